"""The fast JointTrajectory CDR codec agrees with rclpy's serializer in both directions."""

import numpy as np
import pytest

import wing_model.nodes  # noqa: F401

# isort: split

from rclpy.serialization import deserialize_message, serialize_message
from trajectory_msgs.msg import JointTrajectory

from wing_model.nodes import common, trajectory_cdr

NAMES = ["a", "bb", "ccc", "dddd", "e", "ff"]


def _arrays(n=7, j=6, seed=1):
    rng = np.random.default_rng(seed)
    return [rng.normal(size=(n, j)) for _ in range(4)]


@pytest.mark.parametrize("present", [(1, 1, 1, 1), (1, 1, 1, 0), (1, 0, 0, 1), (1, 0, 1, 0)])
def test_encode_is_read_by_rclpy(present):
    fields = [a if p else None for a, p in zip(_arrays(), present, strict=True)]
    offsets = [k * 2_777_778 for k in range(7)]
    stamp = 12 * 10**9 + 345
    msg = deserialize_message(trajectory_cdr.encode(stamp, NAMES, offsets, fields, "frd"), JointTrajectory)
    assert common.stamp_ns(msg.header.stamp) == stamp and msg.header.frame_id == "frd"
    assert list(msg.joint_names) == NAMES
    assert [common.stamp_ns(p.time_from_start) for p in msg.points] == offsets
    for name, f in zip(("positions", "velocities", "accelerations", "effort"), fields, strict=True):
        got = np.array([list(getattr(p, name)) for p in msg.points])
        if f is None:
            assert got.size == 0
        else:
            np.testing.assert_array_equal(got, f)


def test_decode_reads_rclpy_bytes():
    pos, vel, acc, eff = _arrays(n=5)
    msg = common.build_trajectory(7 * 10**9, NAMES, [0, 10, 20, 30, 40], pos, vel, acc, None)
    t = trajectory_cdr.decode(serialize_message(msg))
    assert t.stamp == 7 * 10**9 and t.joint_names == NAMES
    np.testing.assert_array_equal(t.times, 7 * 10**9 + np.array([0, 10, 20, 30, 40]))
    np.testing.assert_array_equal(t.positions, pos)
    np.testing.assert_array_equal(t.accelerations, acc)
    assert t.effort is None
    assert trajectory_cdr.decode_stamp(serialize_message(msg)) == 7 * 10**9


def test_round_trip_and_errors():
    fields = _arrays(n=3)
    t = trajectory_cdr.decode(trajectory_cdr.encode(5, NAMES, [0, 1, 2], fields))
    for a, b in zip((t.positions, t.velocities, t.accelerations, t.effort), fields, strict=True):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError):
        trajectory_cdr.encode(0, NAMES, [0, 1], fields)
    with pytest.raises(ValueError):
        trajectory_cdr.decode(b"\x01\x00\x00\x00" + bytes(16))


def test_decode_points_with_differing_lengths():
    pos, vel, acc, eff = _arrays(n=3)
    msg = common.build_trajectory(0, NAMES, [0, 1, 2], pos, vel, acc, eff)
    msg.points[1].velocities = [1.0, 2.0]  # malformed point: the field is then reported absent
    t = trajectory_cdr.decode(serialize_message(msg))
    np.testing.assert_array_equal(t.positions, pos)
    np.testing.assert_array_equal(t.effort, eff)
    assert t.velocities is None


def _layout_point_by_point(n_points, sizes, start):
    """Reference: the CDR layout walked point by point (what _layout computes without a loop)."""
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


def test_periodic_layout_equals_point_by_point_walk():
    import itertools

    from wing_model.nodes.trajectory_cdr import _layout

    for sizes in itertools.product([0, 1, 6, 7], [0, 6], [0, 5], [0, 3, 6]):
        for start in range(8):
            for n in (0, 1, 2, 3, 41):
                lengths, data, stamps, end = _layout(n, sizes, start)
                ref = _layout_point_by_point(n, sizes, start)
                assert (lengths.tolist(), data.tolist(), stamps.tolist(), end) == (
                    [list(r) for r in ref[0]], [list(r) for r in ref[1]], ref[2], ref[3]), (sizes, start, n)
