# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
BagWriter as the recorder uses it (ROS-free): write failures (a full disk), abort(), ros_distro.

The write failures are injected deterministically: the writer's file object gets a byte budget
after which a write puts only part of its bytes on disk and fails with ENOSPC, as a full file
system does. test/process/test_recorder_disk_full.py does the same on a real full tmpfs (root) and
with the recorder process.
"""

from __future__ import annotations

import errno
import importlib.metadata
import os
import struct

from mcap.reader import make_reader
import pytest
from rosbags.highlevel import AnyReader
from support.disks import fill_up, small_tmpfs
from wing_model.bag import bag_info, BagWriter, iter_messages, recover
from wing_model.bag import writer as writer_module
from wing_model.bag.qos import profile_dict
from wing_model.bag.writer import BagWriteError, ros_distro
from wing_model.ros_env import ensure_ros_environment
import yaml

ensure_ros_environment()


def _cdr(k: int) -> bytes:
    raw = (f'message {k} ' + 'x' * 900).encode() + b'\0'
    return b'\x00\x01\x00\x00' + struct.pack('<I', len(raw)) + raw


class _Budget:
    """
    Installs a byte budget on the bag files created while it is active.

    The budget is on ``BagWriter._stream``.
    """

    def __init__(self, monkeypatch, budget: int | None = None):
        self.left = budget
        outer = self

        class File(writer_module._BagFile):
            def write(self, data):
                n = len(memoryview(data).cast('B'))
                if outer.left is not None and n > outer.left:
                    part, outer.left = outer.left, 0
                    os.write(
                        self.fd, bytes(memoryview(data).cast('B')[:part])
                    )  # what fits lands on disk
                    self.cut(self.position)
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                if outer.left is not None:
                    outer.left -= n
                return super().write(data)

        monkeypatch.setattr(writer_module, '_BagFile', File)


def _fill(w: BagWriter, start: int, n: int, flush_every: int = 10) -> int:
    """
    Write messages start.. until n were written or the writer fails.

    Return how many calls passed.
    """
    done = 0
    for k in range(start, start + n):
        w.write('/chatter', _cdr(k), 1_000 + k * 1_000_000)
        done += 1
        if k % flush_every == flush_every - 1:
            w.flush()
    return done


def _writer(tmp_path, name='bag'):
    w = BagWriter(tmp_path / name, chunk_size=8_000)
    w.add_topic('/chatter', 'std_msgs/msg/String', [profile_dict(depth=7)])
    return w


def _texts(path) -> list[int]:
    return [int(data[8:].split(b' ')[1]) for _t, _y, _l, _p, data in iter_messages(path)]


def test_disk_full_mid_run_stops_cleanly_and_closes_with_summary_and_metadata(
    tmp_path, monkeypatch
):
    budget = _Budget(monkeypatch)
    w = _writer(tmp_path)
    _fill(w, 0, 40)  # 40 messages written and flushed
    budget.left = 12_000  # room for about one more chunk
    with pytest.raises(BagWriteError) as failure:
        _fill(w, 40, 400)
    line = str(failure.value)
    assert (
        '\n' not in line
        and str(w.bag_dir) in line
        and 'No space left on device' in line
        and ' free there)' in line
    )
    with pytest.raises(BagWriteError):  # no more messages are taken
        w.write('/chatter', _cdr(999), 5)
    budget.left = None  # the failed chunk freed its space: the summary and metadata.yaml fit
    with pytest.raises(BagWriteError) as closing:
        w.close()
    text = str(closing.value)
    assert (
        text.startswith(line)
        and 'closed with its summary and metadata.yaml' in text
        and '\n' not in text
    )
    assert f'keeps {w.message_count} messages' in text and 'could not be written' in text
    kept = _texts(w.bag_dir)
    assert (
        kept == list(range(len(kept))) and len(kept) == w.message_count >= 40
    )  # a prefix, no holes
    info = bag_info(w.bag_dir)
    assert info.problems == [] and info.message_count == len(kept)
    meta = yaml.safe_load((w.bag_dir / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert (
        meta['message_count'] == len(kept) == meta['topics_with_message_count'][0]['message_count']
    )
    with open(w.path, 'rb') as f:
        summary = make_reader(f).get_summary()
    assert (
        sum(summary.statistics.channel_message_counts.values())
        == len(kept)
        == summary.statistics.message_count
    )
    with AnyReader([w.bag_dir]) as reader:  # an independent reader takes the closed bag as it is
        assert sum(1 for _ in reader.messages()) == len(kept)


def test_no_room_for_the_summary_leaves_a_bag_that_recover_restores(tmp_path, monkeypatch):
    budget = _Budget(monkeypatch)
    w = _writer(tmp_path)
    _fill(w, 0, 40)
    budget.left = 0  # nothing fits any more
    real_write_text = type(w.bag_dir).write_text

    def no_room(path, *args, **kwargs):
        if path.name == 'metadata.yaml.tmp':
            path.touch()
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write_text(path, *args, **kwargs)

    monkeypatch.setattr(type(w.bag_dir), 'write_text', no_room)
    with pytest.raises(BagWriteError):
        _fill(w, 40, 100)
    with pytest.raises(BagWriteError) as closing:
        w.close()
    assert 'no room for the summary or metadata.yaml' in str(closing.value)
    assert f'bag info {w.bag_dir} --recover OUT' in str(closing.value)
    assert sorted(p.name for p in w.bag_dir.iterdir()) == [
        'bag_0.mcap'
    ]  # no metadata.yaml(.tmp) left
    info = bag_info(w.bag_dir)
    assert len(info.problems) == 1 and 'truncated' in info.problems[0]
    assert info.message_count == 40  # the file ends after its last whole chunk
    monkeypatch.undo()  # room again for the copy
    result = recover(w.bag_dir, tmp_path / 'recovered')
    assert result.message_count == 40 and _texts(tmp_path / 'recovered') == list(range(40))


def test_disk_full_when_closing_a_normal_bag(tmp_path, monkeypatch):
    budget = _Budget(monkeypatch)
    w = _writer(tmp_path)
    _fill(w, 0, 33, flush_every=1000)  # 7 messages per chunk: the last chunk is still open
    budget.left = 0
    with pytest.raises(BagWriteError) as closing:
        w.close()
    assert 'keeps' in str(closing.value) and '--recover OUT' in str(closing.value)
    info = bag_info(w.bag_dir)
    assert info.message_count == len(_texts(w.bag_dir)) == w.message_count < 33


def test_full_disk_at_open_is_one_line(tmp_path, monkeypatch):
    _Budget(monkeypatch, budget=4)
    with pytest.raises(
        BagWriteError, match=r'No space left on device writing bag_0\.mcap \(.* free there\)$'
    ):
        BagWriter(tmp_path / 'bag')


def test_abort_keeps_what_was_written_and_writes_nothing_more(tmp_path):
    w = _writer(tmp_path)
    _fill(w, 0, 30)
    w.write('/chatter', _cdr(30), 99_000_000_000)  # in the open chunk: not written by abort
    size = w.path.stat().st_size
    w.abort()
    w.abort()  # idempotent
    assert w.path.stat().st_size == size and not (w.bag_dir / 'metadata.yaml').exists()
    info = bag_info(w.bag_dir)
    assert info.message_count == 30 and 'truncated' in info.problems[0]
    assert recover(w.bag_dir, tmp_path / 'rec').message_count == 30


def test_ros_distro_is_the_running_one(tmp_path, monkeypatch):
    monkeypatch.setenv('ROS_DISTRO', 'jazzy')
    assert ros_distro() == 'jazzy'
    w = _writer(tmp_path, 'env')
    _fill(w, 0, 3)
    w.close()
    meta = yaml.safe_load((w.bag_dir / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['ros_distro'] == 'jazzy'
    with open(w.path, 'rb') as f:
        (record,) = list(make_reader(f).iter_metadata())
    assert (
        record.metadata['ROS_DISTRO'] == 'jazzy'
        and 'ros_distro: jazzy' in record.metadata['serialized_metadata']
    )
    assert 'ROS Distro:        jazzy' in __import__(
        'wing_model.bag', fromlist=['format_info']
    ).format_info(bag_info(w.bag_dir))

    monkeypatch.delenv('ROS_DISTRO')
    writer_module._installed_rclpy_distro.cache_clear()
    monkeypatch.setattr(
        writer_module, '_installed_rclpy_distro', writer_module._installed_rclpy_distro
    )
    installed = importlib.metadata.version('ros-rclpy')
    expected = writer_module.RCLPY_DISTROS.get(int(installed.split('.')[0]), '')
    assert ros_distro() == expected == ('kilted' if installed.startswith('9.') else expected)

    def fake_version(name):
        if name == 'ros-rclpy':
            return '7.1.5'
        raise importlib.metadata.PackageNotFoundError(name)

    for version, distro in (('7.1.5', 'jazzy'), ('9.1.2', 'kilted'), ('42.0.0', '')):
        writer_module._installed_rclpy_distro.cache_clear()
        monkeypatch.setattr(
            writer_module.importlib.metadata,
            'version',
            lambda name, v=version: v if name == 'ros-rclpy' else fake_version('x'),
        )
        assert ros_distro({}) == distro, version
    writer_module._installed_rclpy_distro.cache_clear()
    monkeypatch.setattr(writer_module.importlib.metadata, 'version', fake_version)
    monkeypatch.setattr(
        writer_module.importlib.metadata,
        'packages_distributions',
        lambda: {'rclpy': ['ros-jazzy-rclpy']},
    )
    monkeypatch.setattr(
        writer_module.importlib.metadata,
        'version',
        lambda name: '1.0' if name == 'ros-jazzy-rclpy' else fake_version('x'),
    )
    assert ros_distro({}) == 'jazzy'  # the wheel's name says it
    writer_module._installed_rclpy_distro.cache_clear()


def test_bagwriter_on_a_tmpfs_filled_behind_its_back(tmp_path):
    """The kernel's own ENOSPC on a real small tmpfs (root), not a budget: the same clean stop."""
    with small_tmpfs(tmp_path / 'fs', '1m') as fs:
        w = _writer(fs)
        for k in range(30):
            w.write('/chatter', _cdr(k) + os.urandom(3000), 1_000 + k)
            if k % 10 == 9:
                w.flush()
        fill_up(fs)
        with pytest.raises(BagWriteError) as failure:
            for k in range(30, 200):
                w.write('/chatter', _cdr(k) + os.urandom(3000), 1_000 + k)
                w.flush()
        assert 'No space left on device writing bag_0.mcap' in str(failure.value)
        with pytest.raises(BagWriteError) as closing:
            w.close()
        assert f'keeps {w.message_count} messages' in str(closing.value)
        assert w.message_count >= 30 and _texts(w.bag_dir) == list(range(w.message_count))
        info = bag_info(w.bag_dir)
        assert info.message_count == w.message_count
        result = recover(w.bag_dir, tmp_path / 'recovered')
        assert result.message_count == w.message_count
