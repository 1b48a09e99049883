# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Stamps validated against the graph's own time (issue 18).

A forged far-future chunk on ``setpoints`` is refused and counted while the graph streams to the
end; a future-stamped ``odom`` does not release earlier chunks; a lock-step stall turns the
generator's /diagnostics ERROR (and back to OK), and aborts a mission with that reason; a tiny
positive ``duration`` still ends the run after one chunk.
"""

from __future__ import annotations

from pathlib import Path
import re
import subprocess
import sys

import pytest
from support.cli import cli
from support.nodes import FS, N, node_command, node_under_test, odometry, stop
from support.probe import DIAGNOSTICS_ONLY, Probe
from support.wait import interrupt, wait_for_log
from test_faults_inputs import _estimator_probe, raw_chunk
from trajectory_msgs.msg import JointTrajectory
from wing_model.nodes import common

pytestmark = pytest.mark.timeout(150)
ERROR, OK = b'\x02', b'\x00'
FORGED_CHUNK = (
    9_000_000  # stamped 1e6 s: on the chunk grid (40 samples at 360 Hz), far beyond any window
)


def _launch(args: list[str], env: dict, log: Path) -> subprocess.Popen:
    with log.open('w') as out:
        return subprocess.Popen(
            [sys.executable, '-m', 'wing_model.cli.main', *args],
            env=env,
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
        )


def _end(proc: subprocess.Popen, *paused: int) -> None:
    for pid in paused:
        subprocess.run(['kill', '-CONT', str(pid)], check=False)
    interrupt(proc)


def test_forged_far_future_setpoints_are_refused_and_the_graph_streams_to_the_end(
    tmp_path, ros_env
):
    log = tmp_path / 'launch.log'
    proc = _launch(['launch', '--duration', '10', '--speed', '2'], ros_env, log)
    h = Probe(int(ros_env['ROS_DOMAIN_ID']), DIAGNOSTICS_ONLY, name='fault_probe')
    try:
        pub = h.node.create_publisher(JointTrajectory, 'setpoints', common.CHAIN_QOS)
        h.spin_until(
            lambda: (
                int(h.last('inputs').get('chunks', 0)) >= 3 and pub.get_subscription_count() >= 1
            ),
            60.0,
            'the estimator streaming and matched',
        )
        pub.publish(raw_chunk(FORGED_CHUNK))
        h.spin_until(
            lambda: h.last('inputs').get('rejected/setpoints') == '1',
            30.0,
            'the forged chunk refused',
        )
        d = h.last('inputs')
        assert (
            d['rejected/setpoints/stamp'] == '1' and 'chunk periods ahead' in d['last_rejection']
        ), d
        assert d['_level'] == b'\x01' and '1 invalid input(s) rejected' in d['_message']
        proc.wait(timeout=120)
        h.spin_until(
            lambda: h.last('generator').get('state') == 'DONE', 10.0, "the generator's DONE status"
        )
    finally:
        _end(proc)
        h.close()
    text = log.read_text()
    assert proc.returncode == 0, text
    assert 'finished: chunks=90 ' in text and 'dropped=0' in text, text
    assert 'Traceback' not in text
    g = h.last('generator')
    assert (g['chunks'], g['acknowledged'], g['stalls']) == ('90', '90', '0'), g
    assert h.last('inputs')['rejected/setpoints'] == '1'  # the real chunks after it were all taken


def test_future_stamped_odom_does_not_release_earlier_chunks(ros_env, tmp_path):
    extra = tmp_path / 'wait.yaml'
    extra.write_text('/**/force_estimator:\n  ros__parameters:\n    wait_for_odometry: true\n')
    with node_under_test(
        node_command('force_estimator', [extra]),
        ros_env,
        _estimator_probe,
        lambda h: h.pub.get_subscription_count() and h.node.count_publishers('estimated_torques'),
        'force_estimator discovery',
    ) as (h, proc):
        h.odom.publish(odometry(0, speed=10.0))
        h.pub.publish(raw_chunk(0))
        h.spin_until(lambda: len(h.torques) == 1, what='chunk 0 estimated')
        h.odom.publish(odometry(common.seconds_to_ns(1e6), speed=1.5, z=-1.0))  # forged: far ahead
        h.spin_until(
            lambda: h.last('inputs').get('rejected/odom') == '1', what='the future odom refused'
        )
        assert h.last('inputs')['rejected/odom/stamp'] == '1'
        h.pub.publish(raw_chunk(1))
        h.spin_until(
            lambda: h.last('inputs').get('accepted/setpoints') == '2', what='chunk 1 accepted'
        )
        assert h.last('inputs')['pending'] == '1'  # held: no odom at or after it has arrived
        assert len(h.torques) == 1
        h.odom.publish(
            odometry(common.seconds_to_ns(N / FS), speed=10.0)
        )  # its own odom releases it
        h.spin_until(lambda: len(h.torques) == 2, what='chunk 1 estimated')
        assert h.last('inputs').get('rejected/odom') == '1'
        out = stop(proc)
    assert 'future-stamped input ignored: odom: stamp' in out


STALL_YAML = '/**/kinematics_generator:\n  ros__parameters:\n    stall_timeout: 2.0\n'


def test_a_stalled_lock_step_turns_the_generator_error_and_recovers(tmp_path, ros_env):
    params = tmp_path / 'stall.yaml'
    params.write_text(STALL_YAML)
    log = tmp_path / 'launch.log'
    proc = _launch(['launch', '--speed', '2', '--params', str(params)], ros_env, log)
    h = Probe(int(ros_env['ROS_DOMAIN_ID']), DIAGNOSTICS_ONLY, name='fault_probe')
    pid = None
    try:
        pid = int(wait_for_log(log, r'started power_monitor \(pid (\d+)\)', proc).group(1))
        h.spin_until(
            lambda: int(h.last('generator').get('acknowledged', 0)) >= 5,
            60.0,
            '5 acknowledged chunks',
        )
        assert h.last('generator')['_level'] == OK
        before = int(h.last('generator')['stalls'])  # (a slow start-up may have counted one)
        subprocess.run(['kill', '-STOP', str(pid)], check=True)
        h.spin_until(
            lambda: h.last('generator').get('_level') == ERROR, 30.0, "the generator's ERROR"
        )
        g = h.last('generator')
        assert re.match(
            r'lock-step stalled: chunk \d+ \(t=[\d.]+ s\) unacknowledged for [\d.]+ s',
            g['_message'],
        ), g
        assert (g['stalled'], int(g['stalls']), g['state']) == ('true', before + 1, 'RUNNING'), g
        acked = int(g['acknowledged'])
        subprocess.run(['kill', '-CONT', str(pid)], check=True)
        h.spin_until(
            lambda: (
                h.last('generator').get('_level') == OK
                and int(h.last('generator')['acknowledged']) > acked + 3
            ),
            30.0,
            'acknowledgements resumed',
        )
        recovered = h.last('generator')
        assert recovered['stalled'] == 'false', recovered
        # On a loaded machine the catch-up itself can wait out stall_timeout once more (a
        # reliable repair waits for the writer's heartbeat), so the count is not pinned to
        # before + 1; what must hold is one count and one log line per stall episode.
        stalls = int(recovered['stalls'])
        assert stalls >= before + 1, recovered
    finally:
        _end(proc, *([pid] if pid else []))
        h.close()
    text = log.read_text()
    assert proc.returncode == 0, text
    assert text.count('lock-step stalled at chunk') >= stalls, text
    assert text.count('lock-step resumed') >= stalls, text
    assert 'Traceback' not in text


STALL_MISSION_YAML = """\
mission:
  name: stall_test
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 60.0}
"""


def test_a_stall_aborts_the_mission_with_the_reason(tmp_path, ros_env):
    mission = tmp_path / 'stall.yaml'
    mission.write_text(STALL_MISSION_YAML)
    params = tmp_path / 'params.yaml'
    params.write_text(STALL_YAML)
    log, err = tmp_path / 'mission.log', tmp_path / 'mission.err'
    with log.open('w') as out, err.open('w') as errors:
        proc = subprocess.Popen(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'mission',
                str(mission),
                '--speed',
                '2',
                '--params',
                str(params),
                '--verbose',
            ],
            env=ros_env,
            stdout=out,
            stderr=errors,
            text=True,
        )
    pid = None
    try:  # the node log and the launcher's lines go to stderr with --verbose
        pid = int(wait_for_log(err, r'started power_monitor \(pid (\d+)\)', proc).group(1))
        wait_for_log(err, r'\[mission_planner\]: mission \S+ started: phase', proc)
        subprocess.run(['kill', '-STOP', str(pid)], check=True)
        wait_for_log(
            err, r'mission aborted: kinematics generator reports ERROR: lock-step stalled', proc
        )
        subprocess.run(['kill', '-CONT', str(pid)], check=True)
        pid = None
        proc.wait(timeout=90)
    finally:
        _end(proc, *([pid] if pid else []))
    assert proc.returncode == 1, log.read_text()[-3000:] + err.read_text()[-3000:]
    last = err.read_text().strip().splitlines()[-1]
    assert re.match(
        r'wing-model mission: aborted: kinematics generator reports '
        r'ERROR: lock-step stalled: chunk \d+',
        last,
    ), last


def test_a_tiny_positive_duration_ends_after_one_chunk(tmp_path, ros_env):
    params = tmp_path / 'tiny.yaml'
    params.write_text('/**/kinematics_generator:\n  ros__parameters:\n    duration: 1.0e-12\n')
    done = cli(
        ['launch', '--speed', 'max', '--params', str(params)], ros_env, tmp_path, timeout=120
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr
    assert 'finished: chunks=1 ' in done.stdout and 'stop condition reached' in done.stdout
    assert 'Traceback' not in done.stdout
