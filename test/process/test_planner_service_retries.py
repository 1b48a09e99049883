# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The planner and the mission client ask again when an answer of a service is lost.

rmw_fastrtps drops a service's answer when the client's response reader has not matched yet
("failed to send response (timeout)"): about one ``wing-model mission`` run in thirty hung in
IDLE here, the planner waiting for ramp_time for ever. A fake generator (the node name the planner
calls, its own get/set_parameters services) drops the first request of each service unanswered:
the planner still reads ramp_time, sets the first chunk's gait and sends that chunk's odometry,
having sent each request twice, the repeat identical to the first. The mission client's
``start_when_ready`` likewise calls a ``~/start`` that drops its first request again.
"""

from __future__ import annotations

import pytest
from support.missions import write_mission
from support.nodes import node_command, start, stop
from support.wait import wait
import wing_model.nodes  # noqa: F401  (the ROS environment, before rclpy)

# isort: split

from diagnostic_msgs.msg import DiagnosticArray  # noqa: I100 (after the ROS environment fix)
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import ParameterType, ParameterValue, SetParametersResult
from rcl_interfaces.srv import GetParameters, SetParameters
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from wing_model.nodes import common
from wing_model.nodes.service_call import RETRY_S
from wing_model.paths import config_file

pytestmark = pytest.mark.timeout(120)


class Dropped(Exception):
    """Raised by a service callback: rclpy sends no answer for that request."""


class DroppingGenerator:
    """Node ``kinematics_generator`` answering get/set_parameters except each one's first call."""

    def __init__(self, domain_id: int):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(
            'kinematics_generator', context=self.context, start_parameter_services=False
        )
        self.gets: list[list[str]] = []
        self.sets: list[list[tuple[str, float]]] = []
        self.node.create_service(GetParameters, '~/get_parameters', self._get)
        self.node.create_service(SetParameters, '~/set_parameters', self._set)
        self.odom: list[Odometry] = []
        self.states: list[str] = []
        self.node.create_subscription(Odometry, 'odom', self.odom.append, common.CHAIN_QOS)
        self.node.create_subscription(
            DiagnosticArray, 'mission_state', self._state, common.LATCHED_QOS
        )
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def _get(self, request, response):
        self.gets.append(list(request.names))
        if len(self.gets) == 1:
            raise Dropped
        response.values = [
            ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=0.25)
            for _ in request.names
        ]
        return response

    def _set(self, request, response):
        self.sets.append([(p.name, p.value.double_value) for p in request.parameters])
        if len(self.sets) == 1:
            raise Dropped
        response.results = [SetParametersResult(successful=True) for _ in request.parameters]
        return response

    def _state(self, msg) -> None:
        if msg.status:
            values = {kv.key: kv.value for kv in msg.status[0].values}
            self.states.append(values.get('state', ''))

    def spin_until(self, condition, timeout: float, what: str, proc) -> None:
        def step():
            try:
                self.executor.spin_once(timeout_sec=0.05)
            except Dropped:
                pass  # the request is taken; no answer goes out
            return condition()

        wait(step, timeout, what, proc=proc, poll=0.0)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


def test_the_planner_asks_again_for_answers_the_generator_dropped(tmp_path, ros_env):
    mission = write_mission(tmp_path)
    params = tmp_path / 'planner.yaml'
    params.write_text(
        '/**/mission_planner:\n  ros__parameters:\n'
        f'    mission: {mission}\n    autostart: true\n    report_path: ""\n'
    )
    fake = DroppingGenerator(int(ros_env['ROS_DOMAIN_ID']))
    proc = start(
        node_command('mission_planner', [config_file('mission_planner.yaml'), params]), ros_env
    )
    try:
        fake.spin_until(lambda: fake.odom, 30.0 + 4 * RETRY_S, 'the first chunk odometry', proc)
        assert fake.gets == [['ramp_time'], ['ramp_time']]
        assert len(fake.sets) == 2 and fake.sets[0] == fake.sets[1]
        names = {name for name, _value in fake.sets[0]}
        assert {'frequency', 'roll_amplitude_deg', 'retraction_deg'} <= names
        assert fake.odom[0].header.stamp.sec == 0 and fake.odom[0].header.stamp.nanosec == 0
        assert fake.odom[0].twist.twist.linear.x == pytest.approx(19.1)  # the cruise phase
        fake.spin_until(lambda: 'RUNNING' in fake.states, 10.0, 'mission_state RUNNING', proc)
    finally:
        try:
            out = stop(proc)
        finally:
            fake.close()
    for service in ('get_parameters', 'set_parameters'):
        assert f'no answer from kinematics_generator/{service} within' in out, out
    assert out.count('asking again') == 2 and 'ABORTED' not in out, out


def test_the_mission_client_asks_again_when_start_was_not_answered(ros_env):
    from std_srvs.srv import Trigger
    from wing_model.mission.client import MissionClient

    domain = int(ros_env['ROS_DOMAIN_ID'])
    fake = DroppingGenerator(domain)  # its context and executor; the planner's ~/start below
    starts = []

    def on_start(_request, response):
        starts.append(True)
        if len(starts) == 1:
            raise Dropped
        response.success, response.message = True, 'mission fake started'
        return response

    planner = rclpy.create_node('mission_planner', context=fake.context)
    planner.create_service(Trigger, '~/start', on_start)
    planner.create_service(Trigger, '~/abort', on_start)
    fake.executor.add_node(planner)
    client = MissionClient(domain_id=domain, node_name='retry_watcher')
    try:
        client.start_when_ready()
        fake.spin_until(lambda: client.started, 20.0, 'the start answered', None)
        assert len(starts) == 2
    finally:
        client.shutdown()
        fake.executor.remove_node(planner)
        planner.destroy_node()
        fake.close()
