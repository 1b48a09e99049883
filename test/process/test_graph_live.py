# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The running graph: live gait change keeps the stroke phase continuous.

Bad parameters are refused with a reason, SIGINT to the launcher ends every node with exit code 0.
"""

from __future__ import annotations

import math
import signal
import subprocess
import sys

import numpy as np
from rclpy.parameter import Parameter
from support.probe import Probe
from wing_model.nodes import common

FS = 360.0


def _set(probe, node, **values):
    client = probe.parameter_client(node)
    future = client.set_parameters([Parameter(k, value=v) for k, v in values.items()])
    return probe.wait_future(future, 30.0, f'set_parameters on {node}').results


def _stroke_phase(msgs, omega_of_stamp):
    """
    Return the starboard roll stroke phase P = atan2(phi, phidot / omega) per sample.

    Each sample takes its chunk's omega.
    """
    phases, omegas = [], []
    for m in msgs:
        w = omega_of_stamp(common.stamp_ns(m.header.stamp))
        for p in m.points:
            phases.append(math.atan2(p.positions[3], p.velocities[3] / w))
            omegas.append(w)
    return np.array(phases), np.array(omegas)


def test_live_changes_refusals_and_sigint(ros_env):
    probe = Probe(int(ros_env['ROS_DOMAIN_ID']))
    proc = subprocess.Popen(
        [sys.executable, '-m', 'wing_model.cli.main', 'launch', '--speed', '3'],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        probe.spin_until(lambda: len(probe.msgs['setpoints']) >= 5, 60.0, '5 setpoint chunks')

        # refused, with reasons: out of range, read-only, not a medium
        (r,) = _set(probe, 'kinematics_generator', roll_amplitude_deg=500.0)
        assert not r.successful and 'roll_amplitude_deg' in r.reason
        (r,) = _set(probe, 'kinematics_generator', sample_rate=100.0)
        assert not r.successful and 'read-only' in r.reason.lower()
        (r,) = _set(probe, 'force_estimator', medium='lava')
        assert not r.successful and 'air' in r.reason and 'water' in r.reason
        (r,) = _set(probe, 'power_monitor', stale_timeout=0.0)
        assert not r.successful and '> 0' in r.reason

        # live frequency change 9 Hz -> 2.5 Hz: accepted, takes effect at a chunk boundary
        (r,) = _set(probe, 'kinematics_generator', frequency=2.5)
        assert r.successful, r.reason
        probe.spin_until(
            lambda: _has_slow_chunks(probe.msgs['setpoints'], 3), 60.0, '3 chunks at 2.5 Hz'
        )
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            output = proc.communicate(timeout=60)[0]
        except subprocess.TimeoutExpired:
            proc.kill()
            output = proc.communicate()[0]
        probe.close()
    assert proc.returncode == 0, output  # the launcher returns 0 only if every node exited with 0
    assert 'received SIGINT' in output

    msgs = probe.msgs['setpoints']
    first_slow = min(common.stamp_ns(m.header.stamp) for m in msgs if _is_slow(m))
    phase, omega = _stroke_phase(msgs, lambda s: 2 * math.pi * (2.5 if s >= first_slow else 9.0))
    # every step of the stroke phase, across the change too, is the frequency in force over that
    # step (that of the earlier sample) times dt: P is the integral of 2 pi f dt
    step = np.mod(np.diff(phase), 2 * math.pi)
    np.testing.assert_allclose(step, omega[:-1] / FS, atol=1e-9)
    assert omega[0] != omega[-1]
    # and the angle itself never jumps by more than a 9 Hz step
    roll = np.concatenate([[p.positions[3] for p in m.points] for m in msgs])
    assert np.max(np.abs(np.diff(roll))) <= math.radians(31) * 2 * math.pi * 9.0 / FS + 1e-12


def _is_slow(msg) -> bool:
    """Return whether a chunk is at 2.5 Hz: roll rate / sqrt(phi0^2 - phi^2) = omega."""
    p = msg.points[0]
    phi0 = math.radians(31.0)
    w = abs(p.velocities[3]) / max(math.sqrt(max(phi0**2 - p.positions[3] ** 2, 0.0)), 1e-9)
    return w < 2 * math.pi * 5


def _has_slow_chunks(msgs, n) -> bool:
    return sum(_is_slow(m) for m in msgs) >= n
