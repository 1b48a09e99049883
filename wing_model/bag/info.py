# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``bag info`` text and ``--recover`` (ROS-free)."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime, UTC
from pathlib import Path
import shutil

from wing_model.bag.files import check_magic, printable, resolve_bag
from wing_model.bag.qos import summarize
from wing_model.bag.reader import _file_messages, _topic, BagInfo, BagScan, Damage
from wing_model.bag.writer import BagWriter
from wing_model.errors import UserError

RECOVER_HINT = (
    'other readers (rosbags, ros2 bag) need a closed file: '
    '`wing-model bag info BAG --recover OUT` writes one'
)


def _stamp(ns: int | None) -> str:
    if ns is None:
        return '-'
    when = datetime.fromtimestamp(ns // 1_000_000_000, tz=UTC)
    return (
        f'{when:%b %d %Y %H:%M:%S}.{ns % 1_000_000_000:09d} '
        f'({ns // 1_000_000_000}.{ns % 1_000_000_000:09d})'
    )


def _size(n: int) -> str:
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if n < 1024 or unit == 'GiB':
            return f'{n:.1f} {unit}' if unit != 'B' else f'{n} B'
        n /= 1024
    return f'{n} B'


def _warnings(info: BagInfo) -> list[str]:
    lines = []
    for scan in info.files:
        lines += [f'warning: {n}' for n in scan.notes]
        for d in scan.damage:
            lines.append(f'warning: {d.line}' + ('' if d.chunk else f'; {RECOVER_HINT}'))
    if info.damaged_chunks:
        lost = [d.messages for s in info.files for d in s.damage if d.chunk]
        known = sum(n for n in lost if n is not None)
        lines.append(
            f'warning: {info.damaged_chunks} corrupt chunk(s): the counts below leave out their '
            f'{known if None not in lost else "at least " + str(known)} messages'
        )
    return lines


def format_info(info: BagInfo) -> str:
    """Multi-line text like ``ros2 bag info``; problems come first, one line each."""
    lines = _warnings(info)
    start, end = info.start_ns, info.end_ns
    duration = (end - start) / 1e9 if start is not None else 0.0
    compression = sorted({printable(c) for s in info.files for c in s.compression})
    compression = compression or ['unknown' if info.problems else 'none']
    meta = info.metadata or {}
    lines += [
        f'Files:             {", ".join(printable(s.path.name) for s in info.files)}',
        f'Bag size:          {_size(info.size_bytes)}',
        'Storage id:        mcap',
        f'ROS Distro:        {printable(meta.get("ros_distro", "-"))}',
        f'Duration:          {duration:.9f}s',
        f'Start:             {_stamp(start)}',
        f'End:               {_stamp(end)}',
        f'Messages:          {info.message_count}',
        f'Chunk compression: {", ".join(compression)}',
        'Topic information:',
    ]
    for t in sorted(info.topics.values(), key=lambda t: t.name):
        lines.append(
            f'  Topic: {printable(t.name)} | Type: {printable(t.type_name)} | Count: {t.count} | '
            f'Serialization Format: cdr | QoS: {summarize(t.offered_qos_profiles)}'
        )
    custom = meta.get('custom_data') or {}
    if isinstance(custom, dict):
        for key, value in sorted(custom.items(), key=lambda kv: str(kv[0])):
            lines.append(f'Custom data:       {printable(key)}: {printable(value)}')
    return '\n'.join(lines)


@dataclass
class Recovery:
    """What ``recover`` wrote and what it left out."""

    writer: BagWriter
    damage: list[Damage] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)  # topics whose messages could not be copied

    @property
    def message_count(self) -> int:
        return self.writer.message_count

    @property
    def bag_dir(self) -> Path:
        return self.writer.bag_dir

    @property
    def dropped_chunks(self) -> int:
        return sum(d.chunk for d in self.damage)

    def report(self) -> list[str]:
        """One line per thing dropped (and why), then the total."""
        lines = [f'recover: dropped {d.dropped}' for d in self.damage]
        lines += [f'recover: dropped {s}' for s in self.skipped]
        lines.append(f'recovered {self.message_count} messages into {self.bag_dir}')
        return lines


def _discard(writer: BagWriter, existed: bool) -> None:
    """Remove what a failed recovery wrote (the output did not exist or was an empty directory)."""
    writer.abort()
    if existed:
        for child in writer.bag_dir.iterdir():
            child.unlink()
    else:
        shutil.rmtree(writer.bag_dir, ignore_errors=True)


def recover(src: str | Path, out: str | Path) -> Recovery:
    """
    Write every readable message of bag ``src`` into a new, cleanly closed bag ``out``.

    Damaged chunks are skipped (the rest of the file is still read); a truncated file is read up to
    its first unreadable record. Schemas (definition text), QoS and type hashes are copied. Nothing
    is written when ``src`` is not a readable bag (UserError before ``out`` is created); a failure
    half way removes ``out`` again.
    """
    files, _ = resolve_bag(src)
    sizes = [check_magic(Path(p)) for p in files]
    out = Path(out)
    existed = out.is_dir()
    writer = BagWriter(out)
    result = Recovery(writer)
    try:
        for path, size in zip(files, sizes, strict=True):
            scan = BagScan(path=Path(path), size_bytes=size)
            refused: dict[str, int] = {}
            for schema, channel, msg in _file_messages(
                Path(path), scan, None, log_time_order=False
            ):
                if channel.topic in refused:
                    refused[channel.topic] += 1
                    continue
                if channel.topic not in writer.topics:
                    t = _topic(channel, schema)
                    try:
                        writer.add_topic(
                            t.name, t.type_name, t.offered_qos_profiles, t.type_hash, t.definition
                        )
                    except UserError:  # no schema, or a type name that is not pkg/msg/Type
                        refused[channel.topic] = 1
                        continue
                writer.write(channel.topic, msg.data, msg.log_time, msg.publish_time)
            result.damage += scan.damage
            result.skipped += [
                f'{n} messages of topic {printable(t)!r} in {printable(Path(path).name)} '
                f'(no valid message type)'
                for t, n in refused.items()
            ]
        problems = [d.dropped for d in result.damage] + result.skipped
        writer.close(
            {'recovered_from': str(src), 'recovery_problems': ' | '.join(problems) or 'none'}
        )
    except BaseException:
        _discard(writer, existed)
        raise
    return result
