# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Inertia tensors of the wing: flat plate (I_RB), added-mass strips (I_A, eq 8), body axes (eq 15).

Geometry (wing axes, origin at the root on the roll axis, see docs/model.md): span along +y from 0
to ``semi_span``; the pitch axis is the y axis and lies ``pitch_axis`` chords aft of the leading
edge, so the chord spans x ∈ [(pitch_axis − 1) c, pitch_axis · c]; thickness spans z ∈ [−t/2, t/2].
Tensors use I = ∫ (|p|² 1 − p pᵀ) dm (products of inertia carry a minus sign).
"""

from __future__ import annotations

import numpy as np

DEFAULT_PITCH_AXIS = 0.25  #: pitch axis position, chords aft of the leading edge (quarter chord)


def point_mass_tensor(mass, position) -> np.ndarray:
    """
    Inertia tensor of point masses about the origin, summed over the second-last axis.

    Parameters
    ----------
    mass
        kg, shape (..., N).
    position
        m, shape (..., N, 3).

    Returns
    -------
        kg m^2, shape (..., 3, 3).

    """
    mass = np.asarray(mass, dtype=float)
    p = np.asarray(position, dtype=float)
    second = np.einsum('...n,...ni,...nj->...ij', mass, p, p)  # Σ m p pᵀ
    trace = np.trace(second, axis1=-2, axis2=-1)
    return trace[..., None, None] * np.eye(3) - second


def _tensor_from_moments(sxx, syy, szz, sxy):
    """I from second moments ∫x², ∫y², ∫z², ∫xy (∫xz = ∫yz = 0 by symmetry); shapes (...)."""
    sxx, syy, szz, sxy = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (sxx, syy, szz, sxy))
    )
    zero = np.zeros_like(sxx)
    return np.stack(
        [
            np.stack([syy + szz, -sxy, zero], axis=-1),
            np.stack([-sxy, sxx + szz, zero], axis=-1),
            np.stack([zero, zero, sxx + syy], axis=-1),
        ],
        axis=-2,
    )


def flat_plate_inertia(
    semi_span, chord, thickness, density, pitch_axis=DEFAULT_PITCH_AXIS
) -> np.ndarray:
    """
    Closed-form inertia tensor I_RB of a uniform rectangular plate about the wing root, wing axes.

    With m = ρ_p s c t, x0 = (a − 1) c, x1 = a c:
    ∫x² dm = m (x1³ − x0³) / (3c), ∫y² dm = m s²/3, ∫z² dm = m t²/12, ∫xy dm = m (a − ½) c s / 2.

    Parameters
    ----------
    semi_span
        s, m, shape (...).
    chord
        c, m, shape (...).
    thickness
        t, m, shape (...).
    density
        plate density ρ_p, kg/m^3, shape (...).
    pitch_axis
        a, pitch-axis position in chords aft of the leading edge, shape (...).

    Returns
    -------
        kg m^2, shape (..., 3, 3).

    """
    return _tensor_from_moments(
        *flat_plate_moments(semi_span, chord, thickness, density, pitch_axis)
    )


def flat_plate_moments(semi_span, chord, thickness, density, pitch_axis=DEFAULT_PITCH_AXIS):
    """
    Second moments (∫x², ∫y², ∫z², ∫xy) dm of the plate, kg m^2, each shape (...).

    (see flat_plate_inertia).
    """
    s, c, t, rho, a = (
        np.asarray(v, dtype=float) for v in (semi_span, chord, thickness, density, pitch_axis)
    )
    m = rho * s * c * t
    x0, x1 = (a - 1.0) * c, a * c
    sxx = m * (x1**3 - x0**3) / (3.0 * c)
    syy = m * s**2 / 3.0
    szz = m * t**2 / 12.0
    sxy = m * (a - 0.5) * c * s / 2.0
    return sxx, syy, szz, sxy


def strip_midpoints(semi_span, n_elements: int) -> np.ndarray:
    """Spanwise midpoints r_j = (j + ½) s / E of E equal strips, m, shape (..., E)."""
    s = np.asarray(semi_span, dtype=float)
    return s[..., None] * ((np.arange(n_elements) + 0.5) / n_elements)


def added_mass_inertia(
    semi_span, chord, fluid_density, n_elements: int = 20, pitch_axis=DEFAULT_PITCH_AXIS
) -> np.ndarray:
    """
    Added-mass inertia I_A.

    E strips of m_a = ¼ρπc² per unit span (eq 8) as point masses at half chord.

    Strip j has mass ¼ρπc² s/E at (x_h, r_j, 0) with x_h = (a − ½) c. Closed form:
    I_A = m_A [[Σr²/E, −x_h s/2, 0], [−x_h s/2, x_h², 0], [0, 0, x_h² + Σr²/E]], m_A = ¼ρπc² s,
    Σr²/E = s² (1/3 − 1/(12E²)).

    Parameters
    ----------
    semi_span
        s, m, shape (...).
    chord
        c, m, shape (...).
    fluid_density
        ρ, kg/m^3, shape (...).
    n_elements
        number of strips E.
    pitch_axis
        a, chords aft of the leading edge, shape (...).

    Returns
    -------
        kg m^2, shape (..., 3, 3).

    """
    return _tensor_from_moments(
        *added_mass_moments(semi_span, chord, fluid_density, n_elements, pitch_axis)
    )


def added_mass_moments(
    semi_span, chord, fluid_density, n_elements: int = 20, pitch_axis=DEFAULT_PITCH_AXIS
):
    """
    Second moments (Σx², Σy², Σz², Σxy) m of the added-mass strips, kg m^2, each (...).

    (see added_mass_inertia).
    """
    s, c, rho, a = (
        np.asarray(v, dtype=float) for v in (semi_span, chord, fluid_density, pitch_axis)
    )
    m_total = 0.25 * rho * np.pi * c**2 * s
    x_h = (a - 0.5) * c
    mean_r2 = s**2 * (1.0 / 3.0 - 1.0 / (12.0 * n_elements**2))
    return m_total * x_h**2, m_total * mean_r2, 0.0 * m_total, m_total * x_h * s / 2.0


def added_pitch_inertia(semi_span, chord, fluid_density):
    """
    Return the added moment of inertia of the strips' plate section about its mid-chord.

    In kg m^2, shape (...).

    A flat plate of half chord b pitching in a fluid carries π ρ b⁴ / 8 per unit span about its
    mid-chord (Theodorsen 1935; Newman, *Marine Hydrodynamics*, 1977, §4.13), on top of the
    translating added mass π ρ b² at mid-chord that eq 8's point masses represent. About the
    quarter chord the point mass alone gives π ρ b⁴ / 4, the exact value is π ρ b⁴ (1/8 + 1/4):
    without this term the added pitch inertia is a third too low. It acts about the spanwise (y)
    axis only: I_yy += π ρ c⁴ s / 128.

    Parameters
    ----------
    semi_span
        span covered by the strips, m, shape (...).
    chord
        c, m, shape (...).
    fluid_density
        ρ, kg/m^3, shape (...).

    """
    s, c, rho = (np.asarray(v, dtype=float) for v in (semi_span, chord, fluid_density))
    return np.pi * rho * c**4 * s / 128.0


def rotate_about_z(components, sin_angle, cos_angle):
    """
    (I_xx, I_xy, I_yy, I_zz) of Rz I Rzᵀ, for Rz the frame rotation about z.

    (v' = Rz v) by an angle.

    Rz = [[cos, sin, 0], [−sin, cos, 0], [0, 0, 1]] (the retraction rotation R_β of eq 9); I_xz =
    I_yz = 0 stay zero and I_zz is unchanged. Arguments broadcast; sin_angle, cos_angle of shape
    (...).
    """
    ixx, ixy, iyy, izz = components
    s, c = sin_angle, cos_angle
    cs, cc, ss = c * s, c * c, s * s
    return (
        cc * ixx + 2.0 * cs * ixy + ss * iyy,
        cs * (iyy - ixx) + (cc - ss) * ixy,
        ss * ixx - 2.0 * cs * ixy + cc * iyy,
        izz,
    )


def tensor_components(sxx, syy, szz, sxy):
    """(I_xx, I_xy, I_yy, I_zz) of the tensor built from these second moments (I_xz = I_yz = 0)."""
    return syy + szz, -sxy, sxx + szz, sxx + syy


def body_inertia(I_wing, R) -> np.ndarray:
    """
    Inertia tensor in body axes, I_XYZ = Rᵀ I_xyz R (eq 15).

    Parameters
    ----------
    I_wing
        kg m^2, shape (..., 3, 3), wing axes.
    R
        rotation body → wing, shape (..., 3, 3).

    Returns
    -------
        kg m^2, shape (..., 3, 3).

    """
    return np.einsum('...ki,...kl,...lj->...ij', R, I_wing, R)
