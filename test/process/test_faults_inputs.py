# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Fault injection on real force_estimator and kinematics_generator processes.

Invalid inputs are rejected, counted on /diagnostics and never propagated; the generator obeys the
latched ``estop`` topic.
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Duration
import numpy as np
import pytest
from std_msgs.msg import Bool
from support.nodes import FS, N, NAMES, node_command, node_under_test, odometry
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from wing_model.interfaces import trajectory_codec
from wing_model.nodes import common

pytestmark = pytest.mark.timeout(90)


def _arrays(k: int):
    t = (k * N + np.arange(N)) / FS
    w = 2 * np.pi * 9.0
    pos = np.tile(0.5 * np.sin(w * t)[:, None], (1, 6))
    return t, pos, pos * 0 + 0.5 * w * np.cos(w * t)[:, None], -w * w * pos


def raw_chunk(k: int, names=NAMES, mutate=None) -> bytes:
    t, pos, vel, acc = _arrays(k)
    if mutate:
        mutate(pos, vel, acc)
    ns = [common.seconds_to_ns(x) for x in t]
    return trajectory_codec.encode(ns[0], names, [s - ns[0] for s in ns], [pos, vel, acc, None])


def short_point_chunk(k: int) -> JointTrajectory:
    t, pos, vel, acc = _arrays(k)
    ns = [common.seconds_to_ns(x) for x in t]
    msg = JointTrajectory(joint_names=NAMES)
    msg.header.stamp = common.time_msg(ns[0])
    msg.points = [
        JointTrajectoryPoint(
            positions=pos[i].tolist(),
            velocities=vel[i].tolist(),
            accelerations=acc[i].tolist(),
            time_from_start=Duration(nanosec=ns[i] - ns[0]),
        )
        for i in range(N)
    ]
    msg.points[3].velocities = msg.points[3].velocities[:4]
    return msg


def _set(index, value):
    def mutate(pos, vel, acc):
        (pos, vel, acc)[index][7, 2] = value

    return mutate


def _estimator_probe(h) -> None:
    h.pub = h.node.create_publisher(JointTrajectory, 'setpoints', common.CHAIN_QOS)
    h.odom = h.node.create_publisher(type(odometry(0)), 'odom', common.CHAIN_QOS)
    h.torques = []
    h.node.create_subscription(
        JointTrajectory,
        'estimated_torques',
        lambda raw: h.torques.append(trajectory_codec.decode(raw)),
        common.CHAIN_QOS,
        raw=True,
    )


@pytest.fixture
def estimator(ros_env):
    with node_under_test(
        node_command('force_estimator'),
        ros_env,
        _estimator_probe,
        lambda h: h.pub.get_subscription_count() and h.node.count_publishers('estimated_torques'),
        'force_estimator discovery',
    ) as rig:
        yield rig


def test_estimator_rejects_counts_and_does_not_propagate(estimator):
    h, proc = estimator
    for k in range(3):
        h.pub.publish(raw_chunk(k))
    h.spin_until(lambda: len(h.torques) == 3, what='3 estimated_torques')
    bad = {
        'non_finite': [
            raw_chunk(3, mutate=_set(0, math.nan)),
            raw_chunk(3, mutate=_set(2, -math.inf)),
        ],
        'lengths': [short_point_chunk(3)],
        'names': [raw_chunk(3, names=[*NAMES[:5], 'tail']), raw_chunk(3, names=NAMES[:5])],
        'stamp': [raw_chunk(1)],  # replayed: starts before chunk 2's last sample
        'other': [b'\x00\x01\x00\x00\x07'],  # truncated CDR
    }
    for msgs in bad.values():
        for m in msgs:
            h.pub.publish(m)
    total = sum(len(m) for m in bad.values())
    h.spin_until(
        lambda: h.last('inputs').get('rejected/setpoints') == str(total),
        what=f'{total} rejections',
    )
    d = h.last('inputs')
    for kind, msgs in bad.items():
        assert d[f'rejected/setpoints/{kind}'] == str(len(msgs)), (kind, d)
    assert (
        d['accepted/setpoints'] == '3'
        and d['_level'] == b'\x01'
        and 'invalid input' in d['_message']
    )
    h.pub.publish(raw_chunk(3))  # the next valid chunk is still estimated
    h.spin_until(lambda: len(h.torques) == 4, what='chunk 3 estimated')
    stamps = [t.stamp for t in h.torques]
    assert stamps == [common.seconds_to_ns(k * N / FS) for k in range(4)]
    assert all(np.all(np.isfinite(t.effort)) and np.any(t.effort != 0) for t in h.torques)
    assert proc.poll() is None


def test_estimator_rejects_bad_odometry(estimator):
    h, _ = estimator
    h.odom.publish(odometry(common.seconds_to_ns(1.0)))
    h.odom.publish(odometry(common.seconds_to_ns(2.0), speed=math.nan))
    h.odom.publish(odometry(common.seconds_to_ns(0.5)))  # backwards
    h.odom.publish(odometry(common.seconds_to_ns(1.0)))  # not after the last accepted
    h.odom.publish(b'\x00\x01\x00\x00\x07')  # raw bytes that are no Odometry: counted, not raised
    h.spin_until(lambda: h.last('inputs').get('rejected/odom') == '4', what='4 odom rejections')
    d = h.last('inputs')
    assert (
        d['accepted/odom'],
        d['rejected/odom/non_finite'],
        d['rejected/odom/stamp'],
        d['rejected/odom/other'],
    ) == ('1', '1', '2', '1')


GENERATOR_YAML = """
/**/kinematics_generator:
  ros__parameters:
    speed_factor: 0.0
    max_chunks_in_flight: 2
    ramp_time: 0.25
"""


def _generator_probe(h) -> None:
    """Acknowledge every chunk as the power monitor would (until ``h.acking`` is cleared)."""
    h.ack = h.node.create_publisher(JointTrajectory, 'joint_power', common.CHAIN_QOS)
    h.estop = h.node.create_publisher(Bool, 'estop', common.ESTOP_QOS)
    h.odom = h.node.create_publisher(type(odometry(0)), 'odom', common.CHAIN_QOS)
    h.chunks, h.acking = [], True

    def on_setpoints(raw):
        h.chunks.append(trajectory_codec.decode(raw))
        if h.acking:
            h.ack.publish(raw)  # the acknowledgement is the chunk's stamp (power monitor stand-in)

    h.node.create_subscription(
        JointTrajectory, 'setpoints', on_setpoints, common.CHAIN_QOS, raw=True
    )


@pytest.fixture
def generator(ros_env, tmp_path):
    extra = tmp_path / 'gen.yaml'
    extra.write_text(GENERATOR_YAML)
    with node_under_test(
        node_command('kinematics_generator', [extra]),
        ros_env,
        _generator_probe,
        lambda h: True,
        'nothing',
    ) as rig:
        yield rig


def _roll_peak(traj) -> float:
    return float(np.max(np.abs(traj.positions[:, [0, 3]])))


def test_generator_estop_streams_the_safe_gait_and_release_ramps_back(generator):
    h, _ = generator
    h.spin_until(lambda: len(h.chunks) >= 10, what='10 chunks')
    assert _roll_peak(h.chunks[-1]) == pytest.approx(math.radians(31.0), rel=0.01)
    h.acking = False
    h.spin_until(lambda: h.last('generator').get('in_flight') == '2', what='window full')
    h.estop.publish(Bool(data=True))
    h.spin_until(lambda: h.last('generator').get('state') == 'ESTOP', what='ESTOP')
    produced = int(
        h.last('generator')['chunks']
    )  # every later chunk was produced after the e-stop
    assert h.last('generator')['_level'] == b'\x01' and h.last('generator')['estops'] == '1'
    h.acking = True
    for traj in h.chunks[-2:]:
        h.ack.publish(
            trajectory_codec.encode(traj.stamp, NAMES, [0], [np.zeros((1, 6))] * 3 + [None])
        )
    h.spin_until(lambda: len(h.chunks) >= produced + 5, what='5 chunks in e-stop')
    held = h.chunks[produced:]
    assert all(
        np.all(t.positions == 0) and np.all(t.velocities == 0) and np.all(t.accelerations == 0)
        for t in held
    )
    h.estop.publish(Bool(data=False))
    h.spin_until(
        lambda: h.last('generator').get('state') == 'RUNNING', what='RUNNING after release'
    )
    released = int(h.last('generator')['chunks'])
    h.spin_until(lambda: len(h.chunks) >= released + 6, what='chunks after release')
    after = h.chunks[released:]
    assert after[0].positions[0, 0] == pytest.approx(0.0, abs=1e-9)  # continuous from the hold
    # the 0.25 s ramp (2.25 chunks) is over by the 4th chunk: full amplitude again
    assert _roll_peak(after[5]) == pytest.approx(math.radians(31.0), rel=0.02)
    stamps = np.array([t.stamp for t in h.chunks])
    assert np.all(np.diff(stamps) > 0)  # simulated time kept running, no chunk repeated


def test_generator_rejects_bad_odometry_and_acknowledgements(generator):
    h, _ = generator
    h.spin_until(lambda: len(h.chunks) >= 2 and h.last('generator'), what='running generator')
    h.odom.publish(odometry(common.seconds_to_ns(1.0)))
    h.odom.publish(odometry(common.seconds_to_ns(2.0), z=math.inf))
    h.odom.publish(odometry(common.seconds_to_ns(1.0)))
    h.ack.publish(b'\x00\x01\x00\x00\x01\x02')
    h.spin_until(lambda: h.last('generator').get('rejected_inputs') == '3', what='3 rejections')
    d = h.last('generator')
    assert (
        d['rejected/odom/non_finite'],
        d['rejected/odom/stamp'],
        d['rejected/joint_power/other'],
    ) == ('1', '1', '1')
    n = len(h.chunks)
    h.spin_until(lambda: len(h.chunks) >= n + 3, what='the generator keeps running')
