# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Write rosbag2-layout MCAP bags with the ``mcap`` library (ROS-free).

Layout and conventions follow ``ros2 bag record -s mcap`` (rosbag2_storage_mcap):

* ``<dir>/<dir-name>_0.mcap`` and ``<dir>/metadata.yaml`` (rosbag2_bagfile_information version 9);
* MCAP header profile ``ros2``; one schema per type, named ``pkg/msg/Type``, encoding ``ros2msg``,
  data = full definition with ``MSG:`` separators; channels with message encoding ``cdr`` and
  metadata ``offered_qos_profiles`` (YAML text) and ``topic_type_hash``;
* zstd-compressed chunks (level :data:`ZSTD_LEVEL`, through :mod:`wing_model.bag.mcap_compat`); a
  ``rosbag2`` metadata record holding ``serialized_metadata`` on close;
* ``ros_distro`` (and the metadata record's ``ROS_DISTRO``): the distribution actually running
  (:func:`ros_distro`).

Every chunk goes to the OS as soon as it is complete and ``flush()`` completes the chunk in
progress, so a writer process that is killed loses only what it received since the last flush. A
full disk (or any write error) stops the writer cleanly: the file is cut back to its last whole
chunk and :meth:`BagWriter.close` writes the summary and ``metadata.yaml`` if there is room (see
there).
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field
import functools
import importlib.metadata
import os
from pathlib import Path
import re
import shutil
import time

from mcap.writer import CompressionType
from wing_model import __version__
from wing_model.bag.mcap_compat import BatchWriter, FAST
from wing_model.bag.msgdefs import full_definition, split_type
from wing_model.bag.qos import dump_profiles, SAFE_DUMPER
from wing_model.errors import UserError
import yaml

METADATA_VERSION = 9
LIBRARY = f'wing_model {__version__} (rosbag2_storage_mcap conventions)'
ZSTD_LEVEL = (
    1  # zstd "fast": 1.2x the speed of the library default 3 on graph chunks, 5 % larger files
)

#: rclpy's major version -> ROS 2 distribution (ros-rclpy wheels and ament installs carry rclpy's
#: own version)
RCLPY_DISTROS = {3: 'humble', 7: 'jazzy', 9: 'kilted'}


@functools.lru_cache(maxsize=1)
def _installed_rclpy_distro() -> str:
    """
    Return the distribution of the installed rclpy, from its package metadata (no rclpy import).

    A ``ros-<distro>-rclpy`` name says it, otherwise the version does (:data:`RCLPY_DISTROS`); ''
    if unknown.
    """
    names = ['ros-rclpy', 'rclpy']
    with contextlib.suppress(Exception):
        names += [
            n
            for n in importlib.metadata.packages_distributions().get('rclpy', [])
            if n not in names
        ]
    for name in names:
        if m := re.fullmatch(r'ros[-_]([a-z]+)[-_]rclpy', name.lower()):
            with contextlib.suppress(importlib.metadata.PackageNotFoundError):
                importlib.metadata.version(name)
                return m.group(1)
            continue
        try:
            text = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            continue
        major = re.match(r'\d+', text or '')
        return RCLPY_DISTROS.get(int(major.group()), '') if major else ''
    return ''


def ros_distro(environ: dict | None = None) -> str:
    """
    Return the ROS 2 distribution this process runs.

    ``ROS_DISTRO`` when set (a sourced ROS install sets it), else the one of the installed rclpy
    package (ros-rclpy 9.x = kilted, 7.x = jazzy); '' when unknown (what rosbag2 writes without
    ``ROS_DISTRO``).
    """
    value = (os.environ if environ is None else environ).get('ROS_DISTRO', '').strip()
    return value or _installed_rclpy_distro()


def _size(n: int | None) -> str:
    if n is None:
        return 'unknown'
    value = float(n)
    for unit in ('B', 'KiB', 'MiB', 'GiB', 'TiB'):
        if value < 1024 or unit == 'TiB':
            return f'{int(value)} B' if unit == 'B' else f'{value:.1f} {unit}'
        value /= 1024
    return f'{n} B'  # not reached


def free_bytes(path: Path) -> int | None:
    """
    Free bytes (for an unprivileged user) on the file system of ``path``.

    None if it cannot be read.
    """
    try:
        return shutil.disk_usage(path).free
    except OSError:
        return None


class BagWriteError(UserError):
    """
    Writing the bag failed (ENOSPC, EDQUOT, EIO, ...).

    One line naming the bag, the file, the reason and the free space, and (from
    :meth:`BagWriter.close`) what the bag keeps.
    """


class _BagFile:
    """
    The ``.mcap`` file as mcap's ``Writer`` sees it (``write``, ``tell``, ``flush``), unbuffered.

    mcap writes whole records (or the magic) per ``write`` call, and each call goes to the OS whole
    (a short write is continued), so the file always ends on a record boundary; a failing write
    (ENOSPC) cuts the file back to where the last whole write ended before the error propagates.
    Data is in the OS as soon as a chunk is written (``flush`` has nothing left to do).
    """

    def __init__(self, path: Path):
        self.fd = os.open(
            path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | getattr(os, 'O_CLOEXEC', 0), 0o666
        )
        self.position = 0

    def write(self, data) -> int:
        view = memoryview(data).cast('B')
        done = 0
        try:
            while done < len(view):
                done += os.write(self.fd, view[done:])
        except BaseException:
            self.cut(self.position)
            raise
        self.position += done
        return done

    def tell(self) -> int:
        return self.position

    def flush(self) -> None:
        pass

    def cut(self, offset: int) -> None:
        """Shorten the file to ``offset`` bytes and write on from there (best effort)."""
        with contextlib.suppress(OSError):
            os.ftruncate(self.fd, offset)
            os.lseek(self.fd, offset, os.SEEK_SET)
            self.position = offset

    @property
    def closed(self) -> bool:
        return self.fd < 0

    def close(self) -> None:
        if self.fd >= 0:
            fd, self.fd = self.fd, -1
            with contextlib.suppress(OSError):
                os.close(fd)


@dataclass
class TopicRecord:
    """Book-keeping for one topic: channel id, type, QoS and message count."""

    name: str
    type_name: str
    channel_id: int
    offered_qos_profiles: list[dict]
    type_hash: str = ''
    count: int = 0
    extra: dict = field(default_factory=dict)


def bag_file_name(bag_dir: Path, index: int = 0) -> str:
    """``<dir-name>_<index>.mcap``, rosbag2's split-file naming."""
    return f'{Path(bag_dir).name}_{index}.mcap'


class BagWriter:
    """
    A rosbag2-style MCAP bag being written.

    Parameters
    ----------
    bag_dir
        directory to create (must not exist or be empty).
    chunk_size
        uncompressed chunk size in bytes before a chunk is closed on its own.
    compression
        ``"zstd"`` or ``"none"``.
    compression_level
        zstd level (1 = fast ... 22; negative = faster, larger).
    fast
        the batch path of :mod:`wing_model.bag.mcap_compat` (default: when the installed mcap
        is the verified one); False = the mcap library's own code (zstd level 3).

    A failed write (ENOSPC, EIO, ...) raises :class:`BagWriteError` (one line) and the writer takes
    no more messages; :meth:`close` then closes the bag as far as the disk allows and raises it
    again, saying what the bag keeps. :meth:`abort` closes the file without writing anything more.

    """

    def __init__(
        self,
        bag_dir: str | Path,
        *,
        chunk_size: int = 1 << 20,
        compression: str = 'zstd',
        compression_level: int = ZSTD_LEVEL,
        fast: bool | None = None,
    ):
        self.bag_dir = Path(bag_dir)
        if self.bag_dir.exists() and (not self.bag_dir.is_dir() or any(self.bag_dir.iterdir())):
            raise UserError(
                f'bag output {str(self.bag_dir)!r}: already exists; choose a new directory'
            )
        if compression not in ('zstd', 'none'):
            raise UserError(f"bag compression {compression!r}: allowed are 'zstd' and 'none'")
        if not -7 <= int(compression_level) <= 22:
            raise UserError(f'bag compression level {compression_level}: allowed is -7 to 22')
        try:
            self.bag_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UserError(
                f'bag output {str(self.bag_dir)!r}: cannot create directory ({exc.strerror})'
            ) from None
        self.path = self.bag_dir / bag_file_name(self.bag_dir)
        self.failed: str | None = None  # the first write failure, one line
        self.summary_written = False  # close() wrote the MCAP summary and footer
        self.metadata_written = False  # close() wrote metadata.yaml
        self._stream: _BagFile | None = None
        try:
            self._stream = _BagFile(self.path)
            self._writer = BatchWriter(
                self._stream,
                chunk_size=chunk_size,
                compression=CompressionType.ZSTD
                if compression == 'zstd'
                else CompressionType.NONE,
                zstd_level=int(compression_level),
                fast=FAST if fast is None else fast,
            )
            self._writer.start(
                profile='ros2', library=LIBRARY
            )  # on disk at once: even an early kill leaves an MCAP file
        except OSError as exc:
            if self._stream is not None:
                self._stream.close()
            raise BagWriteError(self._describe(exc, self.path.name)) from None
        self.ros_distro = ros_distro()
        self._schemas: dict[str, int] = {}
        self.topics: dict[str, TopicRecord] = {}
        self.start_ns: int | None = None
        self.end_ns: int | None = None
        self.closed = False
        self._info: dict | None = None
        self.last_flush_wall = time.monotonic()

    @property
    def fast(self) -> bool:
        """Return True when the batch path of :mod:`wing_model.bag.mcap_compat` is in use."""
        return self._writer.fast

    # ------------------------------------------------------------------ failures
    def _describe(self, exc: OSError, what: str) -> str:
        reason = exc.strerror or str(exc) or type(exc).__name__
        return (
            f'bag {self.bag_dir}: {reason} writing {what} '
            f'({_size(free_bytes(self.bag_dir))} free there)'
        )

    def _note(self, exc: OSError, what: str) -> None:
        """Remember the first failure; the chunk being built is dropped (it cannot be written)."""
        if self.failed is None:
            self.failed = self._describe(exc, what)
        self._writer.discard_open_chunk()

    @contextlib.contextmanager
    def _writing(self, what: str):
        """Run a write; an OSError becomes the writer's failure and a BagWriteError."""
        if self.failed is not None:
            raise BagWriteError(self.failed)
        if self.closed:
            raise BagWriteError(f'bag {self.bag_dir}: already closed')
        try:
            yield
        except OSError as exc:
            self._note(exc, what)
            raise BagWriteError(self.failed) from None

    # ------------------------------------------------------------------ writing
    def add_topic(
        self,
        topic: str,
        type_name: str,
        offered_qos_profiles: list[dict],
        type_hash: str = '',
        definition: str | None = None,
    ) -> TopicRecord:
        """
        Register a topic (idempotent).

        ``definition`` defaults to the installed full ``.msg`` text.
        """
        if topic in self.topics:
            return self.topics[topic]
        split_type(type_name)
        with self._writing(self.path.name):
            if type_name not in self._schemas:
                text = definition if definition is not None else full_definition(type_name)
                self._schemas[type_name] = self._writer.register_schema(
                    name=type_name, encoding='ros2msg', data=text.encode('utf-8')
                )
            metadata = {'offered_qos_profiles': dump_profiles(offered_qos_profiles)}
            if type_hash:
                metadata['topic_type_hash'] = type_hash
            channel_id = self._writer.register_channel(
                topic=topic,
                message_encoding='cdr',
                schema_id=self._schemas[type_name],
                metadata=metadata,
            )
        rec = TopicRecord(topic, type_name, channel_id, list(offered_qos_profiles), type_hash)
        self.topics[topic] = rec
        return rec

    def write(
        self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Append one serialized (CDR) message; times in ns (int) on the recording clock."""
        self.write_many(
            log_time_ns,
            [(topic, data, log_time_ns if publish_time_ns is None else publish_time_ns)],
        )

    def write_many(self, log_time_ns: int, messages: list[tuple[str, bytes, int]]) -> None:
        """
        Append ``(topic, data, publish_time_ns)`` messages received together.

        All logged at ``log_time_ns`` (the recorder's batches); same file as one :meth:`write` per
        message.
        """
        if not messages:
            return
        with self._writing(self.path.name):
            log_time_ns = int(log_time_ns)
            records = []
            topics = self.topics
            for topic, data, publish_ns in messages:
                rec = topics[topic]
                records.append((rec.channel_id, rec.count, max(0, int(publish_ns)), bytes(data)))
                rec.count += 1
            self.start_ns = (
                log_time_ns if self.start_ns is None else min(self.start_ns, log_time_ns)
            )
            self.end_ns = log_time_ns if self.end_ns is None else max(self.end_ns, log_time_ns)
            self._writer.add_messages(log_time_ns, records)

    def flush(self) -> None:
        """
        Write the chunk in progress and hand it to the OS.

        (survives a SIGKILL of this process).
        """
        with self._writing(self.path.name):
            self._writer.flush()
        self.last_flush_wall = time.monotonic()

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    @property
    def dropped_messages(self) -> int:
        """
        Messages handed to the writer that are not in the file.

        (their chunk could not be written).
        """
        return self._writer.dropped_messages

    def metadata(self, custom_data: dict | None = None) -> dict:
        """Return the ``rosbag2_bagfile_information`` mapping for the current state."""
        start = self.start_ns or 0
        duration = (self.end_ns - self.start_ns) if self.start_ns is not None else 0
        count = self.message_count
        return {
            'version': METADATA_VERSION,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': int(duration)},
            'starting_time': {'nanoseconds_since_epoch': int(start)},
            'message_count': count,
            'topics_with_message_count': [
                {
                    'topic_metadata': {
                        'name': t.name,
                        'type': t.type_name,
                        'serialization_format': 'cdr',
                        'offered_qos_profiles': list(t.offered_qos_profiles),  # v9: a list
                        'type_description_hash': t.type_hash,
                    },
                    'message_count': t.count,
                }
                for t in self.topics.values()
            ],
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [self.path.name],
            'files': [
                {
                    'path': self.path.name,
                    'starting_time': {'nanoseconds_since_epoch': int(start)},
                    'duration': {'nanoseconds': int(duration)},
                    'message_count': count,
                }
            ],
            'custom_data': {str(k): str(v) for k, v in (custom_data or {}).items()} or None,
            'ros_distro': self.ros_distro,
        }

    # ------------------------------------------------------------------ closing
    def _counts_from_file(self) -> None:
        """
        After a failure: the topic counts and time span of what is in the file.

        (the statistics of the written chunks; fast path only).
        """
        counts = self._writer.written_counts()
        if counts is None:
            return
        for t in self.topics.values():
            t.count = counts.get(t.channel_id, 0)
        span = self._writer.written_span()
        self.start_ns, self.end_ns = span if span is not None else (None, None)

    def close(self, custom_data: dict | None = None) -> dict:
        """
        Finish the MCAP (summary, indexes), write ``metadata.yaml``; return the metadata mapping.

        After a write failure (before or during the close) the bag is closed as far as the disk
        allows: the chunk that could not be written is dropped, then the summary and
        ``metadata.yaml`` are written if there is room (they describe exactly the chunks in the
        file; the fast path only), otherwise the file ends after its last whole chunk, which
        ``wing-model bag info DIR --recover OUT`` restores. Then :class:`BagWriteError` says what
        the bag keeps.
        """
        if self.closed:
            if self.failed is not None:
                raise BagWriteError(self._final_line())
            return self._info if self._info is not None else self.metadata(custom_data)
        self.closed = True
        try:
            # the open chunk first: the metadata then counts what is in the file
            self._writer.flush()
        except OSError as exc:
            self._note(exc, self.path.name)
        honest = self.failed is None or self._writer.fast  # the statistics describe the file
        if self.failed is not None:
            self._counts_from_file()
        info = self.metadata(custom_data)
        if honest:
            mark = self._stream.tell()
            try:
                text = yaml.dump(
                    info, Dumper=SAFE_DUMPER, default_flow_style=False, sort_keys=False
                )
                self._writer.add_metadata(
                    'rosbag2', {'serialized_metadata': text, 'ROS_DISTRO': self.ros_distro}
                )
                self._writer.finish()
                self.summary_written = True
            except OSError as exc:
                self._note(exc, f'the summary of {self.path.name}')
                self._stream.cut(
                    mark
                )  # the file ends after its last chunk, as if the recorder were killed
        self._stream.close()
        if honest:
            tmp = self.bag_dir / 'metadata.yaml.tmp'
            try:
                tmp.write_text(
                    yaml.dump(
                        {'rosbag2_bagfile_information': info},
                        Dumper=SAFE_DUMPER,
                        default_flow_style=False,
                        sort_keys=False,
                    ),
                    encoding='utf-8',
                )
                tmp.replace(self.bag_dir / 'metadata.yaml')
                self.metadata_written = True
            except OSError as exc:
                self._note(exc, 'metadata.yaml')
                with contextlib.suppress(OSError):
                    tmp.unlink()
        self._info = info
        if self.failed is not None:
            raise BagWriteError(self._final_line())
        return info

    def _final_line(self) -> str:
        """Return the failure and what the bag keeps (after :meth:`close`)."""
        recover = f'`wing-model bag info {self.bag_dir} --recover OUT` writes a closed copy'
        if self.summary_written and self.metadata_written:
            state = 'closed with its summary and metadata.yaml'
        elif self.summary_written:
            state = 'closed with its summary, no room for metadata.yaml'
        elif self.metadata_written:
            state = f'no room for the summary (metadata.yaml written); {recover}'
        else:
            state = f'no room for the summary or metadata.yaml; {recover}'
        if self._writer.fast:
            kept = f'the bag keeps {self.message_count} messages'
            if self.dropped_messages:
                kept += f' (the last {self.dropped_messages} received could not be written)'
        else:
            kept = 'the bag keeps the messages of its complete chunks'
        return f'{self.failed}; {kept}, {state}'

    def abort(self) -> None:
        """
        Close the file as it is, writing nothing more (no summary, no ``metadata.yaml``).

        The chunks already written stay, a bag that ``bag info`` reads and ``--recover`` restores.
        Idempotent.
        """
        if self.closed:
            return
        self.closed = True
        self._writer.discard_open_chunk()
        self._stream.close()
