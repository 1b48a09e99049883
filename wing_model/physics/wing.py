"""Loads on one starboard wing: hydrodynamic force and moment, inertial moment, joint torques and power.

Required moment about the root (wing axes), from dH/dt = M_motor + M_hydro with H = I ω:

    M_motor = I α + ω × (I ω) − M_hydro      (gyroscopic term optional, the paper's eqs 14-18 drop it)

Joint torques are the projections τ_i = M_motor · e_i on the joint axes (roll: body X; pitch: −y' after
roll; retraction: wing z), so that Σ τ_i q̇_i = M_motor · ω exactly.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from wing_model.errors import UserError
from wing_model.physics.blade_element import blade_loads, linear_flow_sums
from wing_model.physics.inertia import (
    DEFAULT_PITCH_AXIS,
    added_mass_inertia,
    flat_plate_inertia,
)
from wing_model.physics.kinematics import (
    JointKinematics,
    rotation_matrix,
    to_body,
    wing_angular_acceleration,
    wing_angular_velocity,
)


class WingLoads(NamedTuple):
    """Loads on ONE starboard wing (+Y), per time step; every field shape (..., T, 3)."""

    force_body: np.ndarray  #: N, fluid force on the wing, body axes XYZ
    moment_body: np.ndarray  #: N m, fluid moment about the wing root, body axes
    force_wing: np.ndarray  #: N, same force in wing axes xyz
    moment_wing: np.ndarray  #: N m, same moment in wing axes
    joint_torque: np.ndarray  #: N m, motor torque per joint [roll, pitch, retraction]
    joint_power: np.ndarray  #: W, joint_torque * joint rate


def wing_inertia(semi_span, chord, fluid_density, *, wing_thickness, wing_density, n_elements=20,
                 added_mass=True, pitch_axis=DEFAULT_PITCH_AXIS) -> np.ndarray:
    """Total inertia I = I_RB + I_A about the root in wing axes, kg m^2, shape (..., 3, 3).

    Arguments as in :func:`evaluate_wing` (all broadcastable to the batch shape (...)).
    """
    inertia = flat_plate_inertia(semi_span, chord, wing_thickness, wing_density, pitch_axis)
    if added_mass:
        inertia = inertia + added_mass_inertia(semi_span, chord, fluid_density, n_elements, pitch_axis)
    return inertia


def _check_elements(n_elements):
    if int(n_elements) != n_elements or n_elements < 1:
        raise UserError(f"n_elements={n_elements!r} is invalid: use an integer >= 1")
    return int(n_elements)


class CoreLoads(NamedTuple):
    """Wing-axis results of :func:`wing_core`; each field shape (..., T, 3)."""

    roll_axis: np.ndarray  #: body X̂ in wing axes (first column of R)
    force_wing: np.ndarray  #: N
    moment_wing: np.ndarray  #: N m, about the root
    joint_torque: np.ndarray  #: N m, [roll, pitch, retraction]


def wing_core(kin: JointKinematics, semi_span, chord, forward_speed, fluid_density, *, cl_max, cd_max,
              wing_thickness, wing_density, n_elements=20, added_mass=True, gyroscopic=True,
              pitch_axis=DEFAULT_PITCH_AXIS) -> CoreLoads:
    """Wing-axis loads and joint torques, written component-wise for speed (arguments: evaluate_wing)."""
    n_elements = _check_elements(n_elements)
    omega = wing_angular_velocity(kin)
    alpha = wing_angular_acceleration(kin)
    theta, beta = kin.angle[..., 1], kin.angle[..., 2]
    st, ct, sb, cb = np.sin(theta), np.cos(theta), np.sin(beta), np.cos(beta)
    roll_axis = np.stack([ct * cb, -ct * sb, -st], axis=-1)

    s = np.asarray(semi_span, dtype=float)
    c = np.asarray(chord, dtype=float)
    a = np.asarray(pitch_axis, dtype=float)
    x_cp = (a - 0.25) * c
    xi = (np.arange(n_elements) + 0.5) / n_elements
    U = np.asarray(forward_speed, dtype=float)[..., None]
    sc = s[..., None]
    sums = linear_flow_sums(
        -U * roll_axis[..., 0], omega[..., 2] * sc,
        omega[..., 1] * x_cp[..., None] - U * roll_axis[..., 2], -omega[..., 0] * sc, xi)
    (fx, fy, fz), (mx, my, mz) = blade_loads(sums, s, c, x_cp, fluid_density, cl_max, cd_max, n_elements)

    inertia = wing_inertia(s, c, fluid_density, wing_thickness=wing_thickness, wing_density=wing_density,
                           n_elements=n_elements, added_mass=added_mass, pitch_axis=a)
    ixx, ixy, iyy, izz = (inertia[..., i, j, None] for i, j in ((0, 0), (0, 1), (1, 1), (2, 2)))
    ox, oy, oz = omega[..., 0], omega[..., 1], omega[..., 2]
    ax, ay, az = alpha[..., 0], alpha[..., 1], alpha[..., 2]
    hx = ixx * ax + ixy * ay - mx
    hy = ixy * ax + iyy * ay - my
    hz = izz * az - mz
    if gyroscopic:  # + ω × (I ω)
        lx, ly, lz = ixx * ox + ixy * oy, ixy * ox + iyy * oy, izz * oz
        hx = hx + oy * lz - oz * ly
        hy = hy + oz * lx - ox * lz
        hz = hz + ox * ly - oy * lx
    torque = np.stack([hx * roll_axis[..., 0] + hy * roll_axis[..., 1] + hz * roll_axis[..., 2],
                       -sb * hx - cb * hy, hz], axis=-1)
    force = np.stack(np.broadcast_arrays(fx, fy, fz), axis=-1)
    moment = np.stack(np.broadcast_arrays(mx, my, mz), axis=-1)
    return CoreLoads(roll_axis, force, moment, torque)


def evaluate_wing(kin: JointKinematics, semi_span, chord, forward_speed, fluid_density, *, cl_max, cd_max,
                  wing_thickness, wing_density, n_elements=20, added_mass=True, gyroscopic=True,
                  pitch_axis=DEFAULT_PITCH_AXIS) -> WingLoads:
    """Hydrodynamic and inertial loads on one starboard wing for any sampled joint trajectory.

    Only kin's per-sample angle / rate / accel are used: no periodicity is assumed.

    Args:
        kin: joint kinematics, shapes (..., T, 3) (rad, rad/s, rad/s^2).
        semi_span: s, m, broadcastable to the batch shape (...).
        chord: c, m, (...).
        forward_speed: U, m/s, (...).
        fluid_density: ρ, kg/m^3, (...). 0 turns the fluid off (and the added mass with it).
        cl_max, cd_max: harmonic lift / drag maxima of eqs 6-7, (...).
        wing_thickness: flat-plate thickness t, m, (...).
        wing_density: flat-plate density ρ_p, kg/m^3, (...).
        n_elements: number of blade elements E.
        added_mass: include I_A (eq 8) in the inertia.
        gyroscopic: include ω × (I ω) in dH/dt (the paper omits it).
        pitch_axis: pitch-axis position in chords aft of the leading edge, (...). Default quarter chord.

    Returns:
        WingLoads, every field shape (..., T, 3).
    """
    core = wing_core(kin, semi_span, chord, forward_speed, fluid_density, cl_max=cl_max, cd_max=cd_max,
                     wing_thickness=wing_thickness, wing_density=wing_density, n_elements=n_elements,
                     added_mass=added_mass, gyroscopic=gyroscopic, pitch_axis=pitch_axis)
    R = rotation_matrix(kin.angle)
    return WingLoads(
        force_body=to_body(R, core.force_wing),
        moment_body=to_body(R, core.moment_wing),
        force_wing=core.force_wing,
        moment_wing=core.moment_wing,
        joint_torque=core.joint_torque,
        joint_power=core.joint_torque * kin.rate,
    )


def mirror_to_port(vectors_body, pseudo: bool = False):
    """Port-wing body-axis vectors from the starboard ones (mirror Y → −Y).

    A force (polar vector) maps to (x, −y, z); a moment (pseudo-vector, ``pseudo=True``) to (−x, y, −z).
    Given a :class:`WingLoads`, returns the port wing's WingLoads: body and wing-axis forces and moments
    mirrored accordingly (the port wing axes are the mirror image of the starboard ones); joint torques
    and powers are unchanged, since joint angles are defined per side (positive roll = downstroke).

    Args:
        vectors_body: shape (..., 3), body axes, or a WingLoads.
        pseudo: treat the vectors as moments.

    Returns:
        shape (..., 3), or a WingLoads.
    """
    if isinstance(vectors_body, WingLoads):
        w = vectors_body
        return w._replace(force_body=mirror_to_port(w.force_body), moment_body=mirror_to_port(w.moment_body, True),
                          force_wing=mirror_to_port(w.force_wing), moment_wing=mirror_to_port(w.moment_wing, True))
    v = np.asarray(vectors_body, dtype=float)
    return v * (np.array([-1.0, 1.0, -1.0]) if pseudo else np.array([1.0, -1.0, 1.0]))
