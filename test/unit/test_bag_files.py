# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""ROS-free bag file tests: rosbag2 layout, schemas, independent readers, bad inputs."""

from __future__ import annotations

import struct

from mcap.reader import make_reader
from mcap.writer import Writer
import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from wing_model.bag import bag_info, BagWriter, format_info, iter_messages
from wing_model.bag.msgdefs import DELIMITER, full_definition
from wing_model.bag.qos import parse_profiles, profile_dict
from wing_model.cli.main import main
import yaml

# std_msgs/msg/String type hash (as DDS reports it; rosbags recomputes and checks it)
STRING_HASH = 'RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18'


def _string_cdr(text: str) -> bytes:
    """CDR (little endian) of std_msgs/String: encapsulation, uint32 length incl. NUL, bytes."""
    raw = text.encode() + b'\0'
    return b'\x00\x01\x00\x00' + struct.pack('<I', len(raw)) + raw


def _write_string_bag(path, n=50, flush_at=None):
    w = BagWriter(path)
    w.add_topic('/chatter', 'std_msgs/msg/String', [profile_dict(depth=7)], STRING_HASH)
    for k in range(n):
        w.write(
            '/chatter', _string_cdr(f'hello {k}'), 1_000 + k * 10_000_000, 900 + k * 10_000_000
        )
        if flush_at is not None and k == flush_at:
            w.flush()
    return w


def test_definition_has_every_dependency_once_with_rosbag2_separator():
    text = full_definition('trajectory_msgs/msg/JointTrajectory')
    names = [line[5:] for line in text.splitlines() if line.startswith('MSG: ')]
    assert names == [
        'std_msgs/msg/Header',
        'builtin_interfaces/msg/Time',
        'trajectory_msgs/msg/JointTrajectoryPoint',
        'builtin_interfaces/msg/Duration',
    ]
    assert text.count(DELIMITER + '\nMSG: ') == 4
    assert (
        text.splitlines()[0].startswith('#')
        and 'JointTrajectoryPoint[] points' in text.split(DELIMITER)[0]
    )


def test_layout_metadata_and_channel_conventions(tmp_path):
    bag = tmp_path / 'mission'
    _write_string_bag(bag).close({'note': 'x'})
    assert sorted(p.name for p in bag.iterdir()) == ['metadata.yaml', 'mission_0.mcap']
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    assert meta['message_count'] == 50 and meta['files'][0]['message_count'] == 50
    assert meta['starting_time']['nanoseconds_since_epoch'] == 1_000
    assert meta['duration']['nanoseconds'] == 49 * 10_000_000
    topic = meta['topics_with_message_count'][0]
    assert topic['topic_metadata']['offered_qos_profiles'][0]['depth'] == 7
    assert topic['topic_metadata']['type_description_hash'] == STRING_HASH
    assert meta['custom_data'] == {'note': 'x'}
    with open(bag / 'mission_0.mcap', 'rb') as f:
        reader = make_reader(f)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        (channel,) = summary.channels.values()
        schema = summary.schemas[channel.schema_id]
        assert (schema.name, schema.encoding, channel.message_encoding) == (
            'std_msgs/msg/String',
            'ros2msg',
            'cdr',
        )
        assert parse_profiles(channel.metadata['offered_qos_profiles'])[0]['depth'] == 7
        assert channel.metadata['topic_type_hash'] == STRING_HASH
        assert {c.compression for c in summary.chunk_indexes} == {'zstd'}
        assert summary.statistics.channel_message_counts[channel.id] == meta['message_count']
        assert [m.name for m in reader.iter_metadata()] == ['rosbag2']


@pytest.mark.parametrize('target', ['dir', 'file'])
def test_rosbags_reads_directory_and_plain_file(tmp_path, target):
    bag = tmp_path / 'b'
    _write_string_bag(bag).close()
    path = bag if target == 'dir' else bag / 'b_0.mcap'
    with AnyReader([path]) as reader:
        got = [
            (c.topic, reader.deserialize(raw, c.msgtype).data, t)
            for c, t, raw in reader.messages()
        ]
    assert got == [('/chatter', f'hello {k}', 1_000 + k * 10_000_000) for k in range(50)]
    ours = list(iter_messages(path))
    assert [o[4] for o in ours] == [_string_cdr(f'hello {k}') for k in range(50)]
    assert ours[3][2:4] == (1_000 + 3 * 10_000_000, 900 + 3 * 10_000_000)


def test_truncated_file_reports_and_recovers_flushed_messages(tmp_path, capsys):
    w = _write_string_bag(tmp_path / 't', n=30, flush_at=19)  # chunk with messages 0..19 on disk
    size_after_flush = w.path.stat().st_size
    data = w.path.read_bytes()[:size_after_flush]  # as if killed right after the flush
    broken = tmp_path / 'broken.mcap'
    broken.write_bytes(data + b'\x06\x10\x00')  # plus a partial record
    info = bag_info(broken)
    assert info.message_count == 20 and len(info.problems) == 1 and 'truncated' in info.problems[0]
    assert main(['bag', 'info', str(broken), '--recover', str(tmp_path / 'rec')]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith('warning: broken.mcap is truncated')
    assert any('Count: 20 ' in line for line in out)
    with AnyReader([tmp_path / 'rec']) as reader:
        texts = [reader.deserialize(raw, c.msgtype).data for c, _t, raw in reader.messages()]
    assert texts == [f'hello {k}' for k in range(20)]


@pytest.mark.parametrize(
    ('make', 'expect'),
    [
        (lambda p: p / 'missing', 'does not exist'),
        (
            lambda p: (p / 'g.mcap').write_bytes(b'not an mcap at all') and p / 'g.mcap',
            'bad magic',
        ),
        (lambda p: (p / 'e.mcap').write_bytes(b'') or p / 'e.mcap', 'empty file'),
        (lambda p: (p / 'd').mkdir() or p / 'd', 'no metadata.yaml'),
    ],
)
def test_bad_inputs_give_one_line_errors(tmp_path, capsys, make, expect):
    path = make(tmp_path)
    assert main(['bag', 'info', str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and expect in err and 'Traceback' not in err


def test_unknown_message_type_is_a_one_line_error(tmp_path, capsys):
    w = BagWriter(tmp_path / 'u')
    w.add_topic('/x', 'nosuch_msgs/msg/Thing', [profile_dict()], definition='int32 a\n')
    w.write('/x', b'\x00\x01\x00\x00\x01\x00\x00\x00', 5)
    w.close()
    assert main(['bag', 'info', str(tmp_path / 'u')]) == 0
    assert 'Type: nosuch_msgs/msg/Thing | Count: 1' in format_info(bag_info(tmp_path / 'u'))
    assert main(['bag', 'play', str(tmp_path / 'u')]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and "'nosuch_msgs/msg/Thing': not installed" in err


def test_writer_refuses_existing_bag(tmp_path):
    _write_string_bag(tmp_path / 'b').close()
    with pytest.raises(Exception, match='already exists'):
        BagWriter(tmp_path / 'b')


def test_batched_writes_give_the_same_file_as_the_mcap_library(tmp_path):
    """
    Test that write_many writes exactly the bytes of mcap's own add_message per message.

    write_many is the recorder's path; the bytes agree across chunk boundaries (small chunks), with
    flushes in between and two channels.
    """
    rng = np.random.default_rng(3)
    batches = []
    for b in range(40):
        sizes = rng.integers(0, 3000, size=int(rng.integers(1, 12)))
        batches.append(
            (
                10_000 * b + int(rng.integers(0, 50)),
                [
                    (
                        ('/a', '/b')[int(rng.integers(0, 2))],
                        rng.bytes(int(k)),
                        int(rng.integers(0, 2**40)),
                    )
                    for k in sizes
                ],
            )
        )
    ours, library = (
        BagWriter(tmp_path / side / 'bag', chunk_size=4096) for side in ('ours', 'library')
    )
    for w in (ours, library):
        for topic in ('/a', '/b'):
            w.add_topic(topic, 'std_msgs/msg/String', [profile_dict()], STRING_HASH)
    for k, (log_ns, messages) in enumerate(batches):
        ours.write_many(log_ns, messages)
        for topic, data, publish_ns in messages:
            rec = library.topics[topic]
            Writer.add_message(
                library._writer,
                channel_id=rec.channel_id,
                log_time=log_ns,
                data=data,
                publish_time=publish_ns,
                sequence=rec.count,
            )
            rec.count += 1
        library.start_ns = min(library.start_ns or log_ns, log_ns)
        library.end_ns = max(library.end_ns or log_ns, log_ns)
        if k % 7 == 6:
            ours.flush(), library.flush()
    ours.close(), library.close()
    n = sum(len(m) for _, m in batches)
    assert ours.message_count == n and ours.path.read_bytes() == library.path.read_bytes()
    assert len(list(make_reader(open(ours.path, 'rb')).iter_messages())) == n


# ---- the bounded reader (wing_model/bag/mcapfile.py) on files of other writers and damaged ones -


def _library_file(path, compression=None, *, times=None, chunking=True, chunk_size=300):
    """
    Write a plain .mcap at ``path`` with the mcap library itself.

    Compression lz4 / none / zstd, chunked or not.
    """
    from mcap.writer import CompressionType

    times = times if times is not None else [1_000 + 10 * k for k in range(40)]
    with open(path, 'wb') as f:
        w = Writer(
            f,
            chunk_size=chunk_size,
            compression=compression or CompressionType.ZSTD,
            use_chunking=chunking,
        )
        w.start(profile='ros2', library='mcap test')
        sid = w.register_schema('std_msgs/msg/String', 'ros2msg', b'string data\n')
        cid = w.register_channel('/chatter', 'cdr', sid, {})
        for k, t in enumerate(times):
            w.add_message(
                cid, log_time=t, data=_string_cdr(f'hello {k}'), publish_time=t, sequence=k
            )
        w.finish()
    return path


@pytest.mark.parametrize('compression', ['LZ4', 'NONE', 'ZSTD'])
@pytest.mark.parametrize('chunking', [True, False])
def test_library_files_read_with_every_compression_chunked_or_not(tmp_path, compression, chunking):
    from mcap.writer import CompressionType

    path = _library_file(
        tmp_path / 'x.mcap', getattr(CompressionType, compression), chunking=chunking
    )
    info = bag_info(path)
    assert info.problems == [] and info.message_count == 40 and info.damaged_chunks == 0
    assert [m[4] for m in iter_messages(path)] == [_string_cdr(f'hello {k}') for k in range(40)]


def test_overlapping_chunks_come_out_in_log_time_order(tmp_path):
    times = [(k * 7919) % 1000 for k in range(60)]  # every chunk spans most of the range
    path = _library_file(tmp_path / 'o.mcap', times=times)
    assert [m[2] for m in iter_messages(path)] == sorted(times)
    assert [m[2] for m in iter_messages(path, log_time_order=False)] == times


def test_damaged_summary_is_a_note_and_the_file_is_read_record_by_record(tmp_path):
    bag = tmp_path / 's'
    _write_string_bag(bag).close()
    mcap = bag / 's_0.mcap'
    with open(mcap, 'rb') as f:
        start = struct.unpack('<Q', f.read()[-8 - 20:-8 - 12])[0]  # footer's summary_start
    data = bytearray(mcap.read_bytes())
    data[start + 12] ^= 0xFF  # inside the first summary record
    mcap.write_bytes(bytes(data))
    info = bag_info(bag)
    assert info.problems == [
        's_0.mcap: summary unusable (summary CRC mismatch); read record by record'
    ]
    assert info.message_count == 50 and info.damaged_chunks == 0
    assert len(list(iter_messages(bag))) == 50


def test_corrupt_chunk_inside_a_truncated_file_is_skipped_and_reading_goes_on(tmp_path):
    w = BagWriter(tmp_path / 't', chunk_size=200)
    w.add_topic('/chatter', 'std_msgs/msg/String', [profile_dict()], STRING_HASH)
    for k in range(30):
        w.write('/chatter', _string_cdr(f'hello {k}'), 1_000 + k)
        w.flush()  # one chunk per message
    data = bytearray(w.path.read_bytes())
    chunk2 = data.find(b'zstd', data.find(b'zstd') + 1)  # the second chunk's compression name
    data[chunk2 + 20] ^= 0xFF
    broken = tmp_path / 'broken.mcap'
    broken.write_bytes(bytes(data))  # no summary, no footer: read record by record
    info = bag_info(broken)
    assert info.damaged_chunks == 1 and info.message_count == 29
    assert (
        info.problems[0].startswith('broken.mcap: chunk 2 at byte ')
        and 'its 1 messages are skipped' in info.problems[0]
    )
    assert 'truncated' in info.problems[1]
    texts = [m[4] for m in iter_messages(broken)]
    assert texts == [_string_cdr(f'hello {k}') for k in range(30) if k != 1]


def test_metadata_yaml_must_be_a_rosbag2_mapping_with_file_names(tmp_path, capsys):
    bag = tmp_path / 'm'
    _write_string_bag(bag).close()
    for text, expect in [
        ('[1, 2]\n', 'no rosbag2_bagfile_information'),
        (
            'rosbag2_bagfile_information: {storage_identifier: mcap, relative_file_paths: 7}\n',
            'relative_file_paths must be',
        ),
        ('rosbag2_bagfile_information: {storage_identifier: sqlite3}\n', "only 'mcap'"),
        ('a: &a [*a]\n' * 2, 'metadata.yaml'),
    ]:
        (bag / 'metadata.yaml').write_text(text)
        assert main(['bag', 'info', str(bag)]) == 2
        err = capsys.readouterr().err
        assert err.count('\n') == 1 and expect in err and 'Traceback' not in err, err
