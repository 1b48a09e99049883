# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Streaming joint-power bookkeeping for the power monitor: energy and wingbeat-cycle mean.

No ROS import.

Per sample i and joint j the mechanical power is ``P_ij = tau_ij * qdot_ij`` (W, as
:func:`wing_model.physics.evaluate_wing` defines ``joint_power``). The power *drawn* is ``P`` in
power mode ``net`` and ``max(P, 0)`` in mode ``positive`` (negative work not recovered). Energy is
the trapezoidal integral of the drawn power over the sample times, carried across chunks. The
wingbeat-cycle mean is the energy drawn between the two latest upward zero crossings of the
starboard roll angle divided by the time between them (before two crossings: the mean since the
first sample).

The total column is normally the sum over the joints. A caller with a better model of the vehicle's
power for a chunk (the aerial model, paper eq 26, in flight) passes it as ``total_power``: the
total column's power, energy, cycle mean and chunk mean then use it, the joint columns stay
``tau*qdot``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from wing_model.interfaces.stamps import NS_PER_S
from wing_model.physics import POWER_MODES


class ChunkPower(NamedTuple):
    """Results for one chunk of T samples and J joints; column J (the last) is the total."""

    power: np.ndarray  #: (T, J+1) W, signed tau*qdot
    energy: np.ndarray  #: (T, J+1) J, energy drawn since the first sample, at each sample
    cycle_mean: np.ndarray  #: (J+1,) W, mean drawn power over the latest complete wingbeat
    chunk_mean_total: float  #: W, mean drawn total power over this chunk's samples


class PowerAccumulator:
    """Carries energy, the previous sample and roll zero crossings from chunk to chunk."""

    def __init__(self, power_mode: str = 'net'):
        if power_mode not in POWER_MODES:
            raise ValueError(f'power_mode={power_mode!r}: use one of {", ".join(POWER_MODES)}')
        self.power_mode = power_mode
        self.last_time_ns = -1
        self.chunks = 0
        self._prev = None  # (t s, drawn (J+1,), energy (J+1,), roll) of the previous sample
        self._first_t = None
        self._crossings: list[tuple[float, np.ndarray]] = []  # (t s, energy (J+1,)), latest two
        self.cycle_mean_total = 0.0
        self.total_energy = 0.0

    def add(self, times_ns, effort, velocity, roll, total_power=None) -> ChunkPower:
        """
        Add a chunk: times_ns (T,) int ns; effort (T, J) N m; velocity (T, J) rad/s.

        Roll (T,) rad; total_power: None (total = sum of the joints) or the vehicle's drawn power,
        W, scalar or (T,).
        """
        # a few whole-chunk passes written into preallocated (T, J+1) arrays, with the carried
        # previous sample handled apart instead of concatenated in front (the same sums, in the
        # same order, as integrating the joined rows)
        t = np.asarray(times_ns, dtype=np.int64) / NS_PER_S
        effort = np.asarray(effort, dtype=float)
        n, j = effort.shape
        power = np.empty((n, j + 1))
        np.multiply(effort, np.asarray(velocity, dtype=float), out=power[:, :j])
        if self.power_mode == 'net':
            drawn = power
        else:
            drawn = np.empty_like(power)
            np.maximum(power[:, :j], 0.0, out=drawn[:, :j])
        if total_power is None:
            power[:, j] = power[:, :j].sum(axis=1)
            if drawn is not power:
                drawn[:, j] = drawn[:, :j].sum(axis=1)
        else:
            power[:, j] = total_power
            drawn[:, j] = total_power
        roll = np.asarray(roll, dtype=float)
        energy = np.empty_like(drawn)  # trapezoid increments first, then their running sum
        dt = np.empty(n)
        np.subtract(t[1:], t[:-1], out=dt[1:])
        np.add(drawn[1:], drawn[:-1], out=energy[1:])
        prev = self._prev
        if prev is None:  # the first sample starts at zero energy
            self._first_t = t[0]
            energy[0], dt[0] = 0.0, 0.0
            start = np.zeros(j + 1)
        else:  # the step from the previous chunk's last sample
            t_prev, d_prev, start, _ = prev
            np.add(drawn[0], d_prev, out=energy[0])
            dt[0] = t[0] - t_prev
        energy *= 0.5
        energy *= dt[:, None]
        np.cumsum(energy, axis=0, out=energy)
        energy += start
        self._record_crossings(prev, t, roll, energy)
        self._prev = (t[-1], drawn[-1], energy[-1], roll[-1])
        self.last_time_ns = int(times_ns[-1])
        self.chunks += 1
        if len(self._crossings) >= 2:
            (t0, e0c), (t1, e1c) = self._crossings[-2:]
            cycle = (e1c - e0c) / (t1 - t0)
        elif t[-1] > self._first_t:
            cycle = energy[-1] / (t[-1] - self._first_t)
        else:
            cycle = drawn[-1].copy()
        self.cycle_mean_total = float(cycle[-1])
        self.total_energy = float(energy[-1, -1])
        # add.reduce / n is ndarray.mean's own arithmetic, without its Python wrapper
        return ChunkPower(power, energy, cycle, float(np.add.reduce(drawn[:, j]) / n))

    def _record_crossings(self, prev, t, roll, energy) -> None:
        """
        Upward zero crossings (roll[i-1] < 0 <= roll[i]) within the chunk or from the last sample.

        Time and energy linearly interpolated; ``prev``: the previous chunk's last sample (t s,
        drawn, energy, roll) or None.
        """
        found = []
        if prev is not None:
            t_prev, _, e_prev, r_prev = prev
            if r_prev < 0.0 <= roll[0]:
                found.append((t_prev, t[0], r_prev, roll[0], e_prev, energy[0]))
        # only the latest two crossings are kept: the earlier ones of a long chunk are not
        # interpolated at all
        upward = roll[:-1] < 0.0
        upward &= roll[1:] >= 0.0
        for i in upward.nonzero()[0][-2:] + 1:
            found.append((t[i - 1], t[i], roll[i - 1], roll[i], energy[i - 1], energy[i]))
        for t0, t1, r0, r1, e0, e1 in found[-2:]:
            frac = -r0 / (r1 - r0)
            self._crossings.append((t0 + frac * (t1 - t0), e0 + frac * (e1 - e0)))
        del self._crossings[:-2]


class MeasuredStates(NamedTuple):
    """Measured joint states at a chunk's sample times (see :func:`measured_at`)."""

    position: np.ndarray  #: (T, J) rad
    velocity: np.ndarray  #: (T, J) rad/s
    effort: np.ndarray  #: (T, J) N m
    gaps: int  #: sample times whose bracketing states are more than ``max_gap_ns`` apart


def measured_at(times_ns, state_times_ns, states, max_gap_ns: int) -> MeasuredStates:
    """
    Pair measured states with a chunk by stamp.

    Each sample time takes the state stamped at that time exactly, else the linear interpolation of
    the two states around it (a driver on its own rate).

    Parameters
    ----------
    times_ns
        (T,) int ns, the chunk's sample times (one outside the states' span takes the
        nearest end state and counts as a gap).
    state_times_ns
        (M,) int ns, strictly increasing stamps of the measured states (M >= 1).
    states
        (M, 3, J) position, velocity, effort of each state.
    max_gap_ns
        largest spacing of the two states around a sample time that is not counted as a
        gap (a lost state: the interpolation across it is not a measurement).

    """
    t = np.asarray(times_ns, dtype=np.int64)
    ts = np.asarray(state_times_ns, dtype=np.int64)
    data = np.asarray(states, dtype=float)
    hi = np.clip(np.searchsorted(ts, t, side='left'), 0, len(ts) - 1)
    exact = ts[hi] == t
    lo = np.clip(hi - 1, 0, len(ts) - 1)
    span = ts[hi] - ts[lo]
    frac = np.where(
        exact | (span == 0), 1.0, (t - ts[lo]) / np.where(span == 0, 1, span).astype(float)
    )
    at = (
        data[lo] + (data[hi] - data[lo]) * frac[:, None, None]
    )  # integer offsets: no float rounding of stamps
    gaps = int(np.count_nonzero(~exact & ((span > max_gap_ns) | (t < ts[0]) | (t > ts[-1]))))
    return MeasuredStates(at[:, 0], at[:, 1], at[:, 2], gaps)
