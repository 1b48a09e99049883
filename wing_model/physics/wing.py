# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Loads on one starboard wing.

Hydrodynamic force and moment, inertial moment, joint torques and power.

Required moment about the root (wing axes), from dH/dt = M_motor + M_hydro with H = I ω:

    M_motor = I α + ω × (I ω) − M_hydro      (gyroscopic term optional, the paper's eqs 14-18 drop
    it)

Joint torques are the projections τ_i = M_motor · e_i on the joint axes (roll: body X; pitch: −y'
after roll; retraction: wing z), so that Σ τ_i q̇_i = M_motor · ω exactly.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from wing_model.physics.blade_element import any_nonzero, element_midpoints, linear_flow_loads
from wing_model.physics.inertia import (
    added_mass_moments,
    added_pitch_inertia,
    DEFAULT_PITCH_AXIS,
    flat_plate_inertia,
    flat_plate_moments,
    rotate_about_z,
    tensor_components,
)
from wing_model.physics.kinematics import (
    angular_components,
    JointKinematics,
    rotation_matrix,
    stack_last,
    to_body,
)
from wing_model.physics.scratch import fresh, give
from wing_model.physics.unsteady_loads import unsteady_strip_loads

#: How retraction β enters the blade elements (docs/model.md §5): "fold" (the paper's folded wing:
#: streamwise strips over the projected semi-span s cos β) or "sweep" (the tip rotated aft by β)
RETRACTION_MODELS = ('fold', 'sweep')
DEFAULT_RETRACTION_MODEL = 'fold'
#: The hydrodynamic model of the blade elements (docs/model.md §15): "paper" (quasi-steady
#: harmonic lift and drag laws, eqs 4-7) or "unsteady" (Theodorsen's lift deficiency on the
#: circulatory part, leading-edge suction in attached flow, the stream's non-circulatory force)
HYDRO_MODELS = ('paper', 'unsteady')
DEFAULT_HYDRO_MODEL = 'paper'


class WingLoads(NamedTuple):
    """Loads on ONE starboard wing (+Y), per time step; every field shape (..., T, 3)."""

    force_body: np.ndarray  #: N, fluid force on the wing, body axes XYZ
    moment_body: np.ndarray  #: N m, fluid moment about the wing root, body axes
    force_wing: np.ndarray  #: N, same force in wing axes xyz
    moment_wing: np.ndarray  #: N m, same moment in wing axes
    joint_torque: np.ndarray  #: N m, motor torque per joint [roll, pitch, retraction]
    joint_power: np.ndarray  #: W, joint_torque * joint rate


def check_retraction_model(retraction_model) -> str:
    """
    ``retraction_model`` if it is one of :data:`RETRACTION_MODELS`.

    Else ValueError naming the allowed values.
    """
    if retraction_model not in RETRACTION_MODELS:
        raise ValueError(
            f'retraction_model={retraction_model!r} is invalid: use one '
            f'of {", ".join(RETRACTION_MODELS)}'
        )
    return retraction_model


def check_hydro_model(hydro_model) -> str:
    """
    ``hydro_model`` if it is one of :data:`HYDRO_MODELS`.

    Else ValueError naming the allowed values.
    """
    if hydro_model not in HYDRO_MODELS:
        raise ValueError(
            f'hydro_model={hydro_model!r} is invalid: use one of {", ".join(HYDRO_MODELS)}'
        )
    return hydro_model


def _fluid_inertia(s, c, rho, n_elements, a, sb, cb, fold, added_pitch):
    """(I_xx, I_xy, I_yy, I_zz) of the added mass in wing axes (see :func:`wing_inertia`)."""
    span = s * cb if fold else s
    ixx, ixy, iyy, izz = tensor_components(*added_mass_moments(span, c, rho, n_elements, a))
    if added_pitch:
        iyy = iyy + added_pitch_inertia(span, c, rho)
    if fold:  # strips laid out in the pitched (β = 0) axes, turned into wing axes by R_β
        return rotate_about_z((ixx, ixy, iyy, izz), sb, cb)
    return ixx, ixy, iyy, izz


def wing_inertia(
    semi_span,
    chord,
    fluid_density,
    *,
    wing_thickness,
    wing_density,
    n_elements=20,
    added_mass=True,
    pitch_axis=DEFAULT_PITCH_AXIS,
    added_pitch=True,
    retraction=0.0,
    retraction_model=DEFAULT_RETRACTION_MODEL,
) -> np.ndarray:
    """
    Total inertia I = I_RB + I_A about the root in wing axes, kg m^2, shape (..., 3, 3).

    I_RB is the plate of span s swept by β (eq 9's rotation). Under ``fold`` the added mass belongs
    to the streamwise strips over the projected span s cos β (as the hydrodynamics, docs/model.md
    §6); under ``sweep`` to strips along the plate's own span. Arguments as in
    :func:`evaluate_wing` (all broadcastable to the batch shape (...)); ``retraction``: β, rad.
    """
    inertia = flat_plate_inertia(semi_span, chord, wing_thickness, wing_density, pitch_axis)
    if added_mass:
        fold = check_retraction_model(retraction_model) == 'fold'
        beta = np.asarray(retraction, dtype=float)
        ixx, ixy, iyy, izz = _fluid_inertia(
            np.asarray(semi_span, dtype=float),
            chord,
            fluid_density,
            check_elements(n_elements),
            pitch_axis,
            np.sin(beta),
            np.cos(beta),
            fold,
            added_pitch,
        )
        ixx, ixy, iyy, izz = np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (ixx, ixy, iyy, izz))
        )
        zero = np.zeros_like(ixx)
        inertia = inertia + np.stack(
            [
                np.stack([ixx, ixy, zero], -1),
                np.stack([ixy, iyy, zero], -1),
                np.stack([zero, zero, izz], -1),
            ],
            -2,
        )
    return inertia


def check_elements(n_elements) -> int:
    """``n_elements`` as an int if it is a whole number >= 1, else a one-line ValueError."""
    if int(n_elements) != n_elements or n_elements < 1:
        raise ValueError(f'n_elements={n_elements!r} is invalid: use an integer >= 1')
    return int(n_elements)


class CoreLoads(NamedTuple):
    """Wing-axis results of :func:`wing_core`; each field shape (..., T, 3)."""

    roll_axis: np.ndarray  #: body X̂ in wing axes (first column of R)
    force_wing: np.ndarray  #: N
    moment_wing: np.ndarray  #: N m, about the root
    joint_torque: np.ndarray  #: N m, [roll, pitch, retraction]


def _minus(h, m):
    """H − m in place, where m may be the scalar 0.0 of a component that vanishes identically."""
    if not (np.isscalar(m) and m == 0.0):
        h -= m
    return h


def wing_core_components(
    st,
    ct,
    sb,
    cb,
    rate,
    accel,
    semi_span,
    chord,
    forward_speed,
    fluid_density,
    *,
    cl_max,
    cd_max,
    wing_thickness,
    wing_density,
    n_elements=20,
    added_mass=True,
    gyroscopic=True,
    pitch_axis=DEFAULT_PITCH_AXIS,
    added_pitch=True,
    retraction_model=DEFAULT_RETRACTION_MODEL,
    hydro_model=DEFAULT_HYDRO_MODEL,
    lift_deficiency=None,
    take=None,
):
    """
    Component-wise core of :func:`wing_core` (no (..., 3) stacking), for batched sweeps.

    Every argument broadcasts against every other one, so the caller chooses the layout: design
    parameters of shape (..., 1) against samples (..., T) (as :func:`wing_core` does), or designs
    (N,) against time-major samples (T, N) (as
    :func:`~wing_model.physics.performance.cycle_performance` does, so that every pass runs over
    long contiguous rows).

    Parameters
    ----------
    st, ct, sb, cb
        sin θ, cos θ, sin β, cos β.
    rate, accel
        joint rate (rad/s) and accel (rad/s^2) triples; β̇, β̈ may be None (constant
        β).
    semi_span, chord, forward_speed, fluid_density, cl_max, cd_max, wing_thickness, wing_density
        design parameters as in :func:`evaluate_wing` (SI units).
    n_elements, added_mass, gyroscopic, pitch_axis, added_pitch, retraction_model, hydro_model
        options as in :func:`evaluate_wing`.
    lift_deficiency
        under ``unsteady``: the operator C[·] of the wake (a
        :class:`~wing_model.physics.lift_deficiency.PeriodicLiftDeficiency` or
        :class:`~wing_model.physics.lift_deficiency.IndicialLiftDeficiency` for this layout).
    take
        optional factory of work arrays of the broadcast shape
        (a :class:`~wing_model.physics.scratch.Scratch`, for chunked loops); None allocates.

    Returns
    -------
        (roll_axis, force, moment, torque): four triples of arrays of the broadcast shape (wing
        axes; N, N m, N m). A component that vanishes identically (the spanwise force under
        ``sweep``, the pitch moment with the pitch axis at the centre of pressure) is the scalar
        0.0.

    """
    n_elements = check_elements(n_elements)
    fold = check_retraction_model(retraction_model) == 'fold'
    unsteady = check_hydro_model(hydro_model) == 'unsteady'
    if unsteady and lift_deficiency is None:
        raise ValueError(
            "hydro_model='unsteady' needs lift_deficiency= (a PeriodicLiftDeficiency for one "
            'period of samples, an IndicialLiftDeficiency for a stream)'
        )
    (ox, oy, oz), (ax, ay, az) = angular_components(st, ct, sb, cb, rate, accel, take=take)
    s = np.asarray(semi_span, dtype=float)
    c = np.asarray(chord, dtype=float)
    a = np.asarray(pitch_axis, dtype=float)
    U = np.asarray(forward_speed, dtype=float)
    nsb = -sb
    ex = np.multiply(ct, cb, out=fresh(take))  # body X̂ in wing axes
    ey = np.multiply(ct, nsb, out=fresh(take))
    ez = np.negative(st, out=fresh(take))
    x_cp = (a - 0.25) * c
    xi = element_midpoints(n_elements)
    tmp, tmp2 = fresh(take), fresh(take)
    if fold:
        # The paper's folded wing: streamwise strips over the projected span s cos β, in the
        # pitched (β = 0) axes, where ω = R_βᵀ ω_wing = (φ̇ cθ, −θ̇, ω_z) and body X̂ = (cθ, 0,
        # −sθ).
        span = s * cb
        o_x = np.multiply(cb, ox, out=fresh(take))
        o_x -= np.multiply(sb, oy, out=tmp)
        o_y = np.multiply(sb, ox, out=fresh(take))
        o_y += np.multiply(cb, oy, out=tmp)
        a_x = np.multiply(ct, -U, out=fresh(take))
    else:  # strips along the swept plate's own span
        span, o_x, o_y = s, ox, oy
        a_x = np.multiply(ct, -U * cb, out=fresh(take))
    a_z = np.multiply(st, U, out=fresh(take))  # −U e_z + ω_y x_cp
    if any_nonzero(x_cp):
        a_z += np.multiply(o_y, x_cp, out=tmp)
    flow = (
        a_x,
        np.multiply(oz, span, out=fresh(take)),
        a_z,
        np.multiply(o_x, -span, out=fresh(take)),
    )
    if unsteady:
        force, moment = unsteady_strip_loads(
            flow, o_x, o_y, (ex, ey, ez) if not fold else (ct, 0.0, ez), xi, span, c, x_cp, U,
            fluid_density, cl_max, cd_max, lift_deficiency,
        )
    else:
        force, moment = linear_flow_loads(
            *flow, xi, span, c, x_cp, fluid_density, cl_max, cd_max, take=take
        )
    give(take, *flow)
    if fold:  # back to wing axes: v_wing = R_β v_pitched
        give(take, o_x, o_y)
        fx, _, fz = force
        mx, my, mz = moment
        force = (fx * cb, fx * nsb, fz)
        if np.isscalar(my) and my == 0.0:
            moment = (mx * cb, mx * nsb, mz)
        else:
            moment = (mx * cb + my * sb, mx * nsb + my * cb, mz)
    mx, my, mz = moment

    # the four nonzero components of wing_inertia (same sums, without building the tensors)
    ixx, ixy, iyy, izz = tensor_components(
        *flat_plate_moments(s, c, wing_thickness, wing_density, a)
    )
    if added_mass:
        am = _fluid_inertia(s, c, fluid_density, n_elements, a, sb, cb, fold, added_pitch)
        ixx, ixy, iyy, izz = ixx + am[0], ixy + am[1], iyy + am[2], izz + am[3]
    hx = np.multiply(ixx, ax, out=fresh(take))
    hx += np.multiply(ixy, ay, out=tmp)
    hx -= mx
    hy = np.multiply(ixy, ax, out=fresh(take))
    hy += np.multiply(iyy, ay, out=tmp)
    _minus(hy, my)
    hz = np.multiply(izz, az, out=fresh(take))
    hz -= mz
    if gyroscopic:  # + ω × (I ω), expanded for I with I_xz = I_yz = 0
        u = np.multiply(izz - iyy, oy, out=tmp)
        u -= np.multiply(ixy, ox, out=tmp2)
        u *= oz
        hx += u
        u = np.multiply(ixx - izz, ox, out=tmp)
        u += np.multiply(ixy, oy, out=tmp2)
        u *= oz
        hy += u
        u = np.multiply(ox, ox, out=tmp)
        u -= np.multiply(oy, oy, out=tmp2)
        u *= ixy
        hz += u
        u = np.multiply(ox, oy, out=tmp)
        u *= iyy - ixx
        hz += u
    # τ_roll = h · e_φ with e_φ = (cθ cβ, −cθ sβ, −sθ); τ_pitch = h · (−sβ, −cβ, 0)
    t_roll = np.multiply(cb, hx, out=fresh(take))
    t_roll += np.multiply(nsb, hy, out=tmp)
    t_roll *= ct
    t_roll += np.multiply(ez, hz, out=tmp)
    t_pitch = np.multiply(nsb, hx, out=fresh(take))
    t_pitch -= np.multiply(cb, hy, out=tmp)
    torque = (t_roll, t_pitch, hz)
    give(take, tmp, tmp2, ox, oy, oz, ax, ay, az)
    return (ex, ey, ez), force, moment, torque


def wing_core(
    kin: JointKinematics,
    semi_span,
    chord,
    forward_speed,
    fluid_density,
    *,
    cl_max,
    cd_max,
    wing_thickness,
    wing_density,
    n_elements=20,
    added_mass=True,
    gyroscopic=True,
    pitch_axis=DEFAULT_PITCH_AXIS,
    added_pitch=True,
    retraction_model=DEFAULT_RETRACTION_MODEL,
    hydro_model=DEFAULT_HYDRO_MODEL,
    lift_deficiency=None,
) -> CoreLoads:
    """
    Wing-axis loads and joint torques without the body-axis transforms.

    (arguments: evaluate_wing).
    """
    theta, beta = kin.angle[..., 1], kin.angle[..., 2]
    rate = tuple(kin.rate[..., i] for i in range(3))
    accel = tuple(kin.accel[..., i] for i in range(3))

    def col(v):
        v = np.asarray(v, dtype=float)
        # one design: a numpy scalar, so that its own terms (plate inertia, flow constants) cost
        # scalar operations, not the per-call overhead of one-element arrays
        return v[()] if v.ndim == 0 else v[..., None]

    design = [
        col(v)
        for v in (
            semi_span,
            chord,
            forward_speed,
            fluid_density,
            cl_max,
            cd_max,
            wing_thickness,
            wing_density,
            pitch_axis,
        )
    ]
    # samples broadcast to the full (..., T) shape, so that the in-place passes have full-size
    # outputs
    full = np.broadcast_shapes(kin.angle.shape[:-1], *(d.shape for d in design))
    st, ct, sb, cb, *motion = (
        v if v.shape == full else np.broadcast_to(v, full)
        for v in (np.sin(theta), np.cos(theta), np.sin(beta), np.cos(beta), *rate, *accel)
    )
    s, c, U, rho, cl, cd, t_w, rho_w, a = design
    parts = wing_core_components(
        st,
        ct,
        sb,
        cb,
        tuple(motion[:3]),
        tuple(motion[3:]),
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
        lift_deficiency=lift_deficiency,
    )
    return CoreLoads(*(stack_last(p, full) for p in parts))


def evaluate_wing(
    kin: JointKinematics,
    semi_span,
    chord,
    forward_speed,
    fluid_density,
    *,
    cl_max,
    cd_max,
    wing_thickness,
    wing_density,
    n_elements=20,
    added_mass=True,
    gyroscopic=True,
    pitch_axis=DEFAULT_PITCH_AXIS,
    added_pitch=True,
    retraction_model=DEFAULT_RETRACTION_MODEL,
    hydro_model=DEFAULT_HYDRO_MODEL,
    lift_deficiency=None,
) -> WingLoads:
    """
    Hydrodynamic and inertial loads on one starboard wing for any sampled joint trajectory.

    Only kin's per-sample angle / rate / accel are used: no periodicity is assumed.

    Parameters
    ----------
    kin
        joint kinematics, shapes (..., T, 3) (rad, rad/s, rad/s^2).
    semi_span
        s, m, broadcastable to the batch shape (...).
    chord
        c, m, (...).
    forward_speed
        U, m/s, (...).
    fluid_density
        ρ, kg/m^3, (...). 0 turns the fluid off (and the added mass with it).
    cl_max, cd_max
        harmonic lift / drag maxima of eqs 6-7, (...).
    wing_thickness
        flat-plate thickness t, m, (...).
    wing_density
        flat-plate density ρ_p, kg/m^3, (...).
    n_elements
        number of blade elements E.
    added_mass
        include I_A (eq 8) in the inertia.
    gyroscopic
        include ω × (I ω) in dH/dt (the paper omits it).
    pitch_axis
        pitch-axis position in chords aft of the leading edge, (...). Default quarter
        chord.
    added_pitch
        include the plate's own added pitch inertia π ρ c⁴ s / 128 (docs/model.md §6).
    retraction_model
        how β enters the blade elements (docs/model.md §5): "fold" (default, the
        paper's folded wing: streamwise strips over the projected span s cos β, chord
        unchanged) or "sweep" (strips along the swept plate, seeing the chordwise flow U cos
        β).
    hydro_model
        the blade elements' hydrodynamics (docs/model.md §15): "paper" (default, the
        quasi-steady harmonic laws) or "unsteady" (lift deficiency, leading-edge suction,
        non-circulatory stream force).
    lift_deficiency
        required under "unsteady": an
        :class:`~wing_model.physics.lift_deficiency.IndicialLiftDeficiency` (a stream: keep one
        per wing and pass it every chunk, it carries the wake) or a
        :class:`~wing_model.physics.lift_deficiency.PeriodicLiftDeficiency` (``kin`` samples
        exactly one period, time axis -1).

    Returns
    -------
        WingLoads, every field shape (..., T, 3).

    """
    core = wing_core(
        kin,
        semi_span,
        chord,
        forward_speed,
        fluid_density,
        cl_max=cl_max,
        cd_max=cd_max,
        wing_thickness=wing_thickness,
        wing_density=wing_density,
        n_elements=n_elements,
        added_mass=added_mass,
        gyroscopic=gyroscopic,
        pitch_axis=pitch_axis,
        added_pitch=added_pitch,
        retraction_model=retraction_model,
        hydro_model=hydro_model,
        lift_deficiency=lift_deficiency,
    )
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
    """
    Port-wing body-axis vectors from the starboard ones (mirror Y → −Y).

    A force (polar vector) maps to (x, −y, z); a moment (pseudo-vector, ``pseudo=True``) to (−x, y,
    −z). Given a :class:`WingLoads`, returns the port wing's WingLoads: body and wing-axis forces
    and moments mirrored accordingly (the port wing axes are the mirror image of the starboard
    ones); joint torques and powers are unchanged, since joint angles are defined per side
    (positive roll = downstroke).

    Parameters
    ----------
    vectors_body
        shape (..., 3), body axes, or a WingLoads.
    pseudo
        treat the vectors as moments.

    Returns
    -------
        shape (..., 3), or a WingLoads.

    """
    if isinstance(vectors_body, WingLoads):
        w = vectors_body
        return w._replace(
            force_body=mirror_to_port(w.force_body),
            moment_body=mirror_to_port(w.moment_body, True),
            force_wing=mirror_to_port(w.force_wing),
            moment_wing=mirror_to_port(w.moment_wing, True),
        )
    v = np.asarray(vectors_body, dtype=float)
    return v * (np.array([-1.0, 1.0, -1.0]) if pseudo else np.array([1.0, -1.0, 1.0]))
