# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Cycle-averaged thrust and power of a wing pair over one harmonic wingbeat (eqs 19-20).

Batched.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
import os
import threading
from typing import NamedTuple

import numpy as np
from wing_model.physics.inertia import DEFAULT_PITCH_AXIS
from wing_model.physics.kinematics import sin_cos
from wing_model.physics.lift_deficiency import PeriodicLiftDeficiency
from wing_model.physics.scratch import fresh, Scratch
from wing_model.physics.wing import (
    check_elements,
    check_hydro_model,
    check_retraction_model,
    DEFAULT_HYDRO_MODEL,
    DEFAULT_RETRACTION_MODEL,
    wing_core_components,
)

POWER_MODES = ('net', 'positive')
DEFAULT_POWER_MODE = 'net'
#: batch chunk size target, in design x time samples: the (T, N) temporaries stay cache-sized while
#: each numpy pass is long enough for two threads to overlap (2**14 gave no gain from a second
#: thread)
_CHUNK_SAMPLES = 1 << 15


class CyclePerformance(NamedTuple):
    """Cycle means for BOTH wings; every field shape (...)."""

    thrust: np.ndarray  #: N, mean body-X fluid force of both wings (positive forward)
    #: W, both wings, roll + pitch joint power per power_mode (β is constant: no retraction power)
    power: np.ndarray
    roll_power: np.ndarray  #: W, both wings
    pitch_power: np.ndarray  #: W, both wings
    peak_roll_torque: np.ndarray  #: N m, max |τ_roll| over the cycle, one joint
    peak_pitch_torque: np.ndarray  #: N m, max |τ_pitch| over the cycle, one joint


def cycle_mean(x, axis=-1) -> np.ndarray:
    """
    Mean over one period sampled at n equally spaced points, endpoint excluded.

    For such samples this is the exact period mean of any trigonometric polynomial of degree < n.

    Parameters
    ----------
    x
        samples, any shape; the period runs along ``axis``.
    axis
        time axis.

    """
    return np.mean(x, axis=axis)


def cycle_times(frequency, n_steps: int) -> np.ndarray:
    """Sample times t_k = k / (n f), k = 0..n−1 (endpoint excluded), s, shape (..., n)."""
    f = np.asarray(frequency, dtype=float)[..., None]
    return np.arange(n_steps) / (n_steps * f)


def _validate(n_steps, n_elements, power_mode):
    if power_mode not in POWER_MODES:
        raise ValueError(
            f'power_mode={power_mode!r} is invalid: use one of {", ".join(POWER_MODES)}'
        )
    if int(n_steps) != n_steps or n_steps < 2:
        raise ValueError(f'n_steps={n_steps!r} is invalid: use an integer >= 2')
    check_elements(n_elements)


def cycle_performance(
    semi_span,
    chord,
    retraction,
    roll_amplitude,
    pitch_amplitude,
    phase,
    frequency,
    forward_speed,
    *,
    fluid_density,
    cl_max,
    cd_max,
    wing_thickness,
    wing_density,
    n_steps=64,
    n_elements=20,
    power_mode=DEFAULT_POWER_MODE,
    added_mass=True,
    gyroscopic=True,
    pitch_axis=DEFAULT_PITCH_AXIS,
    added_pitch=True,
    retraction_model=DEFAULT_RETRACTION_MODEL,
    hydro_model=DEFAULT_HYDRO_MODEL,
    workers=None,
) -> CyclePerformance:
    """
    Thrust and power of both wings over one harmonic wingbeat, for a batch of designs.

    All design arguments broadcast to one batch shape (...). The wingbeat is sampled at ``n_steps``
    equally spaced instants, endpoint excluded, so means are exact periodic means.

    Parameters
    ----------
    semi_span, chord
        m.
    retraction
        β, rad.
    roll_amplitude, pitch_amplitude
        φ0 and θ0, rad.
    phase
        ψ, rad (π/2 gives the paper's eq 3).
    frequency
        f, Hz.
    forward_speed
        U, m/s.
    fluid_density
        kg/m^3.
    cl_max, cd_max
        eq 6-7 maxima.
    wing_thickness
        m.
    wing_density
        kg/m^3.
    n_steps
        samples per wingbeat.
    n_elements
        blade elements per wing.
    power_mode
        "net" (mean of τ q̇ per joint, the paper's; default) or "positive" (mean of
        max(τ q̇, 0) per joint, for drives that cannot regenerate).
    added_mass, gyroscopic, pitch_axis, added_pitch, retraction_model
        as in
        :func:`~wing_model.physics.wing.evaluate_wing` (retraction_model "fold", the default,
        or "sweep").
    hydro_model
        "paper" (default) or "unsteady" (docs/model.md §15): under "unsteady" the lift deficiency
        is the exact per-harmonic C(n k) of the periodic wake (PeriodicLiftDeficiency).
    workers
        threads over batch chunks of 2**15 design-samples (numpy releases the GIL);
        default None = one per CPU. Batches of one chunk (up to 1024 designs at 64 steps)
        always run in the calling thread. The results do not depend on it.

    Returns
    -------
        CyclePerformance, each field shape (...).

    """
    _validate(n_steps, n_elements, power_mode)
    check_retraction_model(retraction_model)
    unsteady = check_hydro_model(hydro_model) == 'unsteady'
    if workers is not None and (int(workers) != workers or workers < 1):
        raise ValueError(
            f'workers={workers!r} is invalid: use None (one thread per CPU) or an integer >= 1'
        )
    params = np.broadcast_arrays(
        *(
            np.asarray(v, dtype=float)
            for v in (
                semi_span,
                chord,
                retraction,
                roll_amplitude,
                pitch_amplitude,
                phase,
                frequency,
                forward_speed,
                fluid_density,
                cl_max,
                cd_max,
                wing_thickness,
                wing_density,
                pitch_axis,
            )
        )
    )
    shape = params[0].shape
    flat = [p.reshape(-1) for p in params]
    n = flat[0].size
    n_steps, n_elements = int(n_steps), int(n_elements)
    # Half-wave symmetry: sample k + n/2 is the mirror image (Z -> -Z) of sample k, with the same
    # body-X force, the same joint powers and opposite torques, so for even n the first half gives
    # exact means.
    n_eval = n_steps // 2 if n_steps % 2 == 0 else n_steps
    chunk = max(1, _CHUNK_SAMPLES // n_eval)
    out = np.empty((6, n))
    # time tables, shape (T, 1): ωt_k = 2πk/n for the samples t_k = k/(n f)
    wt = (2.0 * np.pi / n_steps) * np.arange(n_eval)[:, None]
    s_r, c_r = np.sin(wt), np.cos(wt)

    local = (
        threading.local()
    )  # one Scratch per thread: the n-th temporary of every chunk reuses one buffer
    multi_chunk = n > chunk

    def run(lo):
        # time-major layout: samples (T, N) against designs (N,), so every pass runs over long rows
        sl = slice(lo, min(n, lo + chunk))
        (s, c, beta, phi0, th0, psi, f, U, rho, cl, cd, t_w, rho_w, a) = (p[sl] for p in flat)
        # recycle the temporaries of the previous chunk (nothing to recycle otherwise)
        if multi_chunk:
            if not hasattr(local, 'scratch'):
                local.scratch = Scratch()
            take = local.scratch
            take.start((n_eval, len(s)))
        else:
            take = None
        tmp = fresh(take)
        # harmonic kinematics (eqs 1-3): sin(ωt + ψ) by the angle-addition formula, β constant
        w = 2.0 * np.pi * f
        s_psi, c_psi = np.sin(psi), np.cos(psi)
        theta = np.multiply(s_r, th0 * c_psi, out=fresh(take))  # θ0 sin(ωt + ψ)
        theta += np.multiply(c_r, th0 * s_psi, out=tmp)
        dphi = np.multiply(c_r, phi0 * w, out=fresh(take))
        dth = np.multiply(c_r, th0 * w * c_psi, out=fresh(take))
        dth -= np.multiply(s_r, th0 * w * s_psi, out=tmp)
        rate = (dphi, dth, None)
        accel = (
            np.multiply(s_r, -(phi0 * w * w), out=fresh(take)),
            np.multiply(theta, -(w * w), out=fresh(take)),
            None,
        )
        (ex, ey, ez), (fx, fy, fz), _, torque = wing_core_components(
            *sin_cos(theta, take),
            np.sin(beta),
            np.cos(beta),
            rate,
            accel,
            s,
            c,
            U,
            rho,
            cl_max=cl,
            cd_max=cd,
            wing_thickness=t_w,
            wing_density=rho_w,
            n_elements=n_elements,
            added_mass=added_mass,
            gyroscopic=gyroscopic,
            pitch_axis=a,
            added_pitch=added_pitch,
            retraction_model=retraction_model,
            hydro_model=hydro_model,
            # time-major samples of the first half period when n_eval < n_steps (half-wave
            # symmetry holds for the normal flow too: it has odd harmonics only)
            lift_deficiency=(
                PeriodicLiftDeficiency(f, axis=0, half_wave=n_eval < n_steps) if unsteady else None
            ),
            take=take,
        )
        means = []
        for i in range(2):
            p = np.multiply(torque[i], rate[i], out=tmp)
            if power_mode == 'positive':
                np.maximum(p, 0.0, out=p)
            means.append(2.0 * cycle_mean(p, axis=0))
        roll_p, pitch_p = means
        body_x = np.multiply(ex, fx, out=tmp)  # body X = R X̂ · F_wing
        body_x += np.multiply(ez, fz, out=ex)
        if not np.isscalar(fy):  # a spanwise wing-axis force only under "fold" with β ≠ 0
            body_x += np.multiply(ey, fy, out=ez)
        thrust = 2.0 * cycle_mean(body_x, axis=0)
        out[:, sl] = (
            thrust,
            roll_p + pitch_p,
            roll_p,
            pitch_p,
            np.abs(torque[0], out=tmp).max(axis=0),
            np.abs(torque[1], out=tmp).max(axis=0),
        )

    starts = range(0, n, chunk)
    if workers is None:
        workers = os.cpu_count() or 1
    workers = min(int(workers), len(starts))
    if workers > 1:
        # numpy releases the GIL in its loops
        with ThreadPoolExecutor(max_workers=workers) as pool:
            list(pool.map(run, starts))
    else:
        for lo in starts:
            run(lo)
    fields = [out[i].reshape(shape) for i in range(6)]
    return CyclePerformance(*fields)
