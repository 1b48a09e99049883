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


def linear_flow_sums(a_x, b_x, a_z, b_z, xi, rows_per_chunk: int = 1024):
    """:func:`blade_sums` for flows linear along the span, w = a + b ξ_j, in cache-sized chunks.

    The wing-axis flow of a rigid wing is linear in r: w_x = −U e_x + ω_z r and
    w_z = −U e_z + ω_y x_cp − ω_x r, so with r = s ξ only four (..., T) arrays are needed.

    Args:
        a_x, b_x, a_z, b_z: m/s, broadcastable to one shape (...).
        xi: r_j / s, shape (E,).
        rows_per_chunk: rows of E elements processed at once.

    Returns:
        shape (3, ..., 2): term, batch, moment k, as :func:`blade_sums`.
    """
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a_x, b_x, a_z, b_z)))
    shape = arrays[0].shape
    ax, bx, az, bz = (v.reshape(-1, 1) for v in arrays)
    n_rows, n_e = ax.shape[0], len(xi)
    out = np.empty((3, n_rows, 2))
    rows = min(rows_per_chunk, max(n_rows, 1))
    work = np.empty((5, rows, n_e))
    flow = np.empty((2, rows, n_e))
    for lo in range(0, n_rows, rows):
        hi = min(n_rows, lo + rows)
        k = hi - lo
        w_x, w_z = flow[0, :k], flow[1, :k]
        np.multiply(bx[lo:hi], xi, out=w_x)
        np.add(w_x, ax[lo:hi], out=w_x)
        np.multiply(bz[lo:hi], xi, out=w_z)
        np.add(w_z, az[lo:hi], out=w_z)
        out[:, lo:hi] = blade_sums(w_x, w_z, xi, work=work[:, :k])
    return out.reshape((3,) + shape + (2,))


def blade_loads(sums, semi_span, chord, x_cp, fluid_density, cl_max, cd_max, n_elements):
    """Wing-axis force and root moment of the whole blade from :func:`blade_sums`.

    F_x = k (C_D − C_L) ΣQ0, F_z = k (C_L ΣQ1 + (C_D − C_L) ΣQ2), k = ρ c s/E;
    M_x = Σ r dF_z, M_y = −x_cp F_z, M_z = −Σ r dF_x (moments of p = (x_cp, r, 0) about the root).

    Args:
        sums: shape (3, ..., T, 2) from :func:`linear_flow_sums`.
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
