# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The recorder in the node framework (issue 14) and its drain after a stop.

ROS processes, each on its own domain.

* Parameters are :class:`~wing_model.nodes.common.ParameterSpec`s declared through
  ``common.declare_all`` (rclpy enforces the ranges; ``validating_callback`` the rest), the node
  runs under ``runner.run_node``.
* A refused parameter is one ``error: recorder: ...`` line, caught by the supervisor like any
  node's.
* After SIGINT the recorder takes what is still in flight until its publishers are gone (or each
  topic is quiet / caught up, bounded): a publisher that sends its last messages after the stop
  loses none.
"""

from __future__ import annotations

import io
import signal
import subprocess
import sys
import time

import pytest
from support.bags import REPO
from support.wait import interrupt, reap
from wing_model.bag import bag_info, iter_messages, recorder_command
from wing_model.bag.gaps import cdr_stamp_ns

pytestmark = pytest.mark.timeout(120)


def test_parameters_are_specs_with_ranges():
    from wing_model.nodes import recorder

    names = [p.name for p in recorder.PARAMETERS]
    assert names == list(recorder.DEFAULTS)
    ranges = {
        p.name: (r.from_value, r.to_value)
        for p in recorder.PARAMETERS
        for r in [*p.descriptor.floating_point_range, *p.descriptor.integer_range]
    }
    assert ranges == {
        'flush_interval': (0.01, 60.0),
        'discovery_period': (0.02, 60.0),
        'batch_delay': (0.0, 1.0),
        'max_cache': (1, 100000),
        'gap_factor': (1.5, 1000.0),
    }
    read_only = {p.name for p in recorder.PARAMETERS if p.descriptor.read_only}
    assert read_only == {
        'output',
        'topics',
        'regex',
        'exclude',
        'compression',
        'max_cache',
        'gap_factor',
    }


def test_live_parameters_are_checked_by_rclpy_and_applied(tmp_path):
    import rclpy
    from rclpy.parameter import Parameter
    from wing_model.nodes.recorder import Recorder

    rclpy.init(args=[])
    try:
        node = Recorder([Parameter('output', value=str(tmp_path / 'bag'))])
        try:
            results = node.set_parameters(
                [
                    Parameter('flush_interval', value=100.0),
                    Parameter('batch_delay', value=0.25),
                    Parameter('discovery_period', value=2.0),
                    Parameter('max_cache', value=5),
                ]
            )
            assert [r.successful for r in results] == [False, True, True, False]
            assert 'flush_interval' in results[0].reason or 'range' in results[0].reason
            assert node.intake.batch_delay == 0.25 and node._periods['discovery_period'] == 2.0
            assert node._periods['flush_interval'] == 0.5
        finally:
            node.close_bag()
            node.destroy_node()
    finally:
        rclpy.shutdown()
    assert bag_info(tmp_path / 'bag').problems == []


def test_a_refused_parameter_is_one_error_line_the_supervisor_catches(tmp_path, ros_env):
    from wing_model.graph.supervisor import ProcessSpec, Supervisor

    out = io.StringIO()
    spec = ProcessSpec(
        'recorder', 'recorder', parameters={'output': str(tmp_path / 'bag'), 'regex': '(unclosed'}
    )
    supervisor = Supervisor([spec], env=ros_env, output=out)
    code = supervisor.run()
    text = out.getvalue()
    assert code == 1 and supervisor.returncode('recorder') == 2, text
    assert supervisor.errors['recorder'].startswith(
        "recorder: parameter 'regex' = '(unclosed': not a valid regular expression"
    ), text
    assert 'Traceback' not in text and not (tmp_path / 'bag').exists()


TAIL_PUBLISHER = r"""
import signal, sys, time
from wing_model.ros_env import ensure_ros_environment
ensure_ros_environment()
import rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from builtin_interfaces.msg import Time
from sensor_msgs.msg import JointState

stopped = []
signal.signal(signal.SIGINT, lambda *_: stopped.append(1))
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = rclpy.create_node("tail_publisher")
pub = node.create_publisher(
    JointState, "/tail", QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
)
k = 0
def send():
    global k
    msg = JointState(name=["roll"], position=[float(k)])
    msg.header.stamp = Time(sec=k // 10, nanosec=(k % 10) * 100_000_000)
    pub.publish(msg)
    k += 1
while pub.get_subscription_count() == 0:
    rclpy.spin_once(node, timeout_sec=0.05)
print("matched", flush=True)
while not stopped:
    send()
    time.sleep(0.02)
# the last messages, sent after the stop (a node finishing its chunk)
for _ in range(int(sys.argv[1])):
    time.sleep(0.15)
    send()
pub.wait_for_all_acked(Duration(seconds=10))
print("sent", k, flush=True)
node.destroy_node()
rclpy.shutdown()
"""


def test_drain_takes_what_publishers_send_after_the_stop(tmp_path, ros_env):
    out = tmp_path / 'bag'
    rec = subprocess.Popen(
        recorder_command(out, regex='^/tail$', discovery_period=0.05),
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    pub = subprocess.Popen(
        [sys.executable, '-c', TAIL_PUBLISHER, '5'],
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert pub.stdout.readline().startswith('matched')
        time.sleep(0.5)  # a run of messages (not a wait for a condition)
        for proc in (pub, rec):  # as a supervisor stops a graph: every node at once
            proc.send_signal(signal.SIGINT)
        sent_line = pub.communicate(timeout=30)[0].strip()
        log = rec.communicate(timeout=30)[0]
    finally:
        reap(pub, rec)
    assert rec.returncode == 0 and pub.returncode == 0, log + sent_line
    sent = int(sent_line.split()[-1])
    ks = [cdr_stamp_ns(data) // 100_000_000 for _t, _y, _l, _p, data in iter_messages(out)]
    assert ks == list(range(sent)), (
        sent,
        ks[-8:],
    )  # the last 5, sent up to 0.75 s after the stop, too
    assert bag_info(out).problems == []


def test_drain_beside_a_graph_that_runs_on_is_short(tmp_path, ros_env):
    """
    A recorder stopped alone (Ctrl-C of ``wing-model bag record``) stops soon.

    The topic caught up.
    """
    out = tmp_path / 'bag'
    rec = subprocess.Popen(
        recorder_command(out, regex='^/tail$', discovery_period=0.05),
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    pub = subprocess.Popen(
        [sys.executable, '-c', TAIL_PUBLISHER, '0'],
        env=ros_env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert pub.stdout.readline().startswith('matched')
        time.sleep(0.5)
        t0 = time.monotonic()
        rec.send_signal(signal.SIGINT)
        log = rec.communicate(timeout=30)[0]
        elapsed = time.monotonic() - t0
    finally:
        for proc in (pub, rec):
            interrupt(proc, timeout=10)
    assert rec.returncode == 0, log
    assert elapsed < 3.0, elapsed  # DRAIN_MAX_S is 5 s
    assert bag_info(out).problems == []
