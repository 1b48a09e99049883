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
        first, d0, end0 = _point(mv, pos)
        counts = [n for _, n, _ in first]
        if any(n not in (0, n_names) for n in counts):
            return decode_pointwise(buf)
        offsets = np.empty(n_points, dtype=np.int64)
        s0, ns0 = _TIME.unpack_from(mv, d0)
        offsets[0] = s0 * NS_PER_S + ns0
        values = [np.empty((n_points, n_names)) if n else None for n in counts]
        for v, (_, _, at) in zip(values, first, strict=True):
            if v is not None:
                v[0] = np.frombuffer(mv, dtype="<f8", count=n_names, offset=at)
        if n_points > 1:
            second, d1, end1 = _point(mv, end0)
            stride, rest = end1 - end0, n_points - 1
            if end0 + rest * stride > len(mv) or [n for _, n, _ in second] != counts:
                return decode_pointwise(buf)
            for (count_at, n, _at) in second:
                if np.any(_strided(mv, "<u4", count_at, rest, stride) != n):
                    return decode_pointwise(buf)
            for v, (_, _, at) in zip(values, second, strict=True):
                if v is not None:
                    v[1:] = _strided(mv, "<f8", at, rest, stride, n_names)
            offsets[1:] = (_strided(mv, "<i4", d1, rest, stride).astype(np.int64) * NS_PER_S
                           + _strided(mv, "<u4", d1 + 4, rest, stride))
            end0 = end0 + rest * stride
        if len(mv) - end0 >= 8:  # more bytes than trailing padding: not the layout assumed
            return decode_pointwise(buf)
    except (struct.error, ValueError, TypeError):
        return decode_pointwise(buf)
    return Trajectory(stamp, frame_id, names, offsets, values)
