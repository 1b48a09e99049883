# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The graph's one CDR codec for trajectory_msgs/JointTrajectory (numpy in, numpy out; no ROS import).

Chunks of samples travel as standard JointTrajectory CDR (XCDR1 little endian, as rmw_fastrtps
writes it): nodes publish the bytes made here (``Publisher.publish(bytes)``) and subscribe with
``raw=True``; any ROS 2 subscriber, bag or tool reads them as normal messages.
sensor_msgs/JointState is in :mod:`wing_model.interfaces.joint_state_codec`; the CDR primitives all
three codecs share are :mod:`wing_model.interfaces.cdr`.

Layout from two points and a stride: CDR aligns every item to at most 8 bytes (relative to the end
of the 4-byte encapsulation header) and the padding before a point's first ``float64`` block
absorbs the point's start alignment, so every point *ends* at the same alignment (a point without
doubles is 24 bytes, a multiple of 8). Point 0 may therefore differ, but points 1, 2, ... repeat
point 1's layout with one constant stride. :func:`layout` walks only points 0 and 1, then checks
every point's four sequence lengths at the strided offsets and that the points end the message
exactly (a wire message has no trailing bytes; fewer than 4 are tolerated as alignment padding).
Values are then read and written as strided numpy views: no per-point Python loop.

A message that does not repeat one layout (points with differing sequence lengths) is walked point
by point with bounds checks (:func:`decode` gives the same :class:`Trajectory`); bytes that are not
a JointTrajectory (truncated, garbage, big endian) raise ``ValueError``. Trailing bytes after the
last point are ignored on that path as DDS readers ignore them
(``rclpy.serialization.serialize_message`` returns a buffer of its size estimate, longer than the
message).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from wing_model.interfaces import trajectory_plan
from wing_model.interfaces.cdr import (
    ENCAPSULATION,
    read_f64_sequence,
    read_header,
    read_strings,
    read_u32,
    strided,
    TIME,
    U32,
    write_header,
    write_stamp,
    write_strings,
)
from wing_model.interfaces.stamps import NS_PER_S

#: Point fields in message order.
FIELDS = ('positions', 'velocities', 'accelerations', 'effort')
_MIN_POINT = 4 * 4 + 8  # four empty sequences and time_from_start


# ------------------------------------------------------------------------------------------ layout
class PointOffsets(NamedTuple):
    """
    Payload offsets of one point.

    Each field's sequence length and first double, time_from_start.
    """

    counts: tuple[int, int, int, int]
    data: tuple[int, int, int, int]
    duration: int
    end: int


def point_offsets(sizes: Sequence[int], pos: int) -> PointOffsets:
    """
    Return the offsets of a point with sequence lengths ``sizes``.

    (one per field) starting at payload ``pos``.
    """
    return _point_offsets(tuple(int(n) for n in sizes), int(pos))


@lru_cache(maxsize=256)
def _point_offsets(sizes: tuple[int, ...], pos: int) -> PointOffsets:
    counts, data = [], []
    for n in sizes:
        pos += -pos % 4
        counts.append(pos)
        pos += 4
        if n:
            pos += -pos % 8
        data.append(pos)
        pos += 8 * n
    pos += -pos % 4
    return PointOffsets(tuple(counts), tuple(data), pos, pos + 8)


class TrajectoryLayout(NamedTuple):
    """
    Where everything of one JointTrajectory message is.

    (payload offsets; buffer index = offset + 4).

    Point 0 at ``first``; point k >= 1 at ``rest`` + (k - 1) ``stride`` (``rest`` = ``first`` and
    stride 0 with one point). ``sizes``: every point's sequence length per field. ``end``: end of
    the message.
    """

    stamp: int
    frame_id: str
    joint_names: list[str]
    n_points: int
    sizes: tuple[int, int, int, int]
    first: PointOffsets
    rest: PointOffsets
    stride: int
    end: int


#: The structure before the points of recently decoded messages (frame id, joint names, point
#: count: bytes 12 to the first point), newest first, with what they decode to. The graph's
#: messages repeat it on every chunk, so a byte comparison replaces reading the strings again.
_RECENT_PREFIXES: list[tuple[int, bytes, str, tuple[str, ...], int]] = []
_MAX_PREFIXES = 8


def _known_prefix(buf) -> tuple[int, bytes, str, tuple[str, ...], int] | None:
    """Return the entry of :data:`_RECENT_PREFIXES` that ``buf`` repeats (None: none)."""
    if bytes(buf[:2]) != ENCAPSULATION[:2]:
        return None
    for entry in _RECENT_PREFIXES:
        if buf[12:entry[0]] == entry[1]:
            return entry
    return None


def _points_start(buf) -> tuple[int, str, list[str], int, int]:
    known = _known_prefix(buf)
    if known is None:
        _, frame_id, pos = read_header(buf)
        names, pos = read_strings(buf, pos)
        pos += -pos % 4
        n_points = read_u32(buf, pos)
        pos += 4
        known = (pos + 4, bytes(buf[12:pos + 4]), frame_id, tuple(names), n_points)
        _RECENT_PREFIXES.insert(0, known)
        del _RECENT_PREFIXES[_MAX_PREFIXES:]
    end, _, frame_id, names, n_points = known
    pos = end - 4
    if n_points * _MIN_POINT > len(buf) - 4 - pos:
        raise ValueError(f'{n_points} points cannot fit in the {len(buf) - 4 - pos} bytes left')
    sec, nsec = TIME.unpack_from(buf, 4)
    return sec * NS_PER_S + nsec, frame_id, list(names), n_points, pos


def layout(buf) -> TrajectoryLayout | None:
    """
    Return the layout of serialized JointTrajectory bytes if every point repeats one layout.

    (see the module docstring) and the points end the message; None if not (walk it with
    :func:`decode`). ValueError for bytes that are not a JointTrajectory header.
    """
    buf = memoryview(buf).cast('B') if not isinstance(buf, bytes | bytearray) else buf
    stamp, frame_id, names, n_points, pos = _points_start(buf)
    if n_points == 0:
        empty = PointOffsets((pos,) * 4, (pos,) * 4, pos, pos)
        return (
            TrajectoryLayout(stamp, frame_id, names, 0, (0, 0, 0, 0), empty, empty, 0, pos)
            if len(buf) - 4 - pos < 4
            else None
        )
    sizes, at = [], pos
    for _ in FIELDS:  # point 0's sequence lengths decide every point's layout
        at += -at % 4
        n = read_u32(buf, at)
        if n * 8 > len(buf):
            return None
        sizes.append(n)
        at += 4 + (-(at + 4) % 8 if n else 0) + 8 * n
    first = point_offsets(sizes, pos)
    rest = point_offsets(sizes, first.end) if n_points > 1 else first
    stride = rest.end - first.end if n_points > 1 else 0
    end = first.end + (n_points - 1) * stride
    if not 0 <= len(buf) - 4 - end < 4:
        return None  # truncated, longer (another layout or trailing data): walk it
    # every later point's four sequence lengths, read at the strided offsets, in one pass
    if n_points > 1:
        block = np.ndarray(
            (n_points - 1, stride), dtype=np.uint8, buffer=buf, offset=4 + first.end
        )
        columns, expected = _count_bytes(tuple(sizes), rest.counts, first.end)
        if not (block[:, columns] == expected).all():
            return None
    return TrajectoryLayout(
        stamp, frame_id, names, n_points, tuple(sizes), first, rest, stride, end
    )


@lru_cache(maxsize=256)
def _count_bytes(
    sizes: tuple[int, ...], counts: tuple[int, ...], base: int
) -> tuple[np.ndarray, np.ndarray]:
    """Return the byte columns of the four sequence lengths in a point's row, and their bytes."""
    columns = (np.asarray(counts) - base)[:, None] + np.arange(4)
    return columns.ravel(), np.array(sizes, dtype='<u4').view(np.uint8)


# ------------------------------------------------------------------------------------------ decode
class Trajectory:
    """
    A decoded JointTrajectory.

    ``stamp`` (ns), ``frame_id``, ``joint_names``, ``offsets`` (T,) ns from the stamp, ``times``
    (T,) ns absolute, and ``positions`` / ``velocities`` / ``accelerations`` / ``effort`` as (T, J)
    float arrays (None unless every point has one value per joint); ``lengths[field]`` = the
    distinct per-point sequence lengths of that field (sorted tuple; () without points).
    """

    __slots__ = ('stamp', 'frame_id', 'joint_names', 'offsets', 'times', 'lengths', *FIELDS)

    def __init__(self, stamp, frame_id, joint_names, offsets, fields, lengths):
        self.stamp = int(stamp)
        self.frame_id = frame_id
        self.joint_names = list(joint_names)
        self.offsets = np.asarray(offsets, dtype=np.int64)
        self.times = self.stamp + self.offsets
        self.positions, self.velocities, self.accelerations, self.effort = fields
        self.lengths = dict(zip(FIELDS, lengths, strict=True))


def decode(buf) -> Trajectory:
    """
    Parse serialized JointTrajectory bytes (``raw=True`` subscription, bag).

    Vectorised over points when they repeat one layout, else walked point by point. ValueError when
    the bytes are not a JointTrajectory.
    """
    buf = memoryview(buf).cast('B') if not isinstance(buf, bytes | bytearray) else buf
    known = _known_prefix(buf)
    plan = None if known is None else _PLANS.get((known[0], len(buf)))
    if plan is not None:
        got = trajectory_plan.read(plan, buf)
        if got is not None:
            sec, nsec = TIME.unpack_from(buf, 4)
            return Trajectory(sec * NS_PER_S + nsec, known[2], known[3], *got, plan.lengths)
    lay = layout(buf)
    if lay is None:
        return _walk(buf)
    t, j = lay.n_points, len(lay.joint_names)
    if t:  # the next message of this structure and length is read by the plan
        _remember_plan(buf, lay)
    lengths = [(n,) if t else () for n in lay.sizes]
    stride = lay.stride
    if t == 1 or (
        t > 1
        and lay.rest.duration - lay.first.duration == stride
        and all(r - f == stride for r, f in zip(lay.rest.data, lay.first.data, strict=True))
    ):
        # point 0 sits on the same stride as the others (the usual case): one view per field
        fields = [
            strided(buf, '<f8', at + 4, t, stride, j).copy() if n == j and j else None
            for n, at in zip(lay.sizes, lay.first.data, strict=True)
        ]
        d0 = lay.first.duration + 4
        offsets = strided(buf, '<i4', d0, t, stride).astype(np.int64) * NS_PER_S + strided(
            buf, '<u4', d0 + 4, t, stride
        )
        return Trajectory(lay.stamp, lay.frame_id, lay.joint_names, offsets, fields, lengths)
    offsets = np.empty(t, dtype=np.int64)
    fields = [np.empty((t, j)) if t and n == j and j else None for n in lay.sizes]
    if t:
        sec, nsec = TIME.unpack_from(buf, lay.first.duration + 4)
        offsets[0] = sec * NS_PER_S + nsec
        for values, at in zip(fields, lay.first.data, strict=True):
            if values is not None:
                values[0] = np.frombuffer(buf, dtype='<f8', count=j, offset=at + 4)
    if t > 1:
        rest = t - 1
        for values, at in zip(fields, lay.rest.data, strict=True):
            if values is not None:
                values[1:] = strided(buf, '<f8', at + 4, rest, stride, j)
        d1 = lay.rest.duration + 4
        offsets[1:] = strided(buf, '<i4', d1, rest, stride).astype(np.int64) * NS_PER_S + strided(
            buf, '<u4', d1 + 4, rest, stride
        )
    return Trajectory(lay.stamp, lay.frame_id, lay.joint_names, offsets, fields, lengths)


#: Plans of recently decoded layouts by (payload offset of point 0 + 4, message length): with the
#: prefix bytes equal (:func:`_known_prefix`) only the sequence lengths can differ, and
#: :func:`trajectory_plan.read` compares those of every point before it reads a value.
_PLANS: dict[tuple[int, int], trajectory_plan.Plan] = {}


def _remember_plan(buf, lay: TrajectoryLayout) -> None:
    known = _known_prefix(buf)
    if known is None:
        return
    if len(_PLANS) >= _MAX_PREFIXES:
        _PLANS.pop(next(iter(_PLANS)))
    _PLANS[(known[0], len(buf))] = trajectory_plan.make_plan(
        lay.first, lay.rest, lay.stride, lay.n_points, lay.sizes, len(lay.joint_names)
    )


def _walk(buf) -> Trajectory:
    """Point-by-point parse with bounds checks (points whose sequence lengths differ)."""
    stamp, frame_id, names, n_points, pos = _points_start(buf)
    columns: list[list] = [[] for _ in FIELDS]
    offsets = np.empty(n_points, dtype=np.int64)
    for i in range(n_points):
        for col in columns:
            n, data, pos = read_f64_sequence(buf, pos)
            col.append(
                np.frombuffer(buf, dtype='<f8', count=n, offset=data + 4) if n else np.zeros(0)
            )
        pos += -pos % 4
        if pos + 12 > len(buf):
            raise ValueError(f'truncated message: point {i} has no time_from_start')
        sec, nsec = TIME.unpack_from(buf, pos + 4)
        offsets[i] = sec * NS_PER_S + nsec
        pos += 8
    j = len(names)
    fields, lengths = [], []
    for col in columns:
        sizes = tuple(sorted({len(a) for a in col}))
        lengths.append(sizes)
        fields.append(
            np.array(col, dtype=float).reshape(n_points, j) if sizes == (j,) and j else None
        )
    return Trajectory(stamp, frame_id, names, offsets, fields, lengths)


def decode_stamp(buf) -> int:
    """Only the header stamp (ns) of serialized JointTrajectory (or any Header-first) bytes."""
    return read_header(buf)[0]


# ------------------------------------------------------------------------------------------ encode
def encode(
    stamp: int,
    joint_names: Sequence[str],
    offsets_ns,
    fields: Sequence[np.ndarray | None],
    frame_id: str = '',
) -> bytes:
    """
    Serialize a JointTrajectory (exactly the bytes a DDS writer puts on the wire, padding zeroed).

    Parameters
    ----------
    stamp
        header stamp, ns.
    joint_names
        the names (J of them).
    offsets_ns
        (T,) time_from_start of each point, ns (int).
    fields
        [positions, velocities, accelerations, effort], each (T, n) (SI units) or None
        (empty).
    frame_id
        header frame id.

    """
    offsets = np.asarray(offsets_ns, dtype=np.int64).reshape(-1)
    t = len(offsets)
    rows = [None if f is None else np.asarray(f, dtype='<f8') for f in fields]
    for f in rows:
        if f is not None and (f.ndim != 2 or f.shape[0] != t):
            raise ValueError(f'field has shape {f.shape} for {t} points')
    sizes = tuple(0 if f is None else f.shape[1] for f in rows)
    template, plan = _encode_template(frame_id, tuple(joint_names), t, sizes)
    buf = template.copy()
    write_stamp(buf, stamp)
    if t:
        trajectory_plan.write(plan, buf[4:], offsets, rows)
    return buf.tobytes()


@lru_cache(maxsize=64)
def _encode_template(
    frame_id: str, joint_names: tuple[str, ...], t: int, sizes: tuple[int, ...]
) -> tuple[np.ndarray, trajectory_plan.Plan | None]:
    """
    Return the bytes of a message whose stamp, durations and values are zero, and its plan.

    Everything else (strings, point count, every point's sequence lengths, padding) is in place.
    Read-only; the plan is None without points.
    """
    out = write_header(0, frame_id)
    write_strings(out, joint_names)
    out += b'\x00' * (-(len(out) - 4) % 4)
    out += U32.pack(t)
    if t == 0:
        buf = np.frombuffer(bytes(out), dtype=np.uint8).copy()
        buf.setflags(write=False)
        return buf, None
    first = point_offsets(sizes, len(out) - 4)
    rest = point_offsets(sizes, first.end)
    stride = rest.end - first.end
    end = first.end + (t - 1) * stride
    buf = np.zeros(4 + end, dtype=np.uint8)
    buf[: len(out)] = np.frombuffer(bytes(out), dtype=np.uint8)
    counts = np.array(sizes, dtype='<u4').view(np.uint8).reshape(4, 4)
    for p, count_at in enumerate(first.counts):
        buf[4 + count_at:8 + count_at] = counts[p]
    if t > 1:
        block = buf[4 + first.end:4 + end].reshape(t - 1, stride)
        for p, count_at in enumerate(rest.counts):
            block[:, count_at - first.end:count_at - first.end + 4] = counts[p]
    buf.setflags(write=False)
    return buf, trajectory_plan.make_plan(first, rest, stride, t, sizes, len(joint_names))
