# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Recorder / player processes against small test publishers (ROS, own domain per test)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from support.bags import expected, REPO, run_publisher, start_recorder, stop, TYPES
from wing_model.bag import bag_info, iter_messages
import yaml

N = 60


def _values(topic, msg):
    stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
    if topic.startswith('/js'):
        return {'stamp': stamp, 'name': list(msg.name), 'position': list(msg.position)}
    if topic == '/setpoints':
        p = msg.points[0]
        return {
            'stamp': stamp,
            'joint_names': list(msg.joint_names),
            'positions': list(p.positions),
            'tfs': p.time_from_start.sec,
        }
    s = msg.status[0]
    return {
        'stamp': stamp,
        'status': s.message,
        'level': bytes([s.level]) if isinstance(s.level, int) else bytes(s.level),
    }


def _record(tmp_path, ros_env, name='bag', sig=signal.SIGINT):
    out = tmp_path / name
    rec = start_recorder(out, ros_env)
    pub = run_publisher(ros_env, N)
    assert pub.returncode == 0, pub.stderr
    code, log = stop(rec, sig)
    assert code == 0, log
    return out, log


def test_record_read_by_rosbags_and_mcap(tmp_path, ros_env):
    out, log = _record(tmp_path, ros_env, sig=signal.SIGTERM)
    assert '/js1: 60 messages; no gaps detected' in log
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    meta_counts = {
        t['topic_metadata']['name']: t['message_count'] for t in meta['topics_with_message_count']
    }
    assert meta_counts == dict.fromkeys(TYPES, N)
    assert meta['custom_data']['wing_model.lost_messages'] == '0'
    with open(out / 'bag_0.mcap', 'rb') as f:
        summary = make_reader(f).get_summary()
    mcap_counts = {
        summary.channels[c].topic: n for c, n in summary.statistics.channel_message_counts.items()
    }
    assert mcap_counts == meta_counts
    for path in (out, out / 'bag_0.mcap'):
        seen = {t: [] for t in TYPES}
        with AnyReader([path]) as reader:
            for conn, _t, raw in reader.messages():
                seen[conn.topic].append(_values(conn.topic, reader.deserialize(raw, conn.msgtype)))
        assert seen == {t: [expected(t, k) for k in range(N)] for t in TYPES}
    # publish_time is the DDS source time: not after the receive time
    assert all(pub <= log_t for _tp, _ty, log_t, pub, _d in iter_messages(out))


def test_record_play_record_identical_payloads(tmp_path, ros_env):
    first, _ = _record(tmp_path, ros_env, 'first')
    rec2 = start_recorder(tmp_path / 'second', ros_env)
    play = subprocess.run(
        [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'bag',
            'play',
            str(first),
            '--rate',
            '4',
            '--wait-for-subscribers',
            '20',
        ],
        env=ros_env,
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert play.returncode == 0, play.stderr
    assert '/js2: 60 messages published' in play.stdout
    code, log = stop(rec2)
    assert code == 0, log

    def payloads(bag):
        out = {}
        for topic, type_name, _l, _p, data in iter_messages(bag):
            out.setdefault((topic, type_name), []).append(data)
        return out

    assert payloads(tmp_path / 'second') == payloads(first)


def test_sigkill_leaves_readable_file_up_to_last_flush(tmp_path, ros_env):
    out = tmp_path / 'killed'
    rec = start_recorder(out, ros_env)
    pub = subprocess.Popen(
        [sys.executable, str(REPO / 'test' / 'support' / 'bags.py'), 'publish', '2000', '100'],
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 30
        mcap = out / 'killed_0.mcap'
        while time.monotonic() < deadline:  # wait until at least 100 messages were flushed
            if mcap.exists() and mcap.stat().st_size > 8 and bag_info(mcap).message_count >= 100:
                break
            time.sleep(0.05)
        else:
            raise AssertionError('recorder never flushed 100 messages')
        rec.send_signal(signal.SIGKILL)
        rec.wait(timeout=10)
    finally:
        pub.kill()
        pub.wait(timeout=10)
    info = bag_info(out)  # no metadata.yaml: reads the .mcap sequentially
    assert not (out / 'metadata.yaml').exists()
    assert len(info.problems) == 1 and 'truncated' in info.problems[0]
    assert info.message_count >= 100
    cli = subprocess.run(
        [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'bag',
            'info',
            str(out),
            '--recover',
            str(tmp_path / 'rec'),
        ],
        env=ros_env,
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert cli.returncode == 0, cli.stderr
    assert cli.stdout.splitlines()[0].startswith('warning: killed_0.mcap is truncated')
    indices = {t: [] for t in TYPES}
    with AnyReader([tmp_path / 'rec']) as reader:
        for conn, _t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            k = (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec) // 10_000_000
            assert _values(conn.topic, msg) == expected(conn.topic, k)
            indices[conn.topic].append(k)
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert sum(counts.values()) == info.message_count
    # every readable message is there, in order, without holes
    assert all(ks == list(range(len(ks))) and ks for ks in indices.values())
