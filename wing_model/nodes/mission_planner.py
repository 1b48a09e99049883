# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
mission_planner: runs a mission (config/missions/*.yaml) as a state machine on simulated time.

A thin shell over :class:`wing_model.mission.state_machine.MissionStateMachine`. At the start it
reads the generator's ``ramp_time`` (get_parameters), which decides where gait changes are placed
around phase boundaries (``ramp_placement``: the ramp falls where it does not distort the per-phase
energy). For each chunk *k* it sets the generator's gait parameters (asynchronously, only when they
change) and then publishes ``odom`` stamped ``t_k`` with the phase's forward speed and altitude
(negative under water), which lets the generator produce, and the force estimator process, chunk
*k*. The power monitor's ``joint_power`` messages acknowledge chunks and carry the energy counter
(read from the raw CDR bytes: only the stamp and the last point's total are needed); an
acknowledgement whose stamp fails the stamp gate (wing_model.interfaces.stamp_gate: off the chunk
grid, not after the last accepted one, beyond the in-flight window) is refused and logged, never
counted as a chunk's energy. ``battery`` gives the state of charge; ``/diagnostics`` statuses of an
actuator driver (name ending in ``actuator_status_suffix``) at ERROR or STALE, or silent for
``actuator_timeout``, abort the mission, and so does the generator's own status (``<generator>:
generator``) at ERROR: the lock-step stalled (its message is the abort reason).

Publishes ``mission_state`` (latched), ``mission_events`` and ``mission_report`` (latched JSON);
offers ``~/start`` and ``~/abort`` (std_srvs/Trigger). See docs/mission_planner.md and
docs/interfaces.md.
"""

from __future__ import annotations

from collections import deque
import json
import math
from pathlib import Path
import time

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from diagnostic_msgs.msg import DiagnosticArray  # noqa: I100 (after the ROS environment fix)
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import String
from std_srvs.srv import Trigger
from wing_model.errors import ConfigError
from wing_model.interfaces import (
    diagnostics,
    stamp_gate,
    stamped_codec,
    trajectory_codec,
    validation,
)
from wing_model.interfaces.parameter_files import fully_qualified_name
from wing_model.mission.model import load_mission
from wing_model.mission.state_machine import (
    ChunkCommand,
    Event,
    GaitCommand,
    MissionStateMachine,
    State,
)
from wing_model.nodes import common, runner
from wing_model.nodes.generator_link import GeneratorLink

# CHUNKING: re-exported
from wing_model.nodes.planner_parameters import CHUNKING, declare, PARAMETERS  # noqa: F401

#: mission_state and mission_report: the latest value for late joiners (latched; wing-model
#: mission's watcher subscribes with it). The topics and their profiles:
#: wing_model.interfaces.topics.
LATCHED_QOS = common.LATCHED_QOS
LEVELS = {
    State.IDLE: diagnostics.OK,
    State.RUNNING: diagnostics.OK,
    State.COMPLETE: diagnostics.OK,
    State.ABORTED: diagnostics.ERROR,
}
ODOM_FRAME, BODY_FRAME = 'odom', 'base_link_frd'
TICK_S = 0.1  # wall period of the planner's timer
STATE_PERIOD_S = 0.2  # wall period of mission_state while nothing changes


class MissionPlanner(Node):
    """Drives the graph chunk by chunk from a mission file."""

    def __init__(self):
        super().__init__('mission_planner')
        self.exit_code = 0
        v = declare(self)
        self._v = v
        self.mission = load_mission(v['mission'])
        dt = v['samples_per_message'] / v['sample_rate']
        self.sm = MissionStateMachine(
            self.mission.phases,
            dt,
            max_chunks_in_flight=v['max_chunks_in_flight'],
            battery_reserve=v['battery_reserve'],
            stale_timeout=v['stale_timeout'],
            safe_retraction=math.radians(v['safe_retraction_deg']),
            mission_name=self.mission.name,
            actuator_timeout=v['actuator_timeout'],
        )
        self.add_on_set_parameters_callback(
            common.validating_callback(PARAMETERS, self._accept_changes)
        )
        self.validator = validation.InputValidator()
        self.validator.set_gate(
            'joint_power',
            stamp_gate.StampGate.from_chunking(
                v['sample_rate'],
                v['samples_per_message'],
                v['max_chunks_in_flight'],
                duration=self.sm.total_duration,
            ),
        )
        self._generator_status = (
            f'{fully_qualified_name(v["generator_node"], self.get_namespace())}: generator'
        )

        self._odom_pub = common.publisher(self, 'odom')
        # the 85 odometry values, refilled per chunk and published as CDR bytes (stamped_codec):
        # building an Odometry costs ~75 us of Python each time
        self._odom_values = np.zeros(stamped_codec.ODOMETRY_VALUES)
        self._odom_values[stamped_codec.ODOMETRY_QW] = 1.0
        self._state_pub = common.publisher(self, 'mission_state')
        self._events_pub = common.publisher(self, 'mission_events')
        self._report_pub = common.publisher(self, 'mission_report')
        common.subscription(self, 'joint_power', self._on_power, raw=True)
        common.subscription(self, 'battery', self._on_battery, raw=True)
        common.subscription(self, '/diagnostics', self._on_diagnostics)
        self.create_service(Trigger, '~/start', self._srv_start)
        self.create_service(Trigger, '~/abort', self._srv_abort)
        self._generator = GeneratorLink(self, v['generator_node'])
        self._starting = (
            False  # get_parameters(ramp_time) in flight before the state machine starts
        )

        self._queue: deque[ChunkCommand] = (
            deque()
        )  # issued by the state machine, odom not yet sent
        self._gait_sent: GaitCommand | None = None  # gait the generator confirmed
        self._gait_request: GaitCommand | None = None  # set_parameters in flight
        self._reported = False
        self._last_state_publish = -1.0
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        # 0.1 s (wall): autostart, the stale/actuator watchdogs (seconds) and the 0.2 s
        # mission_state; a 0.01 s timer woke the node ~15,000 times per mission for nothing (issue
        # 15)
        self.create_timer(TICK_S, self._tick, clock=self._steady)
        self._publish_state()
        self.get_logger().info(
            f'mission {self.mission.name}: {len(self.sm.plan)} phases, '
            f'{self.sm.total_chunks} chunks of '
            f'{dt:g} s = {self.sm.total_duration:g} s simulated; autostart {v["autostart"]}'
        )

    def _accept_changes(self, params) -> str | None:
        for p in params:
            if p.name == 'battery_reserve':
                self.sm.battery_reserve = float(p.value)
            elif p.name == 'stale_timeout':
                self.sm.stale_timeout = float(p.value)
            elif p.name == 'safe_retraction_deg':
                self.sm.safe_retraction = math.radians(p.value)
            elif p.name == 'actuator_timeout':
                self.sm.actuator_timeout = float(p.value)
            if p.name in self._v:
                self._v[p.name] = p.value
        return None

    # ------------------------------------------------------------------ services
    def _srv_start(self, _request, response):
        if self.sm.state is not State.IDLE or self._starting:
            state = 'starting' if self.sm.state is State.IDLE else self.sm.state.value
            response.success, response.message = False, f'mission is {state}, not IDLE'
        elif not self._generator.ready():
            response.success, response.message = (
                False,
                'kinematics generator parameter service not available',
            )
        else:
            self._start()
            run = f' (run {self._v["run_id"]})' if self._v['run_id'] else ''
            response.success, response.message = True, f'mission {self.mission.name} started{run}'
        return response

    def _srv_abort(self, _request, response):
        if self.sm.finished:
            response.success, response.message = False, f'mission already {self.sm.state.value}'
        else:
            self._handle(self.sm.abort('abort requested on ~/abort'))
            response.success, response.message = True, 'mission aborted'
        return response

    # ------------------------------------------------------------------ flow
    def _start(self) -> None:
        """
        Read the generator's ramp_time, then start the state machine.

        (gait placement depends on it).
        """
        self._starting = True
        self._generator.read_ramp_time(self._on_ramp_time, self._start_failed)

    def _start_failed(self, reason: str) -> None:
        self._starting = False
        if self.sm.state is State.IDLE:  # not aborted meanwhile
            self._handle(self.sm.abort(reason))

    def _on_ramp_time(self, ramp_time: float) -> None:
        self._starting = False
        if self.sm.state is not State.IDLE:  # aborted meanwhile
            return
        self.sm.ramp_time = ramp_time
        self.get_logger().info(
            f'generator ramp_time {ramp_time:g} s: gait changes placed '
            f'{self.sm.lead_chunks} chunk(s) ahead where the ramp belongs before a boundary'
        )
        self._handle(self.sm.start(time.monotonic()))
        self._pump()

    def _tick(self) -> None:
        if (
            self.sm.state is State.IDLE
            and not self._starting
            and self._v['autostart']
            and self._generator.ready()
        ):
            self._start()
        self._generator.poll()
        self._handle(self.sm.check_stale(time.monotonic()))
        now = time.monotonic()
        # progress for watchers; transitions publish at once
        if now - self._last_state_publish > STATE_PERIOD_S - TICK_S / 2:
            self._publish_state()

    def _on_power(self, raw: bytes) -> None:
        traj, problem = validation.decode_problem(trajectory_codec.decode, raw)
        if problem is None:
            problem = validation.trajectory_problem(traj, required=('positions',))
        now = self.get_clock().now().nanoseconds
        if not self.validator.accept(
            'joint_power',
            problem,
            None if problem else traj.stamp,
            now_ns=now if now > 0 and self.get_parameter('use_sim_time').value else None,
        ):
            self.get_logger().error(
                f'invalid input ignored: {self.validator.last_problem}', throttle_duration_sec=5.0
            )
            return
        names = traj.joint_names
        column = names.index('total') if 'total' in names else len(names) - 1
        energy = float(traj.positions[-1, column])
        self._handle(self.sm.on_power(traj.stamp / common.NS_PER_S, energy, time.monotonic()))
        self._pump()

    def _on_battery(self, raw: bytes) -> None:
        battery, problem = validation.decode_problem(stamped_codec.decode_battery, raw)
        if problem is not None:
            self.get_logger().error(f'battery ignored: {problem}', throttle_duration_sec=5.0)
            return
        stamp, values = battery
        if math.isfinite(values['percentage']):
            self._handle(self.sm.on_battery(values['percentage'], stamp / common.NS_PER_S))

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        suffix = self._v['actuator_status_suffix']
        now = time.monotonic()
        for status in msg.status:
            if (
                status.name == self._generator_status
                and diagnostics.level_of(status.level) >= diagnostics.ERROR
                and self.sm.state is State.RUNNING
            ):
                self._handle(
                    self.sm.abort(
                        f'kinematics generator reports ERROR: {status.message} '
                        f'at t={self.sm.sim_time:.3f} s'
                    )
                )
            elif status.name.endswith(suffix):
                self._handle(
                    self.sm.on_actuator_status(
                        status.name, diagnostics.level_of(status.level), status.message, now
                    )
                )

    def _pump(self) -> None:
        """
        Take the chunks the state machine allows and send them in order.

        (gait first when it changes).
        """
        commands, events = self.sm.next_commands()
        self._queue.extend(commands)
        self._handle(events)
        self._send_queue()

    def _send_queue(self) -> None:
        while self._queue and self._gait_request is None and self.sm.state is State.RUNNING:
            cmd = self._queue[0]
            if cmd.gait != self._gait_sent:
                self._request_gait(cmd.gait)
                return
            self._queue.popleft()
            self._odom_pub.publish(self._odom(cmd))

    def _request_gait(self, gait: GaitCommand) -> None:
        self._gait_request = gait
        self._generator.set_gait(
            gait.as_parameters(),
            lambda refused, g=gait: self._on_gait_set(g, refused),
            self._gait_failed,
        )

    def _gait_failed(self, reason: str) -> None:
        self._gait_request = None
        if not self.sm.finished:
            self._handle(self.sm.abort(reason))

    def _on_gait_set(self, gait: GaitCommand, refused: list[str]) -> None:
        self._gait_request = None
        if self.sm.finished:
            return
        if refused:
            self._handle(self.sm.abort(f'the generator refused the gait: {refused[0]}'))
            return
        self._gait_sent = gait
        self._send_queue()

    def _odom(self, cmd: ChunkCommand) -> bytes:
        values = self._odom_values
        values[stamped_codec.ODOMETRY_X] = float(cmd.distance)
        if cmd.medium == 'water':
            depth = cmd.depth if cmd.depth else self._v['surface_depth']
            values[stamped_codec.ODOMETRY_Z] = -float(depth)
        else:
            values[stamped_codec.ODOMETRY_Z] = float(self._v['air_altitude'])
        values[stamped_codec.ODOMETRY_VX] = float(cmd.speed)
        ns = common.seconds_to_ns(cmd.stamp)
        return stamped_codec.encode_odometry(ns, ODOM_FRAME, BODY_FRAME, values)

    # ------------------------------------------------------------------ outputs
    def _handle(self, events: list[Event]) -> None:
        for event in events:
            self._publish_event(event)
            if event.kind == 'aborted':
                self.get_logger().error(event.text)
                self._queue.clear()
                self._hold()
            else:
                self.get_logger().info(event.text)
        if events:
            self._publish_state()
        if self.sm.finished and not self._reported:
            self._finish()

    def _hold(self) -> None:
        """
        Safe hold on abort: no flapping, safe retraction.

        (no odom follows, so the generator stops).
        """
        self._generator.hold(self.sm.safe_gait.as_parameters())

    def _finish(self) -> None:
        self._reported = True
        report = self.sm.report()
        report['source'] = self.mission.source
        report['run_id'] = self._v['run_id']
        text = json.dumps(report, indent=2)
        self._report_pub.publish(String(data=text))
        path = self._v['report_path']
        if path:
            try:
                Path(path).parent.mkdir(parents=True, exist_ok=True)
                Path(path).write_text(text + '\n', encoding='utf-8')
            except OSError as exc:
                self.get_logger().error(f'cannot write report_path {path!r}: {exc}')
        self.get_logger().info(
            f'mission {self.sm.state.value}: total energy {report["total_energy_J"]:.6g} J '
            f'over {report["total_duration_s"]:.6g} s'
        )

    def _publish_state(self) -> None:
        self._last_state_publish = time.monotonic()
        sm = self.sm
        phase = sm.phase
        values = {
            'state': sm.state.value,
            'mission': self.mission.name,
            'phase': phase.name,
            'phase_index': str(sm.phase_index),
            'phase_count': str(len(sm.plan)),
            'medium': phase.medium,
            'progress': f'{sm.progress:.6f}',
            'sim_time': f'{sm.sim_time:.6f}',
            'total_duration': f'{sm.total_duration:.6f}',
            'reason': sm.abort_reason or '',
            'run_id': self._v['run_id'],
        }
        message = sm.state.value if sm.abort_reason is None else sm.abort_reason
        self._state_pub.publish(
            common.diagnostic_array(
                self,
                'mission',
                LEVELS[sm.state],
                message,
                values.items(),
                common.seconds_to_ns(sm.sim_time),
            )
        )

    def _publish_event(self, event: Event) -> None:
        values = {
            'kind': event.kind,
            'phase': event.phase_name,
            'phase_index': str(event.phase_index),
            'sim_time': f'{event.sim_time:.6f}',
        }
        level = diagnostics.ERROR if event.kind == 'aborted' else diagnostics.OK
        self._events_pub.publish(
            common.diagnostic_array(
                self,
                'event',
                level,
                event.text,
                values.items(),
                common.seconds_to_ns(event.sim_time),
            )
        )


def _make() -> MissionPlanner:
    try:
        return MissionPlanner()
    except ConfigError:
        raise
    except ValueError as exc:  # state machine refused the numbers
        raise ConfigError(f'mission_planner: {exc}') from None


def main(args=None) -> int:
    return runner.run_node(_make, args, defaults=__spec__.name)


if __name__ == '__main__':
    raise SystemExit(main())
