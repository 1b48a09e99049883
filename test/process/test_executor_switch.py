# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
WING_MODEL_EXECUTOR (issue 15): run_node spins the executor it names.

Timers and ``done`` futures work with either executor, SIGINT still ends the node cleanly, the
executor lets its node go before destroy_node, a bad value is one line and exit 2, and the nodes
with their own loop (the recorder) keep the SingleThreadedExecutor.
"""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest
from support.wait import reap
from wing_model.bag import recorder_command

pytestmark = pytest.mark.timeout(90)

NODE = r"""
import sys
import time
import rclpy
import wing_model.nodes
from rclpy.node import Node
from rclpy.task import Future
from std_msgs.msg import Empty
from wing_model.nodes import runner

class Ticker(Node):
    def __init__(self):
        super().__init__("ticker")
        self.ticks = 0
        self.exit_code = 0
        self.done = Future() if sys.argv[1] == "done" else None
        self.pub = self.create_publisher(Empty, "busy", 1)
        self.timer = self.create_timer(0.001 if sys.argv[1] == "busy" else 0.01, self.tick)

    def destroy_node(self):
        # run_node must have let the executor go first (its QoS event handlers, issue 15)
        print(f"executor holds {len(self.executor.get_nodes())} nodes at destroy_node", flush=True)
        super().destroy_node()

    def tick(self):
        self.ticks += 1
        if self.ticks == 3:
            self.get_logger().info(f"spinning {type(self.executor).__name__}")
            if self.done is not None:
                self.exit_code = 3
                self.done.set_result(True)
        if sys.argv[1] == "busy":  # nearly always inside a callback that needs the context
            end = time.monotonic() + 0.005
            while time.monotonic() < end:
                self.pub.get_subscription_count()
                self.pub.publish(Empty())

raise SystemExit(runner.run_node(Ticker, []))
"""


def _run(env: dict, mode: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, '-c', NODE, mode],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


EXPECTED = {
    'events': 'EventsExecutor',
    'single': 'SingleThreadedExecutor',
    '': 'EventsExecutor',  # the default
}


@pytest.mark.parametrize('kind', ['events', 'single', ''], ids=['events', 'single', 'unset'])
def test_done_future_ends_the_node_on_the_chosen_executor(ros_env, kind):
    env = dict(ros_env, WING_MODEL_EXECUTOR=kind)
    proc = _run(env, 'done')
    try:
        out, _ = proc.communicate(timeout=60)
    finally:
        reap(proc)
    assert proc.returncode == 3, out
    assert f'executor: {kind or "events"}' in out, out
    assert f'spinning {EXPECTED[kind]}' in out, out
    assert 'executor holds 0 nodes at destroy_node' in out, out
    assert 'Traceback' not in out


def _signal_when_spinning(env: dict, mode: str, sig: int) -> tuple[int, str]:
    """Start the node, send ``sig`` once it says it is spinning; (exit code, its whole output)."""
    proc = _run(env, mode)
    try:
        seen = ''
        for line in proc.stdout:
            seen += line
            if 'spinning' in line:
                break
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=30)
    finally:
        reap(proc)
    return proc.returncode, seen + out


@pytest.mark.parametrize('kind', ['events', 'single'])
def test_sigint_while_spinning_exits_zero(ros_env, kind):
    code, out = _signal_when_spinning(
        dict(ros_env, WING_MODEL_EXECUTOR=kind), 'spin', signal.SIGINT
    )
    assert f'spinning {EXPECTED[kind]}' in out, out
    assert code == 0, out
    assert 'executor holds 0 nodes at destroy_node' in out, out
    assert 'Traceback' not in out


@pytest.mark.parametrize('kind', ['events', 'single'])
def test_signals_inside_a_busy_callback_exit_zero_without_a_fatal(ros_env, kind):
    """
    A signal that lands in a timer callback using the context ends the node cleanly.

    (CI once saw the EventsExecutor log "publisher's context is invalid" as FATAL there.)
    """
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGINT):
        code, out = _signal_when_spinning(dict(ros_env, WING_MODEL_EXECUTOR=kind), 'busy', sig)
        assert code == 0, (sig, out)
        # only under events does run_node keep the context valid until teardown; under single
        # rclpy's handler still shuts it down mid-callback (rcl may then warn that a rosout
        # publish failed) and the executor raises that into run_node as a clean shutdown
        for bad in ('Traceback', 'FATAL', *(['context is invalid'] if kind == 'events' else [])):
            assert bad not in out, (sig, out)


def test_bad_value_is_one_line_and_exit_2(ros_env):
    proc = _run(dict(ros_env, WING_MODEL_EXECUTOR='multi'), 'spin')
    try:
        out, _ = proc.communicate(timeout=60)
    finally:
        reap(proc)
    assert proc.returncode == 2, out
    lines = out.strip().splitlines()
    assert len(lines) == 1, out
    assert 'WING_MODEL_EXECUTOR' in lines[0] and "'multi'" in lines[0], out
    assert 'events' in lines[0] and 'single' in lines[0], out


def test_recorder_keeps_its_own_loop_on_the_single_executor(ros_env, tmp_path):
    proc = subprocess.Popen(
        recorder_command(tmp_path / 'bag'),
        env=dict(ros_env, WING_MODEL_EXECUTOR='events'),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        seen = ''
        for line in proc.stdout:
            seen += line
            if 'executor:' in line:
                break
        assert 'executor: single' in seen, seen
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
    finally:
        reap(proc)
    assert proc.returncode == 0, seen + out
    assert 'Traceback' not in seen + out
