# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Kinematics: rotation matrices, corrected eqs 10-11 against finite differences of R(t)."""

import numpy as np
import pytest
from wing_model.physics import (
    body_angular_velocity,
    harmonic_joint_kinematics,
    joint_axes_wing,
    JointKinematics,
    rotation_matrix,
    wing_angular_acceleration,
    wing_angular_velocity,
)

RNG = np.random.default_rng(1234)


def _quadratic_trajectory(q0, dq0, ddq0, t):
    """q(t) = q0 + dq0 t + ½ ddq0 t², with exact rate and accel; q* shape (N, 3), t shape (T,)."""
    t = t[None, :, None]
    q0, dq0, ddq0 = (x[:, None, :] for x in (q0, dq0, ddq0))
    return JointKinematics(q0 + dq0 * t + 0.5 * ddq0 * t**2, dq0 + ddq0 * t, ddq0 + 0 * t)


def _skew_to_vector(m):
    return np.stack([m[..., 2, 1], m[..., 0, 2], m[..., 1, 0]], axis=-1)


def test_rotation_matrix_is_proper_orthonormal():
    R = rotation_matrix(RNG.uniform(-np.pi, np.pi, size=(200, 3)))
    assert np.allclose(R @ np.swapaxes(R, -1, -2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0, atol=1e-12)


def test_rotation_matrix_sign_conventions():
    # positive roll moves the starboard tip (wing +y) down (+Z); positive pitch puts the leading
    # edge (wing +x) down; positive retraction sweeps the tip aft (-X). Row i of R = wing axis i in
    # body axes.
    a = 0.3
    assert np.allclose(rotation_matrix([a, 0, 0])[1], [0, np.cos(a), np.sin(a)])
    assert np.allclose(rotation_matrix([0, a, 0])[0], [np.cos(a), 0, np.sin(a)])
    assert np.allclose(rotation_matrix([0, 0, a])[1], [-np.sin(a), np.cos(a), 0])


def test_angular_velocity_and_acceleration_match_finite_differences_of_R():
    n, h = 50, 1e-5
    q0 = RNG.uniform(-1.2, 1.2, size=(n, 3))
    dq0 = RNG.uniform(-5, 5, size=(n, 3))  # includes nonzero retraction rate
    ddq0 = RNG.uniform(-50, 50, size=(n, 3))
    kin = _quadratic_trajectory(q0, dq0, ddq0, np.array([-h, 0.0, h]))
    R = rotation_matrix(kin.angle)
    r_dot = (R[:, 2] - R[:, 0]) / (2 * h)
    omega_fd = _skew_to_vector(-r_dot @ np.swapaxes(R[:, 1], -1, -2))  # Ω̃ = −Ṙ Rᵀ
    omega = wing_angular_velocity(kin)
    assert np.allclose(omega[:, 1], omega_fd, rtol=1e-7, atol=1e-7)
    alpha_fd = (omega[:, 2] - omega[:, 0]) / (2 * h)
    assert np.allclose(wing_angular_acceleration(kin)[:, 1], alpha_fd, rtol=1e-6, atol=1e-5)


def test_angular_velocity_is_sum_of_joint_rates_on_joint_axes():
    kin = _quadratic_trajectory(
        *(RNG.uniform(-2, 2, size=(30, 3)) for _ in range(3)), np.array([0.0])
    )
    via_axes = np.einsum('...ki,...k->...i', joint_axes_wing(kin.angle), kin.rate)
    assert np.allclose(wing_angular_velocity(kin), via_axes)


def test_pure_roll_body_rate_is_along_x():
    kin = JointKinematics(
        np.array([[0.4, 0.0, 0.0]]), np.array([[2.0, 0.0, 0.0]]), np.zeros((1, 3))
    )
    assert np.allclose(body_angular_velocity(kin), [[2.0, 0.0, 0.0]])


def test_harmonic_kinematics_eq3_and_derivatives():
    f, phi0, th0, beta = 1.5, 0.6, 0.3, 0.2
    t = np.linspace(0, 1, 401)
    kin = harmonic_joint_kinematics(t, f, phi0, th0, retraction=beta)
    w = 2 * np.pi * f
    assert np.allclose(kin.angle[:, 0], phi0 * np.sin(w * t))
    assert np.allclose(kin.angle[:, 1], th0 * np.cos(w * t))  # ψ = 90° → eq 3
    assert np.allclose(kin.angle[:, 2], beta) and np.all(kin.rate[:, 2] == 0)
    dt = t[1] - t[0]
    assert np.allclose(
        np.gradient(kin.angle[:, :2], dt, axis=0)[1:-1], kin.rate[1:-1, :2], atol=2e-3
    )
    assert np.allclose(
        np.gradient(kin.rate[:, :2], dt, axis=0)[1:-1], kin.accel[1:-1, :2], atol=2e-2
    )


def test_harmonic_kinematics_broadcasts_design_batch():
    kin = harmonic_joint_kinematics(
        np.linspace(0, 1, 7), np.array([1.0, 2.0])[:, None], np.array([0.1, 0.2, 0.3]), 0.2
    )
    assert kin.angle.shape == (2, 3, 7, 3)
    assert kin.angle[1, 2, 1, 0] == pytest.approx(0.3 * np.sin(2 * np.pi * 2.0 / 6))
