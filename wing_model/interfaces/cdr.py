# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
CDR primitives shared by the graph's codecs (no ROS import).

XCDR1 little endian as rmw_fastrtps writes it: a 4-byte encapsulation header, then every item
aligned to its size (at most 8) relative to the end of that header. The readers take payload
offsets and raise ``ValueError`` for bytes that run short or are not little-endian CDR; the writers
append to a ``bytearray`` that starts with the encapsulation header. Used by
:mod:`~wing_model.interfaces.trajectory_codec`, :mod:`~wing_model.interfaces.joint_state_codec`
and :mod:`~wing_model.interfaces.stamped_codec`.
"""

from __future__ import annotations

from collections.abc import Sequence
import struct

import numpy as np
from wing_model.interfaces.stamps import NS_PER_S

ENCAPSULATION = b'\x00\x01\x00\x00'  # CDR_LE, options 0
U32 = struct.Struct('<I')
TIME = struct.Struct('<iI')


# -------------------------------------------------------------------------------------- primitives
# Offsets below are payload offsets (bytes after the encapsulation header): buffer index = offset +
# 4.
def read_u32(buf, pos: int) -> int:
    """Return the uint32 at payload offset ``pos`` (4-aligned); ValueError past ``buf``."""
    if pos + 8 > len(buf):
        raise ValueError(f'truncated message: {len(buf)} bytes, needs more than {pos + 8}')
    return U32.unpack_from(buf, pos + 4)[0]


def read_string(buf, pos: int) -> tuple[str, int]:
    """
    Return the CDR string starting at payload offset ``pos``.

    (before alignment) and the offset after it.
    """
    pos += -pos % 4
    n = read_u32(buf, pos)
    start = pos + 8
    if n < 1 or start + n > len(buf) or buf[start + n - 1] != 0:
        raise ValueError(f'malformed string at byte {pos + 4} (length {n})')
    return bytes(buf[start:start + n - 1]).decode(), pos + 4 + n


def read_header(buf) -> tuple[int, str, int]:
    """Return ``(stamp ns, frame_id, offset after it)`` of a message starting with a Header."""
    if len(buf) < 16 or bytes(buf[:2]) != ENCAPSULATION[:2]:
        raise ValueError(
            'not a little-endian CDR message (encapsulation 00 01) of at least 16 bytes'
        )
    sec, nsec = TIME.unpack_from(buf, 4)
    frame_id, pos = read_string(buf, 8)
    return sec * NS_PER_S + nsec, frame_id, pos


def read_strings(buf, pos: int) -> tuple[list[str], int]:
    """Return a sequence<string> at offset ``pos`` (before alignment) and the offset after it."""
    pos += -pos % 4
    n = read_u32(buf, pos)
    pos += 4
    if n * 5 > len(buf) - 4 - pos:
        raise ValueError(f'{n} strings cannot fit in the {len(buf) - 4 - pos} bytes left')
    names = []
    for _ in range(n):
        name, pos = read_string(buf, pos)
        names.append(name)
    return names, pos


def read_f64_sequence(buf, pos: int) -> tuple[int, int, int]:
    """
    Return a sequence<double> at payload offset ``pos`` (before alignment).

    ``(length n, payload offset of its first double, offset after it)``; ValueError when the
    doubles run past the end of ``buf``.
    """
    pos += -pos % 4
    n = read_u32(buf, pos)
    pos += 4
    if n:
        pos += -pos % 8
    if pos + 4 + 8 * n > len(buf):
        raise ValueError(
            f'truncated message: {n} doubles at byte {pos + 4} run past its {len(buf)} bytes'
        )
    return n, pos, pos + 8 * n


def write_string(out: bytearray, text: str) -> None:
    """Append a CDR string to ``out`` (which starts with the encapsulation header)."""
    out += b'\x00' * (-(len(out) - 4) % 4)
    data = text.encode() + b'\x00'
    out += U32.pack(len(data))
    out += data


def write_stamp(buf, stamp: int) -> None:
    """Write the Header stamp (ns) into a serialized Header-first message (``buf`` writable)."""
    TIME.pack_into(buf, 4, int(stamp) // NS_PER_S, int(stamp) % NS_PER_S)


def write_header(stamp: int, frame_id: str) -> bytearray:
    """Return the encapsulation header, std_msgs/Header stamp (ns) and frame_id."""
    out = bytearray(ENCAPSULATION) + bytes(TIME.size)
    write_stamp(out, stamp)
    write_string(out, frame_id)
    return out


def write_strings(out: bytearray, names: Sequence[str]) -> None:
    out += b'\x00' * (-(len(out) - 4) % 4)
    out += U32.pack(len(names))
    for name in names:
        write_string(out, name)


def strided(
    buf, dtype: str, offset: int, n: int, stride: int, width: int | None = None
) -> np.ndarray:
    """
    Return a read-only strided view of ``dtype`` items in ``buf``.

    Return a read-only strided view of ``dtype`` items in ``buf``. (n,) (or (n, width)) read-only
    view of ``dtype`` items at buffer index ``offset`` + k ``stride``.
    """
    shape, strides = (
        ((n,), (stride,)) if width is None else ((n, width), (stride, np.dtype(dtype).itemsize))
    )
    return np.ndarray(shape, dtype=dtype, buffer=buf, offset=offset, strides=strides)
