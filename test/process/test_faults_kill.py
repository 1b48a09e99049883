# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
SIGKILL each node of a recorded mission in turn.

The launcher names it, stops the rest, exits non-zero, and the bag stays readable (closed by the
recorder, or recovered when the recorder itself was killed).
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time

import pytest
from support.wait import wait_for_log
from wing_model.bag import bag_info

pytestmark = pytest.mark.timeout(120)
NODES = ['kinematics_generator', 'force_estimator', 'power_monitor', 'mission_planner', 'recorder']


def _messages_in(bag) -> int:
    """Messages in the complete chunks of a bag being written (0 while it has none or no file)."""
    try:
        return bag_info(bag).message_count
    except Exception:  # noqa: BLE001 - not there yet, or caught between two writes
        return 0


@pytest.mark.parametrize('victim', NODES)
def test_sigkill_mid_mission(tmp_path, ros_env, victim):
    log = tmp_path / 'out.log'
    bag = tmp_path / 'bag'
    with log.open('w') as out:
        proc = subprocess.Popen(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'mission',
                'guillemot',
                '--speed',
                '2',
                '--record',
                str(bag),
                '--verbose',
            ],
            env=ros_env,
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
        )
    try:
        pid = int(wait_for_log(log, rf'started {victim} \(pid (\d+)\)', proc).group(1))
        wait_for_log(log, r'\[mission_planner\]: mission \S+ started: phase', proc)
        # every node constructed (their publishers discovered by the recorder), so the run is
        # mid-mission
        for topic in ('/estimated_torques', '/joint_power', '/setpoints', '/odom'):
            wait_for_log(log, f'subscribed to {topic} ', proc)
        # and the bag holds a flushed chunk: the mission starts as soon as its nodes match, so
        # without this wait a killed recorder can die before its first flush
        deadline = time.monotonic() + 60
        while _messages_in(bag) == 0 and time.monotonic() < deadline:
            time.sleep(0.1)
        subprocess.run(['kill', '-KILL', str(pid)], check=True)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=30)
    text = log.read_text()
    assert proc.returncode != 0, text
    assert f'{victim} exited with code -9 (signal SIGKILL)' in text
    assert 'Traceback' not in text
    info = subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', 'bag', 'info', str(bag)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert info.returncode == 0, info.stdout + info.stderr
    count = int(re.search(r'Messages:\s+(\d+)', info.stdout).group(1))
    assert count > 0
