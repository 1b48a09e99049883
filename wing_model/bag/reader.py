# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Read rosbag2-layout MCAP bags (directory or plain ``.mcap``), bounded and checked (ROS-free).

A cleanly closed file is read through its summary: chunk by chunk from the chunk indexes. A file
without a usable summary (recorder killed) is read record by record up to the first broken record.
Every chunk goes through :mod:`wing_model.bag.mcapfile`: size-bounded decompression, CRC checked. A
damaged chunk is skipped and the rest of the file read; what was lost is reported in
:attr:`BagScan.damage` (one line each) instead of raising, so callers can still use what was
readable. Invalid input (not a bag, a FIFO, an unreadable ``metadata.yaml``, not MCAP) raises
:class:`~wing_model.errors.UserError` (one line).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
import heapq
from pathlib import Path

from mcap.opcode import Opcode
from mcap.records import Channel, Message, Schema
from wing_model.bag import mcapfile
from wing_model.bag.files import check_magic, printable, resolve_bag
from wing_model.bag.mcapfile import Damaged, MAGIC
from wing_model.bag.qos import parse_profiles
from wing_model.errors import UserError
import yaml

_KEEP = frozenset({Opcode.SCHEMA, Opcode.CHANNEL, Opcode.MESSAGE, Opcode.CHUNK, Opcode.HEADER})


@dataclass
class TopicInfo:
    """What a bag holds for one topic."""

    name: str
    type_name: str
    count: int
    offered_qos_profiles: list[dict]
    type_hash: str = ''
    definition: str = ''


@dataclass
class Damage:
    """
    One unreadable part of a file.

    A chunk (skipped, the file read on) or the tail (reading stopped).
    """

    line: str  #: for ``bag info`` / play / view warnings
    dropped: str  #: for ``--recover``: what was dropped and why
    messages: int | None = None  #: messages lost there, where the file's indexes say
    chunk: bool = True


@dataclass
class BagScan:
    """Result of reading one MCAP file: topics, counts, times, compression and any damage found."""

    path: Path
    size_bytes: int
    library: str = ''
    profile: str = ''
    topics: dict[str, TopicInfo] = field(default_factory=dict)
    start_ns: int | None = None
    end_ns: int | None = None
    compression: set[str] = field(default_factory=set)
    damage: list[Damage] = field(default_factory=list)
    notes: list[str] = field(
        default_factory=list
    )  # warnings that lost nothing (e.g. summary unusable)
    readable_bytes: int = 0
    channels: dict[int, tuple[Schema | None, Channel]] = field(default_factory=dict)

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    @property
    def problems(self) -> list[str]:
        return self.notes + [d.line for d in self.damage]

    @property
    def problem(self) -> str | None:
        return self.problems[0] if self.problems else None

    @property
    def truncated(self) -> bool:
        return any(not d.chunk for d in self.damage)


def _topic(channel: Channel, schema: Schema | None) -> TopicInfo:
    md = channel.metadata or {}
    try:
        qos = parse_profiles(md.get('offered_qos_profiles', ''))
    except (yaml.YAMLError, TypeError, ValueError, AttributeError, RecursionError):
        qos = []
    return TopicInfo(
        name=channel.topic,
        type_name=schema.name if schema else '',
        count=0,
        offered_qos_profiles=qos,
        type_hash=md.get('topic_type_hash', ''),
        definition=schema.data.decode('utf-8', 'replace') if schema else '',
    )


def _span(start: int, end: int) -> str:
    return f'log time {start / 1e9:.3f}-{end / 1e9:.3f} s'


class _FileReader:
    """Messages of one open MCAP file; damage is appended to ``scan`` as it is found."""

    def __init__(self, f, scan: BagScan, topics: set[str] | None):
        self.f, self.scan, self.topics = f, scan, topics
        self.schemas: dict[int, Schema] = {}
        self.name = printable(scan.path.name)

    def _take(self, records, out: list) -> None:
        scan = self.scan
        for r in records:
            if isinstance(r, Schema):
                self.schemas[r.id] = r
            elif isinstance(r, Channel):
                scan.channels.setdefault(r.id, (self.schemas.get(r.schema_id), r))
            elif isinstance(r, Message) and (known := scan.channels.get(r.channel_id)) is not None:
                if self.topics is None or known[1].topic in self.topics:
                    out.append((known[0], known[1], r))

    def _bad_chunk(self, k: int, of: str, pos: int, end: int, span: str, why: str) -> None:
        n = mcapfile.indexed_messages(self.f, end, self.scan.size_bytes)
        lost = f'its {n} messages are skipped' if n is not None else 'its messages are skipped'
        where = f'chunk {k}{of} at byte {pos}{span}'
        self.scan.damage.append(
            Damage(
                f'{self.name}: {where} is corrupt ({why}); {lost}',
                f'{self.name}: {where}: {"its" if n is None else n} messages ({why})',
                n,
            )
        )

    def indexed(self, summary: mcapfile.Summary, log_time_order: bool) -> Iterator:
        scan, f = self.scan, self.f
        self.schemas.update(summary.schemas)
        for cid, ch in summary.channels.items():
            scan.channels[cid] = (summary.schemas.get(ch.schema_id), ch)
        chunks = sorted(summary.chunk_indexes, key=lambda ci: ci.chunk_start_offset)
        scan.compression.update(ci.compression or 'none' for ci in chunks)
        wanted = (
            None
            if self.topics is None
            else {c for c, (_s, ch) in scan.channels.items() if ch.topic in self.topics}
        )

        def load(k: int) -> list:
            ci = chunks[k]
            if (
                wanted is not None
                and ci.message_index_offsets
                and not wanted & set(ci.message_index_offsets)
            ):
                return []
            out: list = []
            try:
                body = mcapfile.read_chunk_at(f, scan.size_bytes, ci, summary.start)
                self._take(mcapfile.chunk_records(body)[1], out)
            except Damaged as exc:
                end = ci.chunk_start_offset + ci.chunk_length
                self._bad_chunk(
                    k + 1,
                    f' of {len(chunks)}',
                    ci.chunk_start_offset,
                    end,
                    f' ({_span(ci.message_start_time, ci.message_end_time)})',
                    str(exc),
                )
                return []
            return out

        scan.readable_bytes = scan.size_bytes
        if not log_time_order:
            for k in range(len(chunks)):
                yield from load(k)
            return
        order = sorted(range(len(chunks)), key=lambda k: (chunks[k].message_start_time, k))
        heap: list = []
        i = 0
        # merge: load a chunk once the heap's head is not before its start
        while i < len(order) or heap:
            if i < len(order) and (not heap or chunks[order[i]].message_start_time <= heap[0][0]):
                k = order[i]
                i += 1
                for j, item in enumerate(load(k)):
                    heapq.heappush(heap, (item[2].log_time, k, j, item))
                continue
            yield heapq.heappop(heap)[3]

    def sequential(self) -> Iterator:
        scan, f, k = self.scan, self.f, 0
        complete = False
        try:
            for pos, opcode, body, end in mcapfile.file_records(
                f, len(MAGIC), scan.size_bytes, _KEEP
            ):
                out: list = []
                if opcode == Opcode.CHUNK:
                    k += 1
                    try:
                        if body is None:
                            raise Damaged(
                                f'chunk record of {end - pos} bytes is over the '
                                f'{mcapfile.MAX_RECORD_BYTES >> 20} MiB limit'
                            )
                        chunk, records = mcapfile.chunk_records(body)
                    except Damaged as exc:
                        self._bad_chunk(k, '', pos, end, '', str(exc))
                        continue
                    scan.compression.add(chunk.compression or 'none')
                    self._take(records, out)
                elif opcode in (Opcode.DATA_END, Opcode.FOOTER):  # the data section is complete
                    complete = True
                    scan.readable_bytes = scan.size_bytes
                    break
                elif (
                    opcode in (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.MESSAGE) and body is not None
                ):
                    self._take([mcapfile.parse_body(opcode, body)], out)
                scan.readable_bytes = end
                yield from out
            if not complete:
                raise Damaged('no data end or footer: the writer did not close the file')
        except Damaged as exc:
            kind = 'corrupt' if _ends_with_magic(f, scan.size_bytes) else 'truncated'
            scan.damage.append(
                Damage(
                    f'{self.name} is {kind} ({exc}); readable data ends near byte '
                    f'{scan.readable_bytes} of {scan.size_bytes}',
                    f'{self.name}: everything after byte {scan.readable_bytes} ({kind}: {exc})',
                    None,
                    chunk=False,
                )
            )


def _ends_with_magic(f, size: int) -> bool:
    """Tell whether the file ends with the MCAP magic (closed: a failure inside is corruption)."""
    f.seek(max(0, size - len(MAGIC)))
    return f.read() == MAGIC


def _file_messages(
    path: Path,
    scan: BagScan,
    topics: set[str] | None,
    log_time_order: bool,
    summary_out: list | None = None,
) -> Iterator[tuple[Schema | None, Channel, Message]]:
    with open(path, 'rb') as f:
        reader = _FileReader(f, scan, topics)
        try:
            header = mcapfile.read_header(f, scan.size_bytes)
            scan.library, scan.profile = printable(header.library), printable(header.profile)
        except Damaged as exc:
            scan.notes.append(f'{reader.name}: {exc}')
        try:
            summary = mcapfile.read_summary(f, scan.size_bytes)
        except Damaged as exc:
            scan.notes.append(f'{reader.name}: summary unusable ({exc}); read record by record')
            summary = None
        if summary_out is not None:
            summary_out.append(summary)
        if summary is not None and summary.chunk_indexes:
            yield from reader.indexed(summary, log_time_order)
        else:
            yield from reader.sequential()


def _quick_scan(path: Path, scan: BagScan) -> bool:
    """Fill ``scan`` from the summary statistics alone (chunks unread); False if there are none."""
    with open(path, 'rb') as f:
        try:
            header = mcapfile.read_header(f, scan.size_bytes)
            summary = mcapfile.read_summary(f, scan.size_bytes)
        except Damaged:
            return False
    if summary is None or summary.statistics is None:
        return False
    scan.library, scan.profile = printable(header.library), printable(header.profile)
    stats = summary.statistics
    for cid, channel in summary.channels.items():
        info = scan.topics.get(channel.topic) or scan.topics.setdefault(
            channel.topic, _topic(channel, summary.schemas.get(channel.schema_id))
        )
        info.count += stats.channel_message_counts.get(cid, 0)
    if stats.message_count:
        scan.start_ns, scan.end_ns = stats.message_start_time, stats.message_end_time
    scan.compression.update(ci.compression or 'none' for ci in summary.chunk_indexes)
    scan.readable_bytes = scan.size_bytes
    return True


def scan_file(path: str | Path, verify: bool = True) -> BagScan:
    """
    Topics, counts, times and damage of one MCAP file.

    ``verify`` (default): every chunk is read, decompressed (bounded) and CRC-checked, and the
    counts are the messages actually readable. ``verify=False``: a closed file's summary statistics
    only.
    """
    path = Path(path)
    scan = BagScan(path=path, size_bytes=check_magic(path))
    if not verify and _quick_scan(path, scan):
        return scan
    counts: dict[int, int] = {}
    summary: list = []
    for _schema, channel, msg in _file_messages(path, scan, None, False, summary):
        counts[channel.id] = counts.get(channel.id, 0) + 1
        scan.start_ns = msg.log_time if scan.start_ns is None else min(scan.start_ns, msg.log_time)
        scan.end_ns = msg.log_time if scan.end_ns is None else max(scan.end_ns, msg.log_time)
    for cid, (schema, channel) in scan.channels.items():
        info = scan.topics.get(channel.topic) or scan.topics.setdefault(
            channel.topic, _topic(channel, schema)
        )
        info.count += counts.get(cid, 0)
    stats = summary[0].statistics if summary and summary[0] is not None else None
    if stats is not None and not scan.damage and stats.message_count != scan.message_count:
        scan.notes.append(
            f'{printable(path.name)}: its statistics count {stats.message_count} messages, '
            f'{scan.message_count} were read'
        )
    return scan


def iter_messages(
    bag_path: str | Path,
    topics: list[str] | None = None,
    *,
    log_time_order: bool = True,
    on_problem: Callable[[str], None] | None = None,
) -> Iterator[tuple[str, str, int, int, bytes]]:
    """
    Yield ``(topic, type_name, log_time_ns, publish_time_ns, raw_cdr_bytes)``.

    Per file in log-time order (``log_time_order=False``: file order, no merge).

    Damaged chunks are skipped and a truncated file is read up to its first unreadable record;
    ``on_problem`` gets one line for each (after that file). ``topics``: keep only these.
    """
    files, _ = resolve_bag(bag_path)
    wanted = set(topics) if topics is not None else None
    for path in files:
        scan = BagScan(path=path, size_bytes=check_magic(path))
        for schema, channel, msg in _file_messages(path, scan, wanted, log_time_order):
            yield (
                channel.topic,
                schema.name if schema else '',
                msg.log_time,
                msg.publish_time,
                msg.data,
            )
        if on_problem is not None:
            for line in scan.problems:
                on_problem(line)


@dataclass
class BagInfo:
    """``bag info`` facts for a whole bag (all its files)."""

    path: Path
    files: list[BagScan]
    metadata: dict | None

    @property
    def topics(self) -> dict[str, TopicInfo]:
        merged: dict[str, TopicInfo] = {}
        for scan in self.files:
            for name, t in scan.topics.items():
                if name in merged:
                    merged[name].count += t.count
                else:
                    merged[name] = TopicInfo(**vars(t))
        return merged

    @property
    def message_count(self) -> int:
        return sum(s.message_count for s in self.files)

    @property
    def start_ns(self) -> int | None:
        starts = [s.start_ns for s in self.files if s.start_ns is not None]
        return min(starts) if starts else None

    @property
    def end_ns(self) -> int | None:
        ends = [s.end_ns for s in self.files if s.end_ns is not None]
        return max(ends) if ends else None

    @property
    def size_bytes(self) -> int:
        return sum(s.size_bytes for s in self.files)

    @property
    def problems(self) -> list[str]:
        return [p for s in self.files for p in s.problems]

    @property
    def damaged_chunks(self) -> int:
        """Chunks that could not be read (their messages are missing from the counts)."""
        return sum(d.chunk for s in self.files for d in s.damage)


def bag_info(path: str | Path, verify: bool = True) -> BagInfo:
    """
    Scan a bag directory or ``.mcap`` file; never raises for damage (see ``BagInfo.problems``).

    ``verify=False`` trusts a closed file's summary (see :func:`scan_file`).
    """
    files, metadata = resolve_bag(path)
    return BagInfo(Path(path), [scan_file(f, verify) for f in files], metadata)


def deserialize(type_name: str, data: bytes):
    """
    ROS message object from CDR bytes.

    (imports the installed Python type; UserError if missing).
    """
    from rclpy.serialization import deserialize_message

    return deserialize_message(data, message_class(type_name))


def message_class(type_name: str):
    """
    Return the installed Python class of ``pkg/msg/Type``.

    UserError naming the type if it is not installed.
    """
    import importlib

    from wing_model.bag.msgdefs import split_type

    pkg, name = split_type(type_name)
    try:
        return getattr(importlib.import_module(f'{pkg}.msg'), name)
    except (ImportError, AttributeError):
        raise UserError(
            f'message type {type_name!r}: not installed in this Python '
            f'environment (pip install ros-{pkg.replace("_", "-")})'
        ) from None
