# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The graph's JointTrajectory CDR codec agrees with rclpy's serializer in both directions.

The codec is wing_model.interfaces.trajectory_codec; its two-point-and-stride layout equals a
point-by-point walk.
"""

import array
import itertools

import numpy as np
import pytest
import wing_model.nodes  # noqa: F401

# isort: split

from builtin_interfaces.msg import Duration  # noqa: I100 (after the ROS environment fix)
from rclpy.serialization import deserialize_message, serialize_message
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from wing_model.interfaces import trajectory_codec
from wing_model.interfaces.stamps import NS_PER_S, stamp_ns
from wing_model.nodes import common

NAMES = ['a', 'bb', 'ccc', 'dddd', 'e', 'ff']


def build_trajectory(
    stamp, joint_names, offsets_ns, positions, velocities=None, accelerations=None, effort=None
):
    """
    Build the reference: a JointTrajectory message object built point by point with rclpy.

    One point per row.
    """
    msg = JointTrajectory()
    msg.header.stamp = common.time_msg(stamp)
    msg.joint_names = list(joint_names)
    for i, off in enumerate(offsets_ns):
        p = JointTrajectoryPoint()
        for name, values in zip(
            trajectory_codec.FIELDS, (positions, velocities, accelerations, effort), strict=True
        ):
            if values is not None:
                setattr(p, name, array.array('d', np.asarray(values[i], dtype=float)))
        p.time_from_start = Duration(sec=off // NS_PER_S, nanosec=off % NS_PER_S)
        msg.points.append(p)
    return msg


def _arrays(n=7, j=6, seed=1):
    rng = np.random.default_rng(seed)
    return [rng.normal(size=(n, j)) for _ in range(4)]


@pytest.mark.parametrize('present', [(1, 1, 1, 1), (1, 1, 1, 0), (1, 0, 0, 1), (1, 0, 1, 0)])
def test_encode_is_read_by_rclpy(present):
    fields = [a if p else None for a, p in zip(_arrays(), present, strict=True)]
    offsets = [k * 2_777_778 for k in range(7)]
    stamp = 12 * 10**9 + 345
    msg = deserialize_message(
        trajectory_codec.encode(stamp, NAMES, offsets, fields, 'frd'), JointTrajectory
    )
    assert stamp_ns(msg.header.stamp) == stamp and msg.header.frame_id == 'frd'
    assert list(msg.joint_names) == NAMES
    assert [stamp_ns(p.time_from_start) for p in msg.points] == offsets
    for name, f in zip(trajectory_codec.FIELDS, fields, strict=True):
        got = np.array([list(getattr(p, name)) for p in msg.points])
        if f is None:
            assert got.size == 0
        else:
            np.testing.assert_array_equal(got, f)


def test_decode_reads_rclpy_bytes():
    pos, vel, acc, eff = _arrays(n=5)
    msg = build_trajectory(7 * 10**9, NAMES, [0, 10, 20, 30, 40], pos, vel, acc, None)
    t = trajectory_codec.decode(serialize_message(msg))
    assert t.stamp == 7 * 10**9 and t.joint_names == NAMES
    np.testing.assert_array_equal(t.times, 7 * 10**9 + np.array([0, 10, 20, 30, 40]))
    np.testing.assert_array_equal(t.positions, pos)
    np.testing.assert_array_equal(t.accelerations, acc)
    assert t.effort is None and t.lengths['effort'] == (0,)
    assert trajectory_codec.decode_stamp(serialize_message(msg)) == 7 * 10**9


def test_round_trip_and_errors():
    fields = _arrays(n=3)
    t = trajectory_codec.decode(trajectory_codec.encode(5, NAMES, [0, 1, 2], fields))
    for a, b in zip((t.positions, t.velocities, t.accelerations, t.effort), fields, strict=True):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError):
        trajectory_codec.encode(0, NAMES, [0, 1], fields)
    with pytest.raises(ValueError):
        trajectory_codec.decode(b'\x01\x00\x00\x00' + bytes(16))


def test_decode_points_with_differing_lengths():
    pos, vel, acc, eff = _arrays(n=3)
    msg = build_trajectory(0, NAMES, [0, 1, 2], pos, vel, acc, eff)
    msg.points[1].velocities = [1.0, 2.0]  # malformed point: the field is then reported absent
    data = serialize_message(msg)
    t = trajectory_codec.decode(data)
    np.testing.assert_array_equal(t.positions, pos)
    np.testing.assert_array_equal(t.effort, eff)
    assert t.velocities is None and t.lengths['velocities'] == (2, 6)


def _layout_point_by_point(n_points, sizes, start):
    """
    Walk the CDR layout point by point (the reference).

    This is what the codec computes from two points.
    """
    lengths, data, stamps, pos = [], [], [], start
    for _ in range(n_points):
        row_l, row_d = [], []
        for n in sizes:
            pos += -pos % 4
            row_l.append(pos)
            pos += 4
            if n:
                pos += -pos % 8
                row_d.append(pos)
                pos += 8 * n
            else:
                row_d.append(-1)
        pos += -pos % 4
        stamps.append(pos)
        pos += 8
        lengths.append(row_l)
        data.append(row_d)
    return lengths, data, stamps, pos


def _layout_from_two_points(n_points, sizes, start):
    """
    Lay out the points by the codec's rule, from two points and a stride.

    Point 0 is at its own offsets, point k >= 1 at point 1's plus (k - 1) strides.
    """
    first = trajectory_codec.point_offsets(sizes, start)
    rest = trajectory_codec.point_offsets(sizes, first.end)
    stride = rest.end - first.end
    lengths, data, stamps = [], [], []
    for k in range(n_points):
        p, shift = (first, 0) if k == 0 else (rest, (k - 1) * stride)
        lengths.append([c + shift for c in p.counts])
        data.append([d + shift if n else -1 for d, n in zip(p.data, sizes, strict=True)])
        stamps.append(p.duration + shift)
    end = first.end + (n_points - 1) * stride if n_points else start
    return lengths, data, stamps, end


def test_periodic_layout_equals_point_by_point_walk():
    for sizes in itertools.product([0, 1, 6, 7], [0, 6], [0, 5], [0, 3, 6]):
        for start in range(0, 16, 4):  # a point starts 4-aligned
            for n in (0, 1, 2, 3, 41):
                assert _layout_from_two_points(n, sizes, start) == _layout_point_by_point(
                    n, sizes, start
                ), (sizes, start, n)


@pytest.mark.parametrize('frame', ['', 'a', 'abcd', 'base_link_frd'])
@pytest.mark.parametrize(
    'present', [(1, 1, 1, 0), (1, 0, 0, 0), (0, 0, 0, 0), (1, 1, 1, 1), (0, 1, 0, 1)]
)
def test_encoded_messages_take_the_vectorised_path(frame, present):
    """
    Every start alignment (frame id and name lengths) and field mix takes the vectorised path.

    layout() accepts the codec's own bytes (exact length, every point's lengths at the strided
    offsets) and decode equals the walk.
    """
    for j, n in ((6, 1), (6, 2), (7, 40), (1, 3)):
        fields = [
            a if p else None for a, p in zip(_arrays(n, j, seed=n + j), present, strict=True)
        ]
        names = [f'j{i}' * (i % 3 + 1) for i in range(j)]
        data = trajectory_codec.encode(3 * 10**9 + 7, names, np.arange(n) * 1000, fields, frame)
        assert trajectory_codec.layout(data) is not None
        fast, walked = trajectory_codec.decode(data), trajectory_codec._walk(data)
        assert (fast.stamp, fast.frame_id, fast.joint_names, fast.lengths) == (
            walked.stamp,
            walked.frame_id,
            walked.joint_names,
            walked.lengths,
        )
        np.testing.assert_array_equal(fast.times, walked.times)
        for name, f in zip(trajectory_codec.FIELDS, fields, strict=True):
            got = getattr(fast, name)
            assert (got is None) == (f is None) and (got is None) == (
                getattr(walked, name) is None
            )
            if f is not None:
                np.testing.assert_array_equal(got, f)
                np.testing.assert_array_equal(getattr(walked, name), f)
