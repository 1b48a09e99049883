# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Joint kinematics, rotation matrices and wing angular velocity / acceleration (paper eqs 1-3, 9-13).

Conventions (see docs/model.md):

* Body axes XYZ: X forward, Y starboard, Z down. Wing axes xyz coincide with XYZ at zero joint
  angles.
* Joint vector q = [roll φ, pitch θ, retraction β] on the last axis.
* ``R = Rβ Rθ Rφ`` maps body components to wing components, ``v_wing = R @ v_body``:
  Rφ is a frame rotation about X by +φ (positive roll moves the starboard tip down: a downstroke),
  Rθ a frame rotation about the rolled y axis by **−θ** (positive pitch = leading edge down, so the
  paper's angle of attack α = γ − θ holds and θ = θ0 cos ωt feathers the wing on the downstroke),
  Rβ a frame rotation about the pitched z axis by +β (positive retraction sweeps the tip aft).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from wing_model.physics.scratch import fresh, give


class JointKinematics(NamedTuple):
    """Joint angles, rates and accelerations; last axis = joint [roll φ, pitch θ, retraction β]."""

    angle: np.ndarray  #: (..., T, 3) rad
    rate: np.ndarray  #: (..., T, 3) rad/s
    accel: np.ndarray  #: (..., T, 3) rad/s^2


def harmonic_joint_kinematics(
    t, frequency, roll_amplitude, pitch_amplitude, phase=np.pi / 2, retraction=0.0
) -> JointKinematics:
    """
    Harmonic flapping (eqs 1-3): φ = φ0 sin ωt, θ = θ0 sin(ωt + ψ), β constant, ω = 2πf.

    With the default ψ = π/2 this is the paper's eq 3, θ = θ0 cos ωt.

    Parameters
    ----------
    t
        sample times, s, shape (..., T) or (T,).
    frequency
        flapping frequency f, Hz, broadcastable to the batch shape (...).
    roll_amplitude
        φ0, rad, broadcastable to (...).
    pitch_amplitude
        θ0, rad, broadcastable to (...).
    phase
        ψ, pitch lead over roll, rad, broadcastable to (...).
    retraction
        constant β, rad, broadcastable to (...).

    Returns
    -------
        JointKinematics with analytic angle, rate and accel, each (..., T, 3).

    """
    t = np.asarray(t, dtype=float)
    f, phi0, th0, psi, beta = (
        np.asarray(x, dtype=float)[..., None]
        for x in (frequency, roll_amplitude, pitch_amplitude, phase, retraction)
    )
    w = 2.0 * np.pi * f
    wt = w * t
    s_r, c_r = np.sin(wt), np.cos(wt)
    s_p, c_p = np.sin(wt + psi), np.cos(wt + psi)
    shape = np.broadcast_shapes(wt.shape, beta.shape, phi0.shape, th0.shape, psi.shape)
    zero = np.zeros(shape)
    angle = stack_last((phi0 * s_r, th0 * s_p, beta + zero))
    rate = stack_last((phi0 * w * c_r, th0 * w * c_p, zero))
    accel = stack_last((-phi0 * w * w * s_r, -th0 * w * w * s_p, zero))
    return JointKinematics(angle, rate, accel)


def sin_cos(x, take=None):
    """
    (sin x, cos x) of a float64 array; large arrays from t = tan(x/2).

    Sin = 2t/(1+t²), cos = (1−t²)/(1+t²).

    numpy's float64 tan is vectorised and several times faster than its sin and cos, and the
    half-angle form agrees with them to a few ulp for every x (|t| stays below ~1e16). Arrays under
    4096 entries use np.sin / np.cos (fewer calls). ``take``: optional factory of work arrays of
    x's shape.
    """
    x = np.asarray(x, dtype=float)
    if x.size < 4096:
        return np.sin(x, out=fresh(take)), np.cos(x, out=fresh(take))
    t = np.multiply(x, 0.5, out=fresh(take))
    np.tan(t, out=t)
    r = np.multiply(t, t, out=fresh(take))
    c = np.subtract(1.0, r, out=fresh(take))
    r += 1.0
    np.divide(1.0, r, out=r)
    c *= r
    s = np.multiply(t, r, out=t)
    s *= 2.0
    return s, c


def _sincos(angle):
    angle = np.asarray(angle, dtype=float)
    return (
        np.sin(angle[..., 0]),
        np.cos(angle[..., 0]),
        np.sin(angle[..., 1]),
        np.cos(angle[..., 1]),
        np.sin(angle[..., 2]),
        np.cos(angle[..., 2]),
    )


def rotation_matrix(angle) -> np.ndarray:
    """
    R = Rβ Rθ Rφ (eq 9): maps body XYZ components to wing xyz components.

    Parameters
    ----------
    angle
        joint angles [φ, θ, β], rad, shape (..., 3).

    Returns
    -------
        R, shape (..., 3, 3), proper orthonormal. Row i is wing axis i in body components.

    """
    sf, cf, st, ct, sb, cb = _sincos(angle)
    # Rφ = [[1,0,0],[0,cf,sf],[0,-sf,cf]]; Rθ = [[ct,0,st],[0,1,0],[-st,0,ct]] (rotation by -θ
    # about y); Rβ = [[cb,sb,0],[-sb,cb,0],[0,0,1]].  A = Rθ Rφ has rows
    # (ct, -st sf, st cf), (0, cf, sf), (-st, -ct sf, ct cf); R = Rβ A.
    st_sf, st_cf = st * sf, st * cf
    R = np.empty(ct.shape + (3, 3))
    R[..., 0, 0] = cb * ct
    R[..., 0, 1] = sb * cf - cb * st_sf
    R[..., 0, 2] = cb * st_cf + sb * sf
    R[..., 1, 0] = -sb * ct
    R[..., 1, 1] = sb * st_sf + cb * cf
    R[..., 1, 2] = cb * sf - sb * st_cf
    R[..., 2, 0] = -st
    R[..., 2, 1] = -ct * sf
    R[..., 2, 2] = ct * cf
    return R


def stack_last(parts, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """
    Stack broadcastable components (arrays or scalars) along a new last axis.

    ``np.stack(np.broadcast_arrays(*parts), axis=-1)`` filled into one array: the same values,
    without the per-call overhead that dominates the chunk-sized arrays of the graph's nodes.
    ``shape``: the components' broadcast shape when the caller knows it (None = computed).
    """
    if shape is None:
        shape = np.broadcast_shapes(*(np.shape(p) for p in parts))
    out = np.empty(shape + (len(parts),))
    for i, p in enumerate(parts):
        out[..., i] = p
    return out


def joint_axes_wing(angle) -> np.ndarray:
    """
    Return the unit joint axes e_i in wing components, such that ω = Σ q̇_i e_i.

    Roll: body X; pitch: minus the rolled y axis y' (positive θ is leading edge down); retraction:
    z.

    Parameters
    ----------
    angle
        joint angles [φ, θ, β], rad, shape (..., 3).

    Returns
    -------
        shape (..., 3 joints, 3 components).

    """
    sf, cf, st, ct, sb, cb = _sincos(angle)
    zero = np.zeros_like(sb)
    e_roll = (ct * cb, -ct * sb, -st)
    e_pitch = (-sb, -cb, zero)
    e_retr = (zero, zero, zero + 1.0)
    return np.stack([stack_last(e) for e in (e_roll, e_pitch, e_retr)], axis=-2)


def angular_components(st, ct, sb, cb, rate, accel=None, take=None):
    """
    Component form of the corrected eqs 10-11 (wing axes), for callers that avoid stacking.

    Parameters
    ----------
    st, ct, sb, cb
        sin θ, cos θ, sin β, cos β, broadcastable to one shape (...).
    rate
        (φ̇, θ̇, β̇), rad/s, each broadcastable to (...); β̇ may be None (constant
        retraction).
    accel
        (φ̈, θ̈, β̈), rad/s^2 (β̈ may be None), or None to skip α.
    take
        optional factory of (...) work arrays (a
        :class:`~wing_model.physics.scratch.Scratch`).

    Returns
    -------
        ((ω_x, ω_y, ω_z), (α_x, α_y, α_z) or None).

    """
    dphi, dth, dbe = rate
    nsb = -sb
    tmp = fresh(take)
    mst = np.negative(st, out=fresh(take))
    q = np.multiply(dphi, ct, out=fresh(take))
    oz = np.multiply(dphi, mst, out=fresh(take))
    ox = np.multiply(q, cb, out=fresh(take))
    ox -= np.multiply(dth, sb, out=tmp)
    oy = np.multiply(q, nsb, out=fresh(take))
    oy -= np.multiply(dth, cb, out=tmp)
    omega = (ox, oy, oz if dbe is None else oz + dbe)
    if accel is None:
        return omega, None
    ddphi, ddth, ddbe = accel
    # α = dω/dt: the ω formula with (φ̇ cθ, θ̇) -> (φ̈ cθ − φ̇ θ̇ sθ, θ̈), plus the β̇ terms
    g = np.multiply(ddphi, ct, out=fresh(take))
    g += np.multiply(oz, dth, out=tmp)
    ax = np.multiply(g, cb, out=fresh(take))
    ax -= np.multiply(ddth, sb, out=tmp)
    ay = np.multiply(g, nsb, out=fresh(take))
    ay -= np.multiply(ddth, cb, out=tmp)
    az = np.multiply(ddphi, mst, out=fresh(take))
    az -= np.multiply(dth, q, out=tmp)
    give(take, tmp, g, q, mst)
    if dbe is not None:
        ax = ax - dbe * (q * sb + dth * cb)
        ay = ay - dbe * (q * cb - dth * sb)
    if ddbe is not None:
        az = az + ddbe
    return omega, (ax, ay, az)


def _components(kin: JointKinematics, with_accel: bool):
    theta, beta = kin.angle[..., 1], kin.angle[..., 2]
    rate = tuple(kin.rate[..., i] for i in range(3))
    accel = tuple(kin.accel[..., i] for i in range(3)) if with_accel else None
    return angular_components(
        np.sin(theta), np.cos(theta), np.sin(beta), np.cos(beta), rate, accel
    )


def wing_angular_velocity(kin: JointKinematics) -> np.ndarray:
    """
    Wing angular velocity in wing axes (corrected eq 10), including β̇.

    ω = (φ̇ cθ cβ − θ̇ sβ,  −φ̇ cθ sβ − θ̇ cβ,  −φ̇ sθ + β̇).

    Parameters
    ----------
    kin
        joint angles (rad), rates (rad/s), shapes (..., T, 3).

    Returns
    -------
        ω, rad/s, shape (..., T, 3).

    """
    return np.stack(_components(kin, False)[0], axis=-1)


def wing_angular_acceleration(kin: JointKinematics) -> np.ndarray:
    """
    Wing angular acceleration α = dω/dt in wing axes (corrected eq 11).

    Because ω × ω = 0 the time derivative of ω's wing components is α's wing components:

    α_x = φ̈ cθ cβ − φ̇ θ̇ sθ cβ − φ̇ β̇ cθ sβ − θ̈ sβ − θ̇ β̇ cβ
    α_y = −φ̈ cθ sβ + φ̇ θ̇ sθ sβ − φ̇ β̇ cθ cβ − θ̈ cβ + θ̇ β̇ sβ
    α_z = −φ̈ sθ − φ̇ θ̇ cθ + β̈

    Parameters
    ----------
    kin
        joint angles (rad), rates (rad/s), accels (rad/s^2), shapes (..., T, 3).

    Returns
    -------
        α, rad/s^2, shape (..., T, 3).

    """
    return np.stack(_components(kin, True)[1], axis=-1)


def to_body(R, v_wing) -> np.ndarray:
    """
    Body components Rᵀ v of wing-axis vectors (eqs 12-13).

    Parameters
    ----------
    R
        rotation matrices, shape (..., 3, 3).
    v_wing
        vectors in wing axes, shape (..., 3).

    Returns
    -------
        shape (..., 3).

    """
    return np.einsum('...ji,...j->...i', R, v_wing)


def body_angular_velocity(kin: JointKinematics) -> np.ndarray:
    """ω in body axes, Rᵀ ω_xyz (eq 12); rad/s, shape (..., T, 3)."""
    return to_body(rotation_matrix(kin.angle), wing_angular_velocity(kin))


def body_angular_acceleration(kin: JointKinematics) -> np.ndarray:
    """α in body axes, Rᵀ α_xyz (eq 13); rad/s^2, shape (..., T, 3)."""
    return to_body(rotation_matrix(kin.angle), wing_angular_acceleration(kin))
