# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
SIGINT / SIGTERM to every node right after it starts and once it is up: exit 0, no traceback.

Right after the start a node is still importing numpy, scipy and rclpy; exit code 0 and no
traceback hold whatever the moment.

"Right after start" is a condition, not a sleep: the process has installed its early quiet-exit
handler, visible as SIGTERM (bit 15) in ``SigCgt`` of /proc/<pid>/status (Python itself never
catches SIGTERM): the supervisor's own check, :func:`wing_model.graph.supervisor.catches_sigterm`.
"""

from __future__ import annotations

from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest
from support.wait import reap, wait
from wing_model.bag import recorder_command
from wing_model.graph.supervisor import catches_sigterm
from wing_model.paths import config_file

pytestmark = pytest.mark.timeout(90)
NODES = [
    'kinematics_generator',
    'force_estimator',
    'power_monitor',
    'mock_actuator',
    'mission_planner',
    'recorder',
    'rerun_bridge',
]
PARAMS = ['guillemot.yaml', 'graph.yaml', 'mock_actuator.yaml', 'mission_planner.yaml']


def _command(node: str, tmp_path: Path) -> list[str]:
    if node == 'recorder':
        return recorder_command(tmp_path / 'bag')
    cmd = [sys.executable, '-m', f'wing_model.nodes.{node}', '--ros-args']
    for name in PARAMS:
        cmd += ['--params-file', str(config_file(name))]
    return cmd


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
@pytest.mark.parametrize('node', NODES)
def test_signal_while_importing_exits_zero_quietly(tmp_path, ros_env, node, sig):
    proc = subprocess.Popen(
        _command(node, tmp_path),
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        wait(lambda: catches_sigterm(proc.pid), 30.0, 'early signal handler', proc, poll=0.001)
        # the modules are still importing here: import rclpy alone takes far longer than this check
        assert 'rclpy' not in Path(f'/proc/{proc.pid}/maps').read_text()
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=30)
    finally:
        reap(proc)
    assert proc.returncode == 0, err
    assert 'Traceback' not in out + err


@pytest.mark.parametrize('node', ['kinematics_generator', 'force_estimator', 'recorder'])
def test_signal_once_running_exits_zero(tmp_path, ros_env, node):
    proc = subprocess.Popen(
        _command(node, tmp_path),
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        first = proc.stdout.readline()  # the node's first log line: constructed and spinning
        assert first, 'no output'
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=30)
    finally:
        reap(proc)
    assert proc.returncode == 0, first + out
    assert 'Traceback' not in first + out


STUCK_NODE = r"""
import time
import wing_model.nodes
from rclpy.node import Node
from wing_model.nodes import runner

class StuckOnShutdown(Node):
    def __init__(self):
        super().__init__("stuck_on_shutdown")
        self.timer = self.create_timer(0.01, self.spinning)

    def spinning(self):  # the executor runs: the node is past construction
        self.timer.cancel()
        self.get_logger().info("spinning")

    def on_shutdown(self):
        time.sleep(60)  # a shutdown that never finishes

raise SystemExit(runner.run_node(StuckOnShutdown))
"""


def _interrupt_when_spinning(env: dict, code: str, node_name: str) -> tuple[int, str, float]:
    """
    Run ``code``, SIGINT it once node ``node_name`` logs that it spins.

    Return (exit code, output, s to exit).
    """
    proc = subprocess.Popen(
        [sys.executable, '-c', code],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        for line in proc.stdout:
            if f'[{node_name}]: spinning' in line:
                break
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out = proc.stdout.read()
        exit_code = proc.wait(timeout=30)
        return exit_code, out, time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()


def test_stuck_shutdown_dumps_stacks_and_exits_1_before_the_launcher_escalates(ros_env):
    """
    A node whose shutdown hangs after SIGINT prints every thread's stack and exits 1 by itself.

    It exits after SHUTDOWN_DEADLINE_S, before the launcher's 10 s SIGINT -> SIGTERM grace runs
    out.
    """
    from wing_model.nodes.shutdown import SHUTDOWN_DEADLINE_S

    code, out, elapsed = _interrupt_when_spinning(ros_env, STUCK_NODE, 'stuck_on_shutdown')
    assert code == 1, out
    assert SHUTDOWN_DEADLINE_S - 0.5 < elapsed < 10.0, elapsed
    assert 'Timeout (0:00:08)!' in out and 'in on_shutdown' in out, out


STUCK_TEARDOWN_NODE = (
    STUCK_NODE.replace('StuckOnShutdown', 'StuckInTeardown')
    .replace('"stuck_on_shutdown"', '"stuck_in_teardown"')
    .replace(
        '    def on_shutdown(self):\n        time.sleep(60)  # a shutdown that never finishes',
        "    def on_shutdown(self):\n        print('outputs closed', flush=True)\n\n"
        '    def destroy_node(self):\n        time.sleep(60)  # a '
        'DDS teardown that never finishes',
    )
)


def test_stuck_teardown_after_closed_outputs_exits_with_the_node_code_and_a_warning(ros_env):
    """
    A hang in destroy_node after on_shutdown closed the outputs ends with the node's own code.

    Such a hang was seen in Fast DDS participant teardown under load. The node prints a warning and
    every thread's stack, and exits with its own code 0 after TEARDOWN_DEADLINE_S.
    """
    from wing_model.nodes.shutdown import TEARDOWN_DEADLINE_S

    code, out, elapsed = _interrupt_when_spinning(
        ros_env, STUCK_TEARDOWN_NODE, 'stuck_in_teardown'
    )
    assert code == 0, out
    assert TEARDOWN_DEADLINE_S - 0.5 < elapsed < 10.0, elapsed
    assert (
        'outputs closed' in out
        and 'teardown did not finish within 5 s' in out
        and 'in destroy_node' in out
    ), out


GIL_HELD_TEARDOWN_NODE = (
    STUCK_TEARDOWN_NODE.replace('StuckInTeardown', 'GilHeldTeardown')
    .replace('"stuck_in_teardown"', '"gil_held_teardown"')
    .replace(
        'time.sleep(60)  # a DDS teardown that never finishes',
        'ctypes.PyDLL(None).sleep(60)  # a native call that hangs holding the GIL',
    )
    .replace('import time\n', 'import ctypes\nimport time\n', 1)
)


def test_teardown_hung_in_native_code_holding_the_gil_still_exits_with_the_node_code(ros_env):
    """
    A teardown hung in native code holding the GIL still exits with the node's own code.

    The Fast DDS deadlock CI met (rmw_destroy_node spinning in DomainParticipant::set_listener)
    holds the GIL, so no Python watchdog runs: faulthandler prints the stacks and the native exit
    timer ends the process with the node's own code 0 (not faulthandler's 1) within the launcher's
    10 s grace.
    """
    from wing_model.nodes.shutdown import TEARDOWN_DEADLINE_S

    assert 'PyDLL(None).sleep(60)' in GIL_HELD_TEARDOWN_NODE
    code, out, elapsed = _interrupt_when_spinning(
        ros_env, GIL_HELD_TEARDOWN_NODE, 'gil_held_teardown'
    )
    assert code == 0, out
    assert TEARDOWN_DEADLINE_S + 0.5 < elapsed < 10.0, elapsed
    assert (
        'outputs closed' in out and 'Timeout (0:00:05.500000)!' in out and 'in destroy_node' in out
    ), out


SIGINT_IN_CALLBACK_NODE = r"""
import os
import signal
import sys
import time
import wing_model.nodes
from rclpy.node import Node
from wing_model.nodes import runner

class SignalInCallback(Node):
    def __init__(self):
        super().__init__("signal_in_callback")
        self.timer = self.create_timer(0.01, self.work)

    def work(self):
        self.timer.cancel()
        if sys.argv[1] == "sigint":
            os.kill(os.getpid(), signal.SIGINT)
            end = time.monotonic() + 0.3
            while time.monotonic() < end:  # Python code running when the signal is handled
                pass
            print("callback completed", flush=True)
        else:  # a real failure from rclpy's C++ layer, no signal
            raise getattr(__builtins__, sys.argv[1])(
                "Unable to convert call argument '0' to Python object"
            )

raise SystemExit(runner.run_node(SignalInCallback, []))
"""


def test_sigint_never_interrupts_a_callback_half_way(ros_env):
    """
    SIGINT never interrupts a callback half way; the node exits 0 once it completes.

    CI saw SIGINT's KeyboardInterrupt land inside rclpy's C++ conversion of a message (a
    SystemError in the generator's parameter service, a pybind RuntimeError in the planner) and
    inside a Future's ``__del__`` ("Exception ignored ... KeyboardInterrupt"). Under run_node
    SIGINT only shuts the context down (as SIGTERM does): the running callback completes, then the
    node exits 0 with no traceback.
    """
    proc = subprocess.run(
        [sys.executable, '-c', SIGINT_IN_CALLBACK_NODE, 'sigint'],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == 'callback completed\n'
    assert 'Traceback' not in proc.stderr and 'KeyboardInterrupt' not in proc.stderr, proc.stderr


@pytest.mark.parametrize('error', ['RuntimeError', 'SystemError'])
def test_the_same_errors_from_rclpy_without_a_signal_are_crashes(ros_env, error):
    proc = subprocess.run(
        [sys.executable, '-c', SIGINT_IN_CALLBACK_NODE, error],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 1 and f'{error}: Unable to convert call argument' in proc.stderr, (
        proc.stderr
    )


GUARD_ONLY = r"""
import sys, time
from wing_model.nodes import shutdown

class AlwaysOk:
    def ok(self):
        return True

shutdown.TEARDOWN_DEADLINE_S = 0.3
guard = shutdown.ShutdownGuard(AlwaysOk(), watch=False)
guard.begin_teardown("guard_only", 3)
if sys.argv[1] == "finished":
    guard.end_teardown()
time.sleep(2.0)
print("still running", flush=True)
"""


@pytest.mark.parametrize('teardown', ['finished', 'hung'])
def test_a_finished_teardown_disarms_the_exit_deadlines(ros_env, teardown):
    """
    After destroy_node and rclpy.shutdown returned, no exit deadline may end the process.

    The process may live on (``wing-model bag record`` prints its summary). Without end_teardown it
    exits with the given code.
    """
    proc = subprocess.run(
        [sys.executable, '-c', GUARD_ONLY, teardown],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=30,
    )
    if teardown == 'finished':
        assert proc.returncode == 0 and proc.stdout == 'still running\n', proc.stderr
    else:
        assert proc.returncode == 3 and 'still running' not in proc.stdout
        assert 'teardown did not finish within 0.3 s' in proc.stderr, proc.stderr
