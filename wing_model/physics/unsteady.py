# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Closed forms of unsteady thin-aerofoil theory: the references of the unsteady option (issue 16).

A flat plate of half chord ``b`` (m) in a stream ``U`` (m/s), oscillating at ω (rad/s): reduced
frequency ``k = ω b / U`` (-). Sources: Theodorsen, "General theory of aerodynamic instability and
the mechanism of flutter", NACA Report 496 (1935); Garrick, "Propulsion of a flapping and
oscillating airfoil", NACA Report 567 (1936); R. T. Jones, "The unsteady lift of a wing of finite
aspect ratio", NACA Report 681 (1940), for the two-state approximation of Wagner's indicial
function (Wagner, ZAMM 5, 1925). Pure numpy/scipy, no ROS import; every function broadcasts.

These are the closed forms the unsteady option (lift_deficiency.py, unsteady_loads.py) is
validated against (test_physics_unsteady_model.py), and Jones's classical lag constants.
"""

from __future__ import annotations

import numpy as np

#: Jones's two-state approximation of Wagner's function: φ(s) = 1 - Σ A_i exp(-β_i s), s = U t / b.
WAGNER_JONES = ((0.165, 0.0455), (0.335, 0.3))


def theodorsen(k):
    """
    Return Theodorsen's lift deficiency function C(k) = F + iG, exact (Hankel functions).

    Parameters
    ----------
    k
        reduced frequency ω b / U (-), >= 0, any shape.

    Returns
    -------
        complex array of the shape of ``k``; C(0) = 1 (quasi-steady), C(k) -> 1/2 as k -> infinity.

    """
    from scipy.special import hankel2  # here: ~0.15 s of start-up for every node otherwise

    k = np.asarray(k, dtype=float)
    if np.any(k < 0) or not np.all(np.isfinite(k)):
        raise ValueError('reduced frequency k must be finite and >= 0')
    out = np.ones(k.shape, dtype=complex)
    moving = k > 0
    h1, h0 = hankel2(1, k[moving]), hankel2(0, k[moving])
    out[moving] = h1 / (h1 + 1j * h0)
    return out


def lag_response(k, lags):
    """
    Return the frequency response 1 - Σ A_i i k / (i k + β_i) of a sum of first-order lags.

    The C(k) of the Wagner function φ(s) = 1 - Σ A_i exp(-β_i s).

    Parameters
    ----------
    k
        reduced frequency (-), any shape.
    lags
        (A_i, β_i) pairs, e.g. :data:`WAGNER_JONES`.

    Returns
    -------
        complex array of the shape of ``k``.

    """
    ik = 1j * np.asarray(k, dtype=float)
    return 1.0 - sum(a * ik / (ik + beta) for a, beta in lags)


def theodorsen_jones(k):
    """
    Return the frequency response of Jones's two-state form, the state-space C(k) of a chunked run.

    :func:`lag_response` of :data:`WAGNER_JONES`; within 2.5 % of :func:`theodorsen` for k in
    0.05..1 (test_physics_unsteady.py). ``k`` (-) >= 0, any shape.
    """
    return lag_response(k, WAGNER_JONES)


def wagner_jones(s):
    """
    Return Jones's approximation of Wagner's indicial lift growth φ(s), 0.5 at s = 0, 1 as s grows.

    ``s``: distance travelled in half chords, U t / b (-), >= 0, any shape.
    """
    s = np.asarray(s, dtype=float)
    return 1.0 - sum(a * np.exp(-beta * s) for a, beta in WAGNER_JONES)


def garrick_plunge_thrust(k, plunge_amplitude):
    """
    Return Garrick's mean thrust coefficient of a plate in pure harmonic plunge.

    C_T = π k² (h0 / b)² (F² + G²), on ½ ρ U² c with c = 2 b (NACA Report 567): the leading-edge
    suction of attached flow minus the induced drag of the shed wake.

    Parameters
    ----------
    k
        reduced frequency ω b / U (-), >= 0.
    plunge_amplitude
        h0 / b, plunge amplitude in half chords (-).

    """
    c = theodorsen(k)
    return np.pi * np.asarray(k) ** 2 * np.asarray(plunge_amplitude) ** 2 * np.abs(c) ** 2


def theodorsen_lift(k, plunge_amplitude, pitch_amplitude, pivot=-0.5):
    """
    Return the complex lift-coefficient amplitude of a plate in harmonic plunge and pitch.

    h(t) = h0 e^{iωt} (positive down), α(t) = α0 e^{iωt} (nose up) about the pivot x = a b
    (a = -1/2: the quarter chord). Theodorsen's lift, on ½ ρ U² (2 b)::

        C_L = π (-k² ĥ + i k α0 + a k² α0) + 2 π C(k) (i k ĥ + α0 + i k (1/2 - a) α0),  ĥ = h0 / b

    the first term non-circulatory (added mass), the second circulatory; k -> 0 gives the
    quasi-steady 2 π α0.

    Parameters
    ----------
    k
        reduced frequency ω b / U (-), >= 0.
    plunge_amplitude
        h0 / b (-), complex for a phase.
    pitch_amplitude
        α0 (rad), complex for a phase.
    pivot
        a, the pitch axis in half chords aft of mid-chord (-).

    """
    k = np.asarray(k, dtype=float)
    h = np.asarray(plunge_amplitude, dtype=complex)
    alpha = np.asarray(pitch_amplitude, dtype=complex)
    added = np.pi * (-(k**2) * h + 1j * k * alpha + pivot * k**2 * alpha)
    circulatory = 2 * np.pi * theodorsen(k) * (1j * k * h + alpha + 1j * k * (0.5 - pivot) * alpha)
    return added + circulatory
