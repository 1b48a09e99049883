# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
CDR codec for sensor_msgs/JointState, the graph's per-sample joint messages.

(numpy in and out; no ROS).

A JointState is std_msgs/Header, ``name`` (sequence<string>) and ``position`` / ``velocity`` /
``effort`` (sequence<float64>), each empty or one value per joint. The mock actuator publishes one
message per setpoint sample: :func:`encode_joint_states` serializes a whole chunk of samples at
once (one layout, the rows differ only in the stamp and the values), and :func:`decode_joint_state`
/ :func:`layout` read them back with the checks of :mod:`wing_model.interfaces.trajectory_codec`
(the same primitives).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from wing_model.interfaces.cdr import (
    read_f64_sequence,
    read_header,
    read_strings,
    write_header,
    write_stamp,
    write_strings,
)
from wing_model.interfaces.stamps import NS_PER_S

FIELDS = ('position', 'velocity', 'effort')
_U32 = np.dtype('<u4')


class JointStateLayout(NamedTuple):
    """
    Payload offsets (buffer index = offset + 4) of one JointState message.

    ``data[f]`` = first double of field f, ``sizes[f]`` = its length; ``end`` = end of the message.
    """

    stamp: int
    frame_id: str
    name: list[str]
    sizes: tuple[int, int, int]
    data: tuple[int, int, int]
    end: int


def layout(buf) -> JointStateLayout:
    """
    Walk serialized JointState bytes.

    ValueError when they are not one (trailing bytes are ignored).
    """
    stamp, frame_id, pos = read_header(buf)
    names, pos = read_strings(buf, pos)
    sizes, data = [], []
    for _ in FIELDS:
        n, start, pos = read_f64_sequence(buf, pos)
        sizes.append(n)
        data.append(start)
    return JointStateLayout(stamp, frame_id, names, tuple(sizes), tuple(data), pos)


class JointStateArrays:
    """
    A decoded JointState.

    ``stamp`` ns, ``frame_id``, ``name`` (list) and ``position`` / ``velocity`` / ``effort`` float
    arrays (possibly empty), the attribute names of the message.
    """

    __slots__ = ('stamp', 'frame_id', 'name', *FIELDS)

    def __init__(self, stamp, frame_id, name, position, velocity, effort):
        self.stamp, self.frame_id, self.name = int(stamp), frame_id, list(name)
        self.position, self.velocity, self.effort = position, velocity, effort


def decode_joint_state(buf) -> JointStateArrays:
    """Parse one serialized JointState (ValueError when the bytes are not one)."""
    lay = layout(buf)
    values = [
        np.frombuffer(buf, dtype='<f8', count=n, offset=at + 4).copy() if n else np.zeros(0)
        for n, at in zip(lay.sizes, lay.data, strict=True)
    ]
    return JointStateArrays(lay.stamp, lay.frame_id, lay.name, *values)


@lru_cache(maxsize=32)
def _template(frame_id: str, names: tuple[str, ...], sizes: tuple[int, int, int]):
    """
    Return a JointState's bytes with stamp and values zero, and the buffer index of each field.

    Everything else (frame id, names, sequence lengths, padding) is in place; read-only.
    """
    template = write_header(0, frame_id)
    write_strings(template, names)
    offsets = []
    for n in sizes:
        template += b'\x00' * (-(len(template) - 4) % 4)
        template += np.array([n], dtype=_U32).tobytes()
        if n:
            template += b'\x00' * (-(len(template) - 4) % 8)
        offsets.append(len(template))
        template += bytes(8 * n)
    return bytes(template), tuple(offsets)


def _rows(k: int, fields) -> list[np.ndarray | None]:
    """Each of position, velocity, effort as a (k, n) little-endian float64 array, or None."""
    return [
        None if values is None else np.ascontiguousarray(values, dtype='<f8').reshape(k, -1)
        for values in fields
    ]


def _sizes(rows) -> tuple[int, int, int]:
    return tuple(0 if a is None else a.shape[1] for a in rows)


def encode_joint_state(
    stamp_ns: int, names: Sequence[str], position=None, velocity=None, effort=None,
    frame_id: str = '',
) -> bytes:
    """
    Serialize one JointState (the bytes a DDS writer puts on the wire, padding zeroed).

    ``stamp_ns`` int ns; ``position`` / ``velocity`` / ``effort``: (J,) arrays (SI) or None (the
    field is empty). The layout of a repeated ``names`` / ``frame_id`` / lengths is built once.
    """
    rows = _rows(1, (position, velocity, effort))
    template, offsets = _template(frame_id, tuple(names), _sizes(rows))
    out = bytearray(template)
    write_stamp(out, stamp_ns)
    for at, a in zip(offsets, rows, strict=True):
        if a is not None:
            out[at:at + 8 * a.size] = a.tobytes()
    return bytes(out)


def encode_joint_states(
    stamps_ns, names: Sequence[str], position=None, velocity=None, effort=None, frame_id: str = ''
) -> list[bytes]:
    """
    Serialize k JointState messages that share ``names`` and ``frame_id``.

    Parameters
    ----------
    stamps_ns
        (k,) header stamps, ns (int).
    names
        joint names (J).
    frame_id
        header frame id of every message.
    position, velocity, effort
        (k, J) arrays (SI units) or None (the field is empty).

    Returns
    -------
        k messages (bytes), exactly as a DDS writer serializes them (padding zeroed).

    """
    stamps = np.asarray(stamps_ns, dtype=np.int64).reshape(-1)
    k = len(stamps)
    if k == 0:
        return []
    rows = _rows(k, (position, velocity, effort))
    template, offsets = _template(frame_id, tuple(names), _sizes(rows))
    arr = np.tile(np.frombuffer(template, dtype=np.uint8), (k, 1))
    stamp = np.empty(k, dtype=[('sec', '<i4'), ('nanosec', '<u4')])
    stamp['sec'], stamp['nanosec'] = stamps // NS_PER_S, stamps % NS_PER_S
    arr[:, 4:12] = stamp.view(np.uint8).reshape(k, 8)
    for at, a in zip(offsets, rows, strict=True):
        if a is not None:
            arr[:, at:at + a.size // k * 8] = a.view(np.uint8).reshape(k, -1)
    return [row.tobytes() for row in arr]
