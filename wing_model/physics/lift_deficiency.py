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
        if self.half_wave:  # only odd harmonics: even ones are zero in a half-wave history
            gain = np.zeros(np.broadcast_shapes(tuple(harmonic_shape), np.shape(k1)), complex)
            odd = [slice(None)] * first.ndim
            odd[axis] = slice(1, None, 2)
            gain[tuple(odd)] = theodorsen_interpolated(
                np.arange(1, n // 2 + 1, 2, dtype=float).reshape(
                    [-1 if i == axis else 1 for i in range(first.ndim)]
                )
                * k1
            )
        else:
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
    so the chunking does not change the answer. The first call starts from a steady history (z_i =
    x at the first sample), so a constant input gives its quasi-steady value at once. Time runs
    along the last axis; the other axes (the batch) must keep their shape from call to call (a new
    shape starts a new history).

    A chunk of T samples is one matrix product: the recursion's response to the previous sample,
    the chunk and the lag states, tabulated once per (U / b, T) (a stream keeps both for a gait).

    Parameters
    ----------
    sample_period
        Δt between samples, s (> 0).
    lags
        (A_i, β_i) pairs; default :data:`WAGNER_FIT`.

    """

    _CACHE_SIZE = 32  # (rate, T) operators kept: a mission has a few gaits and chunk lengths
    _BLOCK = 256  # longest chunk done as one product (the operator is T x T); longer ones in parts

    def __init__(self, sample_period: float, lags=WAGNER_FIT):
        if not (np.isfinite(sample_period) and sample_period > 0):
            raise ValueError(f'sample_period must be > 0 s, got {sample_period!r}')
        self.sample_period = float(sample_period)
        self.lags = tuple((float(a), float(b)) for a, b in lags)
        self._operators: dict = {}
        self._state = None  # (batch shape, last inputs (S, rows), lag states (S, rows, n_lags))

    def reset(self) -> None:
        """Forget the wake: the next chunk starts from a steady history again."""
        self._state = None

    def _operator(self, rate: float, n: int):
        """(M, P, Z, D): output and end-state maps of one chunk of n samples at U / b = rate."""
        key = (rate, n)
        op = self._operators.get(key)
        if op is not None:
            return op
        amplitudes = np.array([a for a, _ in self.lags])
        m = np.zeros((n, n + 1))
        m[:, 1:] = np.eye(n) * (1.0 - amplitudes.sum())
        from_state = np.empty((n, len(self.lags)))
        end = np.empty((len(self.lags), n + 1))
        decay = np.empty(len(self.lags))
        for i, (a, beta) in enumerate(self.lags):
            h = beta * rate * self.sample_period
            e = np.exp(-h)
            g = -np.expm1(-h) / h if h > 0 else 1.0
            b0, b1 = 1.0 - g, g - e
            row = np.zeros(n + 1)  # z_n as a combination of [x_prev, x_0 .. x_{n-1}]
            for k in range(n):
                row *= e
                row[k] += b1
                row[k + 1] += b0
                m[k] += a * row
            end[i] = row
            powers = e ** np.arange(1, n + 1)
            from_state[:, i] = a * powers
            decay[i] = powers[-1]
        op = (m.T.copy(), from_state.T.copy(), end.T.copy(), decay)
        if len(self._operators) >= self._CACHE_SIZE:
            self._operators.pop(next(iter(self._operators)))
        self._operators[key] = op
        return op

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
        xs = np.stack([np.asarray(x, dtype=float) for x in signals])
        if xs.shape[-1] > self._BLOCK:  # the answer does not depend on the chunking
            parts = [
                self(list(xs[..., i:i + self._BLOCK]), convective_rate)
                for i in range(0, xs.shape[-1], self._BLOCK)
            ]
            return [np.concatenate(p, axis=-1) for p in zip(*parts, strict=True)]
        n_sig, shape = xs.shape[0], xs.shape[1:]
        batch, n = shape[:-1], shape[-1]
        rows = int(np.prod(batch))
        x = xs.reshape(n_sig, rows, n)
        rate = np.broadcast_to(np.asarray(convective_rate, dtype=float), batch + (1,))
        rate = rate.reshape(rows)
        if self._state is None or self._state[0] != (n_sig,) + batch:
            self._state = (
                (n_sig,) + batch,
                x[:, :, 0].copy(),
                np.repeat(x[:, :, :1], len(self.lags), axis=2),
            )
        _, last, lag_state = self._state
        extended = np.concatenate([last[:, :, None], x], axis=2)
        out = np.empty_like(x)
        new_state = np.empty_like(lag_state)
        rates, groups = np.unique(rate, return_inverse=True)
        for g, r in enumerate(rates):
            m, from_state, end, decay = self._operator(float(r), n)
            sel = slice(None) if rates.size == 1 else (groups == g)
            ext, z = extended[:, sel], lag_state[:, sel]
            out[:, sel] = ext @ m + z @ from_state
            new_state[:, sel] = ext @ end + z * decay
        self._state = ((n_sig,) + batch, x[:, :, -1].copy(), new_state)
        return list(out.reshape((n_sig,) + shape))
