# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Quasi-steady blade-element hydrodynamics (paper eqs 4-7), vectorised over (..., T, E).

Every element j is a spanwise strip of width dr = s/E centred at r_j. Its reference point (centre
of pressure, quarter chord) is p_j = (x_cp, r_j, 0) in wing axes with x_cp = (a − ¼) c. The fluid
velocity relative to that point, in wing axes, is w = −U R X̂ − ω × p_j; its spanwise (y) part is
dropped. With û = (w_x, w_z)/V the in-plane flow direction and α the angle of attack (flow from
below the chord positive), sin 2α V² = 2 w_x w_z and (1 − cos 2α) V² = 2 w_z², so

    dD = ½ρ c dr C_Dmax (1 − cos 2α) V²  along û
    dL = ½ρ c dr C_Lmax sin 2α V²        along û × ŷ

which gives the trigonometry-free element force in wing axes
    dF = ρ c dr (w_z / V) [C_Lmax w_x (−w_z, 0, w_x) + C_Dmax w_z (w_x, 0, w_z)].
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import numpy as np
from wing_model.physics.scratch import fresh, give

_TINY = np.finfo(float).tiny  # keeps w_z / V finite (= 0) where V = 0
_SPEED_FLOOR = 1e-6  #: smallest V / (flow scale) used by inverse_speed_moments


class ElementFlow(NamedTuple):
    """In-plane relative flow at every element, wing axes, each shape (..., T, E)."""

    w_x: np.ndarray  #: m/s, chordwise component of the fluid velocity relative to the element
    w_z: np.ndarray  #: m/s, normal component
    r: np.ndarray  #: m, element midpoints, shape (..., 1, E)
    x_cp: np.ndarray  #: m, chordwise position of the reference point, shape (..., 1, 1)


def element_flow(omega_wing, roll_axis_wing, r, x_cp, forward_speed) -> ElementFlow:
    """
    Relative fluid velocity w = −U R X̂ − ω × p at each element, x and z wing components.

    ω × p with p = (x_cp, r, 0) has x = −ω_z r and z = ω_x r − ω_y x_cp.

    Parameters
    ----------
    omega_wing
        wing angular velocity in wing axes, rad/s, shape (..., T, 3).
    roll_axis_wing
        body X̂ in wing axes (first column of R), shape (..., T, 3).
    r
        element midpoints, m, shape (..., E).
    x_cp
        reference point chordwise coordinate, m, shape (...).
    forward_speed
        U, m/s, shape (...).

    Returns
    -------
        ElementFlow with w_x, w_z of shape (..., T, E).

    """
    r = np.asarray(r, dtype=float)[..., None, :]
    x_cp = np.asarray(x_cp, dtype=float)[..., None, None]
    U = np.asarray(forward_speed, dtype=float)[..., None]
    ox, oy, oz = omega_wing[..., 0, None], omega_wing[..., 1], omega_wing[..., 2, None]
    ex, ez = roll_axis_wing[..., 0], roll_axis_wing[..., 2]
    w_x = (
        oz * r
    )  # (fewest full-size passes: the (..., T) terms are formed before broadcasting over E)
    w_x -= (U * ex)[..., None]
    w_z = ox * r
    np.subtract((oy * x_cp[..., 0] - U * ez)[..., None], w_z, out=w_z)
    return ElementFlow(w_x, w_z, r, x_cp)


def heave_velocity(flow: ElementFlow, omega_wing, roll_axis_wing, forward_speed) -> np.ndarray:
    """
    Element velocity normal to the chord due to the wing motion (the paper's heave), m/s.

    (..., T, E).

    It is −(w_z + U R X̂ · ẑ): at θ = 0 this equals φ̇ r cos β (positive on the downstroke).
    """
    U = np.asarray(forward_speed, dtype=float)[..., None, None]
    return -(flow.w_z + U * roll_axis_wing[..., 2, None])


def element_forces(flow: ElementFlow, chord, dr, fluid_density, cl_max, cd_max):
    """
    Hydrodynamic force on every element in wing axes (x and z; y is zero), N, each (..., T, E).

    Reference implementation of the module formula (the batched path uses
    :func:`linear_flow_loads`).

    Parameters
    ----------
    flow
        relative flow from :func:`element_flow`.
    chord
        c, m, shape (...).
    dr
        strip width, m, shape (...).
    fluid_density
        ρ, kg/m^3, shape (...).
    cl_max
        C_Lmax of the harmonic lift law (eq 6), shape (...).
    cd_max
        C_Dmax of the harmonic drag law (eq 7), shape (...).

    Returns
    -------
        (dF_x, dF_z), each shape (..., T, E).

    """

    def col(v):
        return np.asarray(v, dtype=float)[..., None, None]

    k = col(fluid_density) * col(chord) * col(dr)
    cl, cd = col(cl_max), col(cd_max)
    wx, wz = flow.w_x, flow.w_z
    scale = k * wz / np.sqrt(wx * wx + wz * wz + _TINY)
    return scale * (cd - cl) * wx * wz, scale * (cl * wx * wx + cd * wz * wz)


def inverse_speed_moments(c0, c1, c2, xi, n_max: int = 4, rows_per_chunk: int = 4096):
    """
    Spanwise moments Σ_j ξ_j^n / V_j, n = 0..n_max, of a speed with V_j² = c0 + c1 ξ_j + c2 ξ_j².

    The element stage of :func:`linear_flow_loads`: per element only V², its clamp, √ and 1/V are
    formed, each as one pass over a (E, rows) block (V² and the moments are matrix products).
    V² is floored at (1e-6)² (c0 + c2), i.e. V at 10⁻⁶ of the flow scale |a| + |b| (and at the
    smallest normal float): where the flow nearly vanishes at an element, its exact contribution
    P/V ~ V² to the sums of :func:`linear_flow_loads` is below 10⁻¹² of the total anyway, and the
    floor bounds the rounding of the moment combination there (~10⁻¹⁶ / 10⁻⁶ relative) instead of
    letting 1/V explode.

    Parameters
    ----------
    c0, c1, c2
        quadratic coefficients of V², m^2/s^2, broadcastable to one shape (...).
    xi
        element midpoints over the semi-span, r_j / s, shape (E,).
    n_max
        highest moment order.
    rows_per_chunk
        (...) entries per block of E elements (keeps the block cache-sized).

    Returns
    -------
        shape (n_max + 1, ...), s/m.

    """
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (c0, c1, c2)))
    shape = arrays[0].shape
    coef = np.empty((3,) + shape)
    for i, v in enumerate(arrays):
        coef[i] = v
    return _moments(coef, xi, n_max, rows_per_chunk)


def any_nonzero(x) -> bool:
    """``np.any(x)`` of a scalar or array, without np.any's Python wrapper on every call."""
    return bool(np.asarray(x).any())


@functools.lru_cache(maxsize=64)
def element_midpoints(n_elements: int) -> np.ndarray:
    """Read-only ξ_j = (j + ½) / E of E equal strips, shape (E,)."""
    xi = (np.arange(n_elements) + 0.5) / n_elements
    xi.setflags(write=False)
    return xi


@functools.lru_cache(maxsize=16)
def _element_tables(xi_bytes: bytes, n_max: int):
    """Read-only [1, ξ, ξ²] (E, 3) and [ξ^n] (n_max + 1, E) tables for the element midpoints ξ."""
    xi = np.frombuffer(xi_bytes, dtype=float)
    quad = np.stack([np.ones_like(xi), xi, xi * xi], axis=1)
    powers = xi[None, :] ** np.arange(n_max + 1)[:, None]
    for t in (quad, powers):
        t.setflags(write=False)
    return quad, powers


def _moments(coef, xi, n_max, rows_per_chunk, take=None):
    """
    :func:`inverse_speed_moments` of coef = [c0, c1, c2], shape (3, ...); ``take``.

    A Scratch or None.
    """
    shape = coef.shape[1:]
    coef = coef.reshape(3, -1)
    rows = coef.shape[1]
    # floor on V²: _SPEED_FLOOR² (c0 + c2) (for V = |a + b ξ|, c0 + c2 = |a|² + |b|²), at least
    # tiny
    floor = np.add(coef[0], coef[2], out=None if take is None else take(shape=(rows,)))
    floor *= _SPEED_FLOOR**2
    floor += _TINY
    xi = np.asarray(xi, dtype=float)
    n_e = xi.size
    quad, powers = _element_tables(xi.tobytes(), n_max)
    step = max(1, min(rows_per_chunk, rows))
    out = np.empty((n_max + 1, rows)) if take is None else take(shape=(n_max + 1, rows))
    buf = np.empty(n_e * step) if take is None else take(shape=(n_e * step,))
    for lo in range(0, rows, step):
        hi = min(rows, lo + step)
        v = buf[: n_e * (hi - lo)].reshape(n_e, hi - lo)
        np.matmul(quad, coef[:, lo:hi], out=v)  # V²
        np.maximum(v, floor[lo:hi], out=v)
        np.sqrt(v, out=v)
        np.divide(1.0, v, out=v)
        np.matmul(powers, v, out=out[:, lo:hi])
    give(take, floor, buf)
    return out.reshape((n_max + 1,) + shape)


def linear_flow_loads(
    a_x,
    b_x,
    a_z,
    b_z,
    xi,
    semi_span,
    chord,
    x_cp,
    fluid_density,
    cl_max,
    cd_max,
    rows_per_chunk: int = 4096,
    take=None,
):
    """
    Blade-element force and root moment (wing axes) for a flow linear along the span.

    The flow at element j is W = a + b ξ_j.

    The wing-axis flow of a rigid wing is linear in r: w_x = −U e_x + ω_z r and
    w_z = −U e_z + ω_y x_cp − ω_x r, so with r = s ξ only four (...) arrays describe it. The
    element forces per ρ c dr are dF_x = (C_D − C_L) w_x w_z²/V and dF_z = w_z (C_L w_x² + C_D
    w_z²)/V: cubic polynomials in ξ over V. Their spanwise sums Σ ξ^k P(ξ_j)/V_j (k = 0 for the
    force, 1 for the root moment) are therefore combinations of the moments M_n = Σ ξ_j^n / V_j, n
    = 0..4 (:func:`inverse_speed_moments`), so the per-element work is only V and 1/V. Equal to the
    element-by-element :func:`element_forces` up to rounding (cancellation grows only where the
    flow nearly vanishes at an element, |w_j| ≪ |a| + |b|).

    Parameters
    ----------
    a_x, b_x, a_z, b_z
        m/s, broadcastable to one shape (...).
    xi
        r_j / s, shape (E,).
    semi_span, chord, x_cp
        m, broadcastable to (...).
    fluid_density
        kg/m^3, broadcastable to (...).
    cl_max, cd_max
        eq 6-7 maxima, broadcastable to (...).
    rows_per_chunk
        passed to :func:`inverse_speed_moments`.
    take
        optional factory of work arrays (a :class:`~wing_model.physics.scratch.Scratch` whose
        chunk shape is (...)); None allocates.

    Returns
    -------
        ((F_x, F_y, F_z), (M_x, M_y, M_z)): N and N m, wing axes, each shape (...); F_y is 0.0
        (scalar), and so is M_y when x_cp is 0 everywhere.

    """
    flow = [np.asarray(v, dtype=float) for v in (a_x, b_x, a_z, b_z)]
    if len({f.shape for f in flow}) > 1:  # one shape already (the usual case): no views needed
        flow = np.broadcast_arrays(*flow)
    a_x, b_x, a_z, b_z = flow
    # few (...) arrays, reused in place; w_x² = x0 + 2 x1 ξ + x2 ξ², w_z² likewise, V² = c0 + c1 ξ
    # + c2 ξ²
    xs, zs, coef = (np.empty((9,) + a_x.shape) if take is None else take(9)).reshape(
        (3, 3) + a_x.shape
    )
    for out, (p, q) in zip((xs, zs), ((a_x, b_x), (a_z, b_z)), strict=True):
        np.multiply(p, p, out=out[0])
        np.multiply(p, q, out=out[1])
        np.multiply(q, q, out=out[2])
    np.add(xs, zs, out=coef)
    coef[1] *= 2.0
    m = _moments(coef, xi, 4, rows_per_chunk, take)
    cl = np.asarray(cl_max, dtype=float)
    cd = np.asarray(cd_max, dtype=float)
    # H_n = Σ ξ^n Q(ξ)/V for the quadratics Q = w_z² and C_L w_x² + C_D w_z², n = 0..2
    zs[1] *= 2.0
    h_x, tmp = coef, (np.empty_like(coef) if take is None else take(3))  # coef is free again
    np.multiply(zs[0], m[0:3], out=h_x)
    h_x += np.multiply(zs[1], m[1:4], out=tmp)
    h_x += np.multiply(zs[2], m[2:5], out=tmp)
    xs *= cl
    xs[1] *= 2.0
    xs += np.multiply(zs, cd, out=zs)  # zs is not needed after this
    h_z = zs
    np.multiply(xs[0], m[0:3], out=h_z)
    h_z += np.multiply(xs[1], m[1:4], out=tmp)
    h_z += np.multiply(xs[2], m[2:5], out=tmp)
    s_x, s_z, t2 = (
        xs[0:2],
        m[0:2],
        xs[2],
    )  # Σ ξ^k w_x w_z²/V and Σ ξ^k w_z (C_L w_x² + C_D w_z²)/V, k = 0, 1
    for out, h, (p, q) in ((s_x, h_x, (a_x, b_x)), (s_z, h_z, (a_z, b_z))):
        for kk in range(2):
            np.multiply(p, h[kk], out=out[kk])
            out[kk] += np.multiply(q, h[kk + 1], out=t2)
    s = np.asarray(semi_span, dtype=float)
    k = np.asarray(fluid_density, dtype=float) * np.asarray(chord, dtype=float) * s / len(xi)
    kd = k * (cd - cl)
    fx = np.multiply(s_x[0], kd, out=fresh(take))
    fz = np.multiply(s_z[0], k, out=fresh(take))
    mx = np.multiply(s_z[1], k * s, out=fresh(take))
    mz = np.multiply(s_x[1], -(kd * s), out=fresh(take))
    give(take, xs, m, tmp)  # xs: the (3, 3, ...) block
    x_cp = np.asarray(x_cp, dtype=float)
    my = np.multiply(fz, -x_cp, out=fresh(take)) if any_nonzero(x_cp) else 0.0
    return (fx, 0.0, fz), (mx, my, mz)
