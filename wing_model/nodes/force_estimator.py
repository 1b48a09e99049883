# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
force_estimator: fluid loads and motor torques for each setpoint chunk.

(one physics call for the chunks queued together).

Subscribes ``setpoints`` and ``odom``; publishes ``estimated_torques`` (the setpoints plus
``effort`` = motor torque) and the fluid wrenches ``fluid_wrench/left``, ``fluid_wrench/right``
(window means) and ``fluid_wrench/total`` (chunk mean of both wings) and ``/diagnostics``
(``<node>: inputs``). See docs/interfaces.md.

The setpoint chunks already queued when one arrives are taken with it (at most ``MAX_BATCH``) and
evaluated in one vectorised call, each with its own flow along a batch axis: at ``--speed max`` a
call's fixed cost, not its samples, is most of a short chunk's, and the loads are the same bit for
bit. Every chunk still gets its own messages, in order; ``physics_calls`` on /diagnostics counts
the calls.

Hydrodynamics ``model.hydro_model``: ``paper`` (quasi-steady) or ``unsteady``; under ``unsteady``
one :class:`wing_model.physics.IndicialLiftDeficiency` carries the wake state from each chunk of
the setpoint stream to the next (both wings share it: the port wing is the mirrored starboard one,
evaluated in the same batch); a change of medium or a missing chunk starts a new wake.

Input validation (wing_model.interfaces.validation): a ``setpoints`` chunk that does not decode,
lacks six joints x (positions, velocities, accelerations) in every point, holds a non-finite value,
carries joint names other than those of the first accepted chunk, has non-increasing
``time_from_start`` or does not start after the previous accepted chunk's last sample is rejected
whole; an ``odom`` message with a non-finite value or a stamp not after the previous one is
rejected. With the generator's chunking in the node's parameter files (as in every graph), a
``setpoints`` stamp must also pass the stamp gate (wing_model.interfaces.stamp_gate: on the chunk
grid, after the last accepted chunk and at most ``max_chunks_in_flight`` + 2 chunks ahead of it; a
first chunk: 0, or near the node's ``/clock``). An ``odom`` stamped more than that window ahead of
the node's ``/clock`` and of the last accepted chunk gets a (throttled) warning and never becomes
the odom order reference (the real stream after it is still accepted, so chunks keep their own
flow); beyond the planned run as well (the generator's ``duration`` + one chunk, or a day when
unbounded, e.g. a forged 1e6 s) it is refused: it cannot belong to this graph's lock-step and, with
``wait_for_odometry``, would release every held chunk with an older flow. A refused stamp never
becomes the reference. Rejections are counted per topic and kind on /diagnostics (WARN, at once and
every ``DIAGNOSTICS_PERIOD`` s) and never reach the physics or ``estimated_torques``.
"""

from __future__ import annotations

from collections import deque
import sys

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import numpy as np  # noqa: I100 (after the ROS environment fix)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from wing_model.errors import ConfigError
from wing_model.interfaces import (
    diagnostics,
    stamp_gate,
    stamped_codec,
    trajectory_codec,
    validation,
)
from wing_model.nodes import common, intake, runner
from wing_model.nodes.estimator_parameters import PARAMETERS
from wing_model.nodes.flow import FlowTimeline, medium_of
from wing_model.physics import (
    evaluate_wing,
    IndicialLiftDeficiency,
    JointKinematics,
)
from wing_model.physics.body_wrench import window_wrenches

REQUIRED = ('positions', 'velocities', 'accelerations')
#: Wall-clock period of /diagnostics, s (also sent at once after a rejection).
DIAGNOSTICS_PERIOD = 1.0
#: Most setpoint chunks evaluated in one physics call: those already queued behind the one that
#: woke the node join it (one call costs about as much for 8 chunks as for 2 under the paper model)
MAX_BATCH = 16


class ForceEstimator(Node):
    """
    Thin shell over :func:`wing_model.physics.evaluate_wing`.

    Both wings in one vectorised call.
    """

    def __init__(self):
        super().__init__('force_estimator')
        v = common.declare_all(self, PARAMETERS)
        self._v = v
        self._medium = v['medium']
        self._speed = float(v['forward_speed'])
        self._decimation = int(v['wrench_decimation'])
        self._wait_odom = bool(v['wait_for_odometry'])
        self._hydro_model = v['model.hydro_model']
        self.add_on_set_parameters_callback(
            common.validating_callback(PARAMETERS, self._accept_changes)
        )

        self._torque_pub = common.publisher(self, 'estimated_torques')
        self._wrench_pubs = [
            common.publisher(self, 'fluid_wrench/left'),
            common.publisher(self, 'fluid_wrench/right'),
            common.publisher(self, 'fluid_wrench/total'),
        ]
        self._setpoints_sub = common.subscription(self, 'setpoints', self._on_setpoints, raw=True)
        self._odom_sub = common.subscription(self, 'odom', self._on_odom, raw=True)
        self._odom = FlowTimeline(wait=self._wait_odom)
        self._pending: deque[trajectory_codec.Trajectory] = deque()
        self._last_end = None
        self._joint_names: list[str] | None = None  # of the first accepted chunk
        self.validator = validation.InputValidator()
        self._gate = stamp_gate.from_argv(sys.argv, self.get_namespace())
        self.validator.set_gate('setpoints', self._gate)
        #: the wake state of the setpoint stream (None under the quasi-steady ``paper`` model)
        self.lift_deficiency = self._make_lift_deficiency()
        self._wake_medium: str | None = None  # medium of the last chunk (the wake's)
        self._sim_time = bool(self.get_parameter('use_sim_time').value)
        self.chunks = 0
        self.gaps = 0
        self.physics_calls = 0
        self._diag_pub = common.publisher(self, '/diagnostics')
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(DIAGNOSTICS_PERIOD, self._publish_diagnostics, clock=self._steady)
        flow = 'waiting for odom' if self._wait_odom else f'{self._medium} at {self._speed:g} m/s'
        self.get_logger().info(
            f'estimating loads of {v["model.n_elements"]} blade elements per wing '
            f'(retraction model {v["model.retraction_model"]}, hydro model '
            f'{self._hydro_model}); {flow}'
        )

    def _accept_changes(self, params) -> str | None:
        for p in params:
            if p.name == 'medium':
                self._medium = p.value
            elif p.name == 'forward_speed':
                self._speed = float(p.value)
            elif p.name == 'wrench_decimation':
                self._decimation = int(p.value)
        return None

    # ------------------------------------------------------------------ inputs
    def _reject(self, future: bool = False) -> None:
        if future:
            self.get_logger().warning(
                f'future-stamped input ignored: {self.validator.last_problem}',
                throttle_duration_sec=1.0,
            )
        else:
            self.get_logger().error(
                f'invalid input ignored: {self.validator.last_problem}', throttle_duration_sec=1.0
            )
        self._publish_diagnostics()

    def _ahead(self, stamp: int) -> str | None:
        """
        Return why an odom stamp is too far ahead (None = it is not).

        Why an odom stamped ``stamp`` ns is further ahead of the clock and the last accepted chunk
        than the in-flight window (None = it is not).
        """
        if self._gate is None:
            return None
        return self._gate.ahead_problem(
            stamp, self._gate.reference_ns(common.sim_now_ns(self, self._sim_time))
        )

    def _on_odom(self, raw: bytes) -> None:
        self._accept_odom(raw)
        self._drain()

    def _accept_odom(self, raw: bytes) -> None:
        odom, problem = validation.decode_problem(stamped_codec.decode_odometry, raw)
        problem = problem or validation.odometry_problem(odom)
        stamp = None if odom is None else odom.stamp
        ahead = self._ahead(stamp) if problem is None else None
        if ahead and stamp > self._gate.first_bound_ns:
            problem = f'{ahead}, beyond the planned run ({self._gate.first_bound_ns} ns)'
        # ahead of the window but within the run: used for its own time on, never the order
        # reference
        if not self.validator.accept('odom', problem, None if ahead else stamp):
            self._reject(future=ahead is not None)
            return
        if ahead:
            self.get_logger().warning(
                f'future-stamped odom kept for its own time only (not the order '
                f'reference): {ahead}',
                throttle_duration_sec=1.0,
            )
        self._odom.add(stamp, medium_of(odom.z), odom.forward_speed)

    def _on_setpoints(self, raw: bytes) -> None:
        # the chunks queued behind this one join it in one physics call; the odometry queued
        # meanwhile is taken first, so that those chunks are paired as if each had come alone
        for more in (raw, *intake.take_queued(self._setpoints_sub, MAX_BATCH - 1)):
            self._accept_setpoints(more)
        for odom in intake.take_queued(self._odom_sub, MAX_BATCH):
            self._accept_odom(odom)
        self._drain()

    def _accept_setpoints(self, raw: bytes) -> None:
        traj, problem = validation.decode_problem(trajectory_codec.decode, raw)
        if problem is None:
            problem = validation.trajectory_problem(
                traj,
                expected_names=self._joint_names,
                n_joints=validation.N_JOINTS,
                required=REQUIRED,
            )
        first = last = None
        if problem is None:
            first, last = int(traj.times[0]), int(traj.times[-1])
        if not self.validator.accept(
            'setpoints', problem, first, last, now_ns=common.sim_now_ns(self, self._sim_time)
        ):
            self._reject()
            return
        if self._joint_names is None:
            self._joint_names = list(traj.joint_names)
        self._pending.append(traj)

    def _flow(self, stamp: int) -> tuple[str, float] | None:
        """(medium, forward speed) for a chunk stamped ``stamp`` ns, or None to keep waiting."""
        if self._odom.empty and not self._wait_odom:
            return self._medium, self._speed
        return self._odom.at(stamp)

    def _drain(self) -> None:
        while self._pending:
            batch = self._next_batch()
            if not batch:
                return
            self._process(batch)

    def _next_batch(self) -> list[tuple[trajectory_codec.Trajectory, str, float]]:
        """
        Take the pending chunks whose flow is known, oldest first, as one physics call's batch.

        Chunks of one length stack along a batch axis of their own, each with its own flow: the
        loads are the same, bit for bit, as one call per chunk (test_estimator_batching.py).
        Under the unsteady model every call is one chunk, since the wake runs through the stream.
        """
        batch = []
        limit = MAX_BATCH if self.lift_deficiency is None else 1
        while self._pending and len(batch) < limit:
            traj = self._pending[0]
            if batch and len(traj.offsets) != len(batch[0][0].offsets):
                break
            flow = self._flow(traj.stamp)
            if flow is None:
                break
            batch.append((self._pending.popleft(), *flow))
        return batch

    # ------------------------------------------------------------------ physics
    def _track(self, traj: trajectory_codec.Trajectory, medium: str) -> None:
        """Count the chunk, warn of a gap before it and start a new wake where the stream broke."""
        n = len(traj.offsets)
        self.chunks += 1
        gap = (
            self._last_end is not None and traj.stamp - self._last_end[0] > 1.5 * self._last_end[1]
        )
        if gap:
            self.gaps += 1
            self.get_logger().warning(
                f'setpoints gap before stamp {traj.stamp} ns (chunk missing)'
            )
        # the wake carried by the unsteady model belongs to one medium and one unbroken stream:
        # entering the water (or leaving it) or missing a chunk starts a new one
        if self.lift_deficiency is not None and (gap or medium != self._wake_medium):
            self.lift_deficiency.reset()
        self._wake_medium = medium
        step = int(traj.offsets[1] - traj.offsets[0]) if n > 1 else 0
        self._last_end = (int(traj.times[-1]), step or traj.stamp - (self._last_end or (0, 0))[0])

    def _process(self, batch: list[tuple[trajectory_codec.Trajectory, str, float]]) -> None:
        for traj, medium, _ in batch:
            self._track(traj, medium)
        v = self._v
        n = len(batch[0][0].offsets)
        k = len(batch)

        def sides(field):  # k x (T, 6) -> (k, 2, T, 3): [chunk][left, right]
            a = np.stack([getattr(traj, field) for traj, _, _ in batch])
            return a.reshape(k, n, 2, 3).transpose(0, 2, 1, 3)

        def density(medium):
            return v['environment.rho_water'] if medium == 'water' else v['environment.rho_air']

        kin = JointKinematics(sides('positions'), sides('velocities'), sides('accelerations'))
        if k == 1:  # the wings alone as the batch: the unsteady wake's shape, no stacking
            kin = JointKinematics(kin.angle[0], kin.rate[0], kin.accel[0])
            speed, rho = batch[0][2], density(batch[0][1])
        else:  # (k, 1): each chunk's own flow, for both of its wings
            speed = np.array([[s] for _, _, s in batch])
            rho = np.array([[density(m)] for _, m, _ in batch])
        loads = evaluate_wing(
            kin,
            v['vehicle.semi_span'],
            v['vehicle.chord'],
            speed,
            rho,
            cl_max=v['model.cl_max'],
            cd_max=v['model.cd_max'],
            wing_thickness=v['vehicle.wing_thickness'],
            wing_density=v['vehicle.wing_density'],
            n_elements=v['model.n_elements'],
            added_mass=v['added_mass'],
            gyroscopic=v['gyroscopic'],
            retraction_model=v['model.retraction_model'],
            hydro_model=self._hydro_model,
            lift_deficiency=self.lift_deficiency,
        )
        self.physics_calls += 1
        effort = loads.joint_torque.reshape(k, 2, n, 3).transpose(0, 2, 1, 3).reshape(k, n, 6)
        wrenches = [  # per chunk: window forces, moments (2, W, 3), totals (3,)
            w.tolist()
            for w in window_wrenches(
                loads.force_body.reshape(k, 2, n, 3),
                loads.moment_body.reshape(k, 2, n, 3),
                self._decimation,
            )
        ]
        for i, (traj, _, _) in enumerate(batch):
            out = trajectory_codec.encode(
                traj.stamp,
                traj.joint_names,
                traj.offsets,
                [traj.positions, traj.velocities, traj.accelerations, effort[i]],
            )
            self._torque_pub.publish(out)
            self._publish_wrenches(traj, *(w[i] for w in wrenches))

    def _make_lift_deficiency(self) -> IndicialLiftDeficiency | None:
        """
        Return the one wake-state filter of the setpoint stream under ``unsteady`` (else None).

        Its sample period is the generator's, ``1 / sample_rate`` of the chunking in the node's
        parameter files (the stamp gate's); without that chunking ``unsteady`` is a ConfigError.
        """
        if self._hydro_model != 'unsteady':
            return None
        if self._gate is None:
            raise ConfigError(
                f"{self.get_name()}: parameter 'model.hydro_model' = {self._hydro_model!r} needs "
                "the generator's sample_rate: pass the graph's --params-file config/graph.yaml"
            )
        return IndicialLiftDeficiency(sample_period=1.0 / self._gate.sample_rate)

    def _publish_wrenches(self, traj: trajectory_codec.Trajectory, f_win, m_win, f, m) -> None:
        """Publish one chunk's window wrenches per wing and its total (lists, port wing first)."""
        frame = self._v['frame_id']
        windows = len(f_win[0])
        d = len(traj.offsets) // windows
        for side in (0, 1):
            pub = self._wrench_pubs[side]
            for w in range(windows):
                pub.publish(
                    stamped_codec.encode_wrench(
                        int(traj.times[w * d]), frame, f_win[side][w], m_win[side][w]
                    )
                )
        self._wrench_pubs[2].publish(stamped_codec.encode_wrench(traj.stamp, frame, f, m))

    # ------------------------------------------------------------------ diagnostics
    def _publish_diagnostics(self) -> None:
        level, message = diagnostics.OK, f'{self.chunks} chunks estimated'
        if self.validator.total_rejected:
            level, message = diagnostics.WARN, f'{message}; {self.validator.summary()}'
        values = [
            ('chunks', self.chunks),
            ('gaps', self.gaps),
            ('physics_calls', self.physics_calls),
            ('pending', len(self._pending)),
            (
                'stamp_gate',
                'off' if self._gate is None else f'window {self._gate.window}+{self._gate.margin}',
            ),
            *self.validator.diagnostic_values(),
        ]
        stamp = self._last_end[0] if self._last_end is not None else None
        self._diag_pub.publish(
            common.diagnostic_array(self, 'inputs', level, message, values, stamp)
        )


def main(args=None) -> int:
    return runner.run_node(ForceEstimator, args, defaults=__spec__.name)


if __name__ == '__main__':
    raise SystemExit(main())
