"""Write rosbag2-layout MCAP bags with the ``mcap`` library (ROS-free).

Layout and conventions follow ``ros2 bag record -s mcap`` (rosbag2_storage_mcap):

* ``<dir>/<dir-name>_0.mcap`` and ``<dir>/metadata.yaml`` (rosbag2_bagfile_information version 9);
* MCAP header profile ``ros2``; one schema per type, named ``pkg/msg/Type``, encoding ``ros2msg``,
  data = full definition with ``MSG:`` separators; channels with message encoding ``cdr`` and metadata
  ``offered_qos_profiles`` (YAML text) and ``topic_type_hash``;
* zstd-compressed chunks; a ``rosbag2`` metadata record holding ``serialized_metadata`` on close.

``flush()`` closes the chunk in progress and pushes it to the OS, so a writer process that is killed
loses only what it received since the last flush.
"""

from __future__ import annotations

import struct
import time
from dataclasses import dataclass, field
from pathlib import Path

import mcap.records
import mcap.writer
import yaml
import zstandard
from mcap.writer import CompressionType, Writer

from wing_model import __version__
from wing_model.bag.msgdefs import full_definition, split_type
from wing_model.bag.qos import SAFE_DUMPER, dump_profiles
from wing_model.errors import UserError

METADATA_VERSION = 9
ROS_DISTRO = "kilted"  # the rclpy 9.x wheels this project is pinned to
LIBRARY = f"wing_model {__version__} (rosbag2_storage_mcap conventions)"


ZSTD_LEVEL = 1  # zstd "fast": 1.2x the speed of the library default 3 on graph chunks, 5 % larger files


class _LeveledZstd:
    """Stands in for the ``zstandard`` module inside ``mcap.writer``.

    mcap 1.6 compresses a chunk with ``zstandard.compress(data)``, i.e. always at zstd's default
    level 3, with no option to change it; on the graph's float-heavy chunks level 3 was a quarter of
    the recorder's CPU. This object compresses at ``level``, which each :class:`BagWriter` sets to
    its own level before it hands data to its mcap ``Writer`` (so writers with different levels can
    coexist in one thread). Only ``compress`` is used by ``mcap.writer``.
    """

    def __init__(self) -> None:
        self.level = 3
        self._compressors: dict[int, zstandard.ZstdCompressor] = {}

    def compress(self, data: bytes) -> bytes:
        compressor = self._compressors.get(self.level)
        if compressor is None:
            compressor = self._compressors[self.level] = zstandard.ZstdCompressor(level=self.level)
        return compressor.compress(data)


_ZSTD = _LeveledZstd()
mcap.writer.zstandard = _ZSTD

#: Message record head: opcode, record length, channel id, sequence, log time, publish time (MCAP spec).
_MESSAGE_HEAD = struct.Struct("<BQHIQQ")
_MESSAGE_FIXED = _MESSAGE_HEAD.size - 9  # record length = these fields + data
_MESSAGE_OPCODE = int(mcap.records.Opcode.MESSAGE)


class _PackedMessageIndex(mcap.records.MessageIndex):
    """A ``MessageIndex`` written with one ``struct.pack`` (the library writes two 8-byte fields per
    message with a call each: 150 000 calls per mission bag). Same bytes."""

    def write(self, stream) -> None:
        n = len(self.records)
        stream.write(struct.pack(f"<BQHI{2 * n}Q", mcap.records.Opcode.MESSAGE_INDEX, 6 + 16 * n, self.channel_id,
                                 16 * n, *(v for record in self.records for v in record)))


class _BatchWriter(Writer):
    """mcap's ``Writer`` with :meth:`add_messages`: many messages per call, the same file bytes.

    ``Writer.add_message`` builds a ``Message`` object, updates the statistics, appends to the message
    index and writes the record in seven stream writes and two seeks, then checks the chunk size: for
    the recorder's ~75 000 messages per mission that per-message Python was about a third of its CPU.
    :meth:`add_messages` does the same book-keeping in one loop with one packed head per message.
    It uses the library's private statistics and chunk builder (mcap is pinned in
    requirements/lock.txt); test/test_bag_files.py checks the files are byte-identical to the
    library's own path, across chunk boundaries.
    """

    def add_messages(self, log_time: int, messages: list[tuple[int, int, int, bytes]]) -> None:
        """Append ``(channel_id, sequence, publish_time, data)`` messages, all logged at ``log_time`` (ns)."""
        if not messages:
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
            while i < n:  # as the library: a chunk is closed right after the message that overfills it
                channel_id, sequence, publish_time, data = messages[i]
                index = indices.get(channel_id)
                if index is None:
                    index = indices[channel_id] = _PackedMessageIndex(channel_id=channel_id, records=[])
                index.records.append((log_time, offset))
                stream.write(head(_MESSAGE_OPCODE, _MESSAGE_FIXED + len(data), channel_id, sequence, log_time,
                                  publish_time))
                stream.write(data)
                offset += _MESSAGE_HEAD.size + len(data)
                counts[channel_id] += 1
                i += 1
                if offset > limit:
                    break
            builder.num_messages += i - first
            stats.message_count += i - first
            self._Writer__maybe_finalize_chunk()


@dataclass
class TopicRecord:
    """Book-keeping for one topic: channel id, type, QoS and message count."""

    name: str
    type_name: str
    channel_id: int
    offered_qos_profiles: list[dict]
    type_hash: str = ""
    count: int = 0
    extra: dict = field(default_factory=dict)


def bag_file_name(bag_dir: Path, index: int = 0) -> str:
    """``<dir-name>_<index>.mcap``, rosbag2's split-file naming."""
    return f"{Path(bag_dir).name}_{index}.mcap"


class BagWriter:
    """A rosbag2-style MCAP bag being written.

    Args:
        bag_dir: directory to create (must not exist or be empty).
        chunk_size: uncompressed chunk size in bytes before a chunk is closed on its own.
        compression: ``"zstd"`` or ``"none"``.
        compression_level: zstd level (1 = fast ... 22; negative = faster, larger).
    """

    def __init__(self, bag_dir: str | Path, *, chunk_size: int = 1 << 20, compression: str = "zstd",
                 compression_level: int = ZSTD_LEVEL):
        self.bag_dir = Path(bag_dir)
        if self.bag_dir.exists() and (not self.bag_dir.is_dir() or any(self.bag_dir.iterdir())):
            raise UserError(f"bag output {str(self.bag_dir)!r}: already exists; choose a new directory")
        if compression not in ("zstd", "none"):
            raise UserError(f"bag compression {compression!r}: allowed are 'zstd' and 'none'")
        if not -7 <= int(compression_level) <= 22:
            raise UserError(f"bag compression level {compression_level}: allowed is -7 to 22")
        self._level = int(compression_level)
        try:
            self.bag_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(f"bag output {str(self.bag_dir)!r}: cannot create directory ({exc.strerror})") from None
        self.path = self.bag_dir / bag_file_name(self.bag_dir)
        self._stream = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        self._writer = _BatchWriter(
            self._stream,
            chunk_size=chunk_size,
            compression=CompressionType.ZSTD if compression == "zstd" else CompressionType.NONE,
        )
        self._writer.start(profile="ros2", library=LIBRARY)
        self._stream.flush()  # the header is on disk at once: even an early kill leaves an MCAP file
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, TopicRecord] = {}
        self.start_ns: int | None = None
        self.end_ns: int | None = None
        self.closed = False
        self.last_flush_wall = time.monotonic()

    def add_topic(
        self,
        topic: str,
        type_name: str,
        offered_qos_profiles: list[dict],
        type_hash: str = "",
        definition: str | None = None,
    ) -> TopicRecord:
        """Register a topic (idempotent). ``definition`` defaults to the installed full ``.msg`` text."""
        if topic in self.topics:
            return self.topics[topic]
        split_type(type_name)
        if type_name not in self._schemas:
            text = definition if definition is not None else full_definition(type_name)
            self._schemas[type_name] = self._writer.register_schema(
                name=type_name, encoding="ros2msg", data=text.encode("utf-8")
            )
        metadata = {"offered_qos_profiles": dump_profiles(offered_qos_profiles)}
        if type_hash:
            metadata["topic_type_hash"] = type_hash
        channel_id = self._writer.register_channel(
            topic=topic, message_encoding="cdr", schema_id=self._schemas[type_name], metadata=metadata
        )
        rec = TopicRecord(topic, type_name, channel_id, list(offered_qos_profiles), type_hash)
        self.topics[topic] = rec
        return rec

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None) -> None:
        """Append one serialized (CDR) message; times in ns (int) on the recording clock."""
        self.write_many(log_time_ns, [(topic, data, log_time_ns if publish_time_ns is None else publish_time_ns)])

    def write_many(self, log_time_ns: int, messages: list[tuple[str, bytes, int]]) -> None:
        """Append ``(topic, data, publish_time_ns)`` messages received together, all logged at
        ``log_time_ns`` (the recorder's batches); same file as one :meth:`write` per message."""
        if not messages:
            return
        log_time_ns = int(log_time_ns)
        records = []
        topics = self.topics
        for topic, data, publish_ns in messages:
            rec = topics[topic]
            records.append((rec.channel_id, rec.count, max(0, int(publish_ns)), bytes(data)))
            rec.count += 1
        _ZSTD.level = self._level  # a chunk may be closed (compressed) inside add_messages
        self._writer.add_messages(log_time_ns, records)
        self.start_ns = log_time_ns if self.start_ns is None else min(self.start_ns, log_time_ns)
        self.end_ns = log_time_ns if self.end_ns is None else max(self.end_ns, log_time_ns)

    def flush(self) -> None:
        """Write the chunk in progress and hand it to the OS (survives a SIGKILL of this process)."""
        _ZSTD.level = self._level
        self._writer.flush()
        self.last_flush_wall = time.monotonic()

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    def metadata(self, custom_data: dict | None = None) -> dict:
        """The ``rosbag2_bagfile_information`` mapping for the current state."""
        start = self.start_ns or 0
        duration = (self.end_ns - self.start_ns) if self.start_ns is not None else 0
        count = self.message_count
        return {
            "version": METADATA_VERSION,
            "storage_identifier": "mcap",
            "duration": {"nanoseconds": int(duration)},
            "starting_time": {"nanoseconds_since_epoch": int(start)},
            "message_count": count,
            "topics_with_message_count": [
                {
                    "topic_metadata": {
                        "name": t.name,
                        "type": t.type_name,
                        "serialization_format": "cdr",
                        "offered_qos_profiles": list(t.offered_qos_profiles),  # v9: a list
                        "type_description_hash": t.type_hash,
                    },
                    "message_count": t.count,
                }
                for t in self.topics.values()
            ],
            "compression_format": "",
            "compression_mode": "",
            "relative_file_paths": [self.path.name],
            "files": [
                {
                    "path": self.path.name,
                    "starting_time": {"nanoseconds_since_epoch": int(start)},
                    "duration": {"nanoseconds": int(duration)},
                    "message_count": count,
                }
            ],
            "custom_data": {str(k): str(v) for k, v in (custom_data or {}).items()} or None,
            "ros_distro": ROS_DISTRO,
        }

    def close(self, custom_data: dict | None = None) -> dict:
        """Finish the MCAP (summary, indexes), write ``metadata.yaml``; return the metadata mapping."""
        if self.closed:
            return self.metadata(custom_data)
        info = self.metadata(custom_data)
        text = yaml.dump(info, Dumper=SAFE_DUMPER, default_flow_style=False, sort_keys=False)
        self._writer.add_metadata("rosbag2", {"serialized_metadata": text, "ROS_DISTRO": ROS_DISTRO})
        _ZSTD.level = self._level
        self._writer.finish()
        self._stream.close()
        tmp = self.bag_dir / "metadata.yaml.tmp"
        tmp.write_text(
            yaml.dump({"rosbag2_bagfile_information": info}, Dumper=SAFE_DUMPER, default_flow_style=False,
                      sort_keys=False),
            encoding="utf-8",
        )
        tmp.replace(self.bag_dir / "metadata.yaml")
        self.closed = True
        return info
