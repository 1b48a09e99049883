# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The recorder's MCAP fast path (wing_model/bag/mcap_compat.py) against the mcap library (ROS-free).

The fast path reaches into mcap's private writer state, so it is tied to one mcap release: the
first test fails loudly as soon as the installed or pinned mcap is another one. The others check
that the fast path writes exactly the library's bytes (same level: byte for byte), that the zstd
level is the writer's own and the library module is left alone, and that the library fallback
writes valid bags.
"""

from __future__ import annotations

import io
from pathlib import Path
import re
import zlib

from mcap.reader import make_reader
import mcap.writer
from mcap.writer import CompressionType, Writer
import numpy as np
import pytest
from wing_model.bag import BagWriter, iter_messages, mcap_compat
from wing_model.bag.mcap_compat import BatchWriter
from wing_model.bag.qos import profile_dict
import zstandard

REPO = Path(__file__).resolve().parents[2]


def test_installed_and_pinned_mcap_is_the_verified_one():
    pinned = re.search(r'^mcap==(\S+)$', (REPO / 'requirements' / 'lock.txt').read_text(), re.M)
    assert pinned, 'requirements/lock.txt no longer pins mcap'
    hint = (
        "wing_model/bag/mcap_compat.py uses mcap's private Writer "
        'state and copies Writer.__finalize_chunk '
        f'of mcap {mcap_compat.VERIFIED_VERSION}: re-read '
        'mcap/writer.py and mcap/_chunk_builder.py of the new '
        'release, update the copy and VERIFIED_VERSION, then run '
        'this file and test/unit/test_bag_files.py'
    )
    assert pinned.group(1) == mcap_compat.VERIFIED_VERSION, (
        f'lock.txt pins mcap {pinned.group(1)}: {hint}'
    )
    assert mcap_compat.INSTALLED_VERSION == mcap_compat.VERIFIED_VERSION, (
        f'mcap {mcap_compat.INSTALLED_VERSION} is installed: {hint}'
    )
    assert mcap_compat.PROBLEM is None and mcap_compat.FAST, f'{mcap_compat.PROBLEM}: {hint}'


def test_a_different_mcap_version_turns_the_fast_path_off(monkeypatch):
    monkeypatch.setattr(mcap_compat, 'INSTALLED_VERSION', '9.9.9')
    assert '9.9.9 is installed' in mcap_compat._problem()


def _batches(seed: int = 3, n: int = 40):
    """
    Return batches of (log_ns, [(channel index 0/1, data, publish_ns)]).

    Their sizes cross chunk boundaries.
    """
    rng = np.random.default_rng(seed)
    out = []
    for b in range(n):
        sizes = rng.integers(0, 3000, size=int(rng.integers(1, 12)))
        out.append(
            (
                10_000 * b + int(rng.integers(0, 50)),
                [
                    (int(rng.integers(0, 2)), rng.bytes(int(k)), int(rng.integers(0, 2**40)))
                    for k in sizes
                ],
            )
        )
    return out


def _write(writer: Writer, batched: bool) -> bytes:
    """
    Return the bytes of the same content written through ``writer``.

    Written with add_messages per batch (batched) or with the library's add_message.
    """
    stream = writer._test_stream
    writer.start(profile='ros2', library='test')
    sid = writer.register_schema('std_msgs/msg/String', 'ros2msg', b'string data\n')
    channels = [writer.register_channel(t, 'cdr', sid, {'k': 'v'}) for t in ('/a', '/b')]
    seq = [0, 0]
    for k, (log_ns, messages) in enumerate(_batches()):
        if batched:
            rows = []
            for c, data, pub in messages:
                rows.append((channels[c], seq[c], pub, data))
                seq[c] += 1
            writer.add_messages(log_ns, rows)
        else:
            for c, data, pub in messages:
                writer.add_message(channels[c], log_ns, data, pub, seq[c])
                seq[c] += 1
        if k % 7 == 6:
            writer.flush()
    writer.add_metadata('rosbag2', {'x': 'y'})
    writer.finish()
    return stream.getvalue()


def _library(compression) -> Writer:
    stream = io.BytesIO()
    writer = Writer(stream, chunk_size=4096, compression=compression)
    writer._test_stream = stream
    return writer


def _ours(compression, level=3, fast=True) -> BatchWriter:
    stream = io.BytesIO()
    writer = BatchWriter(
        stream, chunk_size=4096, compression=compression, zstd_level=level, fast=fast
    )
    writer._test_stream = stream
    return writer


@pytest.mark.parametrize('compression', [CompressionType.ZSTD, CompressionType.NONE])
def test_fast_path_writes_the_library_bytes(compression):
    """
    At the library's own level (3) the batch path gives mcap's file byte for byte.

    This covers the batch path's own chunk code.
    """
    library = _write(_library(compression), batched=False)
    assert _write(_ours(compression), batched=True) == library
    assert (
        _write(_ours(compression), batched=False) == library
    )  # the library's add_message, our chunks
    assert (
        _write(_ours(compression, fast=False), batched=True) == library
    )  # the fallback: the library


def test_the_zstd_level_is_the_writers_own_and_the_library_is_untouched():
    assert mcap.writer.zstandard is zstandard  # no process-wide stand-in
    fast = _write(_ours(CompressionType.ZSTD, level=1), batched=True)
    again = _write(
        _library(CompressionType.ZSTD), batched=False
    )  # a library writer afterwards: level 3
    assert again == _write(_ours(CompressionType.ZSTD, level=3), batched=True) != fast
    chunks = list(make_reader(io.BytesIO(fast)).iter_messages())
    assert len(chunks) == sum(len(m) for _, m in _batches())
    # every chunk of the level-1 file is zstd level 1 of its uncompressed records, with their CRC
    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader

    seen = 0
    for record in StreamReader(io.BytesIO(fast), emit_chunks=True).records:
        if isinstance(record, Chunk):
            raw = zstandard.ZstdDecompressor().decompress(
                record.data, max_output_size=record.uncompressed_size
            )
            assert zstandard.ZstdCompressor(level=1).compress(raw) == record.data
            assert zlib.crc32(raw) == record.uncompressed_crc
            seen += 1
    assert seen > 5


def test_bagwriter_fast_and_fallback_bags_hold_the_same_messages(tmp_path):
    from wing_model.ros_env import ensure_ros_environment

    ensure_ros_environment()
    bags = {}
    for fast in (True, False):
        w = BagWriter(tmp_path / f'fast{fast}', chunk_size=4096, fast=fast)
        assert w.fast is fast
        for topic in ('/a', '/b'):
            w.add_topic(topic, 'std_msgs/msg/String', [profile_dict()])
        for log_ns, messages in _batches():
            w.write_many(log_ns, [(('/a', '/b')[c], data, pub) for c, data, pub in messages])
        w.close()
        bags[fast] = list(iter_messages(w.bag_dir))
    assert bags[True] == bags[False] and len(bags[True]) == sum(len(m) for _, m in _batches())
