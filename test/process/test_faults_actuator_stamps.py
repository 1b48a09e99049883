# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A forged setpoints stamp on a real mock_actuator process (issue 18).

The process has the graph parameter files, so the stamp gate has the generator's chunking. A chunk
stamped 1e6 s is refused and counted, never integrated; the actuator keeps following the real
chunks and SIGTERM ends it with exit 0.
"""

from __future__ import annotations

import os
import signal
import time

from builtin_interfaces.msg import Duration
from conftest import next_domain_id
import numpy as np
import pytest
from sensor_msgs.msg import JointState
from support.nodes import FS, N, NAMES, node_command, node_under_test
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from wing_model.interfaces import trajectory_codec
from wing_model.nodes import common
from wing_model.paths import config_file

pytestmark = pytest.mark.timeout(120)
FORGED_S = 1.0e6


def _times(k: int) -> tuple[np.ndarray, list[int]]:
    t = (k * N + np.arange(N)) / FS
    return t, [common.seconds_to_ns(x) for x in t]  # as the generator stamps samples


def chunk(k: int) -> JointTrajectory:
    """Setpoints chunk k: a 2 Hz, 0.3 rad sine on every joint."""
    t, ns = _times(k)
    pos = np.tile(0.3 * np.sin(2 * np.pi * 2.0 * t)[:, None], (1, len(NAMES)))
    msg = JointTrajectory(joint_names=list(NAMES))
    msg.header.stamp = common.time_msg(ns[0])
    msg.points = [
        JointTrajectoryPoint(
            positions=row.tolist(), time_from_start=Duration(nanosec=ns[i] - ns[0])
        )
        for i, row in enumerate(pos)
    ]
    return msg


def torque_chunk(k: int, stamp_ns: int | None = None) -> bytes:
    """estimated_torques chunk k (CDR bytes), optionally with a forged stamp."""
    _t, ns = _times(k)
    zeros = np.zeros((N, len(NAMES)))
    return trajectory_codec.encode(
        ns[0] if stamp_ns is None else stamp_ns,
        NAMES,
        [s - ns[0] for s in ns],
        [zeros, zeros, zeros, zeros + 0.1],
    )


def _actuator_probe(h) -> None:
    h.states = []  # (wall time, JointState)
    h.pub = h.node.create_publisher(JointTrajectory, 'setpoints', common.CHAIN_QOS)
    h.node.create_subscription(
        JointState,
        'joint_states',
        lambda m: h.states.append((time.monotonic(), m)),
        common.JOINT_STATES_QOS,
    )


def _overrides(tmp_path, node: str, text: str):
    """
    Return a parameter file for ``node``.

    A file, because a plain -p loses against the node keys of the config files.
    """
    path = tmp_path / f'{node}_overrides.yaml'
    path.write_text(
        f'/**/{node}:\n  ros__parameters:\n' + ''.join(f'    {line}\n' for line in text.split(';'))
    )
    return path


def _forged() -> object:
    msg = chunk(0)
    msg.header.stamp = common.time_msg(
        common.seconds_to_ns(FORGED_S)
    )  # valid content, stamp 1e6 s
    return msg


def test_forged_stamp_is_refused_counted_and_sigterm_exits_zero(tmp_path):
    env = dict(os.environ, ROS_DOMAIN_ID=str(next_domain_id()), PYTHONUNBUFFERED='1')
    # graph.yaml gives the generator's chunking: 40 samples at 360 Hz, window 8
    extra = _overrides(
        tmp_path,
        'mock_actuator',
        'diagnostics_period: 0.2;use_sim_time: false;setpoint_timeout: 30.0',
    )
    cmd = node_command('mock_actuator', [config_file('mock_actuator.yaml'), extra])
    with node_under_test(
        cmd,
        env,
        _actuator_probe,
        lambda h: h.pub.get_subscription_count() > 0,
        'mock_actuator to subscribe',
    ) as (h, proc):
        for k in range(2):
            h.pub.publish(chunk(k))
        h.spin_until(lambda: len(h.states) >= 2 * N, what='the states of chunks 0 and 1')
        h.pub.publish(_forged())
        h.spin_until(
            lambda: h.last('actuator').get('rejected/setpoints/stamp') == '1',
            what='the forged chunk refused',
        )
        d = h.last('actuator')
        assert d['accepted/setpoints'] == '2' and d['chunks'] == '2'
        assert 'chunk periods ahead' in d['last_rejection'] and 'invalid input' in d['_message']
        assert float(d['sim_time_s']) == pytest.approx(
            (2 * N - 1) / 360.0, abs=1e-6
        )  # not moved to 1e6 s
        for k in (2, 3):  # the real chunks after it are followed, sample by sample
            h.pub.publish(chunk(k))
        h.spin_until(lambda: len(h.states) >= 4 * N, what='the states of chunks 2 and 3')
        stamps = [common.stamp_ns(m.header.stamp) for _, m in h.states]
        assert stamps == [common.seconds_to_ns(i / 360.0) for i in range(4 * N)]
        assert list(h.states[-1][1].name) == NAMES
        h.spin_until(
            lambda: h.last('actuator').get('chunks') == '4', what='4 chunks on /diagnostics'
        )
        assert h.last('actuator')['rejected/setpoints'] == '1'
        proc.send_signal(signal.SIGTERM)
        out, _ = proc.communicate(timeout=20)
        assert proc.returncode == 0, out
        assert 'Traceback' not in out


def _state(stamp_ns: int, velocity: float = 1.0, effort: float = 0.5) -> JointState:
    msg = JointState(
        name=list(NAMES), position=[0.0] * 6, velocity=[velocity] * 6, effort=[effort] * 6
    )
    msg.header.stamp = common.time_msg(stamp_ns)
    return msg


def _measured_probe(h) -> None:
    h.torques = h.node.create_publisher(JointTrajectory, 'estimated_torques', common.CHAIN_QOS)
    h.states_pub = h.node.create_publisher(JointState, 'joint_states', common.JOINT_STATES_QOS)


def test_power_monitor_refuses_forged_stamps_of_its_measured_inputs(ros_env, tmp_path):
    """
    The actuator's output side: the power monitor refuses forged stamps of its measured inputs.

    The power monitor (power_source measured) refuses a joint state and an estimated_torques chunk
    stamped 1e6 s, counts them, and pairs the real states with the real chunks.
    """
    forged = common.seconds_to_ns(FORGED_S)
    cmd = node_command(
        'power_monitor', [_overrides(tmp_path, 'power_monitor', 'power_source: measured')]
    )
    with node_under_test(
        cmd,
        ros_env,
        _measured_probe,
        lambda h: h.torques.get_subscription_count() and h.states_pub.get_subscription_count(),
        'power_monitor discovery',
    ) as (h, proc):
        for i in range(N):
            h.states_pub.publish(_state(common.seconds_to_ns(i / 360.0)))
        h.states_pub.publish(_state(forged, velocity=1e3))  # would end every pairing
        h.spin_until(
            lambda: h.last('power').get('invalid_inputs') == '1', what='the forged state refused'
        )
        h.torques.publish(torque_chunk(0))
        h.spin_until(lambda: h.last('power').get('chunks') == '1', what='chunk 0 counted')
        # 6 joints x 0.5 N m x 1 rad/s over the chunk's 39 sample intervals, from the real states
        # only
        assert float(h.last('power')['energy_used_J']) == pytest.approx(
            3.0 * (N - 1) / 360.0, rel=1e-5
        )
        h.torques.publish(torque_chunk(1, stamp_ns=forged))
        h.spin_until(
            lambda: h.last('power').get('invalid_inputs') == '2', what='the forged chunk refused'
        )
        for i in range(N, 2 * N):
            h.states_pub.publish(_state(common.seconds_to_ns(i / 360.0)))
        h.torques.publish(torque_chunk(1))
        h.spin_until(lambda: h.last('power').get('chunks') == '2', what='chunk 1 counted')
        d = h.last('power')
        assert float(d['energy_used_J']) == pytest.approx(3.0 * (2 * N - 1) / 360.0, rel=1e-5)
        assert d['measured_gaps'] == '0' and d['invalid_inputs'] == '2'
        assert proc.poll() is None
