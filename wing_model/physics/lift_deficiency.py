# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The wake's lift deficiency as an operator on sampled normal-velocity histories (docs/model.md §15).

Theodorsen's circulatory lift is that of quasi-steady thin-aerofoil theory with the three-quarter
chord normal velocity Q(t) replaced by C[Q](t): each harmonic e^{iωt} scaled by C(k), k = ω b / U.
Two realisations of that operator, with one call signature ``(signals, convective_rate)``:

* :class:`PeriodicLiftDeficiency`: samples of exactly one period; every Fourier harmonic n is
  multiplied by the exact C(n k) (the periodic steady state, for ``cycle_performance``).
* :class:`IndicialLiftDeficiency`: samples streamed chunk by chunk; C is a sum of first-order lags
  (a fitted Wagner function, :data:`WAGNER_FIT`) whose states carry across calls, so a stream of
  chunks converges to the periodic answer and follows gait changes (the force estimator).

Pure numpy/scipy, no ROS import.
"""

from __future__ import annotations

import functools

import numpy as np
from scipy.signal import lfilter
from wing_model.physics.unsteady import theodorsen

#: A five-lag fit of Theodorsen's C(k): C ~= 1 - Σ A_i i k / (i k + β_i), i.e. Wagner's function
#: φ(s) = 1 - Σ A_i exp(-β_i s), s = U t / b. Least-squares fit of the relative error over
#: k = 0.001..30, Σ A_i = 1/2 (C -> 1/2 at high k); within 0.08 % of the exact C(k) for
#: k = 0.001..100 (test_physics_lift_deficiency.py). Jones's two lags (:data:`WAGNER_JONES`) are
#: 2.5 % off near k = 0.2, which a streamed run could not tell from a 0.5 % steady-state target.
WAGNER_FIT = (
    (0.00950862, 0.00339947),
    (0.0508975, 0.025621),
    (0.180035, 0.102057),
    (0.211358, 0.292099),
    (0.04820088, 0.884627),
)

_TABLE_K = np.logspace(-8.0, 4.0, 6001)  # log-spaced reduced frequencies of the C(k) table


@functools.lru_cache(maxsize=1)
def _table():
    c = theodorsen(_TABLE_K)
    return np.log(_TABLE_K), c.real.copy(), c.imag.copy()


def theodorsen_interpolated(k):
    """
    Return C(k) from a table of the exact function, linear in log k (fast for large batches).

    Within 1e-6 of :func:`~wing_model.physics.unsteady.theodorsen` for k = 1e-8..1e4; C(0) = 1
    exactly, and C = 1/2 beyond the table (|C - 1/2| < 1e-8 there).

    Parameters
    ----------
    k
        reduced frequency ω b / U (-), >= 0, any shape.

    Returns
    -------
        complex array of the shape of ``k``.

    """
    k = np.asarray(k, dtype=float)
    log_k, re, im = _table()
    with np.errstate(divide='ignore'):
        x = np.log(k)
    out = np.interp(x, log_k, re, left=1.0, right=0.5) + 1j * np.interp(
        x, log_k, im, left=0.0, right=0.0
    )
    return out


def lag_response(k, lags=WAGNER_FIT):
    """
    Return the frequency response 1 - Σ A_i i k / (i k + β_i) of a sum of lags.

    Parameters
    ----------
    k
        reduced frequency (-), any shape.
    lags
        (A_i, β_i) pairs, e.g. :data:`WAGNER_FIT`.

    Returns
    -------
        complex array of the shape of ``k``.

    """
    ik = 1j * np.asarray(k, dtype=float)
    return 1.0 - sum(a * ik / (ik + beta) for a, beta in lags)


class PeriodicLiftDeficiency:
    """
    C[Q] of one period of samples: harmonic n scaled by the exact C(n k₁).

    Parameters
    ----------
    frequency
        fundamental frequency f, Hz, broadcastable against a signal with its time axis of length 1.
    axis
        time axis of the signals.
    half_wave
        the signals hold the first half period of a half-wave antisymmetric history (x(t + T/2) =
        -x(t), odd harmonics only: the normal velocity of harmonic kinematics); the output is then
        the first half period too.

    """

    def __init__(self, frequency, axis: int = -1, half_wave: bool = False):
        self.frequency = np.asarray(frequency, dtype=float)
        self.axis = int(axis)
        self.half_wave = bool(half_wave)

    def __call__(self, signals, convective_rate):
        """
        Return C[x] for each x of ``signals``.

        Parameters
        ----------
        signals
            arrays of one shape, samples t_k = k T / n (endpoint excluded) along ``axis``: one
            period, or a half period under ``half_wave``.
        convective_rate
            U / b, 1/s, broadcastable as ``frequency``.

        Returns
        -------
            list of arrays of the shape of the signals.

        """
        first = np.asarray(signals[0])
        axis = self.axis % first.ndim
        n = first.shape[axis] * (2 if self.half_wave else 1)
        k1 = 2.0 * np.pi * self.frequency / np.asarray(convective_rate, dtype=float)
        harmonic_shape = [1] * first.ndim
        harmonic_shape[axis] = n // 2 + 1
        harmonics = np.arange(n // 2 + 1, dtype=float).reshape(harmonic_shape)
        gain = theodorsen_interpolated(harmonics * k1)
        out = []
        for x in signals:
            x = np.asarray(x, dtype=float)
            if self.half_wave:
                x = np.concatenate([x, -x], axis=axis)
            y = np.fft.irfft(np.fft.rfft(x, axis=axis) * gain, n=n, axis=axis)
            if self.half_wave:
                y = np.take(y, np.arange(n // 2), axis=axis)
            out.append(y)
        return out


class IndicialLiftDeficiency:
    """
    C[Q] of a sampled stream, chunk by chunk: Σ of first-order lags whose states carry over.

    C[x] = (1 - Σ A_i) x + Σ A_i z_i with ż_i = λ_i (x - z_i), λ_i = β_i U / b (the lag form of
    :data:`WAGNER_FIT`). Each step is exact for an input linear between samples (first-order hold),
    so the chunking does not change the answer. The first call starts from rest in the sense of a
    steady history (z_i = x at the first sample), so a constant input gives its quasi-steady value
    at once. Time runs along the last axis; the other axes (the batch) must keep their shape from
    call to call.

    Parameters
    ----------
    sample_period
        Δt between samples, s (> 0).
    lags
        (A_i, β_i) pairs; default :data:`WAGNER_FIT`.

    """

    def __init__(self, sample_period: float, lags=WAGNER_FIT):
        if not (np.isfinite(sample_period) and sample_period > 0):
            raise ValueError(f'sample_period must be > 0 s, got {sample_period!r}')
        self.sample_period = float(sample_period)
        self.lags = tuple((float(a), float(b)) for a, b in lags)
        self._state = None  # per signal: (last input (...,), lag states (n_lags, ...))

    def reset(self) -> None:
        """Forget the wake: the next chunk starts from a steady history again."""
        self._state = None

    def __call__(self, signals, convective_rate):
        """
        Return C[x] for each x of ``signals`` and advance the wake states.

        Parameters
        ----------
        signals
            arrays of one shape (..., T), consecutive samples Δt apart, continuing the previous
            call's.
        convective_rate
            U / b, 1/s, broadcastable to (..., 1) (constant within the chunk).

        Returns
        -------
            list of arrays of shape (..., T).

        """
        xs = [np.asarray(x, dtype=float) for x in signals]
        shape = xs[0].shape
        batch = shape[:-1]
        rate = np.broadcast_to(np.asarray(convective_rate, dtype=float), batch + (1,))[..., 0]
        if self._state is None or self._state[0][0].shape != batch:
            self._state = [(x[..., 0].copy(), np.repeat(x[None, ..., 0], len(self.lags), 0))
                           for x in xs]
        rows = int(np.prod(batch))
        flat_rate = rate.reshape(rows)
        rates, groups = np.unique(flat_rate, return_inverse=True)
        out, new_state = [], []
        for x, (last, z) in zip(xs, self._state, strict=True):
            x2 = x.reshape(rows, shape[-1])
            last2 = last.reshape(rows)
            z2 = z.reshape(len(self.lags), rows)
            y = (1.0 - sum(a for a, _ in self.lags)) * x2
            z_end = np.empty_like(z2)
            for g, lam_unit in enumerate(rates):
                sel = groups == g
                for i, (a, beta) in enumerate(self.lags):
                    h = beta * lam_unit * self.sample_period
                    e = np.exp(-h)
                    gfac = -np.expm1(-h) / h if h > 0 else 1.0
                    b0, b1 = 1.0 - gfac, gfac - e
                    zi = (b1 * last2[sel] + e * z2[i, sel])[:, None]
                    zs, _ = lfilter([b0, b1], [1.0, -e], x2[sel], axis=-1, zi=zi)
                    y[sel] += a * zs
                    z_end[i, sel] = zs[:, -1]
            out.append(y.reshape(shape))
            new_state.append((x2[:, -1].reshape(batch).copy(), z_end.reshape(z.shape)))
        self._state = new_state
        return out
