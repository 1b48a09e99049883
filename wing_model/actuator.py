# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
ROS-free servo model of the wing actuators (used by the ``mock_actuator`` node). No ROS import.

Each joint is a position servo: a rigid rotor of effective inertia ``I`` (kg m^2) behind a
position-only controller whose closed loop, without limits, is the second-order low-pass

    q / q_ref = w^2 / (s^2 + 2 zeta w s + w^2),   w = 2 pi bandwidth_hz,

so that with the default ``zeta = 1/sqrt(2)`` the measured amplitude is exactly ``1/sqrt(2)``
(-3 dB) of the setpoint amplitude, lagging by 90 degrees, at ``bandwidth_hz``.

Torque. The load on the joint (fluid, inertia of the wing) at the *setpoint* motion is
``u = tau_ff - I qdd_ref`` where ``tau_ff`` is the feed-forward torque the force estimator computed
for the setpoint (``effort`` of ``estimated_torques``; without it ``tau_ff = I qdd_ref``, no load).
The joint moves with the servo's response, not with the setpoint, so the load it feels is taken at
the *measured* motion: ``L = H[u]``, the setpoint load passed through the same closed loop ``H`` as
the position (a second state per joint, integrated with it). For a load linear in the joint state
(inertia, added mass, a linear damper or spring) this is exactly the load at the measured motion;
for the quadratic drag it is exact for the load's fundamental harmonic, which is the only one a
harmonic stroke's velocity takes power from. The motor torque for the controller's acceleration
``a_des = w^2 (q_ref - q) - 2 zeta w qd`` is ``tau = L + I a_des``, clipped to ``+-max_effort``;
the joint accelerates with ``qdd = (tau - L) / I`` (= ``a_des`` below the limit) and its velocity
is clipped to ``+-max_velocity``. The measured effort is ``tau`` at the sample's state, so the
measured joint power ``tau * qd`` is the power the measured motion takes; over whole strokes it
equals the commanded ``tau_ff * qd_ref`` times ``|H|^2`` at the stroke frequency
(docs/hardware_interface.md, "Measured power"). At a limit the load still follows ``H[u]``, not the
slowed joint: saturated samples are counted and their power is not comparable.

Integration: Heun's method (RK2) with ``substeps`` per sample interval (chosen so that
``w h <= 0.25``); setpoint position and load are interpolated linearly inside an interval (the same
input hold for both, so that the load keeps the motion's phase).

Delay: the servo sees setpoint sample ``i - delay_samples`` at sample ``i`` (a pure transport
delay; before enough samples exist it sees the first one). Noise: zero-mean Gaussian noise of the
given standard deviations is added to the *measured* outputs only (sensor noise, not fed back),
drawn from ``numpy.random.default_rng(seed)`` so that runs are reproducible; results do not depend
on how the samples are split into chunks.

Arrays: J joints, T samples per chunk. Every per-joint argument broadcasts to (J,).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
import math

import numpy as np

SQRT_HALF = 1.0 / math.sqrt(2.0)
MAX_STEP = 0.25  # largest w * h of one integration substep (w rad/s, h s)
MAX_INTERVAL_SUBSTEPS = 100_000  # substeps of one sample interval beyond which step() refuses it


def _clip(x, lo, hi):
    """
    np.clip without its Python wrapper.

    (the servo loop calls it ~10^5 times per simulated minute).
    """
    return np.minimum(np.maximum(x, lo), hi)


class Interrupted(RuntimeError):
    """ServoBank.step stopped because its ``stop`` callable said so."""


@dataclass(frozen=True)
class ServoParams:
    """
    Servo constants per joint (each a float or an array broadcasting to (J,)).

    bandwidth_hz: closed-loop natural frequency, Hz (> 0). damping_ratio: zeta (> 0).
    max_velocity: rad/s (> 0, inf = none). max_effort: N m (> 0, inf = none).
    inertia: effective rotor + wing inertia about the joint, kg m^2 (> 0).
    """

    bandwidth_hz: np.ndarray | float = 30.0
    damping_ratio: np.ndarray | float = SQRT_HALF
    max_velocity: np.ndarray | float = math.inf
    max_effort: np.ndarray | float = math.inf
    inertia: np.ndarray | float = 1.0e-3

    def arrays(self, n_joints: int) -> dict[str, np.ndarray]:
        """
        Every field as a float array of shape (n_joints,).

        ValueError if one is not > 0 or NaN.
        """
        out = {}
        for name in ('bandwidth_hz', 'damping_ratio', 'max_velocity', 'max_effort', 'inertia'):
            a = np.broadcast_to(np.asarray(getattr(self, name), dtype=float), (n_joints,)).copy()
            if not np.all(a > 0):  # also catches NaN
                raise ValueError(f'{name} = {a.tolist()}: every value must be > 0')
            out[name] = a
        return out


@dataclass(frozen=True)
class Noise:
    """
    Standard deviations of the measurement noise: rad, rad/s, N m (>= 0).

    Seed of the generator.
    """

    position: float = 0.0
    velocity: float = 0.0
    effort: float = 0.0
    seed: int = 0

    @property
    def enabled(self) -> bool:
        return self.position > 0 or self.velocity > 0 or self.effort > 0


@dataclass
class Measured:
    """
    Measured joint states of one chunk: each (T, J) in rad, rad/s, N m.

    ``saturated`` counts samples.
    """

    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray
    effort_saturated: np.ndarray  #: (J,) samples of this chunk where |tau| hit max_effort
    velocity_saturated: np.ndarray  #: (J,) samples of this chunk where |qd| hit max_velocity


class ServoBank:
    """J independent servos carrying their state from chunk to chunk (see module docstring)."""

    def __init__(
        self,
        n_joints: int,
        params: ServoParams = ServoParams(),
        *,
        delay_samples: int = 0,
        noise: Noise = Noise(),
        initial_position=None,
    ):
        if n_joints < 1:
            raise ValueError(f'n_joints = {n_joints}: need at least one joint')
        if delay_samples < 0:
            raise ValueError(f'delay_samples = {delay_samples}: must be >= 0')
        self.n = int(n_joints)
        p = params.arrays(self.n)
        self._w = 2.0 * math.pi * p['bandwidth_hz']
        self._zeta = p['damping_ratio']
        self._w2, self._zw2 = self._w * self._w, 2.0 * self._zeta * self._w
        self._tmin = -p['max_effort']
        self._vmax = p['max_velocity']
        self._tmax = p['max_effort']
        self._inertia = p['inertia']
        self.delay_samples = int(delay_samples)
        self.noise = noise
        self._rng = np.random.default_rng(noise.seed)
        self.q = (
            np.zeros(self.n)
            if initial_position is None
            else np.array(initial_position, dtype=float)
        )
        self.qd = np.zeros(self.n)
        self.tau = np.zeros(self.n)
        self.time: float | None = None  # s, time of the last sample simulated
        self._delay_line: deque[np.ndarray] = deque()  # rows [q, qd, qdd, tau_ff] of recent inputs
        self._load = self._load_rate = self._load_in = (
            None  # (J,) load filter: N m, N m/s, last input N m
        )
        self._q_in: np.ndarray | None = (
            None  # (J,) rad, the last setpoint position (the interpolation's start)
        )
        self._initialised = initial_position is not None

    def substeps(self, dt: float) -> int:
        """Integration substeps for a sample interval of ``dt`` s."""
        return max(1, math.ceil(float(np.max(self._w)) * dt / MAX_STEP))

    def _delayed(self, ref: np.ndarray) -> np.ndarray:
        """Ref (T, 4, J) -> the same rows delayed by ``delay_samples`` (carried across chunks)."""
        if self.delay_samples == 0:
            return ref
        out = np.empty_like(ref)
        for i, row in enumerate(ref):
            if not self._delay_line:
                self._delay_line.extend([row] * self.delay_samples)
            self._delay_line.append(row)
            out[i] = self._delay_line.popleft()
        return out

    def step(
        self,
        times,
        position,
        velocity=None,
        acceleration=None,
        effort=None,
        *,
        stop: Callable[[], bool] | None = None,
    ) -> Measured:
        """
        Simulate the servos through one chunk of setpoints and return what the sensors measure.

        Parameters
        ----------
        times
            (T,) s, strictly increasing sample times (after the previous chunk's last time).
        position
            (T, J) rad setpoint positions.
        velocity, acceleration
            (T, J) rad/s, rad/s^2 setpoint derivatives (None = zeros).
        effort
            (T, J) N m feed-forward torque for the setpoint motion (None = inertia *
            acceleration).
        stop
            asked before each sample; True raises :class:`Interrupted` (a node shutting
            down), the state then being that of the last sample simulated.

        An interval longer than ``MAX_INTERVAL_SUBSTEPS`` substeps raises ValueError before
        anything is integrated (the caller bounds its input: the mock's stamp gate).

        """
        t = np.asarray(times, dtype=float)
        q_ref = np.asarray(position, dtype=float).reshape(len(t), self.n)
        zeros = np.zeros_like(q_ref)
        qd_ref = (
            zeros if velocity is None else np.asarray(velocity, dtype=float).reshape(q_ref.shape)
        )
        qdd_ref = (
            zeros
            if acceleration is None
            else np.asarray(acceleration, dtype=float).reshape(q_ref.shape)
        )
        tau_ff = (
            self._inertia * qdd_ref
            if effort is None
            else np.asarray(effort, dtype=float).reshape(q_ref.shape)
        )
        ref = self._delayed(np.stack([q_ref, qd_ref, qdd_ref, tau_ff], axis=1))
        load_ref = (
            ref[:, 3] - self._inertia * ref[:, 2]
        )  # (T, J) N m, the load at the setpoint motion
        if not self._initialised:  # start at rest on the first setpoint, no start-up transient
            self.q = ref[0, 0].copy()
            self._initialised = True
        if self._load is None:  # the load filter starts at rest on the first load
            self._load, self._load_rate, self._load_in = (
                load_ref[0].copy(),
                np.zeros(self.n),
                load_ref[0].copy(),
            )
            self._q_in = ref[0, 0].copy()
        if self.time is None:
            self.time = float(t[0])
        longest = float(np.max(np.diff(np.concatenate([[self.time], t])))) if len(t) else 0.0
        if self.substeps(longest) > MAX_INTERVAL_SUBSTEPS:
            raise ValueError(
                f'sample interval {longest:g} s needs more than {MAX_INTERVAL_SUBSTEPS} substeps'
            )
        vmax, tmax = self._vmax, self._tmax
        out_q, out_qd, out_tau = (np.empty_like(q_ref) for _ in range(3))
        sat_tau = np.zeros(self.n, dtype=int)
        sat_vel = np.zeros(self.n, dtype=int)
        # rows [position, load]: both follow the same closed loop y'' = w^2 (input - y) - 2 zeta w
        # y'
        y = np.stack([self.q, self._load])
        yd = np.stack([self.qd, self._load_rate])
        inp0 = np.stack([self._q_in, self._load_in])
        inputs = np.stack([ref[:, 0], load_ref], axis=1)  # (T, 2, J)
        lo, hi = (
            np.stack([-vmax, np.full(self.n, -np.inf)]),
            np.stack([vmax, np.full(self.n, np.inf)]),
        )
        for i in range(len(t)):
            if stop is not None and stop():
                self._store(y, yd, inp0)
                raise Interrupted(f'stopped at sample {i} of {len(t)}')
            dt = float(t[i]) - self.time
            inp1 = inputs[i]
            if dt > 0:
                m = self.substeps(dt)
                h = dt / m
                step = (inp1 - inp0) / m
                # Heun (RK2) on the clipped dynamics and the load filter, then the speed limit
                for k in range(m):
                    # setpoint position and load interpolated linearly inside the interval
                    a1 = self._deriv(y, yd, inp0 + step * k)
                    y1, yd1 = y + h * yd, _clip(yd + h * a1, lo, hi)
                    a2 = self._deriv(y1, yd1, inp0 + step * (k + 1))
                    y = y + 0.5 * h * (yd + yd1)
                    yd = _clip(yd + 0.5 * h * (a1 + a2), lo, hi)
            tau = self._accel(y[0], yd[0], inp1[0], y[1])[
                1
            ]  # the motor torque at the sample's state
            inp0 = inp1
            sat_tau += np.abs(tau) >= tmax
            sat_vel += np.abs(yd[0]) >= vmax
            out_q[i], out_qd[i], out_tau[i] = y[0], yd[0], tau
            self.time = float(t[i])
        self._store(y, yd, inp0)
        self.tau = out_tau[-1].copy()
        return Measured(*self._add_noise(out_q, out_qd, out_tau), sat_tau, sat_vel)

    def _store(self, y, yd, inp) -> None:
        self.q, self._load = y[0].copy(), y[1].copy()
        self.qd, self._load_rate = yd[0].copy(), yd[1].copy()
        self._q_in, self._load_in = inp[0].copy(), inp[1].copy()

    def _deriv(self, y, yd, inp):
        """
        Accelerations (2, J) of the rows [position, load].

        The load's filter, the joint's clipped dynamics.
        """
        acc = self._w2 * (inp - y) - self._zw2 * yd
        tau = _clip(y[1] + self._inertia * acc[0], self._tmin, self._tmax)
        acc[0] = (tau - y[1]) / self._inertia
        return acc

    def _accel(self, q, qd, q_ref, load):
        """
        (joint acceleration rad/s^2, clipped motor torque N m), each (J,), for state q.

        Qd and the load (N m) at the measured motion: the controller asks for the load plus I *
        a_des.
        """
        w = self._w
        a_des = w * w * (q_ref - q) - 2.0 * self._zeta * w * qd
        tau = np.clip(load + self._inertia * a_des, -self._tmax, self._tmax)
        return (tau - load) / self._inertia, tau

    def _add_noise(self, q, qd, tau):
        if not self.noise.enabled:
            return q, qd, tau
        n = self._rng.standard_normal((q.shape[0], 3, self.n))
        return (
            q + self.noise.position * n[:, 0],
            qd + self.noise.velocity * n[:, 1],
            tau + self.noise.effort * n[:, 2],
        )

    def hold(self, times, target) -> Measured:
        """
        Servo to a fixed ``target``.

        (J,) rad with zero setpoint velocity and no feed-forward load.
        """
        t = np.asarray(times, dtype=float)
        pos = np.broadcast_to(np.asarray(target, dtype=float), (len(t), self.n))
        self._delay_line.clear()  # a hold acts at once, not after the transport delay
        saved, self.delay_samples = self.delay_samples, 0
        try:
            return self.step(t, pos, effort=np.zeros_like(pos))
        finally:
            self.delay_samples = saved
