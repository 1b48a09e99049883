# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
SIGINT at random moments during a recorded ``wing-model launch --duration ...``.

The recorder runs as ``wing_model.bag.recorder_command``. Every process exits 0 without a traceback
and the bag is complete (closed MCAP with summary and footer, ``wing-model bag info`` reads it
without warnings).

The moment of the interrupt is the variable under test: a seeded uniform delay after the launcher
has started the last node (still importing) up to a few seconds into the run.
"""

from __future__ import annotations

import random
import re
import signal
import subprocess
import sys
import time

from mcap.reader import make_reader
import pytest
from support.wait import reap
from wing_model.bag import recorder_command

pytestmark = pytest.mark.timeout(90)
MOMENTS = [round(random.Random(7).uniform(0.0, 4.0), 2) for _ in range(3)] + [0.0]


def _wait_line(proc, pattern: str, lines: list[str], timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        assert line, f'launch ended before {pattern!r}:\n{"".join(lines)}'
        lines.append(line)
        if re.search(pattern, line):
            return
    raise AssertionError(f'no {pattern!r} within {timeout} s')


@pytest.mark.parametrize('moment', MOMENTS)
def test_sigint_during_recorded_launch_leaves_a_complete_bag(tmp_path, ros_env, moment):
    bag = tmp_path / 'bag'
    rec = subprocess.Popen(
        recorder_command(bag),
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    first = rec.stdout.readline()  # the recorder's first log line: bag open, discovering topics
    assert bag.is_dir(), first + rec.stdout.read() if rec.poll() is not None else first
    launch = subprocess.Popen(
        [sys.executable, '-m', 'wing_model.cli.main', 'launch', '--duration', '30'],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    lines: list[str] = []
    try:
        _wait_line(launch, r'started kinematics_generator', lines)
        deadline = time.monotonic() + moment
        while time.monotonic() < deadline:  # the interrupt moment (not a wait for a condition)
            time.sleep(0.01)
        for proc in (launch, rec):
            proc.send_signal(signal.SIGINT)
        out_launch = ''.join(lines) + launch.communicate(timeout=60)[0]
        out_rec = first + rec.communicate(timeout=60)[0]
    finally:
        reap(launch, rec)
    assert launch.returncode == 0, out_launch
    assert rec.returncode == 0, out_rec
    assert 'Traceback' not in out_launch + out_rec
    files = sorted(bag.glob('*.mcap'))
    assert len(files) == 1, list(bag.iterdir())
    with files[0].open('rb') as f:
        assert make_reader(f).get_summary() is not None  # closed: summary and footer written
    info = subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', 'bag', 'info', str(bag)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert info.returncode == 0, info.stdout + info.stderr
    assert 'warning:' not in info.stdout, info.stdout
    assert re.search(r'Messages:\s+\d+', info.stdout)
