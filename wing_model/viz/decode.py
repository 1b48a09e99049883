# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Serialized messages of one topic -> numpy columns, many messages at once (for the Rerun view).

The graph's numeric topics repeat one byte layout message after message (same frame id, joint names
and point count; only stamps and values change). A batch of equally long messages whose structural
bytes (string lengths and contents, sequence lengths, padding) equal the first message's is
therefore read as one ``(messages, bytes)`` array with the value offsets found in the first
message: a few numpy operations per batch instead of Python per message or per point. Batches that
do not repeat one layout (e.g. a renamed frame) fall back to decoding message by message
(``rclpy.serialization``, or the graph's codecs :mod:`wing_model.interfaces.trajectory_codec` /
:mod:`~wing_model.interfaces.joint_state_codec` for trajectories and joint states), with the same
result. The byte layouts come from those codecs.

Decoded forms (times in int ns on the sim-time timeline, values SI):

* ``trajectory_msgs/msg/JointTrajectory`` -> :class:`Columns` ``t`` (N,) = stamp + time_from_start
  over all points of all messages, ``positions`` / ``velocities`` / ``effort`` (N, J) or None.
* ``geometry_msgs/msg/WrenchStamped`` -> ``t`` (k,), ``force`` (k, 3) N.
* ``sensor_msgs/msg/JointState`` -> ``t`` (k,), ``names``, ``velocity`` (k, J) (None if empty).
* ``sensor_msgs/msg/BatteryState`` -> ``t`` (k,), ``voltage`` V, ``current`` A, ``charge`` Ah,
  ``percentage`` (0..1), each (k,).
* ``nav_msgs/msg/Odometry`` -> ``t`` (k,), ``z`` (k,) m (pose.position.z), ``vx`` (k,) m/s.
* anything else -> ``messages``: list of ROS message objects (rare event topics).

ROS-free except the fallback for the other types, which imports rclpy and the message packages
inside.
"""

from __future__ import annotations

from collections.abc import Sequence
import struct

import numpy as np
from wing_model.interfaces import joint_state_codec, stamped_codec, trajectory_codec
from wing_model.interfaces.stamps import NS_PER_S


class Columns(dict):
    """Decoded arrays of a batch; keys as attributes (``cols.t``)."""

    __getattr__ = dict.__getitem__


# ---------------------------------------------------------------------------- byte-level helpers
def _stack(blobs: Sequence[bytes]) -> np.ndarray | None:
    """(k, L) uint8 of equally long messages, else None."""
    n = len(blobs[0])
    if any(len(b) != n for b in blobs):
        return None
    return np.frombuffer(b''.join(blobs), dtype=np.uint8).reshape(len(blobs), n)


def _uniform(arr: np.ndarray, structural: np.ndarray) -> bool:
    """Every message has the first message's bytes where ``structural`` (bool (L,)) is set."""
    return bool((arr[:, structural] == arr[0, structural]).all())


def _f8(arr: np.ndarray, offset: int, n: int = 1) -> np.ndarray:
    """(k, n) float64 read at byte ``offset`` of every row."""
    return np.ascontiguousarray(arr[:, offset:offset + 8 * n]).view('<f8')


def _f4(arr: np.ndarray, offset: int) -> np.ndarray:
    return np.ascontiguousarray(arr[:, offset:offset + 4]).view('<f4')[:, 0].astype(float)


def _times(arr: np.ndarray, offset: int) -> np.ndarray:
    """
    (k,) int64 ns of builtin_interfaces Time/Duration.

    (int32 sec, uint32 nanosec) at ``offset``.
    """
    raw = np.ascontiguousarray(arr[:, offset:offset + 8])
    return raw[:, :4].view('<i4')[:, 0].astype(np.int64) * NS_PER_S + raw[:, 4:].view('<u4')[:, 0]


def _mask(length: int, *value_ranges: tuple[int, int]) -> np.ndarray:
    """
    Return the structural bytes: from 12 (after the stamp) on, except the given ranges.

    The ranges are [start, stop) pairs.
    """
    m = np.zeros(length, dtype=bool)
    m[12:] = True
    for a, b in value_ranges:
        m[a:b] = False
    return m


def _unmask(mask: np.ndarray, starts: np.ndarray, width: int) -> None:
    """Clear ``mask`` over the byte ranges [start, start + width) of every start (an array)."""
    if len(starts):
        mask[(np.asarray(starts)[:, None] + np.arange(width)).ravel()] = False


def _fixed(blobs, layout):
    """
    Uniform-layout fast path.

    ``layout(first) -> (structural-byte mask, reader(arr) -> Columns)`` or None.
    """
    arr = _stack(blobs)
    if arr is None or bytes(arr[0, :2]) != b'\x00\x01':
        return None
    try:
        found = layout(memoryview(blobs[0]))
    except (struct.error, ValueError, IndexError):
        return None
    if found is None:
        return None
    mask, reader = found
    if not _uniform(arr, mask):
        return None
    cols = reader(arr)
    cols['t'] = _times(arr, 4)
    return cols


# ---------------------------------------------------------------------------- per type
def _trajectory_layout(buf):
    """
    Value offsets of a JointTrajectory from :func:`wing_model.interfaces.trajectory_codec.layout`.

    (the first two points and one stride, checked on every point's sequence lengths and the message
    end).

    Returns (structural-byte mask, reader) or None when the points do not follow one layout.
    """
    lay = trajectory_codec.layout(buf)
    if lay is None or lay.n_points == 0:
        return None
    n_points, n_names, stride = lay.n_points, len(lay.joint_names), lay.stride
    step = np.arange(n_points - 1, dtype=np.int64) * stride  # points 1.. repeat point 1's layout
    durations = (
        np.concatenate([[lay.first.duration], lay.rest.duration + step]).astype(np.int64) + 4
    )
    starts = [
        np.concatenate([[a0], a1 + step]).astype(np.int64)
        + 4  # per field, each point's data index
        for a0, a1 in zip(lay.first.data, lay.rest.data, strict=True)
    ]
    mask = _mask(len(buf))
    _unmask(mask, durations, 8)
    for s0, n in zip(starts, lay.sizes, strict=True):
        if n:
            _unmask(mask, s0, 8 * n)
    rest = n_points - 1
    first_data = [a + 4 for a in lay.first.data]
    rest_data = [a + 4 for a in lay.rest.data]

    def gather(arr, first: int, later: int, width: int) -> np.ndarray:
        """
        (k, T, width) uint8: ``width`` bytes at point 0's index ``first`` and at ``later`` +.

        (i - 1) * ``stride`` for points i >= 1 of every row; one strided copy, not a fancy-index
        gather.
        """
        out = np.empty((len(arr), n_points, width), dtype=np.uint8)
        out[:, 0] = arr[:, first:first + width]
        if rest:
            out[:, 1:] = np.lib.stride_tricks.as_strided(
                arr[:, later:],
                shape=(len(arr), rest, width),
                strides=(arr.strides[0], stride, 1),
                writeable=False,
            )
        return out

    def reader(arr):
        raw = gather(
            arr, lay.first.duration + 4, lay.rest.duration + 4, 8
        )  # (k, T, 8): int32 s, uint32 ns
        offsets = (
            raw[..., :4].copy().view('<i4')[..., 0].astype(np.int64) * NS_PER_S
            + raw[..., 4:].copy().view('<u4')[..., 0]
        )
        cols = Columns(offsets=offsets, names=None)
        for name, a0, a1, n in zip(
            trajectory_codec.FIELDS, first_data, rest_data, lay.sizes, strict=True
        ):
            cols[name] = (
                gather(arr, a0, a1, 8 * n).view('<f8').reshape(-1, n_names)
                if n == n_names and n
                else None
            )
        return cols

    return mask, reader


def decode_trajectories(blobs: Sequence[bytes]) -> Columns:
    """
    Decode a batch of JointTrajectory messages into columns.

    ``t`` (N,), ``positions`` / ``velocities`` / ``effort`` (N, J) or None.
    """
    cols = _fixed(blobs, _trajectory_layout)
    if cols is not None:
        t = (cols.pop('t')[:, None] + cols.pop('offsets')).ravel()
        return Columns(
            t=t, positions=cols['positions'], velocities=cols['velocities'], effort=cols['effort']
        )
    parts = [trajectory_codec.decode(b) for b in blobs]
    parts = [p for p in parts if len(p.times)]
    out = Columns(
        t=np.concatenate([p.times for p in parts]) if parts else np.zeros(0, dtype=np.int64)
    )
    for name in ('positions', 'velocities', 'effort'):
        arrays = [getattr(p, name) for p in parts]
        out[name] = (
            None if not arrays or any(a is None for a in arrays) else np.concatenate(arrays)
        )
    return out


def _wrench_layout(buf):
    at = stamped_codec.wrench_values_index(buf)
    end = at + 8 * stamped_codec.WRENCH_VALUES
    return _mask(len(buf), (at, end)), lambda arr: Columns(force=_f8(arr, at, 3))


def _battery_layout(buf):
    at = stamped_codec.battery_values_index(buf)
    column = {name: at + 4 * i for i, name in enumerate(stamped_codec.BATTERY)}
    return _mask(len(buf), (at, at + 4 * len(column))), lambda arr: Columns(
        **{k: _f4(arr, column[k]) for k in ('voltage', 'current', 'charge', 'percentage')}
    )


def _odometry_layout(buf):
    at = stamped_codec.odometry_values_index(buf)
    end = at + 8 * stamped_codec.ODOMETRY_VALUES
    return _mask(len(buf), (at, end)), lambda arr: Columns(
        z=_f8(arr, at + 8 * stamped_codec.ODOMETRY_Z)[:, 0],
        vx=_f8(arr, at + 8 * stamped_codec.ODOMETRY_VX)[:, 0],
    )


def _joint_state_layout(buf):
    """Return a JointState's value offsets (from joint_state_codec.layout)."""
    lay = joint_state_codec.layout(buf)
    ranges = [(at + 4, at + 4 + 8 * n) for at, n in zip(lay.data, lay.sizes, strict=True)]
    vel_at, vel_n = lay.data[1] + 4, lay.sizes[1]
    names = lay.name
    return _mask(len(buf), *ranges), lambda arr: Columns(
        names=names, velocity=_f8(arr, vel_at, vel_n) if vel_n else None
    )


def _from_messages(type_name: str, blobs: Sequence[bytes]) -> Columns:
    """Fallback: rclpy deserialization, message by message."""
    from wing_model.bag.reader import deserialize

    msgs = [deserialize(type_name, b) for b in blobs]
    t = np.array(
        [m.header.stamp.sec * NS_PER_S + m.header.stamp.nanosec for m in msgs], dtype=np.int64
    )
    if type_name == 'geometry_msgs/msg/WrenchStamped':
        f = [(m.wrench.force.x, m.wrench.force.y, m.wrench.force.z) for m in msgs]
        return Columns(t=t, force=np.array(f, dtype=float).reshape(-1, 3))
    if type_name == 'sensor_msgs/msg/BatteryState':
        return Columns(
            t=t,
            **{
                k: np.array([getattr(m, k) for m in msgs], dtype=float)
                for k in ('voltage', 'current', 'charge', 'percentage')
            },
        )
    if type_name == 'nav_msgs/msg/Odometry':
        return Columns(
            t=t,
            z=np.array([m.pose.pose.position.z for m in msgs], dtype=float),
            vx=np.array([m.twist.twist.linear.x for m in msgs], dtype=float),
        )
    return Columns(t=t, messages=msgs)


def _joint_states(blobs: Sequence[bytes]) -> Columns:
    """
    Fallback for JointState.

    The codec, message by message (``messages`` when the names or lengths change).
    """
    msgs = [joint_state_codec.decode_joint_state(b) for b in blobs]
    t = np.array([m.stamp for m in msgs], dtype=np.int64)
    names = list(msgs[0].name)
    if names and all(m.name == names and len(m.velocity) == len(names) for m in msgs):
        return Columns(
            t=t, names=names, velocity=np.array([m.velocity for m in msgs], dtype=float)
        )
    return Columns(t=t, names=names, velocity=None, messages=msgs)


_LAYOUTS = {
    'geometry_msgs/msg/WrenchStamped': _wrench_layout,
    'sensor_msgs/msg/BatteryState': _battery_layout,
    'nav_msgs/msg/Odometry': _odometry_layout,
    'sensor_msgs/msg/JointState': _joint_state_layout,
}


def decode_batch(type_name: str, blobs: Sequence[bytes]) -> Columns:
    """
    Decode serialized messages of one topic (type ``pkg/msg/Type``), in order.

    See the module doc.
    """
    if not blobs:
        raise ValueError('decode_batch: empty batch')
    if type_name == 'trajectory_msgs/msg/JointTrajectory':
        return decode_trajectories(blobs)
    layout = _LAYOUTS.get(type_name)
    cols = _fixed(blobs, layout) if layout is not None else None
    if cols is not None:
        return cols
    return (
        _joint_states(blobs)
        if type_name == 'sensor_msgs/msg/JointState'
        else _from_messages(type_name, blobs)
    )
