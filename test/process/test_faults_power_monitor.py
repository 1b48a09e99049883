# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Fault injection on a real power_monitor process.

Bad odometry and bad torque chunks are rejected, counted on /diagnostics and never reach the energy
counter.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.nodes import NAMES, node_command, node_under_test, odometry
from test_faults_inputs import _arrays
from trajectory_msgs.msg import JointTrajectory
from wing_model.interfaces import trajectory_codec
from wing_model.nodes import common

pytestmark = pytest.mark.timeout(90)


def torque_chunk(k: int, effort_value: float = 0.1) -> bytes:
    t, pos, vel, acc = _arrays(k)
    ns = [common.seconds_to_ns(x) for x in t]
    effort = np.full_like(pos, effort_value)
    return trajectory_codec.encode(ns[0], NAMES, [s - ns[0] for s in ns], [pos, vel, acc, effort])


def _monitor_probe(h) -> None:
    h.torques = h.node.create_publisher(JointTrajectory, 'estimated_torques', common.CHAIN_QOS)
    h.odom = h.node.create_publisher(type(odometry(0)), 'odom', common.CHAIN_QOS)


@pytest.fixture
def monitor(ros_env):
    with node_under_test(
        node_command('power_monitor'),
        ros_env,
        _monitor_probe,
        lambda h: h.torques.get_subscription_count() and h.odom.get_subscription_count(),
        'power_monitor discovery',
    ) as rig:
        yield rig


def test_power_monitor_rejects_bad_inputs_and_keeps_counting(monitor):
    h, proc = monitor
    h.odom.publish(odometry(0, speed=1.5, z=-3.0))  # valid: water, so the joint power is counted
    h.odom.publish(odometry(common.seconds_to_ns(1.0), speed=math.nan, z=-3.0))
    h.odom.publish(odometry(common.seconds_to_ns(0.5), speed=1.5, z=math.inf))
    h.torques.publish(torque_chunk(0))
    h.spin_until(lambda: h.last('power').get('chunks') == '1', what='chunk 0 counted')
    bad_effort = torque_chunk(1, effort_value=math.nan)
    h.torques.publish(bad_effort)
    h.torques.publish(torque_chunk(0))  # replayed: stamp not after the last accepted chunk
    h.spin_until(lambda: h.last('power').get('invalid_inputs') == '4', what='4 rejected inputs')
    d = h.last('power')
    assert d['chunks'] == '1' and 'invalid input' in d['_message']
    assert math.isfinite(float(d['energy_used_J']))
    h.torques.publish(torque_chunk(1))  # the next valid chunk still counts
    h.spin_until(lambda: h.last('power').get('chunks') == '2', what='chunk 1 counted')
    assert math.isfinite(float(h.last('power')['energy_used_J']))
    assert proc.poll() is None
