# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
power_monitor: joint power, wingbeat-cycle mean, energy and a battery model from estimated torques.

Subscribes ``estimated_torques`` and ``odom``; publishes ``joint_power`` (per chunk; also the
generator's lock-step acknowledgement), ``power_summary``, ``battery`` and ``/diagnostics``. See
docs/interfaces.md.

The joint columns are always the blade-element ``tau*qdot``. The ``total`` column (energy counter,
battery) is the vehicle's power: in a chunk whose ``odom`` says air it is the aerial model (paper
eq 26, :func:`wing_model.mission.energy.aerial_phase_power`) at the odom speed, in water (or
without odom) the sum of the joint powers. Odometry pairing is the force estimator's rule: the
latest ``odom`` stamped at or before the chunk; with ``wait_for_odometry`` a chunk is held until an
``odom`` stamped at or after it arrived, so the numbers depend only on message contents. Inputs are
validated (wing_model.interfaces.validation): a chunk that does not decode, lacks six joints x
(positions, velocities, effort) in every point, holds a non-finite value, has non-increasing
``time_from_start`` or a stamp not after the previous chunk's is skipped and counted
(``invalid_inputs``), as are bad ``odom`` and ``joint_states`` messages; chunk stamps also go
through the stamp gate (wing_model.interfaces.stamp_gate: on the generator's grid, within the
in-flight window), and a joint state stamped beyond that window is refused. With ``power_source:
measured`` the states are paired with a chunk by stamp
(:func:`wing_model.power_stream.measured_at`; docs/hardware_interface.md, "Measured power").
"""

from __future__ import annotations

from collections import deque
import math
import sys
import time

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import numpy as np  # noqa: I100 (after the ROS environment fix)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import BatteryState
from wing_model.interfaces import (
    diagnostics,
    joint_state_codec,
    stamp_gate,
    stamped_codec,
    trajectory_codec,
    validation,
)
from wing_model.mission.energy import vehicle_aerial_power
from wing_model.nodes import common, runner
from wing_model.nodes.flow import FlowTimeline, medium_of
from wing_model.nodes.monitor_parameters import AERIAL_PARAMETER_OF, PARAMETERS
from wing_model.power_stream import measured_at, PowerAccumulator

#: Fields every estimated_torques point must hold for all six joints.
REQUIRED = ('positions', 'velocities', 'effort')
#: joint_states reader history: more than the largest window (32 chunks) of the mission's
#: 180-sample chunks can hold, so a burst of measured states is never dropped before the monitor
#: takes it (docs/hardware_interface.md)
STATES_DEPTH = 5000


class PowerMonitor(Node):
    """Integrates joint power per chunk (numbers from message stamps only: deterministic)."""

    def __init__(self):
        super().__init__('power_monitor')
        v = common.declare_all(self, PARAMETERS)
        self._v = v
        self._acc = PowerAccumulator(v['model.power_mode'])
        self._capacity_j = v['battery_capacity'] * 3600.0 * v['battery_voltage']
        self.add_on_set_parameters_callback(
            common.validating_callback(PARAMETERS, self._accept_changes)
        )

        self._power_pub = common.publisher(self, 'joint_power')
        self._summary_pub = common.publisher(self, 'power_summary')
        self._battery_pub = common.publisher(self, 'battery')
        self._diag_pub = common.publisher(self, '/diagnostics')
        common.subscription(self, 'estimated_torques', self._on_torques, raw=True)
        common.subscription(self, 'odom', self._on_odom, raw=True)
        self._wait_odom = bool(v['wait_for_odometry'])
        self._aerial = {kw: v[name] for kw, name in AERIAL_PARAMETER_OF.items()}
        self._aerial_power: dict[float, float] = {}  # speed m/s -> eq 26 total W
        self._odom = FlowTimeline(wait=self._wait_odom)
        self._measured = v['power_source'] == 'measured'
        self._pending: deque = (
            deque()
        )  # chunks waiting for odom and/or joint_states up to their last sample
        self._states: list[
            tuple[int, np.ndarray]
        ] = []  # (stamp ns, (3, 6) position, velocity, effort)
        self._state_names: list[str] | None = None
        self.validator = validation.InputValidator()
        self._gate = stamp_gate.from_argv(
            sys.argv, self.get_namespace()
        )  # chunk stamps: grid and window
        self.validator.set_gate('estimated_torques', self._gate)
        self._sim_time = bool(self.get_parameter('use_sim_time').value)
        self.state_gaps = 0  # chunk samples without a measured state within two sample periods
        if self._measured:
            common.subscription(
                self, 'joint_states', self._on_joint_state, raw=True, depth=STATES_DEPTH
            )

        self._level = None  # the first chunk's level is published at once
        self._message = 'waiting for estimated_torques'
        self._last_input = None
        self._last_stamp = 0
        self.invalid = 0
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(
            v['diagnostics_period'], self._publish_diagnostics, clock=self._steady
        )

    def _accept_changes(self, params) -> str | None:
        for p in params:
            if p.name in self._v:
                self._v[p.name] = p.value
        return None

    # ------------------------------------------------------------------ chunks
    def _reject(self) -> None:
        """
        Count the input the validator just refused and report it.

        (ERROR until the next good chunk).
        """
        self.invalid += 1
        self.get_logger().error(
            f'invalid input ignored: {self.validator.last_problem}', throttle_duration_sec=1.0
        )
        self._set_level(diagnostics.ERROR, f'invalid input: {self.validator.last_problem}')

    def _on_torques(self, raw: bytes) -> None:
        self._last_input = time.monotonic()
        traj, problem = validation.decode_problem(trajectory_codec.decode, raw)
        if problem is None:
            problem = validation.trajectory_problem(
                traj, n_joints=validation.N_JOINTS, required=REQUIRED
            )
        # the stamp must be after the previous accepted chunk's stamp
        if not self.validator.accept(
            'estimated_torques',
            problem,
            None if problem else traj.stamp,
            now_ns=common.sim_now_ns(self, self._sim_time),
        ):
            self._reject()
            return
        self._pending.append(traj)
        self._drain()

    def _state_ahead(self, stamp: int) -> str | None:
        """
        Return why a joint-state stamp is too far ahead (None = it is not).

        Why a joint state stamped ``stamp`` ns is beyond the in-flight window ahead of the clock
        and the last chunk (None = it is not, or no gate): such a state would end every pairing, so
        it is refused.
        """
        if self._gate is None:
            return None
        reference = self._gate.reference_ns(common.sim_now_ns(self, self._sim_time))
        if reference == 0:
            return (
                f'stamp {stamp} ns beyond the planned run ({self._gate.first_bound_ns} ns)'
                if stamp > self._gate.first_bound_ns
                else None
            )
        return self._gate.ahead_problem(stamp, reference)

    def _on_odom(self, raw: bytes) -> None:
        # Same checks as the force estimator: a bad flow condition must never reach the energy
        # counter.
        odom, problem = validation.decode_problem(stamped_codec.decode_odometry, raw)
        problem = problem or validation.odometry_problem(odom)
        if not self.validator.accept('odom', problem, None if problem else odom.stamp):
            self._reject()
            return
        self._odom.add(odom.stamp, medium_of(odom.z), odom.forward_speed)
        self._drain()

    def _flow(self, stamp: int) -> tuple[str, float] | None | bool:
        """
        (medium, speed) of the chunk stamped ``stamp`` ns; False = no odometry known (joint sum).

        None = wait for odometry.
        """
        if self._odom.empty and not self._wait_odom:
            return False
        return self._odom.at(stamp)

    def _total_power(self, flow) -> float | None:
        """
        Vehicle power for a chunk in ``flow``.

        Eq 26 in air (W), None = the sum of the joint powers.
        """
        if not flow or flow[0] != 'air':
            return None
        speed = flow[1]
        if speed not in self._aerial_power:
            if speed <= 0.0:
                self.get_logger().warning(
                    f'odom in air with forward speed {speed:g} m/s: eq 26 needs > 0; '
                    'counting the joint power',
                    throttle_duration_sec=5.0,
                )
                return None
            v = self._v
            self._aerial_power[speed] = float(
                vehicle_aerial_power(
                    speed, v['vehicle.semi_span'], v['vehicle.chord'], **self._aerial
                ).total
            )
        return self._aerial_power[speed]

    def _on_joint_state(self, raw: bytes) -> None:
        msg, problem = validation.decode_problem(joint_state_codec.decode_joint_state, raw)
        if problem is None:
            if self._states and msg.stamp == self._states[-1][0]:
                # a held state re-sent at frozen simulated time (docs/hardware_interface.md)
                return
            problem = validation.joint_state_problem(
                msg,
                expected_names=self._state_names,
                n_joints=validation.N_JOINTS,
                required=('position', 'velocity', 'effort'),
            )
            problem = problem or self._state_ahead(msg.stamp)
        stamp = None if problem else msg.stamp
        if not self.validator.accept('joint_states', problem, stamp):
            self._reject()
            return
        self._state_names = self._state_names or list(msg.name)
        self._states.append(
            (stamp, np.array([msg.position, msg.velocity, msg.effort], dtype=float))
        )
        self._drain()

    def _drain(self) -> None:
        """
        Process pending chunks in order once their odometry is known and, with measured power.

        Once the joint states cover their sample times.
        """
        while self._pending:
            flow = self._flow(self._pending[0].stamp)
            if flow is None:
                return
            if not self._measured:
                self._process(self._pending.popleft(), flow)
                continue
            if not (self._states and self._states[-1][0] >= self._pending[0].times[-1]):
                return
            traj = self._pending.popleft()
            try:
                order = [self._state_names.index(n) for n in traj.joint_names]
            except ValueError:
                self.invalid += 1
                self._set_level(
                    diagnostics.ERROR,
                    f'invalid input: joint_states names {self._state_names} '
                    f'lack some of {traj.joint_names}',
                )
                continue
            t = np.array([s[0] for s in self._states], dtype=np.int64)
            data = np.stack([s[1] for s in self._states])[:, :, order]  # (M, 3, 6)
            period = int(traj.offsets[1] - traj.offsets[0]) if len(traj.offsets) > 1 else 0
            at = measured_at(traj.times, t, data, 2 * period)
            if at.gaps:
                self.state_gaps += at.gaps
                self.get_logger().warning(
                    f'joint_states: {at.gaps} samples of chunk {traj.stamp} ns without a '
                    f'state within two sample periods ({self.state_gaps} so far)',
                    throttle_duration_sec=1.0,
                )
            traj.positions, traj.velocities, traj.effort = at.position, at.velocity, at.effort
            keep = max(int(np.searchsorted(t, traj.times[-1], side='right')) - 1, 0)
            del self._states[:keep]
            self._process(traj, flow)

    def _process(self, traj, flow) -> None:
        chunk = self._acc.add(
            traj.times,
            traj.effort,
            traj.velocities,
            roll=traj.positions[:, 3],
            total_power=self._total_power(flow),
        )
        names = [*traj.joint_names, 'total']
        end_ns = int(traj.times[-1])
        self._last_stamp = end_ns
        self._summary_pub.publish(
            joint_state_codec.encode_joint_state(
                end_ns, names, position=chunk.energy[-1], velocity=chunk.cycle_mean
            )
        )
        self._battery_pub.publish(self._battery(end_ns, chunk))
        # joint_power last: it is the generator's acknowledgement, so everything above is out
        # before
        self._power_pub.publish(
            trajectory_codec.encode(
                traj.stamp, names, traj.offsets, [chunk.energy, chunk.power, None, None]
            )
        )
        total_mean = float(chunk.cycle_mean[-1])
        if total_mean > self._v['power_limit']:
            self._set_level(
                diagnostics.WARN,
                f'cycle-mean power {total_mean:.3f} W above limit {self._v["power_limit"]:g} W',
            )
        else:
            self._set_level(diagnostics.OK, f'cycle-mean power {total_mean:.3f} W')

    def _battery(self, stamp: int, chunk) -> bytes:
        """Serialize the BatteryState at ``stamp`` ns after ``chunk`` (no temperature model)."""
        efficiency = self._v['drivetrain_efficiency']
        used = float(chunk.energy[-1, -1]) / efficiency
        volts = float(self._v['battery_voltage'])
        capacity = float(self._v['battery_capacity'])
        current = -float(chunk.chunk_mean_total) / efficiency / volts
        charge = max(self._capacity_j - used, 0.0) / (3600.0 * volts)
        health = (
            BatteryState.POWER_SUPPLY_HEALTH_GOOD
            if charge > 0
            else BatteryState.POWER_SUPPLY_HEALTH_DEAD
        )
        return stamped_codec.encode_battery(
            stamp,
            (volts, math.nan, current, charge, capacity, capacity, charge / capacity),
            BatteryState.POWER_SUPPLY_STATUS_DISCHARGING,
            health,
            BatteryState.POWER_SUPPLY_TECHNOLOGY_UNKNOWN,
            True,
            location='hull',
        )

    # ------------------------------------------------------------------ diagnostics
    def _set_level(self, level, message) -> None:
        changed = level != self._level
        self._level, self._message = level, message
        if changed:
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        if (
            self._last_input is not None
            and time.monotonic() - self._last_input > self._v['stale_timeout']
            and self._level != diagnostics.ERROR
        ):
            self._level, self._message = (
                diagnostics.ERROR,
                (f'stale: no estimated_torques for more than {self._v["stale_timeout"]:g} s'),
            )
        values = (
            ('energy_used_J', f'{self._acc.total_energy:.6g}'),
            ('cycle_mean_power_W', f'{self._acc.cycle_mean_total:.6g}'),
            ('chunks', self._acc.chunks),
            ('invalid_inputs', self.invalid),
            ('measured_gaps', self.state_gaps),
            ('sim_time_s', f'{self._last_stamp / common.NS_PER_S:.6f}'),
        )
        level = diagnostics.OK if self._level is None else self._level
        self._diag_pub.publish(
            common.diagnostic_array(self, 'power', level, self._message, values, self._last_stamp)
        )


def main(args=None) -> int:
    return runner.run_node(PowerMonitor, args, defaults=__spec__.name)


if __name__ == '__main__':
    raise SystemExit(main())
