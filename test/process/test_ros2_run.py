# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Every node starts as ``ros2 run wing_model <node>``: the installed executable, no arguments.

Each runs in an empty working directory on a domain of its own until it spins, then stops on
SIGINT with exit 0; the recorder writes a bag named like ros2 bag record's, the bridge its .rrd.
"""

import re
import signal
import subprocess

import pytest
from support.cli import console_script
from support.wait import reap, wait_for_log
from wing_model.interfaces.topics import NODES


@pytest.mark.parametrize('node', NODES)
def test_node_starts_with_no_arguments_and_stops_cleanly(node, tmp_path, ros_env):
    work = tmp_path / 'cwd'
    work.mkdir()
    log = tmp_path / 'node.log'
    with log.open('w') as out:
        proc = subprocess.Popen(
            [str(console_script(node))], cwd=work, env=ros_env, stdout=out, stderr=out
        )
    try:
        wait_for_log(log, r'executor: (single|events)', proc, timeout=90)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    finally:
        reap(proc)
    text = log.read_text()
    assert proc.returncode == 0, text
    assert 'error' not in text.lower(), text
    if node == 'recorder':
        bags = [p.name for p in work.iterdir()]
        assert len(bags) == 1 and re.fullmatch(r'wing_model_[\d_]+-[\d_]+', bags[0]), bags
        assert (work / bags[0] / 'metadata.yaml').is_file()
    if node == 'rerun_bridge':
        assert (work / 'wing_model.rrd').is_file()
