# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The force estimator evaluates the setpoint chunks queued together in one physics call.

Each chunk keeps its own flow (medium and speed of its odometry) along a batch axis, and its
``estimated_torques`` are bit for bit those of one :func:`evaluate_wing` call per chunk: batching
changes the cost, never a result. Under the unsteady model every call stays one chunk (the wake
runs through the stream). The node is built in this process and not spun: chunks are handed to its
callbacks, or published to it and left queued on its subscription, which its callback then takes.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from support.estimator import estimator_builder, loads
from support.nodes import FS, N, NAMES
import wing_model.nodes  # noqa: F401

# isort: split

import rclpy  # noqa: I100 (after the ROS environment fix)
from wing_model.interfaces import stamped_codec, trajectory_codec
from wing_model.interfaces.stamps import seconds_to_ns
from wing_model.nodes import common, intake
from wing_model.paths import config_file
from wing_model.physics import harmonic_joint_kinematics, JointKinematics, mirror_to_port

CHUNKS = 4
GRAPH = ['--params-file', str(config_file('guillemot.yaml'))]
GRAPH += ['--params-file', str(config_file('graph.yaml'))]


@pytest.fixture
def build(monkeypatch, tmp_path):
    """Return make(own yaml text, extra args) -> a ForceEstimator built here; shut down after."""
    path = tmp_path / 'estimator.yaml'

    with estimator_builder(monkeypatch) as make_node:

        def make(own: str, *extra: str):
            path.write_text(f'/**/force_estimator:\n  ros__parameters:\n{own}')
            return make_node([*GRAPH, '--params-file', str(path), *extra])

        yield make


def _chunks():
    """CHUNKS consecutive setpoint chunks of a water stroke: (stamp ns, [angle, rate, accel])."""
    t = np.arange(CHUNKS * N) / FS
    kin = harmonic_joint_kinematics(t, 2.5, np.radians(20.0), np.radians(23.6))
    parts = [slice(k * N, (k + 1) * N) for k in range(CHUNKS)]
    return [(seconds_to_ns(p.start / FS), [np.asarray(a)[p] for a in kin]) for p in parts]


def _encode(stamp, one):
    offsets = [seconds_to_ns(i / FS) for i in range(N)]
    both = [np.concatenate([a, 1.1 * a], axis=1) for a in one]  # (T, 6): the wings differ
    return trajectory_codec.encode(stamp, NAMES, offsets, [*both, None])


def _one_call_each(node, chunks, flows, wrench=False):
    """
    Each chunk's efforts (T, 6) from its own evaluate_wing call at its (medium, speed).

    With ``wrench``: each chunk's total body force and moment instead, (6,), the time mean of the
    starboard wing plus the mirrored port wing.
    """
    v = node._v
    out = []
    for (_, one), (medium, speed) in zip(chunks, flows, strict=True):
        kin = JointKinematics(*(np.stack([a, 1.1 * a]) for a in one))
        rho = v['environment.rho_water'] if medium == 'water' else v['environment.rho_air']
        wing = loads(v, kin, speed, rho)
        if wrench:
            force = mirror_to_port(wing.force_body[0]) + wing.force_body[1]
            moment = mirror_to_port(wing.moment_body[0], pseudo=True) + wing.moment_body[1]
            out.append(np.concatenate([force.mean(axis=0), moment.mean(axis=0)]))
        else:
            out.append(wing.joint_torque.transpose(1, 0, 2).reshape(N, 6))
    return out


def _wrench(raw):
    """(stamp ns, force and moment (6,)) of serialized WrenchStamped bytes."""
    at = stamped_codec.wrench_values_index(raw)
    values = np.frombuffer(raw, dtype='<f8', count=stamped_codec.WRENCH_VALUES, offset=at)
    return trajectory_codec.decode_stamp(raw), values


def _odom(stamp, z, speed):
    """Odometry bytes at ``stamp`` ns: altitude ``z`` m (< 0: water), forward speed m/s."""
    values = np.zeros(stamped_codec.ODOMETRY_VALUES)
    values[stamped_codec.ODOMETRY_Z] = z
    values[stamped_codec.ODOMETRY_VX] = speed
    values[stamped_codec.ODOMETRY_QW] = 1.0
    return stamped_codec.encode_odometry(stamp, 'odom', 'base_link', values)


def test_held_chunks_are_one_call_each_with_its_own_flow(build):
    node = build('    wait_for_odometry: true\n')
    sent, totals = [], []
    node._torque_pub.publish = sent.append
    node._wrench_pubs[2].publish = totals.append
    chunks = _chunks()
    flows = [('water', 1.5), ('water', 2.25), ('air', 9.0), ('water', 0.5)]
    for stamp, one in chunks:
        node._on_setpoints(_encode(stamp, one))  # held: no odom yet
    assert node.chunks == 0 and len(node._pending) == CHUNKS
    for (stamp, _), (medium, speed) in zip(chunks[:-1], flows[:-1], strict=True):
        node._accept_odom(_odom(stamp, -1.0 if medium == 'water' else 5.0, speed))
    assert node.chunks == 0  # accepting odometry alone evaluates nothing
    node._on_odom(_odom(chunks[-1][0], -1.0, flows[-1][1]))  # releases all four at once
    assert node.validator.total_rejected == 0, node.validator.last_problem
    assert (node.chunks, node.physics_calls) == (CHUNKS, 1)
    got = [trajectory_codec.decode(raw) for raw in sent]
    assert [t.stamp for t in got] == [stamp for stamp, _ in chunks]
    for mine, want in zip(got, _one_call_each(node, chunks, flows), strict=True):
        assert np.array_equal(mine.effort, want)  # bit for bit
    # each chunk's total fluid wrench is its own flow's too (window means of the whole batch)
    wrenches = [_wrench(raw) for raw in totals]
    assert [stamp for stamp, _ in wrenches] == [stamp for stamp, _ in chunks]
    for (_, mine), want in zip(wrenches, _one_call_each(node, chunks, flows, True), strict=True):
        np.testing.assert_allclose(mine, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    # the flows reached the physics: another flow gives other torques
    other = _one_call_each(node, chunks, [('water', 1.5)] * CHUNKS)
    assert not np.allclose(got[2].effort, other[2], rtol=1e-6, atol=0.0)


def test_chunks_queued_on_the_subscription_are_taken_by_one_callback(build):
    node = build('    medium: water\n    forward_speed: 1.5\n    wait_for_odometry: false\n')
    sent = []
    node._torque_pub.publish = sent.append
    chunks = _chunks()
    source = rclpy.create_node('setpoints_source')
    try:
        pub = common.publisher(source, 'setpoints')
        deadline = time.monotonic() + 20.0
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert pub.get_subscription_count() == 1
        for stamp, one in chunks:
            pub.publish(_encode(stamp, one))
        first = []
        while not first and time.monotonic() < deadline:
            first = intake.take_queued(node._setpoints_sub, 1)
            time.sleep(0.01)
        assert first, 'no setpoints arrived'
        time.sleep(1.0)  # the other three arrive behind the first (same host, reliable)
        node._on_setpoints(first[0])  # as the executor would for the first message
    finally:
        source.destroy_node()
    assert node.validator.total_rejected == 0, node.validator.last_problem
    assert node.chunks == CHUNKS and node.physics_calls == 1
    assert intake.take_queued(node._setpoints_sub, 1) == []  # nothing left for the executor
    got = [trajectory_codec.decode(raw).effort for raw in sent]
    want = _one_call_each(node, chunks, [('water', 1.5)] * CHUNKS)
    for mine, expected in zip(got, want, strict=True):
        assert np.array_equal(mine, expected)


def test_unsteady_evaluates_one_chunk_per_call(build):
    node = build(
        '    medium: water\n    forward_speed: 1.5\n    wait_for_odometry: true\n',
        '-p',
        'model.hydro_model:=unsteady',
    )
    node._torque_pub.publish = lambda raw: None
    chunks = _chunks()
    for stamp, one in chunks:
        node._on_setpoints(_encode(stamp, one))
    node._on_odom(_odom(chunks[-1][0], -1.0, 1.5))
    assert (node.chunks, node.physics_calls) == (CHUNKS, CHUNKS)
