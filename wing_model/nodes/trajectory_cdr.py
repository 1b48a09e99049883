"""Fast CDR (XCDR1 little-endian, as rmw_fastrtps writes it) codec for trajectory_msgs/JointTrajectory.

The node graph moves whole chunks of samples per message; building and converting one rclpy point object
per sample costs far more than the physics. Nodes therefore publish the serialized bytes produced here
(``Publisher.publish(bytes)``) and subscribe with ``raw=True``. The bytes are standard
trajectory_msgs/JointTrajectory CDR: any ROS 2 subscriber, bag or tool reads them normally.
Round trips against ``rclpy.serialization`` are checked in test/test_graph_cdr.py. No ROS import.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence

import numpy as np

NS_PER_S = 1_000_000_000
_HEADER = b"\x00\x01\x00\x00"  # CDR_LE encapsulation
_U32 = struct.Struct("<I")
_TIME = struct.Struct("<iI")


class Trajectory:
    """A decoded JointTrajectory: stamp (ns), joint_names, offsets (T,) ns from the stamp, times (T,) ns
    absolute, and positions / velocities / accelerations / effort as (T, J) float arrays (None when a
    point lacks the field for some joint)."""

    __slots__ = ("stamp", "frame_id", "joint_names", "offsets", "times", "positions", "velocities",
                 "accelerations", "effort")

    def __init__(self, stamp, frame_id, joint_names, offsets, fields):
        self.stamp = int(stamp)
        self.frame_id = frame_id
        self.joint_names = joint_names
        self.offsets = np.asarray(offsets, dtype=np.int64)
        self.times = self.stamp + self.offsets
        self.positions, self.velocities, self.accelerations, self.effort = fields


def _string(out: bytearray, text: str) -> None:
    _pad(out, 4)
    data = text.encode() + b"\x00"
    out += _U32.pack(len(data))
    out += data


def _pad(out: bytearray, align: int) -> None:
    rem = (len(out) - 4) % align
    if rem:
        out += b"\x00" * (align - rem)


def _point_layout(sizes: Sequence[int], pos: int) -> tuple[list[int], list[int], int, int]:
    """One point starting at payload offset ``pos``: its sequence-length offsets (4), first-double
    offsets (4; -1 when empty), time_from_start offset and the end offset."""
    lengths, data = [], []
    for n in sizes:
        pos += -pos % 4
        lengths.append(pos)
        pos += 4
        if n:
            pos += -pos % 8
            data.append(pos)
            pos += 8 * n
        else:
            data.append(-1)
    pos += -pos % 4
    return lengths, data, pos, pos + 8


def _layout(n_points: int, sizes: Sequence[int], start: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Payload offsets (bytes after the encapsulation header) of each point's sequence lengths (T, 4),
    first doubles (T, 4; -1 when empty) and time_from_start (T,), and the end offset.

    Every point has the same sequence sizes, so the layout repeats once a point starts at the same
    offset modulo 8 as the first one (after one or two points): no per-point Python loop.
    """
    lengths = np.empty((n_points, 4), dtype=np.int64)
    data = np.full((n_points, 4), -1, dtype=np.int64)
    stamps = np.empty(n_points, dtype=np.int64)
    if n_points == 0:
        return lengths, data, stamps, start
    period, pos = [], start
    while len(period) < n_points:
        point = _point_layout(sizes, pos)
        period.append(point)
        pos = point[3]
        if pos % 8 == start % 8:
            break
    m = len(period)
    stride = pos - start  # bytes per period of m points
    rep = np.arange(n_points) // m
    phase = np.arange(n_points) % m
    base_len = np.array([p[0] for p in period], dtype=np.int64)
    base_data = np.array([p[1] for p in period], dtype=np.int64)
    base_stamp = np.array([p[2] for p in period], dtype=np.int64)
    shift = rep * stride
    lengths[:] = base_len[phase] + shift[:, None]
    data[:] = np.where(base_data[phase] >= 0, base_data[phase] + shift[:, None], -1)
    stamps[:] = base_stamp[phase] + shift
    end = int(stamps[-1]) + 8
    return lengths, data, stamps, end


def encode(stamp: int, joint_names: Sequence[str], offsets_ns: Sequence[int],
           fields: Sequence[np.ndarray | None], frame_id: str = "") -> bytes:
    """Serialize a JointTrajectory.

    stamp: header stamp, ns. offsets_ns: (T,) time_from_start of each point, ns.
    fields: [positions, velocities, accelerations, effort], each (T, J) (SI units) or None (empty).
    """
    out = bytearray(_HEADER)
    out += _TIME.pack(stamp // NS_PER_S, stamp % NS_PER_S)
    _string(out, frame_id)
    _pad(out, 4)
    out += _U32.pack(len(joint_names))
    for name in joint_names:
        _string(out, name)
    _pad(out, 4)
    n_points = len(offsets_ns)
    out += _U32.pack(n_points)
    rows = [None if f is None else np.asarray(f, dtype=float) for f in fields]
    for f in rows:
        if f is not None and (f.ndim != 2 or f.shape[0] != n_points):
            raise ValueError(f"field has shape {f.shape} for {n_points} points")
    sizes = [0 if f is None else f.shape[1] for f in rows]
    lengths, data, stamps, end = _layout(n_points, sizes, len(out) - 4)
    buf = np.zeros(4 + end + (-end % 8), dtype=np.uint8)
    buf[:len(out)] = np.frombuffer(bytes(out), dtype=np.uint8)
    payload = buf[4:]
    u32, f64 = payload.view("<u4"), payload.view("<f8")
    u32[lengths // 4] = np.asarray(sizes, dtype=np.uint32)
    off = np.asarray(offsets_ns, dtype=np.int64)
    u32[stamps // 4] = (off // NS_PER_S).astype(np.uint32)  # int32 sec >= 0
    u32[stamps // 4 + 1] = (off % NS_PER_S).astype(np.uint32)
    for f, (rows_f, n) in enumerate(zip(rows, sizes, strict=True)):
        if n:
            f64[(data[:, f] // 8)[:, None] + np.arange(n)] = rows_f
    return buf[:4 + end].tobytes()


class _Reader:
    def __init__(self, buf):
        if bytes(buf[:2]) != b"\x00\x01":
            raise ValueError("not little-endian CDR")
        self.buf = memoryview(buf)
        self.pos = 4

    def align(self, n):
        rem = (self.pos - 4) % n
        if rem:
            self.pos += n - rem

    def u32(self):
        self.align(4)
        (v,) = _U32.unpack_from(self.buf, self.pos)
        self.pos += 4
        return v

    def time(self):
        self.align(4)
        sec, nsec = _TIME.unpack_from(self.buf, self.pos)
        self.pos += 8
        return sec * NS_PER_S + nsec

    def string(self):
        n = self.u32()
        text = bytes(self.buf[self.pos:self.pos + n - 1]).decode()
        self.pos += n
        return text

    def doubles(self):
        n = self.u32()
        if n == 0:
            return None
        self.align(8)
        a = np.frombuffer(self.buf, dtype="<f8", count=n, offset=self.pos)
        self.pos += 8 * n
        return a


def decode(buf) -> Trajectory:
    """Parse serialized JointTrajectory bytes (as a ``raw=True`` subscription delivers them)."""
    r = _Reader(buf)
    stamp = r.time()
    frame_id = r.string()
    names = [r.string() for _ in range(r.u32())]
    n_points = r.u32()
    n_joints = len(names)
    first = r.pos - 4
    payload = np.frombuffer(r.buf, dtype=np.uint8, offset=4)
    usable = len(payload) - len(payload) % 8
    u32 = payload[:len(payload) - len(payload) % 4].view("<u4")
    f64 = payload[:usable].view("<f8")
    # the layout follows from the sequence lengths of the first point when every point has the same ones
    sizes = []
    pos = first
    for _ in range(4):
        pos += -pos % 4
        sizes.append(int(u32[pos // 4]) if n_points else 0)
        pos += 4 + (-(pos + 4) % 8 if sizes[-1] else 0) + 8 * sizes[-1]
    lengths, data, stamps, end = _layout(n_points, sizes, first)
    if end > len(payload) or not np.array_equal(u32[lengths // 4], np.broadcast_to(sizes, lengths.shape)):
        return _decode_slow(buf)
    offsets = u32[stamps // 4].astype(np.int64) * NS_PER_S + u32[stamps // 4 + 1]
    fields = []
    for f, n in enumerate(sizes):
        if n_points and n == n_joints and n:
            fields.append(f64[(data[:, f] // 8)[:, None] + np.arange(n)].copy())
        else:
            fields.append(None)
    return Trajectory(stamp, frame_id, names, offsets, fields)


def _decode_slow(buf) -> Trajectory:
    """Point-by-point parse (points with differing sequence lengths)."""
    r = _Reader(buf)
    stamp = r.time()
    frame_id = r.string()
    names = [r.string() for _ in range(r.u32())]
    n_points = r.u32()
    columns = [[], [], [], []]
    offsets = np.empty(n_points, dtype=np.int64)
    for i in range(n_points):
        for col in columns:
            col.append(r.doubles())
        offsets[i] = r.time()
    fields = []
    n_joints = len(names)
    for col in columns:
        if n_points and all(a is not None and a.shape[0] == n_joints for a in col):
            fields.append(np.array(col, dtype=float))
        else:
            fields.append(None)
    return Trajectory(stamp, frame_id, names, offsets, fields)


def decode_stamp(buf) -> int:
    """Only the header stamp (ns) of serialized JointTrajectory bytes."""
    return _Reader(buf).time()
