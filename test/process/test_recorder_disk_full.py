# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A full disk while recording (issue 18), on a real small tmpfs.

Mounting the tmpfs needs root; the tests skip otherwise. BagWriter alone on such a tmpfs:
test/unit/test_recorder_writer.py.

* ``wing-model bag record`` into a 1 MiB tmpfs: it stops by itself with exit 1 and one ``error:``
  line (bag, reason, free space, what the bag keeps), no traceback; the bag holds a gap-free
  prefix.
* A graph's recorder into a 64 KiB tmpfs: one ``error:`` line caught by the supervisor, the
  recorder stays up without subscriptions (the run goes on to its end), exits 1 when stopped; the
  other nodes exit 0.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
import time

import pytest
from support.bags import REPO
from support.disks import small_tmpfs
from wing_model.bag import bag_info, iter_messages, recover
from wing_model.bag.gaps import cdr_stamp_ns

pytestmark = pytest.mark.timeout(180)


BIG_PUBLISHER = r"""
import os, time
from wing_model.ros_env import ensure_ros_environment
ensure_ros_environment()
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from builtin_interfaces.msg import Time
from sensor_msgs.msg import JointState
import numpy as np

rclpy.init()
node = rclpy.create_node("big_publisher")
pub = node.create_publisher(
    JointState, "/big", QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
)
while pub.get_subscription_count() == 0:
    rclpy.spin_once(node, timeout_sec=0.05)
rng = np.random.default_rng(0)
k = 0
while True:
    msg = JointState(name=["roll"], position=rng.random(8000).tolist())  # 64 KB, incompressible
    msg.header.stamp = Time(sec=k // 10, nanosec=(k % 10) * 100_000_000)
    pub.publish(msg)
    k += 1
    time.sleep(0.02)
"""


def _one_error_line(text: str) -> str:
    errors = [line for line in text.splitlines() if 'error:' in line]
    assert len(errors) == 1, text
    assert 'Traceback' not in text, text
    return errors[0]


def test_bag_record_into_a_full_tmpfs_stops_with_one_line(tmp_path, ros_env):
    with small_tmpfs(tmp_path / 'fs', '1m') as fs:
        bag = fs / 'bag'
        pub = subprocess.Popen(
            [sys.executable, '-c', BIG_PUBLISHER],
            env=ros_env,
            cwd=REPO,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        try:
            rec = subprocess.run(
                [
                    sys.executable,
                    '-m',
                    'wing_model.cli.main',
                    'bag',
                    'record',
                    str(bag),
                    '--topics',
                    '/big',
                    '--duration',
                    '60',
                ],
                env=ros_env,
                cwd=REPO,
                capture_output=True,
                text=True,
                timeout=90,
                check=False,
            )
        finally:
            pub.kill()
            pub.wait()
        output = rec.stdout + rec.stderr
        assert rec.returncode == 1, output
        line = _one_error_line(output)
        assert line.startswith('error: recorder: bag ') and str(bag) in line, line
        assert 'No space left on device' in line and ' free there)' in line and 'keeps' in line, (
            line
        )
        ks = [cdr_stamp_ns(data) // 100_000_000 for _t, _y, _l, _p, data in iter_messages(bag)]
        assert ks and ks == list(range(len(ks)))  # what the bag keeps: a prefix without holes
        info = subprocess.run(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'bag',
                'info',
                str(bag),
                '--recover',
                str(tmp_path / 'recovered'),
            ],
            env=ros_env,
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=60,
            check=False,
        )
        assert info.returncode == 0 and 'Traceback' not in info.stdout + info.stderr, (
            info.stdout + info.stderr
        )
        assert f'recovered {len(ks)} messages' in info.stdout


def test_a_graphs_recorder_on_a_full_disk_stays_up_and_exits_1_when_stopped(tmp_path, ros_env):
    from wing_model.graph import topology
    from wing_model.graph.supervisor import ProcessSpec, Supervisor

    with small_tmpfs(tmp_path / 'fs', '64k') as fs:
        bag = fs / 'bag'
        specs = [
            ProcessSpec(
                'recorder', 'recorder', parameters={'output': str(bag), 'use_sim_time': True}
            ),
            *topology.launch_specs(generator={'duration': 8.0}),
        ]
        out = io.StringIO()
        supervisor = Supervisor(specs, env=ros_env, output=out)
        seen: dict[str, float] = {}

        def generator_done(sup) -> bool:
            if 'recorder' in sup.errors and 'error' not in seen:
                seen['error'] = time.monotonic()
                seen['recorder_running'] = sup.returncode('recorder') is None
            return sup.returncode('kinematics_generator') is not None

        code = supervisor.run(generator_done)
        text = out.getvalue()
        assert code == 1, text
        assert supervisor.errors['recorder'].startswith(
            f'recorder: bag {bag}: No space left on device'
        ), text
        assert seen.get('recorder_running') is True, text  # up after the failure: the run went on
        assert supervisor.returncode('recorder') == 1
        assert {
            n: supervisor.returncode(n)
            for n in ('kinematics_generator', 'force_estimator', 'power_monitor')
        } == dict.fromkeys(('kinematics_generator', 'force_estimator', 'power_monitor'), 0), text
        assert 'Traceback' not in text and text.count('error: ') == 1, text
        assert 'finished: chunks=72' in text  # the graph ran to its end
        info = bag_info(bag)
        assert info.damaged_chunks == 0 and info.message_count > 0
        assert recover(bag, tmp_path / 'recovered').message_count == info.message_count


def test_a_mission_recording_onto_a_full_disk_ends_with_its_report_and_one_error_line(
    tmp_path, ros_env, short_mission
):
    """
    ``wing-model mission --record`` into a 128 KiB tmpfs.

    The mission runs to its end and prints its report, then one ``error:`` line that names the
    recorder's failure and the node log it kept (the work directory's when its copy into the full
    bag directory failed too); exit 1, no traceback; the bag keeps what fitted.
    """
    import re

    mission = short_mission
    # paced at 1x, each 0.5 s flush holds about one chunk, so the first ones fit and the 4 s
    # mission overflows the disk; at --speed max the whole run lands in the first flush (the
    # mission starts as soon as its nodes match) and nothing would fit
    with small_tmpfs(tmp_path / 'fs', '128k') as fs:
        bag = fs / 'bag'
        run = subprocess.run(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'mission',
                str(mission),
                '--speed',
                '1',
                '--record',
                str(bag),
            ],
            env=ros_env,
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=170,
            check=False,
        )
        text = run.stdout + run.stderr
        assert run.returncode == 1, text
        assert 'Traceback' not in text, text
        assert 'mission iso_test: COMPLETE' in run.stdout, text
        last = run.stderr.strip().splitlines()[-1]
        match = re.fullmatch(
            rf'wing-model mission: error: recorder: bag {re.escape(str(bag))}: No space left on '
            r'device.* \(node log: (\S+)\)',
            last,
        )
        assert match, last
        assert run.stderr.count('error: ') == 1, run.stderr
        kept = match.group(1)
        # the copy in the bag directory if it fitted after the recorder closed, else the work
        # directory's
        try:
            assert os.path.isfile(kept), kept
            assert kept == str(bag / 'nodes.log') or not kept.startswith(str(fs)), kept
            assert 'No space left on device' in open(kept, encoding='utf-8').read()
        finally:
            if not kept.startswith(str(fs)):
                import shutil

                shutil.rmtree(os.path.dirname(kept), ignore_errors=True)
        info = bag_info(bag)
        assert info.message_count > 0 and info.damaged_chunks == 0
