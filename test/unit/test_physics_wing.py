# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Blade-element loads, joint torques and mirror symmetry of one wing, against hand formulas."""

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from wing_model.physics import (
    element_flow,
    element_forces,
    evaluate_wing,
    heave_velocity,
    JointKinematics,
    mirror_to_port,
    rotation_matrix,
    strip_midpoints,
    wing_angular_acceleration,
    wing_angular_velocity,
    wing_inertia,
)

S, C, U, RHO = 0.4, 0.1, 1.2, 1025.0
PLATE = {'wing_thickness': 0.005, 'wing_density': 1200.0}
COEF = {'cl_max': 1.8, 'cd_max': 1.7}
RNG = np.random.default_rng(7)


def _kin(angle, rate=(0, 0, 0), accel=(0, 0, 0)):
    return JointKinematics(
        *(np.atleast_2d(np.asarray(v, dtype=float)) for v in (angle, rate, accel))
    )


def _random_kin(n):
    return JointKinematics(
        RNG.uniform(-0.8, 0.8, (n, 3)), RNG.uniform(-6, 6, (n, 3)), RNG.uniform(-60, 60, (n, 3))
    )


def test_zero_force_at_zero_angle_of_attack():
    loads = evaluate_wing(_kin([0.5, 0.0, 0.3]), S, C, U, RHO, **COEF, **PLATE)
    assert np.allclose(loads.force_body, 0.0, atol=1e-12)
    assert np.allclose(loads.moment_body, 0.0, atol=1e-12)


@pytest.mark.parametrize('theta', [0.1, 0.4, -0.3])
def test_fixed_pitch_in_steady_flow_is_drag_plus_lift(theta):
    q_s = 0.5 * RHO * U**2 * S * C
    loads = evaluate_wing(_kin([0.0, theta, 0.0]), S, C, U, RHO, **COEF, **PLATE)
    fx, fy, fz = loads.force_body[0]
    assert fx == pytest.approx(-q_s * 1.7 * (1 - np.cos(2 * theta)))  # drag opposes motion (−X)
    assert fy == pytest.approx(0.0, abs=1e-12)
    assert fz == pytest.approx(q_s * 1.8 * np.sin(2 * theta))  # nose down (θ > 0) pushes down (+Z)
    # uniform load along the span: its resultant acts at half span, on the pitch axis (quarter
    # chord)
    assert np.allclose(loads.moment_body[0], [S / 2 * fz, 0.0, -S / 2 * fx], atol=1e-12)


def test_heave_velocity_is_roll_rate_times_distance_from_roll_axis():
    beta = RNG.uniform(-0.8, 0.8, 6)
    rate = RNG.uniform(-5, 5, 6)
    zeros = np.zeros(6)
    kin = _kin(
        np.stack([RNG.uniform(-0.5, 0.5, 6), zeros, beta], -1), np.stack([rate, zeros, zeros], -1)
    )
    r = strip_midpoints(S, 10)
    R = rotation_matrix(kin.angle)
    flow = element_flow(wing_angular_velocity(kin)[None], R[None, ..., 0], r, 0.0, U)
    heave = heave_velocity(flow, wing_angular_velocity(kin)[None], R[None, ..., 0], U)[0]
    assert np.allclose(heave, (rate * np.cos(beta))[:, None] * r)


def test_batched_sums_equal_reference_element_forces():
    # the element-by-element formula of the "sweep" reading (strips along the swept plate); the
    # "fold" reading is reduced to it in test_physics_retraction.py
    kin = _random_kin(40)
    a = 0.0  # leading-edge pitch axis: centre of pressure off the axis, pitch rate enters the flow
    loads = evaluate_wing(
        kin, S, C, U, RHO, **COEF, **PLATE, n_elements=12, pitch_axis=a, retraction_model='sweep'
    )
    R = rotation_matrix(kin.angle)
    flow = element_flow(
        wing_angular_velocity(kin), R[..., 0], strip_midpoints(S, 12), -0.25 * C, U
    )
    dfx, dfz = element_forces(flow, C, S / 12, RHO, 1.8, 1.7)
    assert np.allclose(loads.force_wing[..., 0], dfx.sum(-1))
    assert np.allclose(loads.force_wing[..., 2], dfz.sum(-1))
    assert np.allclose(loads.moment_wing[..., 0], (flow.r * dfz).sum(-1))
    assert np.allclose(loads.moment_wing[..., 1], 0.25 * C * dfz.sum(-1))


def test_pure_roll_inertial_torques_by_hand():
    # θ = β = 0, no fluid: ω = (φ̇, 0, 0), h = (Ixx φ̈, Ixy φ̈, Ixy φ̇²); pitch axis −y, retraction
    # z
    dphi, ddphi = 3.0, -20.0
    inertia = wing_inertia(S, C, 0.0, **PLATE, added_mass=False)
    loads = evaluate_wing(
        _kin([0.2, 0, 0], [dphi, 0, 0], [ddphi, 0, 0]), S, C, U, 0.0, **COEF, **PLATE
    )
    assert np.allclose(
        loads.joint_torque[0],
        [inertia[0, 0] * ddphi, -inertia[0, 1] * ddphi, inertia[0, 1] * dphi**2],
    )
    assert np.allclose(loads.joint_power[0], [inertia[0, 0] * ddphi * dphi, 0.0, 0.0])


@pytest.mark.parametrize('model', ['fold', 'sweep'])
def test_joint_power_sums_to_moment_dot_omega(model):
    kin = _random_kin(60)
    loads = evaluate_wing(
        kin, S, C, U, RHO, **COEF, **PLATE, pitch_axis=0.1, retraction_model=model
    )
    # under "fold" the added mass follows the projected strips, so the tensor depends on each
    # sample's β
    inertia = wing_inertia(
        S, C, RHO, **PLATE, pitch_axis=0.1, retraction=kin.angle[:, 2], retraction_model=model
    )
    w, al = wing_angular_velocity(kin), wing_angular_acceleration(kin)
    m_motor = (
        np.einsum('...ij,...j', inertia, al)
        + np.cross(w, np.einsum('...ij,...j', inertia, w))
        - loads.moment_wing
    )
    assert np.allclose(loads.joint_power.sum(-1), np.einsum('...i,...i', m_motor, w))


def test_mirror_to_port_is_the_reflection_of_positions_and_forces():
    p, f = RNG.normal(size=(20, 3)), RNG.normal(size=(20, 3))
    assert np.allclose(mirror_to_port(f), f * [1, -1, 1])
    assert np.allclose(
        mirror_to_port(np.cross(p, f), pseudo=True), np.cross(mirror_to_port(p), mirror_to_port(f))
    )


def test_wing_pair_has_no_side_force_roll_or_yaw_moment():
    kin = _random_kin(30)
    star = evaluate_wing(kin, S, C, U, RHO, **COEF, **PLATE)
    port = mirror_to_port(star)
    total_f = star.force_body + port.force_body
    total_m = star.moment_body + port.moment_body
    assert np.allclose(total_f[..., 1], 0.0) and np.allclose(
        total_f[..., 0], 2 * star.force_body[..., 0]
    )
    assert np.allclose(total_m[..., [0, 2]], 0.0)
    assert np.array_equal(port.joint_torque, star.joint_torque)


@settings(max_examples=25, deadline=None)
@given(scale=st.floats(0.01, 100.0), seed=st.integers(0, 10_000))
def test_fluid_forces_scale_linearly_with_density(scale, seed):
    rng = np.random.default_rng(seed)
    kin = JointKinematics(
        rng.uniform(-1, 1, (5, 3)), rng.uniform(-5, 5, (5, 3)), rng.uniform(-50, 50, (5, 3))
    )
    a = evaluate_wing(kin, S, C, U, RHO, **COEF, **PLATE)
    b = evaluate_wing(kin, S, C, U, RHO * scale, **COEF, **PLATE)
    assert np.allclose(b.force_body, scale * a.force_body, rtol=1e-10, atol=1e-12)
    assert np.allclose(b.moment_body, scale * a.moment_body, rtol=1e-10, atol=1e-12)


def test_batch_shapes_broadcast():
    kin = JointKinematics(*(RNG.normal(size=(2, 1, 5, 3)) for _ in range(3)))
    loads = evaluate_wing(kin, np.array([0.2, 0.3, 0.4]), 0.05, 1.0, RHO, **COEF, **PLATE)
    assert loads.force_body.shape == (2, 3, 5, 3)
    single = evaluate_wing(
        JointKinematics(*(x[1, 0] for x in kin)), 0.3, 0.05, 1.0, RHO, **COEF, **PLATE
    )
    assert np.allclose(loads.joint_torque[1, 1], single.joint_torque)
