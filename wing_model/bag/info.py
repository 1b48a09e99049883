"""``bag info`` text and ``--recover`` (ROS-free)."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

from wing_model.bag.qos import summarize
from wing_model.bag.reader import BagInfo, BagScan, _check_magic, _stream_records, resolve_bag
from wing_model.bag.writer import BagWriter


def _stamp(ns: int | None) -> str:
    if ns is None:
        return "-"
    when = datetime.fromtimestamp(ns // 1_000_000_000, tz=UTC)
    return f"{when:%b %d %Y %H:%M:%S}.{ns % 1_000_000_000:09d} ({ns // 1_000_000_000}.{ns % 1_000_000_000:09d})"


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024
    return f"{n} B"


def format_info(info: BagInfo) -> str:
    """Multi-line text like ``ros2 bag info``; problems come first, one line each."""
    lines = [f"warning: {p}" for p in info.problems]
    start, end = info.start_ns, info.end_ns
    duration = (end - start) / 1e9 if start is not None else 0.0
    compression = sorted({c for s in info.files for c in s.compression}) or ["unknown" if info.problems else "none"]
    lines += [
        f"Files:             {', '.join(s.path.name for s in info.files)}",
        f"Bag size:          {_size(info.size_bytes)}",
        "Storage id:        mcap",
        f"ROS Distro:        {(info.metadata or {}).get('ros_distro', '-')}",
        f"Duration:          {duration:.9f}s",
        f"Start:             {_stamp(start)}",
        f"End:               {_stamp(end)}",
        f"Messages:          {info.message_count}",
        f"Chunk compression: {', '.join(compression)}",
        "Topic information:",
    ]
    for t in sorted(info.topics.values(), key=lambda t: t.name):
        lines.append(
            f"  Topic: {t.name} | Type: {t.type_name} | Count: {t.count} | "
            f"Serialization Format: cdr | QoS: {summarize(t.offered_qos_profiles)}"
        )
    custom = (info.metadata or {}).get("custom_data") or {}
    for key, value in sorted(custom.items()):
        lines.append(f"Custom data:       {key}: {value}")
    return "\n".join(lines)


def recover(src: str | Path, out: str | Path) -> BagWriter:
    """Write every readable message of bag ``src`` into a new, cleanly closed bag ``out``.

    Schemas (definition text), QoS and type hashes are copied from the damaged file. Returns the
    closed writer (``.topics`` has the per-topic counts).
    """
    files, _ = resolve_bag(src)
    writer = BagWriter(out)
    problems = []
    for path in files:
        scan = BagScan(path=Path(path), size_bytes=_check_magic(Path(path)))
        for schema, channel, msg in _stream_records(Path(path), scan):
            if channel.topic not in writer.topics:
                from wing_model.bag.reader import _topic

                t = _topic(channel, schema)
                writer.add_topic(t.name, t.type_name, t.offered_qos_profiles, t.type_hash, t.definition)
            writer.write(channel.topic, msg.data, msg.log_time, msg.publish_time)
        if scan.problem:
            problems.append(scan.problem)
    writer.close({"recovered_from": str(src), "recovery_problems": " | ".join(problems) or "none"})
    return writer
