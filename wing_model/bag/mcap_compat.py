# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The one module that reaches into the ``mcap`` library's private writer state (ROS-free).

``mcap.writer.Writer`` (1.6) has no batch call and no compression level: ``add_message`` builds a
``Message`` object and writes it in seven stream writes per message (about a third of the
recorder's CPU on a mission's ~75 000 messages), and a chunk is always compressed with
``zstandard.compress`` at level 3 (a quarter of its CPU; level 1 is 1.2x faster for 5 % larger
files). :class:`BatchWriter` adds :meth:`~BatchWriter.add_messages` (many messages per call, the
same bytes as one ``add_message`` each) and compresses its chunks at its own zstd level, without
touching the library module (no process-wide patch). It also makes a chunk's write all-or-nothing:
the chunk and its message indexes go to the stream in one ``write``, and when that fails (ENOSPC)
the chunk's messages are taken out of the statistics again, so a summary written afterwards
describes exactly the chunks that are in the file.

Both need the private names in :data:`PRIVATE_WRITER_NAMES` / :data:`PRIVATE_BUILDER_NAMES`
(mcap/writer.py, mcap/_chunk_builder.py, mcap/data_stream.py of mcap 1.6.0), and the override of
``Writer.__finalize_chunk`` copies that method of mcap 1.6.0. They are used only when the installed
mcap is :data:`VERIFIED_VERSION` and every name is there (:data:`PROBLEM` is None); otherwise
:class:`BatchWriter` is the library's own
writer (public ``add_message`` per message, the library's zstd level 3): valid bags with the same
messages, slower, and without the all-or-nothing chunk. test/unit/test_recorder_mcap_compat.py
fails while the installed or pinned (requirements/lock.txt) mcap is not :data:`VERIFIED_VERSION`,
and checks the files against the library's own writer byte for byte; after re-reading the library's
writer, update the copy below and :data:`VERIFIED_VERSION` together.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
import io
import struct
import zlib

import mcap.records
from mcap.records import Chunk, ChunkIndex
from mcap.writer import CompressionType, IndexType, Writer
import zstandard

#: The mcap release whose private writer state this module was written against (and tested with).
VERIFIED_VERSION = '1.6.0'
try:
    INSTALLED_VERSION = version('mcap')
except PackageNotFoundError:  # pragma: no cover - a source checkout of mcap
    INSTALLED_VERSION = 'unknown'

#: Private attributes of a ``Writer`` instance used here (name-mangled ``Writer.__x``).
PRIVATE_WRITER_NAMES = (
    '_Writer__statistics',
    '_Writer__chunk_builder',
    '_Writer__chunk_size',
    '_Writer__chunk_indices',
    '_Writer__compression',
    '_Writer__enable_crcs',
    '_Writer__enable_data_crcs',
    '_Writer__index_types',
    '_Writer__record_builder',
    '_Writer__stream',
    '_Writer__flush',
    '_Writer__maybe_finalize_chunk',
    '_Writer__finalize_chunk',
)
#: Attributes of mcap's private ``ChunkBuilder`` used here (``record_writer._buffer``: its
#: BytesIO).
PRIVATE_BUILDER_NAMES = (
    'message_indices',
    'num_messages',
    'message_start_time',
    'message_end_time',
    'record_writer',
    'count',
    'end',
    'reset',
)


def _problem() -> str | None:
    """Why the private fast path cannot be used with the installed mcap (None: it can)."""
    if INSTALLED_VERSION != VERIFIED_VERSION:
        return (
            f'mcap {INSTALLED_VERSION} is installed; '
            'wing_model.bag.mcap_compat was verified with '
            f'{VERIFIED_VERSION}'
        )
    try:
        probe = Writer(io.BytesIO(), compression=CompressionType.NONE)
        missing = [n for n in PRIVATE_WRITER_NAMES if not hasattr(probe, n)]
        builder = getattr(probe, '_Writer__chunk_builder', None)
        missing += [f'ChunkBuilder.{n}' for n in PRIVATE_BUILDER_NAMES if not hasattr(builder, n)]
        if not missing and not isinstance(
            getattr(builder.record_writer, '_buffer', None), io.BytesIO
        ):
            missing.append('ChunkBuilder.record_writer._buffer')
    except Exception as exc:  # noqa: BLE001 - any surprise means: do not use the private path
        return (
            f'mcap {INSTALLED_VERSION}: its Writer could not be probed '
            f'({type(exc).__name__}: {exc})'
        )
    if missing:
        return f'mcap {INSTALLED_VERSION}: private writer names missing: {", ".join(missing)}'
    return None


#: None when the fast path is usable; otherwise the one-line reason (the library's own path is
#: used).
PROBLEM: str | None = _problem()
FAST = PROBLEM is None

#: Message record head: opcode, record length, channel id, sequence, log time, publish time (MCAP
#: spec).
_MESSAGE_HEAD = struct.Struct('<BQHIQQ')
_MESSAGE_FIXED = _MESSAGE_HEAD.size - 9  # record length = these fields + data
_MESSAGE_OPCODE = int(mcap.records.Opcode.MESSAGE)


class _PackedMessageIndex(mcap.records.MessageIndex):
    """
    A ``MessageIndex`` written with one ``struct.pack``.

    (the library writes two 8-byte fields per message with a call each: 150 000 calls per mission
    bag). Same bytes.
    """

    def write(self, stream) -> None:
        n = len(self.records)
        stream.write(
            struct.pack(
                f'<BQHI{2 * n}Q',
                mcap.records.Opcode.MESSAGE_INDEX,
                6 + 16 * n,
                self.channel_id,
                16 * n,
                *(v for record in self.records for v in record),
            )
        )


class BatchWriter(Writer):
    """
    mcap's ``Writer`` with :meth:`add_messages`, a per-writer zstd level and all-or-nothing chunks.

    Parameters
    ----------
    stream
        the output (anything with ``write``, ``tell``, ``flush``).
    chunk_size
        uncompressed bytes after which a chunk is closed (as the library: right after
        the message that overfills it).
    compression
        ``CompressionType.ZSTD`` or ``CompressionType.NONE``.
    zstd_level
        the zstd level of this writer's chunks (fast path only; the library's own is
        3).
    fast
        use the private fast path (default :data:`FAST`); False = the library's own code
        throughout.

    """

    def __init__(
        self,
        stream,
        *,
        chunk_size: int,
        compression: CompressionType,
        zstd_level: int = 3,
        fast: bool = FAST,
    ):
        super().__init__(stream, chunk_size=chunk_size, compression=compression)
        self.fast = (
            bool(fast) and FAST and compression in (CompressionType.ZSTD, CompressionType.NONE)
        )
        self._zstd = (
            zstandard.ZstdCompressor(level=int(zstd_level))
            if compression == CompressionType.ZSTD
            else None
        )
        #: messages taken out again because their chunk could not be written (fast path)
        self.dropped_messages = 0

    # ------------------------------------------------------------------ messages
    def add_messages(self, log_time: int, messages: list[tuple[int, int, int, bytes]]) -> None:
        """
        Append ``(channel_id, sequence, publish_time, data)`` messages.

        All logged at ``log_time`` (ns); the same file as one ``add_message`` per message.
        """
        if not messages:
            return
        if not self.fast:
            for channel_id, sequence, publish_time, data in messages:
                self.add_message(channel_id, log_time, data, publish_time, sequence)
            return
        stats = self._Writer__statistics
        builder = self._Writer__chunk_builder
        if stats.message_count == 0:
            stats.message_start_time = log_time
        stats.message_start_time = min(stats.message_start_time, log_time)
        stats.message_end_time = max(stats.message_end_time, log_time)
        counts = stats.channel_message_counts
        limit = self._Writer__chunk_size
        head = _MESSAGE_HEAD.pack
        i, n = 0, len(messages)
        while i < n:
            if builder.num_messages == 0:
                builder.message_start_time = log_time
            builder.message_start_time = min(builder.message_start_time, log_time)
            builder.message_end_time = max(builder.message_end_time, log_time)
            indices = builder.message_indices
            stream = builder.record_writer._buffer
            offset = stream.tell()
            first = i
            # as the library: a chunk is closed right after the message that overfills it
            while i < n:
                channel_id, sequence, publish_time, data = messages[i]
                index = indices.get(channel_id)
                if index is None:
                    index = indices[channel_id] = _PackedMessageIndex(
                        channel_id=channel_id, records=[]
                    )
                index.records.append((log_time, offset))
                stream.write(
                    head(
                        _MESSAGE_OPCODE,
                        _MESSAGE_FIXED + len(data),
                        channel_id,
                        sequence,
                        log_time,
                        publish_time,
                    )
                )
                stream.write(data)
                offset += _MESSAGE_HEAD.size + len(data)
                counts[channel_id] += 1
                i += 1
                if offset > limit:
                    break
            builder.num_messages += i - first
            stats.message_count += i - first
            self._Writer__maybe_finalize_chunk()

    # ------------------------------------------------------------------ chunks
    # overrides the library's private Writer.__finalize_chunk
    def _Writer__finalize_chunk(self) -> None:  # noqa: N802
        """
        Mcap 1.6.0's ``Writer.__finalize_chunk`` with this writer's zstd level.

        The chunk and its message indexes in one stream write, and the statistics only counting a
        chunk once it is written.
        """
        if not self.fast:
            Writer._Writer__finalize_chunk(self)
            return
        builder = self._Writer__chunk_builder
        if not builder or builder.num_messages == 0:
            return
        chunk_data = builder.end()
        if self._zstd is not None:
            compression, compressed = 'zstd', self._zstd.compress(chunk_data)
        else:
            compression, compressed = '', chunk_data
        chunk = Chunk(
            compression=compression,
            data=compressed,
            message_start_time=builder.message_start_time,
            message_end_time=builder.message_end_time,
            uncompressed_crc=zlib.crc32(chunk_data) if self._Writer__enable_crcs else 0,
            uncompressed_size=len(chunk_data),
        )
        records = self._Writer__record_builder
        try:
            self._Writer__flush()  # nothing is pending between chunks; as the library
        except BaseException:
            self.discard_open_chunk()
            raise
        start = self._Writer__stream.tell()
        chunk.write(records)
        chunk_length = records.count
        index = ChunkIndex(
            message_start_time=chunk.message_start_time,
            message_end_time=chunk.message_end_time,
            chunk_start_offset=start,
            chunk_length=chunk_length,
            message_index_offsets={},
            message_index_length=0,
            compression=chunk.compression,
            compressed_size=len(compressed),
            uncompressed_size=chunk.uncompressed_size,
        )
        if self._Writer__index_types & IndexType.MESSAGE:
            for channel_id, message_index in builder.message_indices.items():
                index.message_index_offsets[channel_id] = start + records.count
                message_index.write(records)
        index.message_index_length = records.count - chunk_length
        try:
            self._Writer__flush()  # one write: the chunk and its message indexes
        except BaseException:
            self.discard_open_chunk()
            raise
        self._Writer__statistics.chunk_count += 1
        self._Writer__chunk_indices.append(index)
        builder.reset()

    def discard_open_chunk(self) -> int:
        """
        Drop the messages of the chunk being built (not written) from the statistics.

        Return how many. Fast path only (0 otherwise): afterwards the statistics describe the
        written chunks exactly.
        """
        if not self.fast:
            return 0
        builder = self._Writer__chunk_builder
        stats = self._Writer__statistics
        n = builder.num_messages
        counts = stats.channel_message_counts
        for channel_id, message_index in builder.message_indices.items():
            counts[channel_id] -= len(message_index.records)
            if counts[channel_id] <= 0:
                del counts[channel_id]
        stats.message_count -= n
        written = self._Writer__chunk_indices
        stats.message_start_time = min((c.message_start_time for c in written), default=0)
        stats.message_end_time = max((c.message_end_time for c in written), default=0)
        builder.reset()
        self.dropped_messages += n
        return n

    def written_counts(self) -> dict[int, int] | None:
        """
        Messages per channel id in the written chunks plus the open one.

        (fast path; None otherwise).
        """
        if not self.fast:
            return None
        return dict(self._Writer__statistics.channel_message_counts)

    def written_span(self) -> tuple[int, int] | None:
        """
        (first, last) log time of the counted messages.

        (fast path, None otherwise or when there are none).
        """
        if not self.fast:
            return None
        stats = self._Writer__statistics
        return (stats.message_start_time, stats.message_end_time) if stats.message_count else None
