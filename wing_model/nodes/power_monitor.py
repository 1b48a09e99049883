"""power_monitor: joint power, wingbeat-cycle mean, energy and a battery model from estimated torques.

Subscribes ``estimated_torques`` and ``odom``; publishes ``joint_power`` (per chunk; also the generator's
lock-step acknowledgement), ``power_summary``, ``battery`` and ``/diagnostics``. See docs/interfaces.md.

The joint columns are always the blade-element ``tau*qdot``. The ``total`` column (energy counter,
battery) is the vehicle's power: in a chunk whose ``odom`` says air it is the aerial model (paper eq 26,
:func:`wing_model.mission.energy.aerial_phase_power`) at the odom speed, in water (or without odom) the
sum of the joint powers. Odometry pairing is the force estimator's rule: the latest ``odom`` stamped at
or before the chunk; with ``wait_for_odometry`` a chunk is held until an ``odom`` stamped at or after it
arrived, so the numbers depend only on message contents.
"""

from __future__ import annotations

import math
import struct
import time
from collections import deque
from types import SimpleNamespace

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import BatteryState, JointState
from trajectory_msgs.msg import JointTrajectory

from wing_model.mission.energy import aerial_phase_power
from wing_model.nodes import common, trajectory_cdr, validation, vehicle_parameters
from wing_model.nodes.common import ParameterSpec as P
from wing_model.nodes.flow import FlowTimeline, medium_of
from wing_model.physics import POWER_MODES
from wing_model.power_stream import PowerAccumulator

LEVEL_NAMES = {DiagnosticStatus.OK: "OK", DiagnosticStatus.WARN: "WARN", DiagnosticStatus.ERROR: "ERROR"}


def _power_mode(value) -> str | None:
    return None if value in POWER_MODES else f"use one of {', '.join(POWER_MODES)}"


POWER_SOURCES = ("commanded", "measured")

PARAMETERS = [
    P("power_source", Parameter.Type.STRING, common.plain_descriptor(
        "'commanded': tau*qdot of estimated_torques; 'measured': velocity and effort of joint_states (the "
        "actuators or mock_actuator) interpolated at the chunk's sample times", read_only=True,
        choices=POWER_SOURCES), lambda v: None if v in POWER_SOURCES else f"use one of {', '.join(POWER_SOURCES)}"),
    P("model.power_mode", Parameter.Type.STRING, common.plain_descriptor(
        "'net': energy is the integral of signed tau*qdot; 'positive': negative joint power is not recovered",
        read_only=True, choices=POWER_MODES), _power_mode),
    P("battery_capacity", Parameter.Type.DOUBLE, common.float_descriptor(
        "Battery capacity, Ah", 0.0, 1000.0, read_only=True), common.positive),
    P("battery_voltage", Parameter.Type.DOUBLE, common.float_descriptor(
        "Battery nominal voltage, V (constant-voltage model)", 0.0, 1000.0, read_only=True), common.positive),
    P("drivetrain_efficiency", Parameter.Type.DOUBLE, common.float_descriptor(
        "Battery energy per joint energy drawn = 1 / efficiency", 0.0, 1.0, read_only=True), common.positive),
    P("power_limit", Parameter.Type.DOUBLE, common.float_descriptor(
        "Diagnostics WARN when the cycle-mean total power exceeds this, W", 0.0, 1.0e6)),
    P("stale_timeout", Parameter.Type.DOUBLE, common.float_descriptor(
        "Diagnostics ERROR when no estimated_torques arrived for this long (wall clock), s", 0.0, 3600.0),
      common.positive),
    P("diagnostics_period", Parameter.Type.DOUBLE, common.float_descriptor(
        "Wall-clock period of /diagnostics, s (also sent at once on a level change)", 0.0, 60.0),
      common.positive),
    P("wait_for_odometry", Parameter.Type.BOOL, common.plain_descriptor(
        "Hold each chunk until an odom stamped >= its stamp arrives; the medium and speed are those of the "
        "latest odom stamped <= the chunk stamp (as the force estimator)", read_only=True)),
]


#: Inputs of the aerial power model (eq 26), from config/guillemot.yaml (key /**).
AERIAL_PARAMETERS = vehicle_parameters.constants(
    "vehicle.mass", "vehicle.semi_span", "vehicle.chord", "vehicle.hull_diameter", "model.k_induced",
    "model.cd_profile", "model.cd_body", "environment.rho_air", "environment.g",
)
PARAMETERS += AERIAL_PARAMETERS


def aerial_constants(values: dict) -> SimpleNamespace:
    """The ``constants`` argument of ``aerial_phase_power`` from the dotted parameter values."""
    sections: dict[str, dict] = {"vehicle": {}, "model": {}, "environment": {}}
    for spec in AERIAL_PARAMETERS:
        section, key = spec.name.split(".")
        sections[section][key] = float(values[spec.name])
    return SimpleNamespace(**{k: SimpleNamespace(**v) for k, v in sections.items()})


class PowerMonitor(Node):
    """Integrates joint power per chunk (numbers from message stamps only: deterministic)."""

    def __init__(self):
        super().__init__("power_monitor")
        v = common.declare_all(self, PARAMETERS)
        self._v = v
        self._acc = PowerAccumulator(v["model.power_mode"])
        self._capacity_j = v["battery_capacity"] * 3600.0 * v["battery_voltage"]
        self.add_on_set_parameters_callback(common.validating_callback(PARAMETERS, self._accept_changes))

        self._power_pub = self.create_publisher(JointTrajectory, "joint_power", common.CHAIN_QOS)
        self._summary_pub = self.create_publisher(JointState, "power_summary", common.STATUS_QOS)
        self._battery_pub = self.create_publisher(BatteryState, "battery", common.STATUS_QOS)
        self._diag_pub = self.create_publisher(DiagnosticArray, "/diagnostics", common.DIAGNOSTICS_QOS)
        self.create_subscription(JointTrajectory, "estimated_torques", self._on_torques, common.CHAIN_QOS,
                                 raw=True)
        self.create_subscription(Odometry, "odom", self._on_odom, common.CHAIN_QOS)
        self._wait_odom = bool(v["wait_for_odometry"])
        self._aerial = aerial_constants(v)
        self._aerial_power: dict[float, float] = {}  # speed m/s -> eq 26 total W
        self._odom = FlowTimeline(wait=self._wait_odom)
        self._last_in_ns = -1  # stamp of the latest accepted estimated_torques chunk
        self._measured = v["power_source"] == "measured"
        self._pending: deque = deque()  # chunks waiting for odom and/or joint_states up to their last sample
        self._states: list[tuple[int, np.ndarray]] = []  # (stamp ns, (3, 6) position, velocity, effort)
        self._state_names: list[str] | None = None
        self.state_check = validation.InputValidator()
        if self._measured:
            from wing_model.nodes.mock_actuator import JOINT_STATES_QOS

            self.create_subscription(JointState, "joint_states", self._on_joint_state, JOINT_STATES_QOS)

        self._level = None  # the first chunk's level is published at once
        self._message = "waiting for estimated_torques"
        self._last_input = None
        self._last_stamp = 0
        self.invalid = 0
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(v["diagnostics_period"], self._publish_diagnostics, clock=self._steady)

    def _accept_changes(self, params) -> str | None:
        for p in params:
            if p.name in self._v:
                self._v[p.name] = p.value
        return None

    # ------------------------------------------------------------------ chunks
    def _on_torques(self, raw: bytes) -> None:
        self._last_input = time.monotonic()
        try:
            traj = trajectory_cdr.decode(raw)
        except (ValueError, struct.error, UnicodeDecodeError) as exc:
            self.invalid += 1
            self._set_level(DiagnosticStatus.ERROR, f"invalid input: undecodable message ({exc})")
            return
        problem = _invalid(traj)
        if problem is None and traj.stamp <= self._last_in_ns:
            problem = f"stamp {traj.stamp} ns is not after the previous chunk's"
        if problem is not None:
            self.invalid += 1
            self.get_logger().error(f"invalid estimated_torques: {problem}; ignored")
            self._set_level(DiagnosticStatus.ERROR, f"invalid input: {problem}")
            return
        self._last_in_ns = traj.stamp
        self._pending.append(traj)
        self._drain()

    def _on_odom(self, msg: Odometry) -> None:
        stamp = common.stamp_ns(msg.header.stamp)
        # Same checks as the force estimator: a bad flow condition must never reach the energy counter.
        if not self.state_check.accept("odom", validation.odometry_problem(msg), stamp):
            self.invalid += 1
            self.get_logger().error(f"invalid odom ignored: {self.state_check.last_problem}",
                                    throttle_duration_sec=1.0)
            self._set_level(DiagnosticStatus.ERROR, f"invalid input: {self.state_check.last_problem}")
            return
        self._odom.add(stamp, medium_of(msg.pose.pose.position.z), msg.twist.twist.linear.x)
        self._drain()

    def _flow(self, stamp: int) -> tuple[str, float] | None | bool:
        """(medium, speed) of the chunk stamped ``stamp`` ns; False = no odometry known (joint sum);
        None = wait for odometry."""
        if self._odom.empty and not self._wait_odom:
            return False
        return self._odom.at(stamp)

    def _total_power(self, flow) -> float | None:
        """Vehicle power for a chunk in ``flow``: eq 26 in air (W), None = the sum of the joint powers."""
        if not flow or flow[0] != "air":
            return None
        speed = flow[1]
        if speed not in self._aerial_power:
            if speed <= 0.0:
                self.get_logger().warning(f"odom in air with forward speed {speed:g} m/s: eq 26 needs > 0; "
                                          "counting the joint power", throttle_duration_sec=5.0)
                return None
            c = self._aerial
            self._aerial_power[speed] = float(aerial_phase_power(speed, c.vehicle.semi_span, c.vehicle.chord,
                                                                 c).total)
        return self._aerial_power[speed]

    def _on_joint_state(self, msg: JointState) -> None:
        stamp = common.stamp_ns(msg.header.stamp)
        if self._states and stamp == self._states[-1][0]:
            return  # a held state re-sent at frozen simulated time (docs/hardware_interface.md)
        problem = validation.joint_state_problem(msg, expected_names=self._state_names, n_joints=6,
                                                 required=("position", "velocity", "effort"))
        if not self.state_check.accept("joint_states", problem, stamp):
            self.invalid += 1
            self.get_logger().error(f"invalid joint_states ignored: {self.state_check.last_problem}",
                                    throttle_duration_sec=1.0)
            self._set_level(DiagnosticStatus.ERROR, f"invalid input: {self.state_check.last_problem}")
            return
        self._state_names = self._state_names or list(msg.name)
        self._states.append((stamp, np.array([msg.position, msg.velocity, msg.effort], dtype=float)))
        self._drain()

    def _drain(self) -> None:
        """Process pending chunks in order once their odometry is known and, with measured power, once the
        joint states cover their sample times."""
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
                self._set_level(DiagnosticStatus.ERROR, f"invalid input: joint_states names {self._state_names} "
                                f"lack some of {traj.joint_names}")
                continue
            t = np.array([s[0] for s in self._states], dtype=float)
            data = np.stack([s[1] for s in self._states])[:, :, order]  # (M, 3, 6)
            at = [np.stack([np.interp(traj.times.astype(float), t, data[:, k, j]) for j in range(len(order))],
                           axis=1) for k in range(3)]
            traj.positions, traj.velocities, traj.effort = at
            keep = max(int(np.searchsorted(t, traj.times[-1], side="right")) - 1, 0)
            del self._states[:keep]
            self._process(traj, flow)

    def _process(self, traj, flow) -> None:
        chunk = self._acc.add(traj.times, traj.effort, traj.velocities, roll=traj.positions[:, 3],
                              total_power=self._total_power(flow))
        names = [*traj.joint_names, "total"]
        end_ns = int(traj.times[-1])
        self._last_stamp = end_ns
        summary = JointState(name=names)
        summary.header.stamp = common.time_msg(end_ns)
        summary.position = chunk.energy[-1].tolist()
        summary.velocity = chunk.cycle_mean.tolist()
        self._summary_pub.publish(summary)
        self._battery_pub.publish(self._battery(end_ns, chunk))
        # joint_power last: it is the generator's acknowledgement, so everything above is out before
        self._power_pub.publish(trajectory_cdr.encode(
            traj.stamp, names, traj.offsets.tolist(), [chunk.energy, chunk.power, None, None]))
        total_mean = float(chunk.cycle_mean[-1])
        if total_mean > self._v["power_limit"]:
            self._set_level(DiagnosticStatus.WARN,
                            f"cycle-mean power {total_mean:.3f} W above limit {self._v['power_limit']:g} W")
        else:
            self._set_level(DiagnosticStatus.OK, f"cycle-mean power {total_mean:.3f} W")

    def _battery(self, stamp: int, chunk) -> BatteryState:
        used = float(chunk.energy[-1, -1]) / self._v["drivetrain_efficiency"]
        volts = float(self._v["battery_voltage"])
        msg = BatteryState()
        msg.header.stamp = common.time_msg(stamp)
        msg.voltage = volts
        msg.current = -float(chunk.chunk_mean_total) / self._v["drivetrain_efficiency"] / volts
        msg.capacity = msg.design_capacity = float(self._v["battery_capacity"])
        msg.charge = max(self._capacity_j - used, 0.0) / (3600.0 * volts)
        msg.percentage = msg.charge / msg.capacity
        msg.power_supply_status = BatteryState.POWER_SUPPLY_STATUS_DISCHARGING
        msg.power_supply_health = (BatteryState.POWER_SUPPLY_HEALTH_GOOD if msg.charge > 0
                                   else BatteryState.POWER_SUPPLY_HEALTH_DEAD)
        msg.power_supply_technology = BatteryState.POWER_SUPPLY_TECHNOLOGY_UNKNOWN
        msg.present = True
        msg.temperature = math.nan  # not modelled
        msg.location = "hull"
        return msg

    # ------------------------------------------------------------------ diagnostics
    def _set_level(self, level, message) -> None:
        changed = level != self._level
        self._level, self._message = level, message
        if changed:
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        if (self._last_input is not None and time.monotonic() - self._last_input > self._v["stale_timeout"]
                and self._level != DiagnosticStatus.ERROR):
            self._level, self._message = DiagnosticStatus.ERROR, (
                f"stale: no estimated_torques for more than {self._v['stale_timeout']:g} s")
        status = DiagnosticStatus(level=DiagnosticStatus.OK if self._level is None else self._level, name=f"{self.get_fully_qualified_name()}: power",
                                  message=self._message, hardware_id="wing_model")
        status.values = [KeyValue(key=k, value=str(x)) for k, x in (
            ("energy_used_J", f"{self._acc.total_energy:.6g}"),
            ("cycle_mean_power_W", f"{self._acc.cycle_mean_total:.6g}"),
            ("chunks", self._acc.chunks), ("invalid_inputs", self.invalid),
            ("sim_time_s", f"{self._last_stamp / common.NS_PER_S:.6f}"))]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = common.time_msg(self._last_stamp)
        self._diag_pub.publish(msg)


def _invalid(traj: trajectory_cdr.Trajectory) -> str | None:
    if len(traj.offsets) == 0:
        return "no points"
    if len(traj.joint_names) != 6:
        return f"{len(traj.joint_names)} joints, expected 6"
    for name in ("positions", "velocities", "effort"):
        a = getattr(traj, name)
        if a is None:
            return f"points lack {name} for every joint"
        if not np.all(np.isfinite(a)):
            return f"non-finite {name}"
    if np.any(np.diff(traj.offsets) <= 0):
        return "time_from_start not increasing"
    return None


def main(args=None) -> int:
    return common.run_node(PowerMonitor, args)


if __name__ == "__main__":
    raise SystemExit(main())
