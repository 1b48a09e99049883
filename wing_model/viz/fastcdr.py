"""Vectorised decoding of serialized trajectory_msgs/JointTrajectory for the Rerun view (no ROS import).

``wing_model.nodes.trajectory_cdr.decode`` walks the message point by point (four small numpy arrays
per point); for the viewer, which decodes every chunk of a whole mission, that loop is the hot path.
Here only the first two points are walked: in XCDR1 every item is at most 8-byte aligned and the
padding before a point's first ``float64`` block absorbs the point's start alignment, so every point
*ends* at the same alignment and points 1, 2, ... repeat with one constant stride. The remaining points
are read as strided numpy views of the buffer (no copy per point). The layout assumption is checked
(every point's sequence lengths and the message end); anything else falls back to the point-by-point
decoder, so the result is always the same :class:`~wing_model.nodes.trajectory_cdr.Trajectory`.
"""

from __future__ import annotations

import struct
from typing import NamedTuple

import numpy as np

from wing_model.nodes.trajectory_cdr import Trajectory
from wing_model.nodes.trajectory_cdr import decode as decode_pointwise

NS_PER_S = 1_000_000_000
_U32 = struct.Struct("<I")
_TIME = struct.Struct("<iI")
N_FIELDS = 4  # positions, velocities, accelerations, effort


def _align(pos: int, n: int) -> int:
    rem = (pos - 4) % n  # CDR alignment is relative to the end of the 4-byte encapsulation header
    return pos + (n - rem if rem else 0)


def _string(buf, pos: int) -> tuple[str, int]:
    pos = _align(pos, 4)
    (n,) = _U32.unpack_from(buf, pos)
    return bytes(buf[pos + 4:pos + 3 + n]).decode(), pos + 4 + n


def _point(buf, pos: int) -> tuple[list[tuple[int, int, int]], int, int]:
    """Walk one JointTrajectoryPoint from byte ``pos``.

    Returns ([(count offset, count, data offset)] per field, duration offset, end offset).
    """
    fields = []
    for _ in range(N_FIELDS):
        pos = _align(pos, 4)
        (n,) = _U32.unpack_from(buf, pos)
        count_at = pos
        pos += 4
        if n:
            pos = _align(pos, 8)
        fields.append((count_at, n, pos))
        pos += 8 * n
    pos = _align(pos, 4)
    return fields, pos, pos + 8


def _strided(buf, dtype: str, offset: int, n: int, stride: int, width: int = 1) -> np.ndarray:
    shape, strides = ((n,), (stride,)) if width == 1 else ((n, width), (stride, np.dtype(dtype).itemsize))
    return np.ndarray(shape, dtype=dtype, buffer=buf, offset=offset, strides=strides)


class PointLayout(NamedTuple):
    """Byte layout of a JointTrajectory's points: point 0 at its own offsets, points k >= 1 at the
    offsets of point 1 plus (k - 1) * ``stride``."""

    counts: list[int]  #: sequence length per field (positions, velocities, accelerations, effort): 0 or J
    first: list[int]  #: point 0: byte offset of each field's float64 data
    first_duration: int  #: point 0: byte offset of time_from_start
    rest: list[int]  #: point 1: byte offset of each field's data
    rest_duration: int  #: point 1: byte offset of time_from_start
    stride: int  #: bytes from one point to the next from point 1 on (0 with one point)


def point_layout(buf, pos: int, n_points: int, n_names: int) -> PointLayout | None:
    """Walk points 0 and 1 from byte ``pos`` (n_points >= 1) and check that every point repeats point 1's
    layout (its sequence lengths, read at the strided offsets) and that the points end the message;
    None when they do not (the caller falls back to a point-by-point decoder)."""
    first, d0, end = _point(buf, pos)
    counts = [n for _, n, _ in first]
    if any(n not in (0, n_names) for n in counts):
        return None
    second, d1, stride = first, d0, 0
    if n_points > 1:
        second, d1, end1 = _point(buf, end)
        stride, rest = end1 - end, n_points - 1
        if end + rest * stride > len(buf) or [n for _, n, _ in second] != counts:
            return None
        for count_at, n, _at in second:
            if np.any(_strided(buf, "<u4", count_at, rest, stride) != n):
                return None
        end += rest * stride
    if end > len(buf) or len(buf) - end >= 8:  # truncated, or more than trailing padding: not this layout
        return None
    return PointLayout(counts, [at for _, _, at in first], d0, [at for _, _, at in second], d1, stride)


def decode_trajectory(buf) -> Trajectory:
    """Parse serialized JointTrajectory bytes (little-endian CDR) into arrays, vectorised over points.

    Args:
        buf: the serialized message (bytes / memoryview, as a ``raw=True`` subscription or a bag gives it).

    Returns:
        :class:`Trajectory`: stamp ns, offsets (T,) ns, times (T,) ns, fields (T, J) float64 or None.
    """
    mv = memoryview(buf)
    if len(mv) < 8 or bytes(mv[:2]) != b"\x00\x01":
        return decode_pointwise(buf)  # raises for what it cannot read either
    sec, nsec = _TIME.unpack_from(mv, 4)
    frame_id, pos = _string(mv, 12)
    pos = _align(pos, 4)
    (n_names,) = _U32.unpack_from(mv, pos)
    pos += 4
    names = []
    for _ in range(n_names):
        name, pos = _string(mv, pos)
        names.append(name)
    pos = _align(pos, 4)
    (n_points,) = _U32.unpack_from(mv, pos)
    pos += 4
    stamp = sec * NS_PER_S + nsec
    if n_points == 0:
        return Trajectory(stamp, frame_id, names, np.zeros(0, dtype=np.int64), [None] * N_FIELDS)
    try:
        layout = point_layout(mv, pos, n_points, n_names)
        if layout is None:
            return decode_pointwise(buf)
        offsets = np.empty(n_points, dtype=np.int64)
        s0, ns0 = _TIME.unpack_from(mv, layout.first_duration)
        offsets[0] = s0 * NS_PER_S + ns0
        values = [np.empty((n_points, n_names)) if n else None for n in layout.counts]
        for v, at in zip(values, layout.first, strict=True):
            if v is not None:
                v[0] = np.frombuffer(mv, dtype="<f8", count=n_names, offset=at)
        if n_points > 1:
            rest, stride = n_points - 1, layout.stride
            for v, at in zip(values, layout.rest, strict=True):
                if v is not None:
                    v[1:] = _strided(mv, "<f8", at, rest, stride, n_names)
            d1 = layout.rest_duration
            offsets[1:] = (_strided(mv, "<i4", d1, rest, stride).astype(np.int64) * NS_PER_S
                           + _strided(mv, "<u4", d1 + 4, rest, stride))
    except (struct.error, ValueError, TypeError):
        return decode_pointwise(buf)
    return Trajectory(stamp, frame_id, names, offsets, values)
