# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
One node process under test.

Its command line, start, stop, and :func:`node_under_test` (the process with a
:class:`support.probe.Probe` of its diagnostics on its domain).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
import signal
import subprocess
import sys

from support.probe import DIAGNOSTICS_ONLY, Probe
import wing_model.nodes  # noqa: F401

# isort: split

from nav_msgs.msg import Odometry  # noqa: I100 (after the ROS environment fix)
from wing_model.nodes import common
from wing_model.paths import config_file

#: The generator's default joint names, in the graph's order; sample rate (Hz) and samples per
#: chunk.
NAMES = [
    'left_wing_roll',
    'left_wing_pitch',
    'left_wing_retraction',
    'right_wing_roll',
    'right_wing_pitch',
    'right_wing_retraction',
]
FS, N = 360.0, 40


def node_command(
    module: str, extra_files: Sequence[Path] = (), params: Sequence[str] = ()
) -> list[str]:
    """
    Return ``python -m wing_model.nodes.<module>`` with its parameter files.

    The files are guillemot.yaml, graph.yaml, then ``extra_files``.
    """
    cmd = [sys.executable, '-m', f'wing_model.nodes.{module}', '--ros-args']
    for f in [config_file('guillemot.yaml'), config_file('graph.yaml'), *extra_files]:
        cmd += ['--params-file', str(f)]
    for p in params:
        cmd += ['-p', p]
    return cmd


def odometry(stamp_ns: int, speed: float = 10.0, z: float = 5.0) -> Odometry:
    msg = Odometry()
    msg.header.stamp = common.time_msg(stamp_ns)
    msg.pose.pose.position.z = z
    msg.pose.pose.orientation.w = 1.0
    msg.twist.twist.linear.x = speed
    return msg


def start(cmd: list[str], env: dict) -> subprocess.Popen:
    return subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )


def stop(proc: subprocess.Popen) -> str:
    """SIGINT, wait, return the output; the process must exit 0 without a traceback."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    elif proc.stdout is None or proc.stdout.closed:  # stopped and read by the test already
        assert proc.returncode == 0
        return ''
    out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 0, out
    assert 'Traceback' not in out, out
    return out


@contextmanager
def node_under_test(
    cmd: list[str],
    env: dict,
    setup: Callable[[Probe], None],
    ready: Callable[[Probe], object],
    what: str,
) -> Iterator[tuple[Probe, subprocess.Popen]]:
    """
    Start ``cmd`` with a probe of its diagnostics on its domain; yield ``(probe, process)``.

    ``setup`` gives the probe its endpoints, and the process is waited for until ``ready``.
    Afterwards the process must stop on SIGINT with exit 0, no traceback.
    """
    proc = start(cmd, env)
    h = Probe(int(env['ROS_DOMAIN_ID']), DIAGNOSTICS_ONLY, name='fault_probe')
    try:
        setup(h)
        h.spin_until(lambda: ready(h), 30.0, what)
        yield h, proc
    finally:
        try:
            stop(proc)
        finally:
            h.close()
