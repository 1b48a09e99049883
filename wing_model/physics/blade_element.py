"""Quasi-steady blade-element hydrodynamics (paper eqs 4-7), vectorised over (..., T, E).

Every element j is a spanwise strip of width dr = s/E centred at r_j. Its reference point (centre of
pressure, quarter chord) is p_j = (x_cp, r_j, 0) in wing axes with x_cp = (a − ¼) c. The fluid velocity
relative to that point, in wing axes, is w = −U R X̂ − ω × p_j; its spanwise (y) part is dropped.
With û = (w_x, w_z)/V the in-plane flow direction and α the angle of attack (flow from below the
chord positive), sin 2α V² = 2 w_x w_z and (1 − cos 2α) V² = 2 w_z², so

    dD = ½ρ c dr C_Dmax (1 − cos 2α) V²  along û
    dL = ½ρ c dr C_Lmax sin 2α V²        along û × ŷ

which gives the trigonometry-free element force in wing axes
    dF = ρ c dr (w_z / V) [C_Lmax w_x (−w_z, 0, w_x) + C_Dmax w_z (w_x, 0, w_z)].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

_TINY = np.finfo(float).tiny  # keeps w_z / V finite (= 0) where V = 0


class ElementFlow(NamedTuple):
    """In-plane relative flow at every element, wing axes, each shape (..., T, E)."""

    w_x: np.ndarray  #: m/s, chordwise component of the fluid velocity relative to the element
    w_z: np.ndarray  #: m/s, normal component
    r: np.ndarray  #: m, element midpoints, shape (..., 1, E)
    x_cp: np.ndarray  #: m, chordwise position of the reference point, shape (..., 1, 1)


def element_flow(omega_wing, roll_axis_wing, r, x_cp, forward_speed) -> ElementFlow:
    """Relative fluid velocity w = −U R X̂ − ω × p at each element, x and z wing components.

    ω × p with p = (x_cp, r, 0) has x = −ω_z r and z = ω_x r − ω_y x_cp.

    Args:
        omega_wing: wing angular velocity in wing axes, rad/s, shape (..., T, 3).
        roll_axis_wing: body X̂ in wing axes (first column of R), shape (..., T, 3).
        r: element midpoints, m, shape (..., E).
        x_cp: reference point chordwise coordinate, m, shape (...).
        forward_speed: U, m/s, shape (...).

    Returns:
        ElementFlow with w_x, w_z of shape (..., T, E).
    """
    r = np.asarray(r, dtype=float)[..., None, :]
    x_cp = np.asarray(x_cp, dtype=float)[..., None, None]
    U = np.asarray(forward_speed, dtype=float)[..., None]
    ox, oy, oz = omega_wing[..., 0, None], omega_wing[..., 1], omega_wing[..., 2, None]
    ex, ez = roll_axis_wing[..., 0], roll_axis_wing[..., 2]
    w_x = oz * r  # (fewest full-size passes: the (..., T) terms are formed before broadcasting over E)
    w_x -= (U * ex)[..., None]
    w_z = ox * r
    np.subtract((oy * x_cp[..., 0] - U * ez)[..., None], w_z, out=w_z)
    return ElementFlow(w_x, w_z, r, x_cp)


def heave_velocity(flow: ElementFlow, omega_wing, roll_axis_wing, forward_speed) -> np.ndarray:
    """Element velocity normal to the chord due to the wing motion (the paper's heave), m/s, (..., T, E).

    It is −(w_z + U R X̂ · ẑ): at θ = 0 this equals φ̇ r cos β (positive on the downstroke).
    """
    U = np.asarray(forward_speed, dtype=float)[..., None, None]
    return -(flow.w_z + U * roll_axis_wing[..., 2, None])


def element_forces(flow: ElementFlow, chord, dr, fluid_density, cl_max, cd_max):
    """Hydrodynamic force on every element in wing axes (x and z; y is zero), N, each (..., T, E).

    Reference implementation of the module formula (the batched path uses :func:`blade_sums`).

    Args:
        flow: relative flow from :func:`element_flow`.
        chord: c, m, shape (...).
        dr: strip width, m, shape (...).
        fluid_density: ρ, kg/m^3, shape (...).
        cl_max: C_Lmax of the harmonic lift law (eq 6), shape (...).
        cd_max: C_Dmax of the harmonic drag law (eq 7), shape (...).

    Returns:
        (dF_x, dF_z), each shape (..., T, E).
    """
    def col(v):
        return np.asarray(v, dtype=float)[..., None, None]

    k = col(fluid_density) * col(chord) * col(dr)
    cl, cd = col(cl_max), col(cd_max)
    wx, wz = flow.w_x, flow.w_z
    scale = k * wz / np.sqrt(wx * wx + wz * wz + _TINY)
    return scale * (cd - cl) * wx * wz, scale * (cl * wx * wx + cd * wz * wz)


def blade_sums(w_x, w_z, xi, out=None, work=None):
    """Spanwise sums of the three element terms that fix the blade-element loads.

    With V = |(w_x, w_z)| the element force per ρ c dr is
    dF_x = (C_D − C_L) w_x w_z²/V and dF_z = C_L w_z V + (C_D − C_L) w_z³/V, so force and root moment
    follow from Σ_j ξ_j^k Q_j (k = 0, 1) of Q = (w_x w_z²/V, w_z V, w_z³/V); see :func:`blade_loads`.

    Args:
        w_x, w_z: relative flow, m/s, shape (M, E) (overwritten when ``work`` is given).
        xi: element midpoints over the semi-span, r_j / s, shape (E,).
        out: optional result array, shape (3, M, 2).
        work: optional scratch, shape (5, M, E): reuse it to avoid allocations in loops.

    Returns:
        shape (3 terms, M, 2 moments k), m^2/s^2.
    """
    w_x, w_z = np.broadcast_arrays(np.asarray(w_x, dtype=float), np.asarray(w_z, dtype=float))
    m, n_e = w_x.shape
    if work is None:
        work = np.empty((5, m, n_e))
    terms, speed, wz2 = work[:3], work[3], work[4]
    np.multiply(w_x, w_x, out=speed)
    np.multiply(w_z, w_z, out=wz2)
    np.add(speed, wz2, out=speed)
    np.add(speed, _TINY, out=speed)
    np.sqrt(speed, out=speed)
    np.multiply(w_z, speed, out=terms[1])
    np.divide(wz2, speed, out=wz2)  # w_z² / V
    np.multiply(w_x, wz2, out=terms[0])
    np.multiply(w_z, wz2, out=terms[2])
    weights = np.stack([np.ones_like(xi), xi], axis=-1)
    res = np.matmul(terms.reshape(3 * m, n_e), weights, out=None if out is None else out.reshape(3 * m, 2))
    return res.reshape(3, m, 2)


def inverse_speed_moments(c0, c1, c2, xi, n_max: int = 4, rows_per_chunk: int = 4096):
    """Spanwise moments Σ_j ξ_j^n / V_j, n = 0..n_max, of a speed with V_j² = c0 + c1 ξ_j + c2 ξ_j².

    The element stage of :func:`linear_flow_loads`: per element only V², its clamp, √ and 1/V are
    formed, each as one pass over a (E, rows) block (V² and the moments are matrix products).
    V² is clamped at the smallest normal float, so a vanishing flow gives a finite 1/V.

    Args:
        c0, c1, c2: quadratic coefficients of V², m^2/s^2, broadcastable to one shape (...).
        xi: element midpoints over the semi-span, r_j / s, shape (E,).
        n_max: highest moment order.
        rows_per_chunk: (...) entries per block of E elements (keeps the block cache-sized).

    Returns:
        shape (n_max + 1, ...), s/m.
    """
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (c0, c1, c2)))
    shape = arrays[0].shape
    rows = arrays[0].size
    coef = np.empty((3, rows))
    for i, v in enumerate(arrays):
        coef[i] = v.reshape(-1)
    xi = np.asarray(xi, dtype=float)
    n_e = xi.size
    quad = np.stack([np.ones_like(xi), xi, xi * xi], axis=1)  # (E, 3)
    powers = xi[None, :] ** np.arange(n_max + 1)[:, None]  # (n_max + 1, E)
    out = np.empty((n_max + 1, rows))
    step = max(1, min(rows_per_chunk, rows))
    buf = np.empty(n_e * step)
    for lo in range(0, rows, step):
        hi = min(rows, lo + step)
        v = buf[:n_e * (hi - lo)].reshape(n_e, hi - lo)
        np.matmul(quad, coef[:, lo:hi], out=v)  # V²
        np.maximum(v, _TINY, out=v)
        np.sqrt(v, out=v)
        np.divide(1.0, v, out=v)
        np.matmul(powers, v, out=out[:, lo:hi])
    return out.reshape((n_max + 1,) + shape)


def linear_flow_loads(a_x, b_x, a_z, b_z, xi, semi_span, chord, x_cp, fluid_density, cl_max, cd_max,
                      rows_per_chunk: int = 4096):
    """Blade-element force and root moment (wing axes) for a flow linear along the span, w = a + b ξ_j.

    The wing-axis flow of a rigid wing is linear in r: w_x = −U e_x + ω_z r and
    w_z = −U e_z + ω_y x_cp − ω_x r, so with r = s ξ only four (...) arrays describe it. The element
    forces per ρ c dr are dF_x = (C_D − C_L) w_x w_z²/V and dF_z = w_z (C_L w_x² + C_D w_z²)/V: cubic
    polynomials in ξ over V. Their spanwise sums Σ ξ^k P(ξ_j)/V_j (k = 0 for the force, 1 for the root
    moment) are therefore combinations of the moments M_n = Σ ξ_j^n / V_j, n = 0..4
    (:func:`inverse_speed_moments`), so the per-element work is only V and 1/V. Equal to the
    element-by-element :func:`element_forces` up to rounding (cancellation grows only where the flow
    nearly vanishes at an element, |w_j| ≪ |a| + |b|).

    Args:
        a_x, b_x, a_z, b_z: m/s, broadcastable to one shape (...).
        xi: r_j / s, shape (E,).
        semi_span, chord, x_cp: m; fluid_density: kg/m^3; cl_max, cd_max: eq 6-7 maxima; each
            broadcastable to (...).
        rows_per_chunk: passed to :func:`inverse_speed_moments`.

    Returns:
        ((F_x, F_y, F_z), (M_x, M_y, M_z)): N and N m, wing axes, each shape (...); F_y is 0.0 (scalar).
    """
    a_x, b_x, a_z, b_z = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a_x, b_x, a_z, b_z)))
    x0, x1, x2 = a_x * a_x, 2.0 * a_x * b_x, b_x * b_x  # w_x² = x0 + x1 ξ + x2 ξ²
    z0, z1, z2 = a_z * a_z, 2.0 * a_z * b_z, b_z * b_z  # w_z²
    m = inverse_speed_moments(x0 + z0, x1 + z1, x2 + z2, xi, 4, rows_per_chunk)
    cl = np.asarray(cl_max, dtype=float)
    cd = np.asarray(cd_max, dtype=float)
    # H_n = Σ ξ^n Q(ξ)/V for the quadratics Q = w_z² and C_L w_x² + C_D w_z², n = 0..2
    h_x = z0 * m[0:3] + z1 * m[1:4] + z2 * m[2:5]
    h_z = (cl * x0 + cd * z0) * m[0:3] + (cl * x1 + cd * z1) * m[1:4] + (cl * x2 + cd * z2) * m[2:5]
    s_x = a_x * h_x[0:2] + b_x * h_x[1:3]  # Σ ξ^k w_x w_z²/V, k = 0, 1
    s_z = a_z * h_z[0:2] + b_z * h_z[1:3]  # Σ ξ^k w_z (C_L w_x² + C_D w_z²)/V
    s = np.asarray(semi_span, dtype=float)
    k = np.asarray(fluid_density, dtype=float) * np.asarray(chord, dtype=float) * s / len(xi)
    kd = k * (cd - cl)
    fx = kd * s_x[0]
    fz = k * s_z[0]
    return (fx, 0.0, fz), ((k * s) * s_z[1], -np.asarray(x_cp, dtype=float) * fz, -(kd * s) * s_x[1])


def blade_loads(sums, semi_span, chord, x_cp, fluid_density, cl_max, cd_max, n_elements):
    """Wing-axis force and root moment of the whole blade from :func:`blade_sums`.

    F_x = k (C_D − C_L) ΣQ0, F_z = k (C_L ΣQ1 + (C_D − C_L) ΣQ2), k = ρ c s/E;
    M_x = Σ r dF_z, M_y = −x_cp F_z, M_z = −Σ r dF_x (moments of p = (x_cp, r, 0) about the root).

    Args:
        sums: shape (3, ..., T, 2) from :func:`blade_sums` (term, batch, moment k).
        semi_span, chord, x_cp: m, shape (...). fluid_density: kg/m^3. cl_max, cd_max: shape (...).
        n_elements: E.

    Returns:
        (force, moment) in wing axes, N and N m, each a tuple of three (..., T) arrays.
    """
    def col(v):
        return np.asarray(v, dtype=float)[..., None]

    s = col(semi_span)
    k = col(fluid_density) * col(chord) * s / n_elements
    cl, dc = col(cl_max), col(cd_max) - col(cl_max)
    fx = k * dc * sums[0, ..., 0]
    fz = k * (cl * sums[1, ..., 0] + dc * sums[2, ..., 0])
    mx = k * s * (cl * sums[1, ..., 1] + dc * sums[2, ..., 1])
    mz = -k * s * dc * sums[0, ..., 1]
    return (fx, np.zeros_like(fx), fz), (mx, -col(x_cp) * fz, mz)
