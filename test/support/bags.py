# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Helpers for the bag tests (no tests here): a small publisher process and expected values.

Run as a process: ``python test/support/bags.py publish N [--rate HZ]`` publishes N messages on
each of /js1, /js2 (sensor_msgs/JointState), /setpoints (trajectory_msgs/JointTrajectory) and
/diagnostics (diagnostic_msgs/DiagnosticArray), with values derived from the index k, then waits
until every message is acknowledged by the subscribers and exits 0.
"""

from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

REPO = Path(__file__).resolve().parents[2]
TOPICS = ('/js1', '/js2', '/setpoints', '/diagnostics')
TYPES = {
    '/js1': 'sensor_msgs/msg/JointState',
    '/js2': 'sensor_msgs/msg/JointState',
    '/setpoints': 'trajectory_msgs/msg/JointTrajectory',
    '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
}
DT_NS = 10_000_000  # stamp step: 10 ms


def expected(topic: str, k: int) -> dict:
    """Plain values of message k on topic (what the publisher sends)."""
    stamp = k * DT_NS
    if topic.startswith('/js'):
        off = 0.0 if topic == '/js1' else 100.0
        return {'stamp': stamp, 'name': ['roll', 'pitch'], 'position': [off + k, off - 0.5 * k]}
    if topic == '/setpoints':
        return {'stamp': stamp, 'joint_names': ['roll'], 'positions': [0.25 * k], 'tfs': k % 7}
    return {'stamp': stamp, 'status': f'chunk {k}', 'level': bytes([k % 3])}


def build(topic: str, k: int):
    """Return the ROS message k on topic."""
    from builtin_interfaces.msg import Duration, Time
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    e = expected(topic, k)
    stamp = Time(sec=e['stamp'] // 1_000_000_000, nanosec=e['stamp'] % 1_000_000_000)
    if topic.startswith('/js'):
        msg = JointState(name=e['name'], position=e['position'])
    elif topic == '/setpoints':
        point = JointTrajectoryPoint(
            positions=e['positions'], time_from_start=Duration(sec=e['tfs'])
        )
        msg = JointTrajectory(joint_names=e['joint_names'], points=[point])
    else:
        msg = DiagnosticArray(
            status=[DiagnosticStatus(level=e['level'], name='wing', message=e['status'])]
        )
    msg.header.stamp = stamp
    return msg


def publish(count: int, rate: float, topics=TOPICS) -> int:
    from wing_model.ros_env import ensure_ros_environment

    ensure_ros_environment()
    import rclpy
    from rclpy.duration import Duration
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from wing_model.bag.reader import message_class

    rclpy.init()
    node = rclpy.create_node('bag_test_publisher')
    qos = QoSProfile(depth=count + 10, reliability=ReliabilityPolicy.RELIABLE)
    pubs = {t: node.create_publisher(message_class(TYPES[t]), t, qos) for t in topics}
    deadline = time.monotonic() + 20.0
    while any(p.get_subscription_count() == 0 for p in pubs.values()):
        if time.monotonic() > deadline:
            print('no subscriber appeared', file=sys.stderr)
            return 1
        rclpy.spin_once(node, timeout_sec=0.05)
    period = 1.0 / rate if rate > 0 else 0.0
    start = time.monotonic()
    for k in range(count):
        for t, pub in pubs.items():
            pub.publish(build(t, k))
        if period:
            time.sleep(max(0.0, start + (k + 1) * period - time.monotonic()))
    for pub in pubs.values():
        pub.wait_for_all_acked(Duration(seconds=20))
    node.destroy_node()
    rclpy.shutdown()
    return 0


def start_recorder(out: Path, env: dict, *extra: str) -> subprocess.Popen:
    """Start a recorder process on ``out`` recording the test topics (plus ``extra`` ros-args)."""
    from wing_model.bag import recorder_command

    cmd = recorder_command(
        out, regex='^/(js|setpoints|diagnostics|clock)', flush_interval=0.1, discovery_period=0.05
    )
    return subprocess.Popen(
        [*cmd, *extra],
        env=env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def run_publisher(env: dict, count: int, rate: float = 0.0) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, __file__, 'publish', str(count), str(rate)],
        env=env,
        cwd=REPO,
        timeout=60,
        capture_output=True,
        text=True,
        check=False,
    )


def stop(proc: subprocess.Popen, sig=signal.SIGINT, timeout: float = 20.0) -> tuple[int, str]:
    """Send ``sig`` and wait; returns (exit code, output)."""
    os.kill(proc.pid, sig)
    out, _ = proc.communicate(timeout=timeout)
    return proc.returncode, out


if __name__ == '__main__' and len(sys.argv) >= 3 and sys.argv[1] == 'publish':
    sys.exit(publish(int(sys.argv[2]), float(sys.argv[3]) if len(sys.argv) > 3 else 0.0))
