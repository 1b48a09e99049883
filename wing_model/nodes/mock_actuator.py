# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
mock_actuator: stands in for the wing-actuator driver (contract: docs/hardware_interface.md).

Subscribes ``setpoints`` (trajectory_msgs/JointTrajectory chunks; ``effort``, when present, is the
feed-forward torque: the launcher remaps it to ``estimated_torques``) and ``estop`` (std_msgs/Bool,
latched). Publishes ``joint_states`` (sensor_msgs/JointState: measured position, velocity, effort;
one message per setpoint sample, stamped with the sample time) and ``/diagnostics``. Services
``~/estop`` and ``~/reset`` (std_srvs/Trigger).

Each joint is a :class:`wing_model.actuator.ServoBank` servo. Time comes only from the setpoint
stamps (deterministic, seeded noise). Watchdog (wall clock, since simulated time stops with the
setpoints): after ``setpoint_timeout`` s without a valid chunk the servos hold the last measured
position (or ``safe_pose_deg`` when ``use_safe_pose``), publishing at ``hold_rate`` Hz stamped with
the frozen simulated time (the last sample's), and /diagnostics turns WARN; the hold moves a copy
of the servos, so the next chunk goes on from the state at the frozen time (a stall's wall-clock
length never changes a run). E-stop: the servos track the safe pose on the setpoints' time base
(setpoints are ignored and counted) until ``~/reset`` or ``estop: false``; /diagnostics ERROR.
Setpoint stamps go through the stamp gate (wing_model.interfaces.stamp_gate; the generator's
chunking from this node's parameter files, else from the first chunk with a window of
``FALLBACK_WINDOW``): a chunk off the grid or beyond the in-flight window is refused and counted,
never integrated; a shutdown stops the integration between samples.
"""

from __future__ import annotations

import copy
import sys
import time

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import numpy as np  # noqa: I100 (after the ROS environment fix)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Bool
from std_srvs.srv import Trigger
from wing_model.actuator import Interrupted, Noise, ServoBank, ServoParams
from wing_model.interfaces import (
    diagnostics,
    joint_state_codec,
    stamp_gate,
    trajectory_codec,
    validation,
)
from wing_model.nodes import common, runner
from wing_model.nodes.actuator_parameters import PARAMETERS

#: The in-flight window a gate made from the first chunk assumes (the generator's largest
#: max_chunks_in_flight).
FALLBACK_WINDOW = 32
WAITING, TRACKING, HOLD, ESTOP = 'WAITING', 'TRACKING', 'HOLD', 'ESTOP'
LEVELS = {
    WAITING: diagnostics.OK,
    TRACKING: diagnostics.OK,
    HOLD: diagnostics.WARN,
    ESTOP: diagnostics.ERROR,
}


def _six(values) -> np.ndarray:
    a = np.asarray(list(values), dtype=float)
    return np.concatenate([a, a]) if a.size == 3 else a


class MockActuator(Node):
    """
    Servo models tracking the setpoints.

    Watchdog, e-stop, input validation (see module docstring).
    """

    def __init__(self):
        super().__init__('mock_actuator')
        v = common.declare_all(self, PARAMETERS)
        self._v = v
        self._names = list(v['joint_names'])
        self._params = ServoParams(
            bandwidth_hz=_six(v['bandwidth_hz']),
            damping_ratio=float(v['damping_ratio']),
            max_velocity=_six(v['max_velocity']),
            max_effort=_six(v['max_effort']),
            inertia=_six(v['inertia']),
        )
        self._params.arrays(6)  # validated again as arrays
        self._noise = Noise(
            float(v['noise_position']),
            float(v['noise_velocity']),
            float(v['noise_effort']),
            int(v['seed']),
        )
        self._safe_pose = np.radians(_six(v['safe_pose_deg']))
        self.add_on_set_parameters_callback(
            common.validating_callback(PARAMETERS, self._accept_changes)
        )

        self._state_pub = common.publisher(self, 'joint_states')
        self._diag_pub = common.publisher(self, '/diagnostics')
        common.subscription(
            self, 'setpoints', self._on_setpoints, raw=True
        )  # the launcher remaps it
        common.subscription(self, 'estop', self._on_estop_topic)
        self.create_service(Trigger, '~/estop', self._srv_estop)
        self.create_service(Trigger, '~/reset', self._srv_reset)

        self.validator = validation.InputValidator()
        # setpoint stamps on the generator's chunk grid, at most its in-flight window ahead (the
        # chunking from the generator's entry of this node's parameter files; without it, from the
        # first chunk)
        self._gate = stamp_gate.from_argv(sys.argv, self.get_namespace())
        self.validator.set_gate('setpoints', self._gate)
        self._sim_time = bool(self.get_parameter('use_sim_time').value)
        self.bank: ServoBank | None = None
        self._held: ServoBank | None = None  # the watchdog hold's servos (a copy: see _hold_step)
        self.state = WAITING
        self._reason = 'waiting for setpoints'
        self._dt = None  # s between setpoint samples (from the first chunk)
        self._target = None  # (6,) rad held in HOLD / ESTOP
        self._last_chunk_wall = None
        self._last_hold_wall = 0.0
        self.counts = {
            'chunks': 0,
            'samples': 0,
            'late_samples': 0,
            'ignored_in_estop': 0,
            'timeouts': 0,
        }
        self._saturated = np.zeros((2, 6), dtype=int)  # effort, velocity samples at the limit
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.005, self._watchdog, clock=self._steady)
        self._diag_timer = self.create_timer(
            v['diagnostics_period'], self._publish_diagnostics, clock=self._steady
        )

    def _accept_changes(self, params) -> str | None:
        for p in params:
            if p.name == 'safe_pose_deg':
                self._safe_pose = np.radians(_six(p.value))
            if p.name in self._v:
                self._v[p.name] = p.value
            if p.name == 'diagnostics_period':
                self._diag_timer.cancel()
                self._diag_timer = self.create_timer(
                    float(p.value), self._publish_diagnostics, clock=self._steady
                )
        return None

    # ------------------------------------------------------------------ setpoints
    def _on_setpoints(self, raw: bytes) -> None:
        traj, problem = validation.decode_problem(trajectory_codec.decode, raw)
        if problem is None:
            problem = validation.trajectory_problem(traj, expected_names=self._names)
        first = last = None
        if problem is None:
            first, last = int(traj.times[0]), int(traj.times[-1])
            if self._gate is None:
                self._fallback_gate(traj)
        if not self.validator.accept(
            'setpoints', problem, first, last, now_ns=common.sim_now_ns(self, self._sim_time)
        ):
            self.get_logger().error(
                f'invalid setpoints ignored: {self.validator.last_problem}',
                throttle_duration_sec=1.0,
            )
            self._publish_diagnostics()
            return
        self._last_chunk_wall = time.monotonic()
        times = traj.times / common.NS_PER_S
        if self.bank is None:
            self._dt = float(np.diff(times)[0]) if len(times) > 1 else 1.0 / self._v['hold_rate']
            delay_samples = round(self._v['delay'] / self._dt)
            self.bank = ServoBank(6, self._params, delay_samples=delay_samples, noise=self._noise)
        keep = times > self.bank.time if self.bank.time is not None else np.ones(len(times), bool)
        self.counts['late_samples'] += int(np.count_nonzero(~keep))
        if not np.any(keep):
            return
        self.counts['chunks'] += 1
        self.counts['samples'] += int(np.count_nonzero(keep))
        if self.state == ESTOP:
            self.counts['ignored_in_estop'] += 1
            measured = self.bank.hold(times[keep], self._target)
        else:
            if self.state != TRACKING:
                self._held = (
                    None  # the hold's copy is dropped: tracking goes on from the frozen state
                )
                self._set_state(TRACKING, 'tracking setpoints')

            def sel(a):
                return None if a is None else a[keep]

            try:
                measured = self.bank.step(
                    times[keep],
                    traj.positions[keep],
                    sel(traj.velocities),
                    sel(traj.accelerations),
                    sel(traj.effort),
                    stop=self._stopping,
                )
            except Interrupted:
                return  # shutting down: SIGINT/SIGTERM end the node now, not after the chunk
        self._saturated += np.stack([measured.effort_saturated, measured.velocity_saturated])
        self._publish_states(traj.times[keep], measured)

    def _stopping(self) -> bool:
        return not self.context.ok()

    def _fallback_gate(self, traj) -> None:
        """
        Without the generator's chunking in the parameter files.

        A gate with the first chunk's sample rate and size and the largest in-flight window, so one
        far-off stamp is refused, never integrated.
        """
        n = len(traj.times)
        if n < 2:
            return
        rate = common.NS_PER_S * (n - 1) / float(traj.times[-1] - traj.times[0])
        self._gate = stamp_gate.StampGate.from_chunking(rate, n, FALLBACK_WINDOW)
        self.validator.set_gate('setpoints', self._gate)

    def _publish_states(self, times_ns, measured) -> None:
        for data in joint_state_codec.encode_joint_states(
            times_ns, self._names, measured.position, measured.velocity, measured.effort
        ):
            self._state_pub.publish(data)

    # ------------------------------------------------------------------ watchdog, e-stop
    def _hold_target(self) -> np.ndarray:
        if self._v['use_safe_pose'] or self.bank is None:
            return self._safe_pose.copy()
        return self.bank.q.copy()

    def _watchdog(self) -> None:
        now = time.monotonic()
        if (
            self.state == TRACKING
            and self._last_chunk_wall is not None
            and now - self._last_chunk_wall > self._v['setpoint_timeout']
        ):
            self.counts['timeouts'] += 1
            self._target = self._hold_target()
            self._held = copy.deepcopy(self.bank) if self.bank is not None else None
            self._set_state(
                HOLD,
                f'no setpoints for more than {self._v["setpoint_timeout"]:g} s: holding '
                f'{np.degrees(self._target).round(2).tolist()} deg',
            )
        if (
            self.state in (HOLD, ESTOP)
            and self.bank is not None
            and self._last_chunk_wall is not None
        ):
            idle = now - max(self._last_chunk_wall, self._last_hold_wall)
            if (
                idle >= 1.0 / self._v['hold_rate']
                and now - self._last_chunk_wall > self._v['setpoint_timeout']
            ):
                self._hold_step(now)

    def _hold_step(self, now: float) -> None:
        """
        Advance the held servos and publish the newest sample.

        Advance the held servos by the wall time since the last output and publish the newest
        sample. Simulated time is frozen while no setpoints arrive (as /clock is), so the sample is
        stamped with the last setpoint sample time, like a ros2_control broadcaster stamping with a
        stopped clock. A watchdog hold moves a copy of the servos (``_held``): no simulated time
        passes, so the next chunk continues from the state at the frozen time and the run does not
        depend on how long (wall time) the stream stalled. An e-stop moves the servos themselves
        (it acts on the setpoints' time base).
        """
        elapsed = now - max(self._last_chunk_wall, self._last_hold_wall)
        n = int(min(max(round(elapsed / self._dt), 1), 1000))
        bank = self._held if self.state == HOLD and self._held is not None else self.bank
        frozen = bank.time
        measured = bank.hold(frozen + self._dt * np.arange(1, n + 1), self._target)
        bank.time = frozen
        self._last_hold_wall = now
        last = type(measured)(
            *(a[-1:] for a in (measured.position, measured.velocity, measured.effort)),
            measured.effort_saturated,
            measured.velocity_saturated,
        )
        self._publish_states([common.seconds_to_ns(frozen)], last)

    def engage_estop(self, source: str) -> None:
        if self.state == ESTOP:
            return
        self._target = self._hold_target()
        self._held = (
            None  # the e-stop moves the servos themselves, from the state at the frozen time
        )
        self._set_state(
            ESTOP, f'e-stop ({source}): holding {np.degrees(self._target).round(2).tolist()} deg'
        )
        if self.bank is not None and self.bank.time is not None:
            self._last_hold_wall = 0.0
            self._hold_step(time.monotonic())

    def release_estop(self, source: str) -> bool:
        if self.state != ESTOP:
            return False
        self._set_state(HOLD, f'e-stop released ({source}): holding until setpoints arrive')
        self._last_chunk_wall = self._last_chunk_wall or time.monotonic()
        return True

    def _on_estop_topic(self, msg: Bool) -> None:
        if msg.data:
            self.engage_estop('estop topic')
        else:
            self.release_estop('estop topic')

    def _srv_estop(self, _request, response):
        self.engage_estop('~/estop service')
        response.success, response.message = True, self._reason
        return response

    def _srv_reset(self, _request, response):
        released = self.release_estop('~/reset service')
        response.success = released
        response.message = self._reason if released else f'not in e-stop (state {self.state})'
        return response

    # ------------------------------------------------------------------ diagnostics
    def _set_state(self, state: str, reason: str) -> None:
        self.state, self._reason = state, reason
        if state == ESTOP:  # one call site per severity (rclpy caches it per call site)
            self.get_logger().error(reason)
        elif state == HOLD:
            self.get_logger().warning(reason)
        else:
            self.get_logger().info(reason)
        self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        level = LEVELS[self.state]
        message = self._reason
        if self.validator.total_rejected:
            message += '; ' + self.validator.summary()
            level = max(level, diagnostics.WARN)
        values = [
            ('state', self.state),
            *((k, str(n)) for k, n in self.counts.items()),
            *self.validator.diagnostic_values(),
        ]
        values += [
            (f'{kind}_saturated/{name}', str(int(n)))
            for kind, row in zip(('effort', 'velocity'), self._saturated, strict=True)
            for name, n in zip(self._names, row, strict=True)
        ]
        if self.bank is not None and self.bank.time is not None:
            values.append(('sim_time_s', f'{self.bank.time:.6f}'))
        if self._last_chunk_wall is not None:
            values.append(('setpoint_age_s', f'{time.monotonic() - self._last_chunk_wall:.3f}'))
        stamp = (
            common.seconds_to_ns(self.bank.time)
            if self.bank is not None and self.bank.time is not None
            else None
        )
        self._diag_pub.publish(
            common.diagnostic_array(self, 'actuator', level, message, values, stamp)
        )


def main(args=None) -> int:
    return runner.run_node(MockActuator, args, defaults=__spec__.name)


if __name__ == '__main__':
    raise SystemExit(main())
