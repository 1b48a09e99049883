# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Streaming harmonic gait (paper eqs 1-2) with phase continuity and smooth ramps. No ROS import.

The gait is generated chunk by chunk at a fixed sample rate. Joint order is
``[roll, pitch, retraction]`` (radians), the same for both wings (see docs/architecture.md):

* roll        ``phi(t)   = A_phi(t)   * sin(P(t))``
* pitch       ``theta(t) = A_theta(t) * sin(P(t) + psi(t))``
* retraction  ``beta(t)  = B(t)``

where the stroke phase ``P`` is the integral of ``2 pi f`` over time, taken sample by sample, so a
frequency change never makes the angle jump (the new frequency applies from the next chunk).
Amplitudes ``A_phi``, ``A_theta``, the phase offset ``psi`` and the retraction ``B`` move to a new
target along a smoothstep ramp ``3u^2 - 2u^3`` over ``ramp_time`` seconds, so angles and rates stay
continuous; rates and accelerations are the exact time derivatives of the angles above.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math

import numpy as np
from wing_model.physics.kinematics import stack_last

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class GaitTarget:
    """
    Harmonic gait parameters (SI, radians).

    frequency: wingbeat frequency f in Hz (>= 0).
    roll_amplitude: phi_0 in rad. pitch_amplitude: theta_0 in rad.
    phase: pitch lead psi over roll in rad. retraction: constant retraction angle in rad.
    """

    frequency: float
    roll_amplitude: float
    pitch_amplitude: float
    phase: float
    retraction: float

    @property
    def is_still(self) -> bool:
        """Return True when the wing does not move (zero frequency or both amplitudes zero)."""
        return self.frequency == 0.0 or (
            self.roll_amplitude == 0.0 and self.pitch_amplitude == 0.0
        )

    @classmethod
    def from_degrees(
        cls, frequency, roll_amplitude_deg, pitch_amplitude_deg, phase_deg, retraction_deg
    ):
        """Build from the degree-valued parameters used at the edges (YAML, CLI)."""
        return cls(
            float(frequency),
            math.radians(roll_amplitude_deg),
            math.radians(pitch_amplitude_deg),
            math.radians(phase_deg),
            math.radians(retraction_deg),
        )


_RAMPED = ('roll_amplitude', 'pitch_amplitude', 'phase', 'retraction')


@dataclass
class _Ramp:
    """Smoothstep from ``start`` (at time ``t0``, s) to ``end`` over ``duration`` s."""

    start: float
    end: float
    t0: float
    duration: float

    def evaluate(self, t: np.ndarray) -> tuple:
        """
        Value, first and second time derivative at times ``t`` (s, shape (T,), ascending).

        Scalars (the same numbers) where the ramp is flat over all of ``t``: none, not yet
        started or already done, which is most chunks; arrays of ``t``'s shape otherwise.
        """
        delta = self.end - self.start
        if self.duration <= 0.0 or delta == 0.0:
            return self.end, 0.0, 0.0
        if t[0] >= self.t0 + self.duration:  # u = 1 at every sample
            return self.start + delta, 0.0, 0.0
        if t[-1] <= self.t0:  # u = 0 at every sample
            return self.start + delta * 0.0, 0.0, 0.0
        u = np.clip((t - self.t0) / self.duration, 0.0, 1.0)
        inside = (u > 0.0) & (u < 1.0)
        value = self.start + delta * u * u * (3.0 - 2.0 * u)
        rate = np.where(inside, delta * 6.0 * u * (1.0 - u) / self.duration, 0.0)
        accel = np.where(inside, delta * (6.0 - 12.0 * u) / self.duration**2, 0.0)
        return value, rate, accel

    def value_at(self, t: float) -> float:
        return float(np.reshape(self.evaluate(np.array([t], dtype=float))[0], -1)[0])


@dataclass(frozen=True)
class GaitChunk:
    """
    One chunk of samples.

    times: (T,) s, absolute simulated time of each sample.
    angle, rate, accel: (T, 3) rad, rad/s, rad/s^2; columns [roll, pitch, retraction].
    """

    times: np.ndarray
    angle: np.ndarray
    rate: np.ndarray
    accel: np.ndarray


class StreamingGait:
    """
    Produces consecutive chunks of the harmonic gait; targets may change between chunks.

    sample_rate: Hz (> 0). ramp_time: s (>= 0), duration of amplitude/phase/retraction ramps.
    The stream starts at ``t = 0`` with stroke phase 0 at the ``initial`` target (no ramp).
    """

    def __init__(self, initial: GaitTarget, sample_rate: float, ramp_time: float = 0.0):
        if sample_rate <= 0.0:
            raise ValueError(f'sample_rate must be > 0 Hz, got {sample_rate}')
        self.sample_rate = float(sample_rate)
        self.ramp_time = float(ramp_time)
        self._target = initial
        self._ramps = {
            name: _Ramp(getattr(initial, name), getattr(initial, name), 0.0, 0.0)
            for name in _RAMPED
        }
        self._sample_index = 0  # index of the next sample to produce
        self._stroke_phase = 0.0  # P at the next sample, wrapped to [0, 2 pi)

    @property
    def target(self) -> GaitTarget:
        return self._target

    @property
    def next_time(self) -> float:
        """Return the simulated time (s) of the next sample to be produced."""
        return self._sample_index / self.sample_rate

    @property
    def stroke_phase(self) -> float:
        """Stroke phase P (rad, in [0, 2 pi)) of the next sample."""
        return self._stroke_phase

    def set_target(self, target: GaitTarget, ramp_time: float | None = None) -> None:
        """Change the gait from the next sample on: frequency at once, the rest ramped."""
        if ramp_time is not None:
            self.ramp_time = float(ramp_time)
        t_now = self.next_time
        for name in _RAMPED:
            current = self._ramps[name].value_at(t_now)
            goal = getattr(target, name)
            if goal != self._ramps[name].end or current != goal:
                self._ramps[name] = _Ramp(current, goal, t_now, self.ramp_time)
        self._target = replace(target)

    def next_chunk(self, n_samples: int) -> GaitChunk:
        """Return the next ``n_samples`` samples (one vectorised evaluation)."""
        if n_samples < 1:
            raise ValueError(f'n_samples must be >= 1, got {n_samples}')
        k = np.arange(n_samples, dtype=float)
        times = (self._sample_index + k) / self.sample_rate
        omega = TWO_PI * self._target.frequency
        stroke = self._stroke_phase + omega * k / self.sample_rate
        a_phi, da_phi, dda_phi = self._ramps['roll_amplitude'].evaluate(times)
        a_th, da_th, dda_th = self._ramps['pitch_amplitude'].evaluate(times)
        psi, dpsi, ddpsi = self._ramps['phase'].evaluate(times)
        beta, dbeta, ddbeta = self._ramps['retraction'].evaluate(times)

        roll = _harmonic(a_phi, da_phi, dda_phi, stroke, omega, 0.0)
        pitch = _harmonic(a_th, da_th, dda_th, stroke + psi, omega + dpsi, ddpsi)
        shape = (n_samples,)
        angle = stack_last((roll[0], pitch[0], beta), shape)
        rate = stack_last((roll[1], pitch[1], dbeta), shape)
        accel = stack_last((roll[2], pitch[2], ddbeta), shape)

        self._sample_index += n_samples
        self._stroke_phase = math.fmod(
            self._stroke_phase + omega * n_samples / self.sample_rate, TWO_PI
        )
        return GaitChunk(times, angle, rate, accel)


def _harmonic(amp, damp, ddamp, arg, darg, ddarg):
    """X = A sin(P) and its first two time derivatives, given A, A', A'', P, P', P''."""
    s, c = np.sin(arg), np.cos(arg)
    x = amp * s
    dx = damp * s + amp * darg * c
    ddx = ddamp * s + 2.0 * damp * darg * c + amp * ddarg * c - amp * darg * darg * s
    return x, dx, ddx
