# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Element loads of the ``unsteady`` hydro model beyond the harmonic law (docs/model.md §15).

The circulatory force is the paper's harmonic law evaluated at the effective flow (w_x, C[Q]),
C[Q] the lift-deficient three-quarter-chord normal velocity (``wing.py``). This module adds what
the harmonic law lacks:

* leading-edge suction in attached flow, Garrick's S = (π ρ b / 2)(2 C[Q] − b α̇)² per unit span
  (NACA Report 567), scaled by C_Lmax / π so that it belongs to the law's own small-angle lift
  slope 2 C_Lmax (thin-aerofoil theory when C_Lmax = π). It hands over to the harmonic law's
  chordwise force as the effective incidence grows: full suction up to :data:`SUCTION_HANDOVER`
  [0], none from [1] on (linear in sin² α between), none in reversed flow. Why: a sharp flat
  plate keeps its suction only while the flow stays attached at the leading edge, a few degrees;
  past that the suction is lost (Polhamus's analogy) and the force turns normal to the plate, as
  the paper's law with C_Lmax = C_Dmax has it.
* the non-circulatory force of the free stream over the pitching plate, π ρ b² (−U ė_z) per unit
  span at the three-quarter chord (Theodorsen's π ρ b² U α̇ term and its moment, NACA Report
  496). The plate-acceleration part of the non-circulatory load is the added-mass inertia I_A,
  already in the moment equation (wing.py), so it is not added again.

Vectorised over (..., ) rows and E elements; no ROS import.
"""

from __future__ import annotations

import numpy as np
from wing_model.physics.blade_element import linear_flow_loads

#: effective incidence (rad) up to which the leading-edge suction is full, and from which none
SUCTION_HANDOVER = (np.radians(10.0), np.radians(20.0))
_TINY = np.finfo(float).tiny


def suction_weight(w_x, w_c, handover=SUCTION_HANDOVER):
    """
    Return the share of leading-edge suction kept: 1 in attached flow, 0 once separated.

    Parameters
    ----------
    w_x
        chordwise relative flow, m/s (negative: flow from the leading edge), any shape.
    w_c
        effective (lift-deficient) normal flow, m/s, same shape.
    handover
        (full, none) effective incidences, rad, 0 < full < none < π/2.

    Returns
    -------
        weight in [0, 1], shape of the inputs: linear in sin² α between the two angles, 0 where
        w_x >= 0 (reversed flow).

    """
    w_x = np.asarray(w_x, dtype=float)
    w_c2 = np.square(np.asarray(w_c, dtype=float))
    speed2 = np.maximum(w_x * w_x + w_c2, _TINY)
    return _weight(w_c2, speed2, w_x, *_handover_constants(handover))


def _handover_constants(handover):
    lo, hi = np.sin(handover[0]) ** 2, np.sin(handover[1]) ** 2
    return 1.0 + lo / (hi - lo), 1.0 / (hi - lo)


def _weight(w_c2, speed2, w_x, offset, slope, out=None):
    """:func:`suction_weight` from w_c², V² (floored > 0) and w_x (the arrays are not changed)."""
    t = np.divide(w_c2, speed2, out=out)  # sin² α
    t *= -slope
    t += offset
    np.clip(t, 0.0, 1.0, out=t)
    t *= w_x < 0.0  # reversed flow: no suction
    return t


def suction_correction(
    a_x, b_x, a_c, b_c, pitch_rate, xi, semi_span, chord, fluid_density, cl_max, cd_max,
    rows_per_chunk: int = 2048,
):
    """
    Return the chordwise force and root yaw moment that turn the law's chordwise force to suction.

    Per element j: w_j (S_j − F_x,j), with F_x,j the harmonic law's chordwise force at the
    effective flow, S_j the suction (module docstring) and w_j :func:`suction_weight`. Worked in
    cache-sized blocks of (E, rows); the element flows and the spanwise sums are matrix products.

    Parameters
    ----------
    a_x, b_x
        chordwise flow w_x = a_x + b_x ξ, m/s, broadcastable to one shape (...).
    a_c, b_c
        effective normal flow C[Q] = a_c + b_c ξ, m/s, (...).
    pitch_rate
        ω_y of the strip axes, rad/s (α̇ = −ω_y), (...).
    xi
        element midpoints r_j / s, shape (E,).
    semi_span, chord
        strip span s and chord c, m, (...).
    fluid_density
        ρ, kg/m^3, (...).
    cl_max, cd_max
        harmonic-law maxima, (...).
    rows_per_chunk
        (...) entries per block.

    Returns
    -------
        (ΔF_x, ΔM_z): N and N m in the strip axes, each shape (...); ΔM_z = −Σ r_j ΔF_x,j.

    """
    c = np.asarray(chord, dtype=float)
    cl = np.asarray(cl_max, dtype=float)
    rows_in = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (a_x, b_x, a_c, b_c, pitch_rate, c, cl, cd_max))
    )
    shape = rows_in[0].shape
    ax, bx, ac, bc, q, c_r, cl_r, cd_r = (v.reshape(-1) for v in rows_in)
    flow_x, flow_c = np.stack([ax, bx]), np.stack([ac, bc])
    lead_rate = 0.5 * c_r * q  # b α̇ term of Garrick's suction, m/s
    law_gain = cd_r - cl_r
    suction_gain = 0.25 * cl_r
    xi = np.asarray(xi, dtype=float)
    table = np.stack([np.ones_like(xi), xi], axis=1)  # (E, 2)
    lo, inv_width = _handover_constants(SUCTION_HANDOVER)
    rows = ax.size
    # Σ_j ξ_j^k w_j S_j / suction_gain and Σ_j ξ_j^k w_j F_x,j / law_gain, k = 0, 1
    sums = np.empty((2, 2, rows))
    step = max(1, min(rows_per_chunk, rows))
    for start in range(0, rows, step):
        blk = slice(start, min(rows, start + step))
        w_x = table @ flow_x[:, blk]
        w_c = table @ flow_c[:, blk]
        speed = np.multiply(w_x, w_x)
        w_c2 = np.multiply(w_c, w_c)
        speed += w_c2
        np.maximum(speed, _TINY, out=speed)  # V², floored where the flow vanishes
        weight = _weight(w_c2, speed, w_x, lo, inv_width)
        np.sqrt(speed, out=speed)
        law = np.multiply(w_c2, w_x, out=w_c2)
        law /= speed
        law *= weight
        w_c *= 2.0  # the suction's 2 C[Q] − b α̇, squared
        w_c += lead_rate[blk]
        w_c *= w_c
        w_c *= weight
        np.matmul(table.T, w_c, out=sums[0, :, blk])
        np.matmul(table.T, law, out=sums[1, :, blk])
    sums = suction_gain * sums[0] - law_gain * sums[1]
    s = np.asarray(semi_span, dtype=float)
    per_element = fluid_density * c * s / xi.size
    force = per_element * sums[0].reshape(shape)
    moment = -(per_element * s) * sums[1].reshape(shape)
    return force, moment


def apparent_camber_force(forward_speed, roll_axis_rate_z, semi_span, chord, fluid_density):
    """
    Return the non-circulatory normal force of the stream over the moving plate, N.

    π ρ b² (−U ė_z) per unit span, uniform along the span (b = c / 2; e_z the z component of body
    X̂ in the strip axes, so −U ė_z is the stream's part of the mid-chord normal-velocity rate).
    It acts at the three-quarter chord: root roll moment ΔF s / 2, pitch moment −x_¾ ΔF.

    Parameters
    ----------
    forward_speed
        U, m/s, (...).
    roll_axis_rate_z
        ė_z, 1/s, (...).
    semi_span, chord
        m, (...).
    fluid_density
        kg/m^3, (...).

    Returns
    -------
        normal force, shape (...).

    """
    b = 0.5 * np.asarray(chord, dtype=float)
    return (np.pi * fluid_density) * b * b * semi_span * (-forward_speed) * roll_axis_rate_z


def unsteady_strip_loads(
    flow, o_x, o_y, roll_axis, xi, span, c, x_cp, U, rho, cl_max, cd_max, lift_deficiency
):
    """
    Return the strip-axis force and root moment of the ``unsteady`` model (docs/model.md §15).

    The harmonic law at the lift-deficient three-quarter-chord normal flow, at the quarter chord
    (:func:`~wing_model.physics.blade_element.linear_flow_loads`), plus
    :func:`suction_correction` and :func:`apparent_camber_force`.

    Parameters
    ----------
    flow
        (a_x, b_x, a_z, b_z): the quarter-chord flow w = a + b ξ of the strips, m/s, each (...).
    o_x, o_y
        strip-axis angular velocity components, rad/s, (...).
    roll_axis
        (e_x, e_y, e_z): body X̂ in the strip axes, (...) or scalars.
    xi
        element midpoints r_j / s, (E,).
    span, c, x_cp
        strip span, chord, quarter-chord position aft of the pitch axis (negative aft), m.
    U
        forward speed, m/s.
    rho, cl_max, cd_max
        fluid density (kg/m^3) and harmonic-law maxima.
    lift_deficiency
        the wake operator C[·] (lift_deficiency.py) for this array layout.

    Returns
    -------
        ((F_x, 0.0, F_z), (M_x, M_y, M_z)) in the strip axes, N and N m.

    """
    a_x, b_x, a_z, b_z = flow
    half = 0.5 * c
    three_quarter = x_cp - half  # chordwise position of the three-quarter chord, m
    a_c, b_c = lift_deficiency((a_z - o_y * half, b_z), U / half)
    (fx, _, fz), (mx, my, mz) = linear_flow_loads(
        a_x, b_x, a_c, b_c, xi, span, c, x_cp, rho, cl_max, cd_max
    )
    dfx, dmz = suction_correction(a_x, b_x, a_c, b_c, o_y, xi, span, c, rho, cl_max, cd_max)
    ex, ey, _ = roll_axis
    e_z_rate = o_y * ex - o_x * ey  # d/dt of body X̂'s z component in the strip axes
    fn = apparent_camber_force(U, e_z_rate, span, c, rho)
    return (fx + dfx, 0.0, fz + fn), (mx + fn * (0.5 * span), my - three_quarter * fn, mz + dmz)
