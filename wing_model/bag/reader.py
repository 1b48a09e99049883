"""Read rosbag2-layout MCAP bags (directory or plain ``.mcap``) with the ``mcap`` library (ROS-free).

A cleanly closed file is read through its summary and index. A file without a valid footer (recorder
killed) or with a damaged record is read sequentially up to the first bad byte; the problem is
reported in :attr:`BagScan.problem` instead of raising, so callers can still use what was readable.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Footer, Message, Schema
from mcap.stream_reader import StreamReader

from wing_model.bag.qos import parse_profiles
from wing_model.errors import ConfigError, UserError

MAGIC = b"\x89MCAP0\r\n"


@dataclass
class TopicInfo:
    """What a bag holds for one topic."""

    name: str
    type_name: str
    count: int
    offered_qos_profiles: list[dict]
    type_hash: str = ""
    definition: str = ""


@dataclass
class BagScan:
    """Result of opening one MCAP file: topics, counts, times, compression and any problem found."""

    path: Path
    size_bytes: int
    library: str = ""
    profile: str = ""
    topics: dict[str, TopicInfo] = field(default_factory=dict)
    start_ns: int | None = None
    end_ns: int | None = None
    compression: set[str] = field(default_factory=set)
    problem: str | None = None  # one line when the file is truncated or corrupt
    readable_bytes: int = 0

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())


def resolve_bag(path: str | Path) -> tuple[list[Path], dict | None]:
    """MCAP files of a bag directory (from ``metadata.yaml``) or a plain file, and the metadata mapping."""
    path = Path(path)
    if not path.exists():
        raise UserError(f"bag {str(path)!r}: does not exist (give a bag directory or an .mcap file)")
    if path.is_file():
        return [path], None
    meta_path = path / "metadata.yaml"
    if not meta_path.is_file():
        files = sorted(path.glob("*.mcap"))
        if not files:
            raise UserError(f"bag {str(path)!r}: directory has no metadata.yaml and no .mcap file")
        return files, None
    try:
        info = yaml.safe_load(meta_path.read_text(encoding="utf-8"))["rosbag2_bagfile_information"]
        names = [Path(p).name for p in info["relative_file_paths"]]
    except (yaml.YAMLError, KeyError, TypeError) as exc:
        raise ConfigError(f"bag metadata {str(meta_path)!r}: not a rosbag2 metadata file ({exc!r})") from None
    if info.get("storage_identifier") != "mcap":
        raise ConfigError(
            f"bag metadata {str(meta_path)!r}: storage_identifier {info.get('storage_identifier')!r}; only 'mcap' is supported"
        )
    files = [path / n for n in names]
    if missing := [str(f) for f in files if not f.is_file()]:
        raise UserError(f"bag {str(path)!r}: files listed in metadata.yaml are missing: {missing}")
    return files, info


def _check_magic(path: Path) -> int:
    size = path.stat().st_size
    with open(path, "rb") as f:
        head = f.read(len(MAGIC))
    if head != MAGIC:
        what = "empty file" if size == 0 else "bad magic bytes"
        raise UserError(f"bag file {str(path)!r}: not an MCAP file ({what})")
    return size


def _topic(channel: Channel, schema: Schema | None) -> TopicInfo:
    md = channel.metadata or {}
    try:
        qos = parse_profiles(md.get("offered_qos_profiles", ""))
    except (yaml.YAMLError, TypeError, ValueError, AttributeError):
        qos = []
    return TopicInfo(
        name=channel.topic,
        type_name=schema.name if schema else "",
        count=0,
        offered_qos_profiles=qos,
        type_hash=md.get("topic_type_hash", ""),
        definition=schema.data.decode("utf-8", "replace") if schema else "",
    )


def _stream_records(path: Path, scan: BagScan) -> Iterator[tuple[Schema | None, Channel, Message]]:
    """Sequential read up to the first bad record; sets ``scan.problem`` on truncation or damage."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    footer = False
    with open(path, "rb") as f:
        reader = StreamReader(f, validate_crcs=True, record_size_limit=scan.size_bytes + 1)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Chunk):
                    scan.compression.add(record.compression or "none")
                elif isinstance(record, Footer):
                    footer = True
                elif isinstance(record, Message) and record.channel_id in channels:
                    channel = channels[record.channel_id]
                    scan.readable_bytes = f.tell()
                    yield schemas.get(channel.schema_id), channel, record
            if not footer:
                raise McapError("no footer")
        except Exception as exc:  # noqa: BLE001 - any decode failure means "stop here and report"
            kind = "corrupt" if _ends_with_magic(path) else "truncated"
            scan.problem = (
                f"{path.name} is {kind} ({type(exc).__name__}: {str(exc) or 'unexpected end'}); "
                f"readable data ends near byte {scan.readable_bytes} of {scan.size_bytes}"
            )


def _ends_with_magic(path: Path) -> bool:
    """A file that still ends with the MCAP magic was closed; a failure inside it is corruption."""
    with open(path, "rb") as f:
        f.seek(max(0, path.stat().st_size - len(MAGIC)))
        return f.read() == MAGIC


def _iter_file(path: Path, scan: BagScan, topics) -> Iterator[tuple[Schema | None, Channel, Message]]:
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            summary = reader.get_summary()
            if summary is not None and summary.statistics is not None:
                scan.compression.update(ci.compression or "none" for ci in summary.chunk_indexes)
                yield from reader.iter_messages(topics=topics, log_time_order=True)
                return
    except (McapError, ValueError, OSError, EOFError, KeyError):
        pass
    for item in _stream_records(path, scan):
        if topics is None or item[1].topic in topics:
            yield item


def scan_file(path: str | Path) -> BagScan:
    """Topics, counts, times and problems of one MCAP file (reads the summary when the file is clean)."""
    path = Path(path)
    scan = BagScan(path=path, size_bytes=_check_magic(path))
    try:
        with open(path, "rb") as f:
            reader = make_reader(f)
            header = reader.get_header()
            scan.library, scan.profile = header.library, header.profile
            summary = reader.get_summary()
    except Exception:  # noqa: BLE001 - no readable summary: fall through to a sequential scan
        summary = None
    if summary is not None and summary.statistics is not None:
        stats = summary.statistics
        for cid, channel in summary.channels.items():
            info = _topic(channel, summary.schemas.get(channel.schema_id))
            info.count = stats.channel_message_counts.get(cid, 0)
            scan.topics[channel.topic] = info
        if stats.message_count:
            scan.start_ns, scan.end_ns = stats.message_start_time, stats.message_end_time
        scan.compression.update(ci.compression or "none" for ci in summary.chunk_indexes)
        scan.readable_bytes = scan.size_bytes
        return scan
    for schema, channel, msg in _stream_records(path, scan):
        info = scan.topics.get(channel.topic) or scan.topics.setdefault(channel.topic, _topic(channel, schema))
        info.count += 1
        scan.start_ns = msg.log_time if scan.start_ns is None else min(scan.start_ns, msg.log_time)
        scan.end_ns = msg.log_time if scan.end_ns is None else max(scan.end_ns, msg.log_time)
    return scan


def iter_messages(
    bag_path: str | Path, topics: list[str] | None = None
) -> Iterator[tuple[str, str, int, int, bytes]]:
    """Yield ``(topic, type_name, log_time_ns, publish_time_ns, raw_cdr_bytes)`` in log-time order per file.

    Works on truncated files too (stops at the first unreadable record). ``topics``: keep only these.
    """
    files, _ = resolve_bag(bag_path)
    wanted = set(topics) if topics is not None else None
    for path in files:
        scan = BagScan(path=path, size_bytes=_check_magic(path))
        for schema, channel, msg in _iter_file(path, scan, wanted):
            yield channel.topic, schema.name if schema else "", msg.log_time, msg.publish_time, msg.data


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
        return [s.problem for s in self.files if s.problem]


def bag_info(path: str | Path) -> BagInfo:
    """Scan a bag directory or ``.mcap`` file; never raises for truncation (see ``BagInfo.problems``)."""
    files, metadata = resolve_bag(path)
    return BagInfo(Path(path), [scan_file(f) for f in files], metadata)


def deserialize(type_name: str, data: bytes):
    """ROS message object from CDR bytes (imports the installed Python type; UserError if missing)."""
    from rclpy.serialization import deserialize_message

    return deserialize_message(data, message_class(type_name))


def message_class(type_name: str):
    """The installed Python class of ``pkg/msg/Type``; UserError naming the type if it is not installed."""
    import importlib

    from wing_model.bag.msgdefs import split_type

    pkg, name = split_type(type_name)
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError):
        raise UserError(
            f"message type {type_name!r}: not installed in this Python environment (pip install ros-{pkg.replace('_', '-')})"
        ) from None
