# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Recorder honesty about what it missed (issue 18).

Tested: wing_model.bag.gaps.GapTracker (ROS-free), and the recorder process joining a publisher,
and a running graph, late.

* A publisher's first recorded message with DDS sequence number s > 1: s - 1 messages were sent
  before the recorder matched it, reported in the log, in ``metadata.yaml`` (``custom_data``) and
  ``bag info``, placed in stamps from the publisher's first (the graph's start) to the first
  recorded one.
* A recorder started beside a running publisher records everything its transient-local history
  still holds, and says how many came before.
"""

from __future__ import annotations

import struct
import subprocess
import sys

import pytest
from support.wait import reap
from wing_model.bag.gaps import cdr_stamp_ns, GapTracker
import yaml

MS = 1_000_000


def _stamped(stamp_ns: int) -> bytes:
    return (
        b'\x00\x01\x00\x00'
        + struct.pack('<iI', stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
        + b'\0' * 8
    )


def _feed(
    tracker: GapTracker, topic: str, ks, step_ns=111 * MS, gid=b'A', seq_offset=1, sequences=True
):
    for k in ks:
        tracker.on_message(
            topic, _stamped(k * step_ns), gid, k + seq_offset if sequences else None
        )


def test_a_topic_joined_late_is_a_gap_from_the_publishers_first_message():
    g = GapTracker()
    g.add_topic('/setpoints', stamped=True)
    g.add_topic('/estimated_torques', stamped=True)
    _feed(g, '/setpoints', range(180))
    _feed(g, '/estimated_torques', range(137, 180))  # the publisher's messages 138..180
    assert g.pop_notices() == [
        '/estimated_torques: the first message recorded from a publisher is its number '
        '138: 137 sent before the recorder matched it'
    ]
    report = g.report()
    assert '/setpoints' not in report
    assert report['/estimated_torques'] == (
        '137 missed before its first recorded message '
        '(stamps from about 0.000 s; recorded from 15.207 s)'
    )
    data = g.custom_data()
    assert (
        data['wing_model.missed_at_start'] == '137' and data['wing_model.lost_messages'] == '137'
    )
    assert data['wing_model.gap_report'].startswith('/estimated_torques: 137 missed before')


def test_gaps_in_the_middle_and_per_publisher_sequences():
    g = GapTracker()
    g.add_topic('/diagnostics', stamped=True)
    # two publishers, interleaved, each with its own sequence numbers and stamps: no false alarms
    for k in range(20):
        for gid, offset in ((b'A', 0), (b'B', 55 * MS)):
            g.on_message('/diagnostics', _stamped(k * 1000 * MS + offset), gid, k + 1)
    assert g.report() == {} and g.custom_data()['wing_model.lost_messages'] == '0'
    g.add_topic('/joint_power', stamped=True)
    _feed(g, '/joint_power', [k for k in range(50) if k not in (10, 11, 12)])
    assert g.report()['/joint_power'] == '3 lost (publisher sequence gaps)'
    assert g.custom_data()['wing_model.missed_at_start'] == '0'
    assert g.custom_data()['wing_model.lost_messages'] == '3'


def test_a_publisher_that_appears_later_is_not_a_gap():
    g = GapTracker()
    g.add_topic('/odom', stamped=True)
    _feed(g, '/odom', range(10), gid=b'A')
    _feed(g, '/odom', range(10), gid=b'B')  # a second publisher, recorded from its first message
    assert g.report() == {} and g.pop_notices() == []


def test_without_sequence_numbers_the_stamps_place_a_late_start():
    g = GapTracker()
    for t in ('/setpoints', '/estimated_torques', '/wall'):
        g.add_topic(t, stamped=True)
    _feed(g, '/setpoints', range(100), sequences=False)
    _feed(g, '/estimated_torques', range(40, 100), sequences=False)
    _feed(
        g, '/wall', range(50), step_ns=1_000 * MS, sequences=False
    )  # another time base: not compared
    for k in range(50):
        g.on_message('/wall', _stamped(1_800_000_000 * 10**9 + k * 1_000 * MS), b'', None)
    report = g.report()
    assert report['/estimated_torques'].startswith(
        'about 40 missed before its first recorded message'
    )
    assert g.custom_data()['wing_model.missed_at_start'] == '40'
    assert '/setpoints' not in report


# ---- the recorder process -----------------------------------------------------------------------

LATE_PUBLISHER = r"""
import sys, time
from wing_model.ros_env import ensure_ros_environment
ensure_ros_environment()
import rclpy
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from builtin_interfaces.msg import Time
from sensor_msgs.msg import JointState

before, depth, after = (int(a) for a in sys.argv[1:4])
rclpy.init()
node = rclpy.create_node("late_publisher")
qos = QoSProfile(
    depth=depth,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
pub = node.create_publisher(JointState, "/late", qos)
def send(k):
    msg = JointState(name=["roll"], position=[float(k)])
    msg.header.stamp = Time(sec=k // 10, nanosec=(k % 10) * 100_000_000)
    pub.publish(msg)
for k in range(before):
    send(k)
print("published", before, flush=True)
deadline = time.monotonic() + 60
while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.05)
pub.wait_for_all_acked(Duration(seconds=20))
for k in range(before, before + after):
    send(k)
    time.sleep(0.01)
pub.wait_for_all_acked(Duration(seconds=20))
print("done", flush=True)
"""


@pytest.mark.timeout(120)
@pytest.mark.parametrize(('before', 'depth'), [(30, 64), (100, 64)])
def test_recorder_beside_a_running_publisher_records_its_history_and_says_what_came_before(
    tmp_path, ros_env, before, depth
):
    from support.bags import REPO
    from wing_model.bag import bag_info, format_info, iter_messages, recorder_command

    after = 20
    pub = subprocess.Popen(
        [sys.executable, '-c', LATE_PUBLISHER, str(before), str(depth), str(after)],
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    rec = None
    try:
        assert pub.stdout.readline().startswith('published'), pub.stdout.read()
        out = tmp_path / 'bag'
        rec = subprocess.Popen(
            [*recorder_command(out, regex='^/late$', discovery_period=0.05)],
            env=ros_env,
            cwd=REPO,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        assert pub.stdout.readline().startswith('done')
        pub.wait(timeout=30)
        rec.send_signal(2)
        log, _ = rec.communicate(timeout=30)
    finally:
        reap(pub, rec)
    assert rec.returncode == 0, log
    held = min(
        before, depth
    )  # what the transient-local history still held when the recorder matched
    ks = [cdr_stamp_ns(data) // (100 * MS) for _t, _y, _l, _p, data in iter_messages(out)]
    assert ks == list(range(before - held, before + after)), ks
    missed = before - held
    meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['custom_data']['wing_model.missed_at_start'] == str(missed)
    if missed:
        line = f'/late: {held + after} messages; {missed} missed before its first recorded message'
        assert line in log, log
        assert f'stamps from about 0.000 s; recorded from {missed / 10:.3f} s' in log, log
        assert f'{missed} sent before the recorder matched it' in log  # said at once, too
        assert f'/late: {missed} missed before its first recorded message' in format_info(
            bag_info(out)
        )
    else:
        assert f'/late: {held + after} messages; no gaps detected' in log, log


@pytest.mark.timeout(180)
def test_bag_record_started_beside_a_running_graph_reports_what_it_missed(tmp_path, ros_env):
    """
    The issue's case: ``wing-model bag record`` started once the graph has streamed for a while.

    Every chain topic is recorded without holes from its first recorded chunk to the end, and the
    chunks before are reported exactly (from chunk 0 at stamp 0), in the log and in
    ``metadata.yaml``.
    """
    from support.bags import REPO
    from support.probe import Probe
    from wing_model.bag import iter_messages

    chunks = 216  # 24 s at 9 chunks/s, speed 1
    launch = subprocess.Popen(
        [sys.executable, '-m', 'wing_model.cli.main', 'launch', '--duration', '24'],
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    rec = None
    probe = Probe(int(ros_env['ROS_DOMAIN_ID']))
    try:
        # the graph streams on until its setpoints' history (64 chunks) has moved past chunk 0,
        # however slow
        # the machine: the recorder must join late
        probe.spin_until(
            lambda: any(
                round(m.header.stamp.sec * 9 + m.header.stamp.nanosec * 9e-9) >= 80
                for m in probe.msgs['setpoints']
            ),
            120.0,
            '80 chunks of setpoints',
        )
        probe.close()
        probe = None
        rec = subprocess.Popen(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'bag',
                'record',
                str(tmp_path / 'bag'),
                '--exclude',
                'rosout|parameter_events',
            ],
            env=ros_env,
            cwd=REPO,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        launch_out = launch.communicate(timeout=90)[0]
        rec.send_signal(2)
        log = rec.communicate(timeout=30)[0]
    finally:
        if probe is not None:
            probe.close()
        reap(launch, rec)
    assert launch.returncode == 0 and rec.returncode == 0, launch_out + log
    assert f'finished: chunks={chunks}' in launch_out, launch_out
    meta = yaml.safe_load((tmp_path / 'bag' / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information'
    ]
    report = meta['custom_data']['wing_model.gap_report']
    total = 0
    for topic in ('/setpoints', '/estimated_torques', '/joint_power'):
        ks = [
            round(cdr_stamp_ns(d) * 9 / 1e9)
            for _t, _y, _l, _p, d in iter_messages(tmp_path / 'bag', [topic])
        ]
        first = ks[0]
        assert ks == list(range(first, chunks)), (topic, ks)  # no hole up to the last chunk
        assert first > 0, (topic, 'the recorder was expected to join after the history moved on')
        line = (
            f'{topic}: {len(ks)} messages; {first} missed before its '
            'first recorded message (stamps from about '
            f'0.000 s; recorded from {first / 9:.3f} s)'
        )
        assert line in log, log
        assert f'{topic}: {first} missed before its first recorded message' in report, report
        total += first
    assert int(meta['custom_data']['wing_model.missed_at_start']) >= total
