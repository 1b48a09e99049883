"""Test helper: an rclpy node on a child graph's domain that records every graph topic."""

from __future__ import annotations

import time

import wing_model.nodes  # noqa: F401

# isort: split

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter_client import AsyncParameterClient
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import BatteryState, JointState
from trajectory_msgs.msg import JointTrajectory

from wing_model.nodes import common

TOPICS = {
    "setpoints": (JointTrajectory, common.CHAIN_QOS),
    "estimated_torques": (JointTrajectory, common.CHAIN_QOS),
    "joint_power": (JointTrajectory, common.CHAIN_QOS),
    "power_summary": (JointState, common.STATUS_QOS),
    "battery": (BatteryState, common.STATUS_QOS),
    "fluid_wrench/left": (WrenchStamped, common.STATUS_QOS),
    "fluid_wrench/right": (WrenchStamped, common.STATUS_QOS),
    "fluid_wrench/total": (WrenchStamped, common.STATUS_QOS),
    "/diagnostics": (DiagnosticArray, common.DIAGNOSTICS_QOS),
    "/clock": (Clock, common.CLOCK_QOS),
}


class Probe:
    """Records messages per topic (``self.msgs[topic]`` lists) on domain ``domain_id``."""

    def __init__(self, domain_id: int):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node("graph_probe", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.msgs: dict[str, list] = {t: [] for t in TOPICS}
        self.subs = {topic: self.node.create_subscription(mtype, topic, self.msgs[topic].append, qos)
                     for topic, (mtype, qos) in TOPICS.items()}
        self.odom_pub = self.node.create_publisher(Odometry, "odom", common.CHAIN_QOS)

    def wait_for_publishers(self, timeout: float = 60.0) -> None:
        """Until every recorded topic has a matched publisher (so nothing volatile is missed)."""
        self.spin_until(lambda: all(s.get_publisher_count() > 0 for s in self.subs.values())
                        and self.odom_pub.get_subscription_count() >= 2, timeout, "graph discovery")

    def publish_odom(self, stamps_s, speed: float, altitude: float) -> None:
        """Flow condition messages for a graph started with wait_for_odometry."""
        for t in stamps_s:
            msg = Odometry()
            msg.header.stamp = common.time_msg(common.seconds_to_ns(t))
            msg.header.frame_id = "odom"
            msg.child_frame_id = "base_link_frd"
            msg.pose.pose.position.z = float(altitude)
            msg.twist.twist.linear.x = float(speed)
            self.odom_pub.publish(msg)

    def spin_until(self, condition, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out after {timeout} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.05)

    def wait_future(self, future, timeout: float, what: str):
        self.spin_until(future.done, timeout, what)
        return future.result()

    def parameter_client(self, node_name: str) -> AsyncParameterClient:
        client = AsyncParameterClient(self.node, node_name)
        self.spin_until(lambda: client.services_are_ready(), 30.0, f"{node_name} parameter services")
        return client

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
