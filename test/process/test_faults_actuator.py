# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Fault injection on a real mock_actuator process: bad inputs rejected and counted, watchdog, e-stop.

One actuator process serves the whole module (process start is the slow part); tests run in order.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

from builtin_interfaces.msg import Duration
from conftest import next_domain_id
import numpy as np
import pytest
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from support.nodes import FS, N, NAMES, node_under_test
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from wing_model.nodes import common
from wing_model.nodes.common import JOINT_STATES_QOS
from wing_model.paths import config_file

pytestmark = pytest.mark.timeout(120)
TIMEOUT = 0.4


def chunk(k: int, value: float = 0.3, names=NAMES) -> JointTrajectory:
    t = (k * N + np.arange(N)) / FS
    pos = np.tile(value * np.sin(2 * np.pi * 2.0 * t)[:, None], (1, len(names)))
    msg = JointTrajectory(joint_names=list(names))
    ns = [common.seconds_to_ns(x) for x in t]  # as the generator stamps samples
    msg.header.stamp = common.time_msg(ns[0])
    msg.points = [
        JointTrajectoryPoint(
            positions=row.tolist(), time_from_start=Duration(nanosec=ns[i] - ns[0])
        )
        for i, row in enumerate(pos)
    ]
    return msg


def _actuator_probe(h) -> None:
    h.states = []  # (wall time, JointState)
    h.pub = h.node.create_publisher(JointTrajectory, 'setpoints', common.CHAIN_QOS)
    h.node.create_subscription(
        JointState,
        'joint_states',
        lambda m: h.states.append((time.monotonic(), m)),
        JOINT_STATES_QOS,
    )
    h.estop = h.node.create_client(Trigger, 'mock_actuator/estop')
    h.reset = h.node.create_client(Trigger, 'mock_actuator/reset')


def diags(h) -> list[tuple[float, dict]]:
    """Return the actuator's /diagnostics statuses so far: (wall time, values)."""
    return h.diags.get('actuator', [])


@pytest.fixture(scope='module')
def rig():
    env = dict(os.environ, ROS_DOMAIN_ID=str(next_domain_id()), PYTHONUNBUFFERED='1')
    cmd = [
        sys.executable,
        '-m',
        'wing_model.nodes.mock_actuator',
        '--ros-args',
        '--params-file',
        str(config_file('mock_actuator.yaml')),
        '-p',
        f'setpoint_timeout:={TIMEOUT}',
        '-p',
        'diagnostics_period:=0.2',
        '-p',
        'hold_rate:=20.0',
        '-p',
        'use_sim_time:=false',
    ]
    with node_under_test(
        cmd,
        env,
        _actuator_probe,
        lambda h: h.pub.get_subscription_count() > 0,
        'mock_actuator to subscribe',
    ) as both:
        yield both


def test_tracks_setpoints_sample_by_sample(rig):
    h, _ = rig
    for k in range(3):
        h.pub.publish(chunk(k))
    h.spin_until(lambda: len(h.states) >= 3 * N, what='120 joint_states')
    stamps = [common.stamp_ns(m.header.stamp) for _, m in h.states]
    assert stamps == [common.seconds_to_ns(i / FS) for i in range(3 * N)]
    last = h.states[-1][1]
    assert (
        list(last.name) == NAMES
        and len(last.position) == len(last.velocity) == len(last.effort) == 6
    )
    # a 2 Hz sine through a 40 Hz servo: within 2 % of the 0.3 rad amplitude (|H| >= 0.997, lag 4
    # deg)
    assert abs(last.position[0]) < 0.3 * 1.02


def bad_chunks():
    nan = chunk(3)
    nan.points[5].positions[2] = math.nan
    inf = chunk(3)
    inf.points[0].positions[0] = math.inf
    short = chunk(3)
    short.points[7].positions = short.points[7].positions[:5]
    names = chunk(3, names=[*NAMES[:5], 'tail'])
    backwards = chunk(1)  # older than chunk 2, already used
    return {'non_finite': [nan, inf], 'lengths': [short], 'names': [names], 'stamp': [backwards]}


def test_bad_setpoints_are_rejected_counted_and_not_propagated(rig):
    h, proc = rig
    before = len(h.states)
    bad = bad_chunks()
    for msgs in bad.values():
        for m in msgs:
            h.pub.publish(m)
    h.spin_until(
        lambda: h.last('actuator').get('rejected/setpoints') == '5',
        what='5 rejections on /diagnostics',
    )
    d = h.last('actuator')
    for kind, msgs in bad.items():
        assert d[f'rejected/setpoints/{kind}'] == str(len(msgs))
    assert d['accepted/setpoints'] == '3'
    assert 'invalid input' in d['_message']
    h.pub.publish(chunk(3))  # a valid chunk after the bad ones is still used
    h.spin_until(lambda: len(h.states) >= before + N, what='chunk 3 states')
    assert len(h.states) == before + N
    assert proc.poll() is None
    assert all(np.all(np.isfinite(m.position)) for _, m in h.states)


def test_watchdog_holds_after_the_timeout(rig):
    h, _ = rig
    sent = (
        time.monotonic()
    )  # before publishing: the actuator may receive the chunk before this line runs
    h.pub.publish(chunk(4))
    # A HOLD left over from an earlier test may still be in flight: measure from the first HOLD
    # that follows a report of the actuator tracking this chunk.
    h.spin_until(
        lambda: any(t > sent and d.get('state') != 'HOLD' for t, d in diags(h)), what='tracking'
    )
    tracking = next(
        i for i, (t, d) in enumerate(diags(h)) if t > sent and d.get('state') != 'HOLD'
    )
    h.spin_until(
        lambda: any(d.get('state') == 'HOLD' for _, d in diags(h)[tracking:]),
        what='HOLD on /diagnostics',
    )
    reaction = next(t for t, d in diags(h)[tracking:] if d.get('state') == 'HOLD') - sent
    print(f'watchdog reaction {reaction * 1000:.0f} ms (timeout {TIMEOUT * 1000:.0f} ms)')
    assert (
        reaction >= TIMEOUT
    )  # never trips early (the upper bound is reported in docs/reliability.md)
    assert h.last('actuator')['_level'] == b'\x01'  # WARN
    last_tracked = common.stamp_ns(h.states[-1][1].header.stamp)
    n = len(h.states)
    h.spin_until(lambda: len(h.states) >= n + 5, what='held joint_states at hold_rate')
    held = [m for _, m in h.states[n:]]
    # simulated time is frozen without setpoints: held states carry the last sample's stamp
    assert len(held) >= 5 and all(common.stamp_ns(m.header.stamp) == last_tracked for m in held)
    assert np.allclose(held[-1].velocity, 0.0, atol=1e-3)
    assert np.allclose(held[-1].position, held[0].position, atol=2e-2)


def test_estop_goes_to_the_safe_state_and_reset_resumes(rig):
    h, _ = rig
    response = h.call(h.estop)
    assert response.success and 'e-stop' in response.message
    h.spin_until(lambda: h.last('actuator').get('state') == 'ESTOP', what='ESTOP on /diagnostics')
    assert h.last('actuator')['_level'] == b'\x02'  # ERROR
    ignored = int(h.last('actuator')['ignored_in_estop'])
    n = len(h.states)
    big = chunk(
        20, value=1.0
    )  # ahead in time (within the in-flight window): ignored while stopped
    h.pub.publish(big)
    h.spin_until(
        lambda: int(h.last('actuator').get('ignored_in_estop', 0)) == ignored + 1,
        what='ignored count',
    )
    h.spin_until(lambda: len(h.states) >= n + N, what='states of the ignored chunk')
    moved = [m for _, m in h.states[n:]]
    held = moved[0].position
    assert all(np.allclose(m.position, held, atol=2e-2) for m in moved)
    assert not h.call(h.estop).message == ''
    assert h.call(h.reset).success
    assert not h.call(h.reset).success  # not in e-stop any more
    h.pub.publish(chunk(21, value=1.0))
    h.spin_until(
        lambda: h.last('actuator').get('state') == 'TRACKING', what='TRACKING after reset'
    )


def test_sigint_exits_zero(rig):
    _, proc = rig
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=20)
    assert proc.returncode == 0, out
    assert 'Traceback' not in out


@pytest.mark.parametrize(
    'override, words',
    [
        ('bandwidth_hz:=[1.0,2.0]', ['bandwidth_hz', '3 values']),
        ('max_effort:=[1.0,-2.0,1.0]', ['max_effort', '> 0']),
        ('setpoint_timeout:=-1.0', ['setpoint_timeout']),
        ('joint_names:=[a,b,c]', ['joint_names', '6 distinct']),
    ],
)
def test_bad_parameters_give_one_line_and_exit_2(ros_env, override, words):
    proc = subprocess.run(
        [
            sys.executable,
            '-m',
            'wing_model.nodes.mock_actuator',
            '--ros-args',
            '--params-file',
            str(config_file('mock_actuator.yaml')),
            '-p',
            override,
        ],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    errors = [line for line in proc.stderr.splitlines() if line.startswith('error:')]
    assert len(errors) == 1 and all(w in errors[0] for w in words), proc.stderr
    assert 'Traceback' not in proc.stderr


def test_a_parameter_no_file_sets_is_named_with_the_installed_files_to_pass(ros_env, tmp_path):
    # a file of the user's own: no defaults are added, and it sets none of the node's parameters
    own = tmp_path / 'own.yaml'
    own.write_text('/**:\n  ros__parameters:\n    use_sim_time: false\n')
    proc = subprocess.run(
        [sys.executable, '-m', 'wing_model.nodes.mock_actuator', '--ros-args', '--params-file']
        + [str(own)],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2, proc.stderr
    assert "parameter 'joint_names' is not set" in proc.stderr and 'Traceback' not in proc.stderr
    named = re.findall(r'--params-file (\S+)', proc.stderr)
    assert [Path(f).name for f in named] == ['guillemot.yaml', 'graph.yaml', 'mock_actuator.yaml']
    assert all(Path(f).is_file() for f in named), named
