# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The interfaces codecs against the real CDR: rclpy's own serialize/deserialize and DDS wire bytes.

JointTrajectory with 0, 1, 2, 40 and 400 points, 6 joints (and other joint counts), every mix of
empty and full fields; JointState; Odometry and WrenchStamped; malformed bytes are rejected
(ValueError), never misread.
"""

from __future__ import annotations

import itertools
import time

import numpy as np
import pytest
import wing_model.nodes  # noqa: F401

# isort: split

from builtin_interfaces.msg import Duration  # noqa: I100 (after the ROS environment fix)
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import BatteryState, JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from wing_model.interfaces import joint_state_codec, stamped_codec, trajectory_codec
from wing_model.interfaces.stamps import NS_PER_S, stamp_ns

SIX = [
    'left_wing_roll',
    'left_wing_pitch',
    'left_wing_retraction',
    'right_wing_roll',
    'right_wing_pitch',
    'right_wing_retraction',
]
SIZES = (0, 1, 2, 40, 400)
MIXES = list(
    itertools.product((0, 1), repeat=4)
)  # which of positions, velocities, accelerations, effort


def _fields(n_points, n_joints, mix, seed):
    rng = np.random.default_rng(seed)
    return [rng.normal(size=(n_points, n_joints)) if present else None for present in mix]


def _message(stamp, names, offsets, fields, frame=''):
    msg = JointTrajectory(joint_names=list(names))
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp), NS_PER_S)
    msg.header.frame_id = frame
    for i, off in enumerate(offsets):
        p = JointTrajectoryPoint(
            time_from_start=Duration(sec=int(off) // NS_PER_S, nanosec=int(off) % NS_PER_S)
        )
        for name, values in zip(trajectory_codec.FIELDS, fields, strict=True):
            if values is not None:
                setattr(p, name, values[i].tolist())
        msg.points.append(p)
    return msg


def _assert_same(traj, stamp, names, offsets, fields, frame=''):
    assert (traj.stamp, traj.frame_id, traj.joint_names) == (stamp, frame, list(names))
    np.testing.assert_array_equal(traj.offsets, offsets)
    for name, values in zip(trajectory_codec.FIELDS, fields, strict=True):
        got = getattr(traj, name)
        if values is None or not len(names) or not len(offsets):
            assert got is None, name
        else:
            np.testing.assert_array_equal(got, values)


@pytest.mark.parametrize('n_points', SIZES)
@pytest.mark.parametrize('frame', ['', 'base_link_frd'])
def test_rclpy_round_trips_every_field_mix(n_points, frame):
    """
    Encode -> rclpy deserialize gives the message; rclpy serialize -> decode gives the arrays.

    Decode gives them also through the vectorised path once rclpy's size-estimate tail is cut to
    the message's own length.
    """
    for mix in MIXES:
        fields = _fields(n_points, 6, mix, seed=n_points + sum(mix))
        offsets = (
            np.arange(n_points, dtype=np.int64) * 2_777_778 + 3 * NS_PER_S
        )  # crosses whole seconds
        stamp = 12 * NS_PER_S + 345
        ours = trajectory_codec.encode(stamp, SIX, offsets, fields, frame)
        msg = deserialize_message(ours, JointTrajectory)
        assert stamp_ns(msg.header.stamp) == stamp and msg.header.frame_id == frame
        assert list(msg.joint_names) == SIX and len(msg.points) == n_points
        assert [stamp_ns(p.time_from_start) for p in msg.points] == offsets.tolist()
        for name, values in zip(trajectory_codec.FIELDS, fields, strict=True):
            got = [list(getattr(p, name)) for p in msg.points]
            if values is None:
                assert not any(got), (mix, name)
            else:
                np.testing.assert_array_equal(np.array(got).reshape(values.shape), values)
        theirs = serialize_message(_message(stamp, SIX, offsets, fields, frame))
        _assert_same(trajectory_codec.decode(theirs), stamp, SIX, offsets, fields, frame)
        exact = theirs[
            : len(ours)
        ]  # rclpy's buffer is its size estimate; the message is as long as ours
        assert trajectory_codec.layout(exact) is not None, mix
        _assert_same(trajectory_codec.decode(exact), stamp, SIX, offsets, fields, frame)


@pytest.mark.parametrize('n_joints', [0, 1, 7])
def test_other_joint_counts(n_joints):
    names = [f'j{i}' * (i + 1) for i in range(n_joints)]
    for n_points, mix in itertools.product(
        (0, 1, 2, 3), [(1, 1, 1, 1), (1, 0, 0, 0), (0, 0, 0, 0), (0, 1, 0, 1)]
    ):
        fields = _fields(n_points, n_joints, mix, seed=n_points)
        offsets = np.arange(n_points) * 10
        ours = trajectory_codec.encode(5, names, offsets, fields, 'f')
        msg = deserialize_message(ours, JointTrajectory)
        assert list(msg.joint_names) == names and len(msg.points) == n_points
        _assert_same(trajectory_codec.decode(ours), 5, names, offsets, fields, 'f')
        _assert_same(
            trajectory_codec.decode(serialize_message(msg)), 5, names, offsets, fields, 'f'
        )


def test_wire_bytes_of_rclpy_publishers(ros_env):
    """
    The codec gives the length and values of the messages an rclpy publisher puts on DDS.

    The messages are taken with a raw subscription.
    """
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    context = Context()
    rclpy.init(context=context, domain_id=int(ros_env['ROS_DOMAIN_ID']))
    try:
        node = rclpy.create_node('codec_probe', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        got: list[bytes] = []
        pub = node.create_publisher(JointTrajectory, 'codec_check', 50)
        node.create_subscription(JointTrajectory, 'codec_check', got.append, 50, raw=True)
        deadline = time.monotonic() + 30
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        cases = [(n, mix) for n in SIZES for mix in [(1, 1, 1, 0), (0, 0, 0, 0), (1, 0, 0, 1)]]
        sent = []
        for n, mix in cases:
            fields = _fields(n, 6, mix, seed=n)
            offsets = np.arange(n, dtype=np.int64) * 1000
            sent.append((offsets, fields, trajectory_codec.encode(7, SIX, offsets, fields)))
            pub.publish(_message(7, SIX, offsets, fields))
        while len(got) < len(cases) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert len(got) == len(cases)
        for (offsets, fields, ours), wire in zip(sent, got, strict=True):
            assert len(wire) == len(ours)
            assert trajectory_codec.layout(wire) is not None
            _assert_same(trajectory_codec.decode(wire), 7, SIX, offsets, fields)
        executor.shutdown()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


def test_truncated_and_corrupted_messages_are_rejected():
    fields = _fields(3, 6, (1, 1, 1, 0), seed=3)
    data = trajectory_codec.encode(NS_PER_S, SIX, [0, 10, 20], fields, 'frd')
    for cut in range(len(data)):
        with pytest.raises(ValueError):
            trajectory_codec.decode(data[:cut])
    big = trajectory_codec.encode(
        NS_PER_S, SIX, np.arange(40), _fields(40, 6, (1, 1, 1, 0), seed=4)
    )
    for cut in range(0, len(big), 97):
        with pytest.raises(ValueError):
            trajectory_codec.decode(big[:cut])
    with pytest.raises(ValueError):
        trajectory_codec.decode(b'\x00\x01\x00\x00' + b'\xff' * 40)  # absurd counts
    with pytest.raises(ValueError):
        trajectory_codec.decode_stamp(b'\x00\x01\x00\x00\x01\x02')
    # a later point's sequence length changed: the strided check refuses the layout; read exactly,
    # never as if every point repeated point 1
    lay = trajectory_codec.layout(big)
    at = 4 + lay.rest.counts[1] + 5 * lay.stride  # point 6's velocities length
    bad = bytearray(big)
    bad[at:at + 4] = (5).to_bytes(4, 'little')
    assert trajectory_codec.layout(bytes(bad)) is None
    try:
        traj = trajectory_codec.decode(bytes(bad))
    except ValueError:
        pass
    else:
        assert traj.velocities is None or traj.lengths['velocities'] != (6,)


@pytest.mark.parametrize('n_joints', [0, 1, 6, 7])
def test_joint_state_round_trips(n_joints):
    names = [f'joint_{i}' * (i % 2 + 1) for i in range(n_joints)]
    rng = np.random.default_rng(n_joints)
    k = 5
    for mix in itertools.product((0, 1), repeat=3):
        values = [rng.normal(size=(k, n_joints)) if p else None for p in mix]
        stamps = np.arange(k, dtype=np.int64) * 2_777_778 + 5 * NS_PER_S
        blobs = joint_state_codec.encode_joint_states(stamps, names, *values)
        assert len(blobs) == k
        for i, blob in enumerate(blobs):
            msg = deserialize_message(blob, JointState)
            assert stamp_ns(msg.header.stamp) == stamps[i] and list(msg.name) == names
            for name, v in zip(joint_state_codec.FIELDS, values, strict=True):
                got = np.array(getattr(msg, name))
                assert got.size == 0 if v is None or not n_joints else np.array_equal(got, v[i])
            for data in (blob, serialize_message(msg)):
                decoded = joint_state_codec.decode_joint_state(data)
                assert decoded.stamp == stamps[i] and decoded.name == names
                for name, v in zip(joint_state_codec.FIELDS, values, strict=True):
                    expected = np.zeros(0) if v is None or not n_joints else v[i]
                    np.testing.assert_array_equal(getattr(decoded, name), expected)
            # one message alone: the same bytes as the batch encoder's
            one = [None if v is None else v[i] for v in values]
            assert joint_state_codec.encode_joint_state(stamps[i], names, *one) == blob
        for cut in range(0, len(blobs[0]), 3):
            with pytest.raises(ValueError):
                joint_state_codec.decode_joint_state(blobs[0][:cut])


@pytest.mark.parametrize(('frame', 'child'), [('', ''), ('odom', 'base_link_frd'), ('ab', 'xyz')])
def test_odometry_decode_equals_rclpy_fields(frame, child):
    """Every frame-id length (each padding case) gives rclpy's stamp, frame ids and 85 values."""
    rng = np.random.default_rng(len(frame) + 7 * len(child))
    msg = Odometry()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345_678_901
    msg.header.frame_id, msg.child_frame_id = frame, child
    pose, twist = msg.pose.pose, msg.twist.twist
    pose.position.x, pose.position.y, pose.position.z = rng.normal(size=3).tolist()
    q = pose.orientation
    q.x, q.y, q.z, q.w = rng.normal(size=4).tolist()
    msg.pose.covariance = rng.normal(size=36)
    twist.linear.x, twist.linear.y, twist.linear.z = rng.normal(size=3).tolist()
    twist.angular.x, twist.angular.y, twist.angular.z = rng.normal(size=3).tolist()
    msg.twist.covariance = rng.normal(size=36)
    expected = [
        pose.position.x, pose.position.y, pose.position.z, q.x, q.y, q.z, q.w,
        *msg.pose.covariance,
        twist.linear.x, twist.linear.y, twist.linear.z,
        twist.angular.x, twist.angular.y, twist.angular.z,
        *msg.twist.covariance,
    ]  # fmt: skip
    data = serialize_message(msg)
    odom = stamped_codec.decode_odometry(data)
    assert odom.stamp == 12 * NS_PER_S + 345_678_901
    assert (odom.frame_id, odom.child_frame_id) == (frame, child)
    np.testing.assert_array_equal(odom.values, expected)
    assert odom.z == pose.position.z and odom.forward_speed == twist.linear.x
    end = stamped_codec.odometry_values_index(data) + 8 * stamped_codec.ODOMETRY_VALUES
    for cut in range(0, end, 5):
        with pytest.raises(ValueError):
            stamped_codec.decode_odometry(data[:cut])


@pytest.mark.parametrize('frame', ['', 'b', 'base_link_frd'])
def test_wrench_encode_is_read_by_rclpy(frame):
    force, torque = [1.5, -2.25, 3e-3], [-4.0, 5.5, -6.125e2]
    stamp = 3 * NS_PER_S + 7
    data = stamped_codec.encode_wrench(stamp, frame, force, torque)
    msg = deserialize_message(data, WrenchStamped)
    assert stamp_ns(msg.header.stamp) == stamp and msg.header.frame_id == frame
    w = msg.wrench
    assert [w.force.x, w.force.y, w.force.z] == force
    assert [w.torque.x, w.torque.y, w.torque.z] == torque
    # rclpy's bytes at the same offsets (its padding bytes are not zeroed, its buffer may be
    # longer)
    theirs = serialize_message(msg)
    at = stamped_codec.wrench_values_index(data)
    assert at == stamped_codec.wrench_values_index(theirs)
    assert at + 8 * stamped_codec.WRENCH_VALUES == len(data)
    assert theirs[:16] == data[:16] and theirs[at:len(data)] == data[at:]


def test_repeated_structure_is_recognised_by_its_bytes_only():
    """
    The decoder's memo of recent structures never hands one message's names to another.

    Same lengths, another name, another frame or point count: each decodes as itself.
    """
    fields = _fields(4, 6, (1, 1, 0, 0), seed=9)
    renamed = [*SIX[:5], 'right_wing_retractioX']  # same length as the original
    cases = [
        (SIX, 'frd', 4),
        (renamed, 'frd', 4),
        (SIX, 'fre', 4),
        (SIX, 'frd', 3),
        (SIX, 'frd', 4),
    ]
    for names, frame, n in cases * 2:
        offsets = np.arange(n, dtype=np.int64) * 10
        cut = [None if f is None else f[:n] for f in fields]
        data = trajectory_codec.encode(5 * NS_PER_S + n, names, offsets, cut, frame)
        _assert_same(trajectory_codec.decode(data), 5 * NS_PER_S + n, names, offsets, cut, frame)


def test_a_layout_plan_reads_only_messages_of_its_own_sequence_lengths():
    """
    A message of a planned one's names, point count and length, other fields, is not misread.

    Velocities-only and accelerations-only chunks are the same length; each decodes as itself, and
    a point whose count was changed is walked (and refused as truncated), never read by the plan.
    """
    offsets = np.arange(40, dtype=np.int64) * 2_777_778
    values = _fields(40, 6, (1, 1, 1, 1), seed=3)
    velocities = [values[0], values[1], None, None]
    accelerations = [values[0], None, values[2], None]
    for fields in (velocities, accelerations, velocities, accelerations):
        data = trajectory_codec.encode(NS_PER_S, SIX, offsets, fields, 'frd')
        _assert_same(trajectory_codec.decode(data), NS_PER_S, SIX, offsets, fields, 'frd')
    ragged = bytearray(trajectory_codec.encode(NS_PER_S, SIX, offsets, velocities, 'frd'))
    trajectory_codec.decode(bytes(ragged))  # the plan of this layout is known now
    lay = trajectory_codec.layout(bytes(ragged))
    at = 4 + lay.rest.counts[1] + 10 * lay.stride  # point 11's velocity count: 6 -> 5
    ragged[at:at + 4] = (5).to_bytes(4, 'little')
    with pytest.raises(ValueError, match='truncated message'):  # walked, and refused
        trajectory_codec.decode(bytes(ragged))


def test_odometry_encode_is_read_by_rclpy_and_decodes_back():
    values = np.random.default_rng(3).normal(size=stamped_codec.ODOMETRY_VALUES)
    for frame, child in [('odom', 'base_link_frd'), ('', 'c'), ('abc', '')]:
        data = stamped_codec.encode_odometry(9 * NS_PER_S + 1, frame, child, values)
        msg = deserialize_message(data, Odometry)
        assert stamp_ns(msg.header.stamp) == 9 * NS_PER_S + 1
        assert (msg.header.frame_id, msg.child_frame_id) == (frame, child)
        assert msg.pose.pose.position.z == values[stamped_codec.ODOMETRY_Z]
        assert msg.twist.twist.linear.x == values[stamped_codec.ODOMETRY_VX]
        assert msg.twist.covariance[35] == values[-1] and msg.pose.covariance[0] == values[7]
        np.testing.assert_array_equal(stamped_codec.decode_odometry(data).values, values)
        np.testing.assert_array_equal(
            stamped_codec.decode_odometry(serialize_message(msg)).values, values
        )
    with pytest.raises(ValueError):
        stamped_codec.encode_odometry(0, 'odom', 'base', values[:-1])


def test_battery_values_equal_rclpy_fields():
    msg = BatteryState(
        voltage=7.4, temperature=21.5, current=-2.25, charge=1.5, capacity=3.0,
        design_capacity=3.0, percentage=0.5, location='hull',
    )  # fmt: skip
    msg.cell_voltage = [3.7, 3.7]
    msg.header.stamp.sec, msg.header.stamp.nanosec = 4, 5
    msg.header.frame_id = 'batt'
    data = serialize_message(msg)
    stamp, values = stamped_codec.decode_battery(data)
    assert stamp == 4 * NS_PER_S + 5
    for name in stamped_codec.BATTERY:  # float32 on the wire: rclpy's value rounded the same way
        assert values[name] == pytest.approx(getattr(msg, name), rel=1e-7), name
    with pytest.raises(ValueError):
        stamped_codec.decode_battery(data[: stamped_codec.battery_values_index(data) + 20])


@pytest.mark.parametrize(('frame', 'location'), [('', ''), ('batt', 'hull'), ('abc', 'wing_root')])
def test_battery_encode_is_read_by_rclpy(frame, location):
    values = (7.4, float('nan'), -2.25, 1.5, 3.0, 3.25, 0.5)
    codes = (
        BatteryState.POWER_SUPPLY_STATUS_DISCHARGING,
        BatteryState.POWER_SUPPLY_HEALTH_DEAD,
        BatteryState.POWER_SUPPLY_TECHNOLOGY_LIPO,
    )
    data = stamped_codec.encode_battery(
        4 * NS_PER_S + 5, values, *codes, True, location=location, frame_id=frame
    )
    msg = deserialize_message(data, BatteryState)
    assert stamp_ns(msg.header.stamp) == 4 * NS_PER_S + 5 and msg.header.frame_id == frame
    got = [getattr(msg, name) for name in stamped_codec.BATTERY]
    np.testing.assert_array_equal(np.float32(got), np.float32(values))  # float32 on the wire
    assert (msg.power_supply_status, msg.power_supply_health, msg.power_supply_technology) == codes
    assert msg.present and msg.location == location and msg.serial_number == ''
    assert list(msg.cell_voltage) == [] and list(msg.cell_temperature) == []
    # rclpy writes the same message to the same length (its padding bytes are not zeroed)
    assert len(serialize_message(msg)) == len(data)
    assert stamped_codec.decode_battery(data)[1]['percentage'] == 0.5
