"""Test helper for fault-injection tests: an rclpy node on a child process's domain with condition waits."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

import wing_model.nodes  # noqa: F401

# isort: split

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from std_srvs.srv import Trigger

from wing_model.nodes import common
from wing_model.paths import config_file

#: The generator's default joint names, in the graph's order; sample rate (Hz) and samples per chunk.
NAMES = ["left_wing_roll", "left_wing_pitch", "left_wing_retraction",
         "right_wing_roll", "right_wing_pitch", "right_wing_retraction"]
FS, N = 360.0, 40


def node_command(module: str, extra_files: Sequence[Path] = (), params: Sequence[str] = ()) -> list[str]:
    """``python -m wing_model.nodes.<module>`` with guillemot.yaml, graph.yaml, then ``extra_files``."""
    cmd = [sys.executable, "-m", f"wing_model.nodes.{module}", "--ros-args"]
    for f in [config_file("guillemot.yaml"), config_file("graph.yaml"), *extra_files]:
        cmd += ["--params-file", str(f)]
    for p in params:
        cmd += ["-p", p]
    return cmd


class Harness:
    """A probe node: ``diags[suffix]`` lists of (wall time, {key: value, _level, _message})."""

    def __init__(self, domain: int):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("fault_probe", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.diags: dict[str, list[tuple[float, dict]]] = {}
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, common.DIAGNOSTICS_QOS)

    def _on_diag(self, msg) -> None:
        for s in msg.status:
            values = {kv.key: kv.value for kv in s.values}
            values["_level"], values["_message"] = s.level, s.message
            self.diags.setdefault(s.name.split(": ")[-1], []).append((time.monotonic(), values))

    def last(self, what: str) -> dict:
        entries = self.diags.get(what)
        return entries[-1][1] if entries else {}

    def spin_until(self, cond, timeout: float = 30.0, what: str = "condition") -> None:
        deadline = time.monotonic() + timeout
        while not cond():
            assert time.monotonic() < deadline, f"timed out waiting for {what}; diagnostics {self.diags and {k: v[-1][1] for k, v in self.diags.items()}}"
            self.executor.spin_once(timeout_sec=0.01)

    def call(self, client):
        """Call a ``std_srvs/Trigger`` service once it is ready; return the response."""
        self.spin_until(client.service_is_ready, what="service")
        future = client.call_async(Trigger.Request())
        self.spin_until(future.done, what="service response")
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


def odometry(stamp_ns: int, speed: float = 10.0, z: float = 5.0) -> Odometry:
    msg = Odometry()
    msg.header.stamp = common.time_msg(stamp_ns)
    msg.pose.pose.position.z = z
    msg.pose.pose.orientation.w = 1.0
    msg.twist.twist.linear.x = speed
    return msg


def start(cmd: list[str], env: dict) -> subprocess.Popen:
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def stop(proc: subprocess.Popen) -> str:
    """SIGINT, wait, return the output; the process must exit 0 without a traceback."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    elif proc.stdout is None or proc.stdout.closed:  # stopped and read by the test already
        assert proc.returncode == 0
        return ""
    out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 0, out
    assert "Traceback" not in out, out
    return out


@contextmanager
def node_under_test(cmd: list[str], env: dict, setup: Callable[[Harness], None], ready: Callable[[Harness], object],
                    what: str) -> Iterator[tuple[Harness, subprocess.Popen]]:
    """Start ``cmd``, give a probe ``Harness`` on its domain its endpoints (``setup``), wait until ``ready``;
    yield ``(harness, process)``; afterwards the process must stop on SIGINT with exit 0, no traceback."""
    proc = start(cmd, env)
    h = Harness(int(env["ROS_DOMAIN_ID"]))
    try:
        setup(h)
        h.spin_until(lambda: ready(h), 30.0, what)
        yield h, proc
    finally:
        try:
            stop(proc)
        finally:
            h.close()
