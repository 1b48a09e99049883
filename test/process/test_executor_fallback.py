# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
WING_MODEL_EXECUTOR=events on an rclpy without ``rclpy.experimental.EventsExecutor``.

Older rclpy releases (Humble, early Jazzy syncs) lack it: the node warns in one line and spins the
SingleThreadedExecutor instead, and says so (``executor: single``). The pinned Kilted and Jazzy
wheels have it (test_executor_switch.py runs it under both).
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from support.wait import reap

pytestmark = pytest.mark.timeout(90)

NODE = r"""
import sys
sys.modules['rclpy.experimental'] = None  # as if this rclpy had no EventsExecutor
import rclpy
from rclpy.node import Node
from rclpy.task import Future
from wing_model.nodes import runner

class Ticker(Node):
    def __init__(self):
        super().__init__('ticker')
        self.ticks = 0
        self.exit_code = 0
        self.done = Future()
        self.timer = self.create_timer(0.01, self.tick)

    def tick(self):
        self.ticks += 1
        if self.ticks == 3:
            self.get_logger().info(f'spinning {type(self.executor).__name__}')
            self.exit_code = 3
            self.done.set_result(True)

raise SystemExit(runner.run_node(Ticker, []))
"""


def _run_ticker(env) -> tuple[int, str, str]:
    proc = subprocess.Popen(
        [sys.executable, '-c', NODE], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True,
    )
    try:
        out, err = proc.communicate(timeout=60)
    finally:
        reap(proc)
    return proc.returncode, out, err


def test_events_without_an_events_executor_warns_once_and_spins_single(ros_env):
    code, out, err = _run_ticker(dict(ros_env, WING_MODEL_EXECUTOR='events'))
    assert code == 3, out + err
    warnings = [line for line in err.splitlines() if 'EventsExecutor' in line]
    assert len(warnings) == 1, err
    assert warnings[0].startswith('warning: WING_MODEL_EXECUTOR=events'), warnings
    assert 'SingleThreadedExecutor' in warnings[0], warnings
    assert 'executor: single' in out + err and 'spinning SingleThreadedExecutor' in out + err
    assert 'Traceback' not in out + err


def test_the_default_falls_back_to_single_without_a_warning(ros_env):
    code, out, err = _run_ticker({k: v for k, v in ros_env.items() if k != 'WING_MODEL_EXECUTOR'})
    assert code == 3, out + err
    assert 'warning' not in err, err  # nobody asked for events: nothing to warn about
    assert 'executor: single' in out + err and 'spinning SingleThreadedExecutor' in out + err
