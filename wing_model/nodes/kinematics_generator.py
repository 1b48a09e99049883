# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
kinematics_generator: owns simulated time; streams wing joint setpoints from the harmonic gait.

Publishes ``/clock`` (the stamp of the chunk that follows it, before chunk 0 and then at most
``clock_rate`` times per wall second, and the end time after the last chunk) and ``setpoints``
(trajectory_msgs/JointTrajectory, one chunk of ``samples_per_message`` samples per message) and
subscribes to ``joint_power`` (the power monitor's
per-chunk output, the lock-step acknowledgement), ``odom`` and ``estop`` (std_msgs/Bool, latched).
See docs/interfaces.md.

E-stop: on ``estop: true`` the generator stops producing motion at once: from the next chunk on it
streams the safe gait :data:`SAFE_GAIT` (frequency 0, zero amplitudes and retraction: wings level
and unswept, held still; the mock actuator's default ``safe_pose_deg``), keeping simulated time and
the lock-step running so the graph shows the power of the hold. Gait parameter changes are stored
but not applied while stopped; ``estop: false`` ramps from the hold to the commanded gait over
``ramp_time``.

Inputs are validated (wing_model.interfaces.validation): an ``odom`` with a non-finite value or a
stamp not after the previous one, or a ``joint_power`` acknowledgement that does not decode or
whose stamp is off the chunk grid (wing_model.interfaces.stamp_gate), is rejected and counted. An
on-grid acknowledgement of a chunk not in flight (a transient-local replay, a repeat, a chunk not
yet produced) is ignored and counted. ``/diagnostics`` (``<node>: generator``, every
``DIAGNOSTICS_PERIOD`` s wall clock and at once on a change) reports state, chunk counters, dropped
chunks, e-stops and rejections; it is ERROR ("lock-step stalled ...": the oldest unacknowledged
chunk and for how long) while chunks are in flight and no acknowledgement has made progress for
``stall_timeout`` wall seconds (before the first acknowledgement ``STARTUP_STALL_FACTOR`` times
that: discovery and the chain's first chunk take seconds on a loaded machine), and OK again once
one does.

``duration`` > 0 produces ``max(1, ceil(duration * sample_rate / samples_per_message))`` chunks:
any positive duration ends the run, after at least one chunk.
"""

from __future__ import annotations

import math
import time

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import numpy as np  # noqa: I100 (after the ROS environment fix)
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import Bool
from wing_model.gait import GaitTarget, StreamingGait
from wing_model.interfaces import (
    diagnostics,
    stamp_gate,
    stamped_codec,
    trajectory_codec,
    validation,
)
from wing_model.nodes import common, runner
from wing_model.nodes.generator_parameters import GAIT_PARAMETERS, PARAMETERS

#: Streamed while e-stopped: no flapping, wings level and unswept (rad, Hz).
SAFE_GAIT = GaitTarget(
    frequency=0.0, roll_amplitude=0.0, pitch_amplitude=0.0, phase=0.0, retraction=0.0
)
#: Wall-clock period of /diagnostics, s.
DIAGNOSTICS_PERIOD = 1.0
#: Before the first acknowledgement a stall is reported after this many times ``stall_timeout``.
STARTUP_STALL_FACTOR = 3.0
#: Wall seconds to wait for ``wait_for_subscribers`` before starting without them.
SUBSCRIBER_TIMEOUT = 60.0


class KinematicsGenerator(Node):
    """Streams the harmonic gait in acknowledged chunks on simulated time."""

    def __init__(self):
        super().__init__('kinematics_generator')
        self.exit_code = 0
        self.done = Future()
        v = common.declare_all(self, PARAMETERS)
        self._names = list(v['joint_names'])
        self._n = int(v['samples_per_message'])
        self._fs = float(v['sample_rate'])
        self._gait_values = {k: float(v[k]) for k in GAIT_PARAMETERS}
        self._gait = StreamingGait(self._target(), self._fs, float(v['ramp_time']))
        self._window = int(v['max_chunks_in_flight'])
        self._speed = float(v['speed_factor'])
        self._wait_odom = bool(v['wait_for_odometry'])
        self._exit_when_done = bool(v['exit_when_done'])
        self._wait_names = {name for name in v['wait_for_subscribers'] if name}
        self._wait_deadline = time.monotonic() + SUBSCRIBER_TIMEOUT
        duration = float(v['duration'])
        self._last_chunk = (
            max(1, math.ceil(duration * self._fs / self._n - 1e-9)) if duration > 0 else None
        )
        self._stall_timeout = float(v['stall_timeout'])
        self._gate = stamp_gate.StampGate.from_chunking(self._fs, self._n, self._window)
        self._gait_dirty = False
        self.add_on_set_parameters_callback(
            common.validating_callback(PARAMETERS, self._accept_changes)
        )

        self._clock_pub = common.publisher(self, '/clock')
        self._clock_msg = ClockMsg()  # refilled per chunk: building one costs more than publishing
        # /clock at most clock_rate times per wall second (as `ros2 bag play --clock` does): at
        # --speed max one per chunk woke every sim-time node for ~10 % of a mission's CPU
        self._clock_period = 1.0 / v['clock_rate'] if v['clock_rate'] > 0 else 0.0
        self._clock_wall = -math.inf
        self._setpoint_pub = common.publisher(self, 'setpoints')
        self._ack_sub = common.subscription(self, 'joint_power', self._on_ack, raw=True)
        self._odom_sub = common.subscription(self, 'odom', self._on_odom, raw=True)
        self._estop_sub = common.subscription(self, 'estop', self._on_estop)
        self._diag_pub = common.publisher(self, '/diagnostics')
        self.validator = validation.InputValidator()
        self.estopped = False
        self.estops = 0
        self.ignored_acks = 0

        self._next_chunk = 0
        self._in_flight: dict[int, int] = {}  # chunk index -> stamp ns
        self._acked = 0
        self._progress_wall = (
            time.monotonic()
        )  # last acknowledgement progress, or the start of the wait
        self.stalls = 0
        self._stalled = False
        self.dropped = 0
        self._odom_stamp = -1
        self._started = False
        self._wall_start = 0.0
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(
            0.002 if self._speed > 0 else 0.02, self._try_produce, clock=self._steady
        )
        self._diag_timer = self.create_timer(
            DIAGNOSTICS_PERIOD, self._publish_diagnostics, clock=self._steady
        )
        self.get_logger().info(
            f'{self._n} samples/message at {self._fs:g} Hz, window {self._window}, '
            f'speed {"max" if self._speed == 0 else f"{self._speed:g}x"}, '
            f'duration {"forever" if self._last_chunk is None else f"{duration:g} s"}'
        )

    # ---------------------------------------------------------------- parameters
    def _target(self) -> GaitTarget:
        g = self._gait_values
        return GaitTarget.from_degrees(
            g['frequency'],
            g['roll_amplitude_deg'],
            g['pitch_amplitude_deg'],
            g['phase_deg'],
            g['retraction_deg'],
        )

    def _accept_changes(self, params) -> str | None:
        for p in params:
            if p.name in GAIT_PARAMETERS:
                self._gait_values[p.name] = float(p.value)
                self._gait_dirty = True
            elif p.name == 'ramp_time':
                self._gait.ramp_time = float(p.value)
            elif p.name == 'max_chunks_in_flight':
                self._window = int(p.value)
            elif p.name == 'speed_factor':
                # re-anchor pacing so the new factor applies from the current simulated time
                self._speed = float(p.value)
                self._wall_start = time.monotonic() - (
                    self._gait.next_time / self._speed if self._speed else 0
                )
        return None

    # ---------------------------------------------------------------- flow control
    def _on_ack(self, raw: bytes) -> None:
        stamp, problem = validation.decode_problem(trajectory_codec.decode_stamp, raw)
        if problem is None:
            problem = self._gate.grid_problem(stamp)
        if not self.validator.accept('joint_power', problem):
            self._reject()
            return
        index = self._gate.index(stamp)
        if index not in self._in_flight:
            self.ignored_acks += 1
            return  # a replayed (transient-local) or foreign acknowledgement
        for earlier in [k for k in self._in_flight if k < index]:
            self.dropped += 1
            del self._in_flight[earlier]
            self.get_logger().warning(f'chunk {earlier} was never acknowledged (dropped)')
        del self._in_flight[index]
        self._acked += 1
        self._progress_wall = time.monotonic()
        if self._stalled:
            self._stalled = False
            self.get_logger().info(f'lock-step resumed: chunk {index} acknowledged')
            self._publish_diagnostics()
        self._try_produce()
        self._check_done()

    def _on_odom(self, raw: bytes) -> None:
        odom, problem = validation.decode_problem(stamped_codec.decode_odometry, raw)
        problem = problem or validation.odometry_problem(odom)
        if not self.validator.accept('odom', problem, None if problem else odom.stamp):
            self._reject()
            return
        self._odom_stamp = max(self._odom_stamp, odom.stamp)
        self._try_produce()

    def _reject(self) -> None:
        self.get_logger().error(
            f'invalid input ignored: {self.validator.last_problem}', throttle_duration_sec=1.0
        )
        self._publish_diagnostics()

    # ---------------------------------------------------------------- e-stop
    def _on_estop(self, msg: Bool) -> None:
        if bool(msg.data) == self.estopped:
            return
        self.estopped = bool(msg.data)
        if self.estopped:
            self.estops += 1
            ramp = self._gait.ramp_time
            self._gait.set_target(SAFE_GAIT, ramp_time=0.0)  # at once, from the next chunk
            self._gait.ramp_time = ramp
            self.get_logger().error(
                f'e-stop: streaming the safe gait from t = {self._gait.next_time:.3f} s'
            )
        else:
            self._gait_dirty = True  # ramp back to the commanded gait over ramp_time
            self.get_logger().warning(
                f'e-stop released: ramping to the commanded gait from t = '
                f'{self._gait.next_time:.3f} s'
            )
        self._publish_diagnostics()

    def _subscribers_matched(self) -> bool:
        """
        Return whether every awaited observer has matched the setpoints writer.

        Every node of ``wait_for_subscribers`` subscribes to setpoints and this writer has matched
        every subscription it sees. The writer's own match count is what counts: an observer
        visible to another process can still be unknown here, and a chunk published before the
        match would reach it only through the 64-chunk transient-local history.
        """
        if not self._wait_names:
            return True
        infos = self.get_subscriptions_info_by_topic(self._setpoint_pub.topic_name)
        seen = {info.node_name for info in infos}
        if self._wait_names <= seen and self._setpoint_pub.get_subscription_count() >= len(infos):
            return True
        if time.monotonic() > self._wait_deadline:
            self.get_logger().warning(
                f'starting without {sorted(self._wait_names - seen)}: not subscribed to '
                f'setpoints after {SUBSCRIBER_TIMEOUT:g} s'
            )
            self._wait_names = set()
            return True
        return False

    def _ready(self) -> bool:
        if not self._started:
            if self._setpoint_pub.get_subscription_count() == 0 or not self._subscribers_matched():
                return False
            self._started = True
        if len(self._in_flight) >= self._window:
            return False
        if self._last_chunk is not None and self._next_chunk >= self._last_chunk:
            return False
        t_next = self._gait.next_time
        if self._wait_odom and self._odom_stamp < common.seconds_to_ns(t_next):
            return False
        return not (self._speed > 0 and time.monotonic() < self._wall_start + t_next / self._speed)

    def _try_produce(self) -> None:
        while self._ready():
            self._produce()

    def _produce(self) -> None:
        if self._gait_dirty and not self.estopped:
            self._gait.set_target(self._target())
            self._gait_dirty = False
        chunk = self._gait.next_chunk(self._n)
        index = self._next_chunk
        if index == 0:
            self._wall_start = (
                time.monotonic()
            )  # pacing and the realtime factor count from chunk 0
        first_sample = index * self._n
        sample_ns = common.seconds_to_ns(
            np.arange(first_sample, first_sample + self._n) / self._fs
        )
        stamp = int(sample_ns[0])
        both = (np.concatenate([a, a], axis=1) for a in (chunk.angle, chunk.rate, chunk.accel))
        msg = trajectory_codec.encode(stamp, self._names, sample_ns - stamp, [*both, None])
        now = time.monotonic()
        if index == 0 or now - self._clock_wall >= self._clock_period:
            self._publish_clock(stamp)
            self._clock_wall = now
        if not self._in_flight:
            self._progress_wall = time.monotonic()  # the wait for an acknowledgement starts now
        self._in_flight[index] = stamp
        self._next_chunk += 1
        self._setpoint_pub.publish(msg)

    def _publish_clock(self, stamp: int) -> None:
        clock = self._clock_msg.clock
        clock.sec, clock.nanosec = common.split_ns(stamp)
        self._clock_pub.publish(self._clock_msg)

    def _check_done(self) -> None:
        if (
            self._last_chunk is None
            or self._next_chunk < self._last_chunk
            or self._in_flight
            or self.done.done()
        ):
            return
        wall = time.monotonic() - self._wall_start
        sim = self._last_chunk * self._n / self._fs
        self._publish_clock(common.seconds_to_ns(sim))
        self.get_logger().info(
            f'finished: chunks={self._last_chunk} '
            f'samples={self._last_chunk * self._n} simulated={sim:.3f} s '
            f'wall={wall:.3f} s realtime_factor={sim / wall if wall > 0 else float("inf"):.1f} '
            f'dropped={self.dropped}'
        )
        self._publish_diagnostics()
        if self._exit_when_done:
            self.done.set_result(True)

    # ---------------------------------------------------------------- diagnostics
    def _stall(self) -> str | None:
        """
        Return the stall message, or None when the lock-step chain is not stalled.

        'lock-step stalled ...' while chunks are in flight and no acknowledgement progressed for
        ``stall_timeout`` wall seconds (None = not stalled).
        """
        waited = time.monotonic() - self._progress_wall
        limit = self._stall_timeout * (1.0 if self._acked else STARTUP_STALL_FACTOR)
        if not self._in_flight or waited < limit:
            return None
        oldest = min(self._in_flight)
        if not self._stalled:
            self._stalled = True
            self.stalls += 1
            self.get_logger().error(
                f'lock-step stalled at chunk {oldest}: no acknowledgement for {waited:.1f} s'
            )
        return (
            f'lock-step stalled: chunk {oldest} '
            f'(t={self._in_flight[oldest] / common.NS_PER_S:.3f} s) '
            f'unacknowledged for {waited:.1f} s ({len(self._in_flight)} in flight, limit '
            f'{limit:g} s)'
        )

    def _publish_diagnostics(self) -> None:
        finished = (
            self._last_chunk is not None
            and self._next_chunk >= self._last_chunk
            and not self._in_flight
        )
        state = (
            'ESTOP'
            if self.estopped
            else 'DONE'
            if finished
            else 'RUNNING'
            if self._started
            else 'WAITING'
        )
        level, message = diagnostics.OK, f'{state.lower()}: {self._next_chunk} chunks published'
        problems = []
        if self.estopped:
            problems.append('e-stop: streaming the safe gait')
        if self.dropped:
            problems.append(f'{self.dropped} chunk(s) never acknowledged')
        if self.validator.total_rejected:
            problems.append(self.validator.summary())
        if problems:
            level, message = diagnostics.WARN, '; '.join([message, *problems])
        stall = self._stall()
        if stall:
            level, message = diagnostics.ERROR, '; '.join([stall, message, *problems])
        values = [
            ('state', state),
            ('chunks', self._next_chunk),
            ('acknowledged', self._acked),
            ('in_flight', len(self._in_flight)),
            ('dropped', self.dropped),
            ('estops', self.estops),
            ('ignored_acks', self.ignored_acks),
            ('sim_time_s', f'{self._gait.next_time:.6f}'),
            ('stalled', str(bool(stall)).lower()),
            ('stalls', self.stalls),
            *self.validator.diagnostic_values(),
        ]
        self._diag_pub.publish(
            common.diagnostic_array(
                self,
                'generator',
                level,
                message,
                values,
                common.seconds_to_ns(self._gait.next_time),
            )
        )


def main(args=None) -> int:
    return runner.run_node(KinematicsGenerator, args, defaults=__spec__.name)


if __name__ == '__main__':
    raise SystemExit(main())
