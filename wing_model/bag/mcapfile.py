# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Bounded, validating reads of MCAP records: what :mod:`wing_model.bag.reader` builds on (ROS-free).

Why not ``mcap.reader`` for this: mcap 1.6 decompresses a chunk with ``zstandard.decompress(data,
uncompressed_size)``, which allocates whatever size the zstd *frame* declares (a 33 KB frame of
zeros declaring 1 GB takes 1 GB and a minute of parsing), checks no CRC unless asked, and parses
records inside a chunk with lengths it does not bound. Here every read is bounded:

* a record is read into memory only if it fits in the file and in :data:`MAX_RECORD_BYTES`;
* a chunk declaring more than :data:`MAX_CHUNK_BYTES` uncompressed is refused unread; its data is
  decompressed to at most the declared size + 1 byte, and output of any other length is refused
  (:class:`Damaged` names why); its CRC is checked whenever the writer stored one (non-zero);
* records inside a chunk must fit in it, opcode 0x00 (invalid in MCAP) ends the chunk as damaged.

The mcap library's record classes are reused for parsing bodies already cut to their length.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from io import BytesIO
import struct
import zlib

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, ChunkIndex, Header, Message, Schema, Statistics

MAGIC = b'\x89MCAP0\r\n'
MAX_CHUNK_BYTES = (
    256 << 20
)  #: 256 MiB: the largest uncompressed chunk read (the recorder writes 1 MiB chunks)
MAX_RECORD_BYTES = MAX_CHUNK_BYTES + (
    1 << 20
)  #: a compressed chunk may be a little larger than its content
_HEAD = struct.Struct('<BQ')  # opcode, record length
_FOOTER = struct.Struct(
    '<BQQQI'
)  # opcode, length (20), summary_start, summary_offset_start, summary_crc
_CHUNK_FIXED = struct.Struct(
    '<QQQII'
)  # start, end, uncompressed size, uncompressed crc, compression length
_MESSAGE_FIXED = struct.Struct('<HIQQ')  # channel id, sequence, log time, publish time
FOOTER_SIZE = _FOOTER.size
_PARSED = {
    Opcode.SCHEMA: Schema,
    Opcode.CHANNEL: Channel,
    Opcode.HEADER: Header,
    Opcode.STATISTICS: Statistics,
    Opcode.CHUNK_INDEX: ChunkIndex,
}


class Damaged(Exception):
    """A record or chunk that cannot be read; ``str(exc)`` is the reason, one line."""


def op_name(opcode: int) -> str:
    try:
        return Opcode(opcode).name.lower().replace('_', ' ')
    except ValueError:
        return f'unknown (opcode 0x{opcode:02x})'


def parse_body(opcode: int, body: bytes):
    """Return the mcap record of a Schema/Channel/Header/Statistics/ChunkIndex/Message body."""
    try:
        if opcode == Opcode.MESSAGE:
            if len(body) < _MESSAGE_FIXED.size:
                raise Damaged(
                    f'message record of {len(body)} bytes is shorter than its fixed fields'
                )
            cid, seq, log_time, pub_time = _MESSAGE_FIXED.unpack_from(body)
            return Message(
                channel_id=cid,
                sequence=seq,
                log_time=log_time,
                publish_time=pub_time,
                data=body[_MESSAGE_FIXED.size:],
            )
        return _PARSED[opcode].read(ReadDataStream(BytesIO(body)))
    except Damaged:
        raise
    except Exception as exc:  # noqa: BLE001 - short fields, bad UTF-8, ... in a hostile body
        raise Damaged(f'{op_name(opcode)} record unreadable: {type(exc).__name__}') from None


def records_in(buf: bytes, what: str) -> Iterator[tuple[int, int, bytes]]:
    """
    ``(offset, opcode, body)`` of the records packed in ``buf``.

    (chunk content or summary section).
    """
    pos, n = 0, len(buf)
    while pos < n:
        if pos + _HEAD.size > n:
            raise Damaged(f'a record header is cut off at {what} byte {pos}')
        opcode, length = _HEAD.unpack_from(buf, pos)
        if opcode == 0:
            raise Damaged(f'invalid opcode 0x00 at {what} byte {pos}')
        end = pos + _HEAD.size + length
        if end > n:
            raise Damaged(
                f'{op_name(opcode)} record at {what} byte {pos} runs past the end of the {what}'
            )
        yield pos, opcode, buf[pos + _HEAD.size:end]
        pos = end


def parse_chunk(body: bytes) -> Chunk:
    """Return a Chunk record body -> ``mcap.records.Chunk`` (compressed data not yet touched)."""
    if len(body) < _CHUNK_FIXED.size:
        raise Damaged('chunk record shorter than its fixed fields')
    start, end, size, crc, comp_len = _CHUNK_FIXED.unpack_from(body)
    pos = _CHUNK_FIXED.size + comp_len
    if pos + 8 > len(body):
        raise Damaged('chunk compression name runs past the record')
    try:
        compression = body[_CHUNK_FIXED.size:pos].decode('utf-8')
    except UnicodeDecodeError:
        raise Damaged('chunk compression name is not UTF-8') from None
    (records_len,) = struct.unpack_from('<Q', body, pos)
    if pos + 8 + records_len > len(body):
        raise Damaged(f'chunk data ({records_len} bytes) runs past the record')
    return Chunk(
        compression=compression,
        data=body[pos + 8:pos + 8 + records_len],
        message_end_time=end,
        message_start_time=start,
        uncompressed_crc=crc,
        uncompressed_size=size,
    )


def _zstd(data: bytes, size: int) -> bytes:
    import zstandard

    frame_size = zstandard.frame_content_size(data) if len(data) >= 4 else -1
    if frame_size == size:  # one frame declaring the chunk's size: libzstd stops at it
        return zstandard.ZstdDecompressor().decompress(data, max_output_size=size)
    if frame_size > size:
        raise Damaged(
            f'decompression bomb: its zstd frame declares {frame_size} bytes, the chunk {size}'
        )
    with zstandard.ZstdDecompressor().stream_reader(data, read_across_frames=True) as reader:
        return reader.read(size + 1)


def _lz4(data: bytes, size: int) -> bytes:
    import lz4.frame

    return lz4.frame.LZ4FrameDecompressor().decompress(data, max_length=size + 1)


def chunk_content(chunk: Chunk, *, verify_crc: bool = True) -> bytes:
    """
    Return the uncompressed records of ``chunk``, bounded by its declared size.

    :class:`Damaged` otherwise.
    """
    size = chunk.uncompressed_size
    if size > MAX_CHUNK_BYTES:
        raise Damaged(
            f'declares {size} bytes uncompressed, over the {MAX_CHUNK_BYTES >> 20} MiB limit'
        )
    codec = {'zstd': _zstd, 'lz4': _lz4, '': None}.get(chunk.compression, False)
    if codec is False:
        raise Damaged(f'compression {chunk.compression!r} is not supported (zstd, lz4 or none)')
    try:
        data = bytes(chunk.data) if codec is None else codec(chunk.data, size)
    except Damaged:
        raise
    except Exception as exc:  # noqa: BLE001 - zstandard.ZstdError, lz4's RuntimeError, ...
        raise Damaged(
            f'{chunk.compression} data corrupt: '
            f'{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}'
        ) from None
    if len(data) > size:
        raise Damaged(
            f'decompression bomb: decompresses to more than the {size} bytes it declares'
        )
    if len(data) < size:
        raise Damaged(f'decompresses to {len(data)} bytes, declares {size}')
    if verify_crc and chunk.uncompressed_crc and zlib.crc32(data) != chunk.uncompressed_crc:
        raise Damaged(
            f'CRC mismatch: stored 0x{chunk.uncompressed_crc:08x}, '
            f'computed 0x{zlib.crc32(data):08x}'
        )
    return data


def chunk_records(body: bytes, *, verify_crc: bool = True) -> tuple[Chunk, list]:
    """
    Chunk record body -> (chunk, its Schema/Channel/Message records), all checked.

    Else :class:`Damaged`.
    """
    chunk = parse_chunk(body)
    out = []
    for _pos, opcode, inner in records_in(chunk_content(chunk, verify_crc=verify_crc), 'chunk'):
        if opcode in (Opcode.MESSAGE, Opcode.SCHEMA, Opcode.CHANNEL):
            out.append(parse_body(opcode, inner))
    return chunk, out


def file_records(
    f, pos: int, size: int, keep: frozenset[int]
) -> Iterator[tuple[int, int, bytes | None, int]]:
    """
    ``(offset, opcode, body, end)`` of the records from ``pos`` on.

    ``body`` is read only for opcodes in ``keep`` that fit :data:`MAX_RECORD_BYTES` (else None).
    Raises :class:`Damaged` at the first record that is cut off or invalid; returns at the end of
    the file.
    """
    while pos < size:
        f.seek(pos)
        head = f.read(_HEAD.size)
        if len(head) < _HEAD.size:
            raise Damaged(f'a record header is cut off at byte {pos}')
        opcode, length = _HEAD.unpack(head)
        if opcode == 0:
            raise Damaged(f'invalid opcode 0x00 at byte {pos}')
        end = pos + _HEAD.size + length
        if end > size:
            raise Damaged(f'{op_name(opcode)} record at byte {pos} runs past the end of the file')
        body = None
        if opcode in keep and length <= MAX_RECORD_BYTES:
            body = f.read(length)
        yield pos, opcode, body, end
        pos = end


def indexed_messages(f, pos: int, size: int) -> int | None:
    """
    Messages listed by the MessageIndex records that follow a chunk at ``pos``.

    (None: no index there).
    """
    total, seen = 0, False
    try:
        for _p, opcode, body, _end in file_records(
            f, pos, size, frozenset({Opcode.MESSAGE_INDEX})
        ):
            if opcode != Opcode.MESSAGE_INDEX or body is None or len(body) < 6:
                break
            seen = True
            total += struct.unpack_from('<I', body, 2)[0] // 16
    except Damaged:
        pass
    return total if seen else None


@dataclass
class Summary:
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    statistics: Statistics | None = None
    chunk_indexes: list[ChunkIndex] = field(default_factory=list)
    start: int = 0  #: byte offset of the summary section (end of the data section)


def read_header(f, size: int) -> Header:
    """Return the Header record right after the magic; :class:`Damaged` if there is none."""
    for _pos, opcode, body, _end in file_records(f, len(MAGIC), size, frozenset({Opcode.HEADER})):
        if opcode != Opcode.HEADER or body is None:
            raise Damaged(f'the first record is a {op_name(opcode)} record, not a header')
        return parse_body(opcode, body)
    raise Damaged('no header record after the magic bytes')


def read_summary(f, size: int) -> Summary | None:
    """
    Return the summary section named by the footer.

    None when the file has no footer (not closed) or a footer without summary; :class:`Damaged`
    when the footer points at a summary that cannot be used.
    """
    if size < 2 * len(MAGIC) + FOOTER_SIZE:
        return None
    f.seek(size - len(MAGIC) - FOOTER_SIZE)
    tail = f.read(FOOTER_SIZE + len(MAGIC))
    if tail[FOOTER_SIZE:] != MAGIC:
        return None
    opcode, length, start, _offsets, crc = _FOOTER.unpack_from(tail)
    if opcode != Opcode.FOOTER or length != 20:
        return None
    if start == 0:
        return None
    end = size - len(MAGIC) - FOOTER_SIZE
    if not len(MAGIC) < start <= end:
        raise Damaged(f"the footer's summary offset {start} is outside the file")
    if end - start > MAX_RECORD_BYTES:
        raise Damaged(
            f'summary section of {end - start} bytes is over the '
            f'{MAX_RECORD_BYTES >> 20} MiB limit'
        )
    f.seek(start)
    buf = f.read(end - start)
    if crc and zlib.crc32(tail[: FOOTER_SIZE - 4], zlib.crc32(buf)) != crc:
        raise Damaged('summary CRC mismatch')
    summary = Summary(start=start)
    for _pos, opcode, body in records_in(buf, 'summary'):
        if opcode == Opcode.CHUNK or opcode == Opcode.MESSAGE:
            raise Damaged(f'the summary section holds a {op_name(opcode)} record')
        if opcode not in _PARSED or opcode == Opcode.HEADER:
            continue
        record = parse_body(opcode, body)
        if isinstance(record, Schema):
            summary.schemas[record.id] = record
        elif isinstance(record, Channel):
            summary.channels[record.id] = record
        elif isinstance(record, Statistics):
            summary.statistics = record
        else:
            summary.chunk_indexes.append(record)
    return summary


def read_chunk_at(f, size: int, index: ChunkIndex, data_end: int) -> bytes:
    """Return the body of the chunk a ChunkIndex points at, after checking it is one and fits."""
    pos = index.chunk_start_offset
    if not len(MAGIC) <= pos < data_end:
        raise Damaged(f'its index points at byte {pos}, outside the data section')
    for _p, opcode, body, end in file_records(f, pos, data_end, frozenset({Opcode.CHUNK})):
        if opcode != Opcode.CHUNK:
            raise Damaged(f'its index points at a {op_name(opcode)} record')
        if index.chunk_length and end - pos != index.chunk_length:
            raise Damaged(
                f'record length {end - pos} differs from its index ({index.chunk_length})'
            )
        if body is None:
            raise Damaged(
                f'chunk record of {end - pos} bytes is over the {MAX_RECORD_BYTES >> 20} MiB limit'
            )
        return body
    raise Damaged(f'its index points at byte {pos}, past the data')
