# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The one probe node of the process tests: an rclpy node on a child graph's domain.

It records the graph's topics (``msgs[topic]``: lists of messages), parses ``/diagnostics`` by
status name (``diags[suffix]``: lists of ``(wall time, {key: value, _level, _message})``, the
suffix is what follows the last ``": "`` of the status name), publishes odometry, waits while
spinning, calls services and parameter clients.
"""

from __future__ import annotations

from collections.abc import Iterable
import time

import wing_model.nodes  # noqa: F401  (the ROS environment, before rclpy)

# isort: split

from diagnostic_msgs.msg import DiagnosticArray  # noqa: I100 (after the ROS environment fix)
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter_client import AsyncParameterClient
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import BatteryState, JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory
from wing_model.nodes import common

#: Every graph topic the probe can record: message type and the QoS the graph offers it with.
TOPICS = {
    'setpoints': (JointTrajectory, common.CHAIN_QOS),
    'estimated_torques': (JointTrajectory, common.CHAIN_QOS),
    'joint_power': (JointTrajectory, common.CHAIN_QOS),
    'power_summary': (JointState, common.STATUS_QOS),
    'battery': (BatteryState, common.STATUS_QOS),
    'fluid_wrench/left': (WrenchStamped, common.STATUS_QOS),
    'fluid_wrench/right': (WrenchStamped, common.STATUS_QOS),
    'fluid_wrench/total': (WrenchStamped, common.STATUS_QOS),
    '/diagnostics': (DiagnosticArray, common.DIAGNOSTICS_QOS),
    '/clock': (Clock, common.CLOCK_QOS),
}
#: Seconds a probe spins after a service is discovered before calling it: until the server's
#: response writer matched the probe's reader, rmw_fastrtps drops the answer ("failed to send
#: response (timeout)"), and the probe's view of the service can come first.
SETTLE_S = 0.3
#: A probe of one node's health only (fault tests): its /diagnostics.
DIAGNOSTICS_ONLY = ('/diagnostics',)


class Probe:
    """
    A probe on domain ``domain_id`` recording ``topics``.

    By default it records every graph topic, with an ``odom`` publisher for graphs started with
    ``wait_for_odometry``.
    """

    def __init__(
        self, domain_id: int, topics: Iterable[str] | None = None, name: str = 'graph_probe'
    ):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        wanted = list(TOPICS) if topics is None else list(topics)
        self.msgs: dict[str, list] = {t: [] for t in wanted}
        self.diags: dict[str, list[tuple[float, dict]]] = {}
        self.subs = {
            topic: self.node.create_subscription(
                TOPICS[topic][0], topic, self._recorder(topic), TOPICS[topic][1]
            )
            for topic in wanted
        }
        self.odom_pub = (
            self.node.create_publisher(Odometry, 'odom', common.CHAIN_QOS)
            if topics is None
            else None
        )

    def _recorder(self, topic: str):
        store = self.msgs[topic].append
        if topic != '/diagnostics':
            return store

        def on_diagnostics(msg) -> None:
            store(msg)
            for s in msg.status:
                values = {kv.key: kv.value for kv in s.values}
                values['_level'], values['_message'] = s.level, s.message
                self.diags.setdefault(s.name.split(': ')[-1], []).append(
                    (time.monotonic(), values)
                )

        return on_diagnostics

    def last(self, what: str) -> dict:
        """Return the latest diagnostics values of status ``...: what`` ({} before any)."""
        entries = self.diags.get(what)
        return entries[-1][1] if entries else {}

    def wait_for_publishers(self, timeout: float = 60.0) -> None:
        """
        Wait until every recorded topic has a matched publisher and ``odom`` its subscribers.

        So nothing volatile is missed; the subscribers of ``odom`` are the graph's estimator and
        monitor.
        """
        self.spin_until(
            lambda: (
                all(s.get_publisher_count() > 0 for s in self.subs.values())
                and self.odom_pub.get_subscription_count() >= 2
            ),
            timeout,
            'graph discovery',
        )

    def publish_odom(self, stamps_s, speed: float, altitude: float) -> None:
        """
        Publish flow condition messages, one per stamp (s).

        They are for a graph started with wait_for_odometry.
        """
        for t in stamps_s:
            msg = Odometry()
            msg.header.stamp = common.time_msg(common.seconds_to_ns(t))
            msg.header.frame_id = 'odom'
            msg.child_frame_id = 'base_link_frd'
            msg.pose.pose.position.z = float(altitude)
            msg.twist.twist.linear.x = float(speed)
            self.odom_pub.publish(msg)

    def spin_until(self, condition, timeout: float = 30.0, what: str = 'condition') -> None:
        """
        Spin until ``condition()``.

        Raise an AssertionError naming ``what`` (and the latest diagnostics) after ``timeout`` wall
        seconds.
        """
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                latest = {k: v[-1][1] for k, v in self.diags.items()}
                raise AssertionError(
                    f'timed out after {timeout} s waiting for {what}'
                    + (f'; diagnostics {latest}' if latest else '')
                )
            self.executor.spin_once(timeout_sec=0.02)

    def wait_future(self, future, timeout: float, what: str):
        self.spin_until(future.done, timeout, what)
        return future.result()

    def settle(self, seconds: float = SETTLE_S) -> None:
        """Spin for ``seconds``: the server's side of a just-discovered service matches us too."""
        end = time.monotonic() + seconds
        self.spin_until(lambda: time.monotonic() >= end, seconds + 1.0, 'settling')

    def call(self, client, timeout: float = 30.0):
        """Call a ``std_srvs/Trigger`` service once it is ready; return the response."""
        self.spin_until(client.service_is_ready, timeout, 'service')
        self.settle()  # a Trigger may not be idempotent: no second request if the answer is lost
        return self.wait_future(client.call_async(Trigger.Request()), timeout, 'service response')

    def parameter_client(self, node_name: str) -> AsyncParameterClient:
        client = AsyncParameterClient(self.node, node_name)
        self.spin_until(
            lambda: client.services_are_ready(), 30.0, f'{node_name} parameter services'
        )
        self.settle()
        return client

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
