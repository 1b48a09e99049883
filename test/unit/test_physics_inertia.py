# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Inertia tensors: flat plate (closed form, brute force) and added-mass strips.

Also the body-axis transform.
"""

import numpy as np
import pytest
from wing_model.physics import (
    added_mass_inertia,
    body_inertia,
    flat_plate_inertia,
    point_mass_tensor,
    rotation_matrix,
)

S, C, T, RHO = 0.4, 0.1, 0.01, 1200.0


def test_flat_plate_leading_edge_pitch_axis_closed_form():
    # plate x ∈ [−c, 0], y ∈ [0, s], z ∈ [−t/2, t/2]: ∫x² = m c²/3, ∫xy = −m c s/4
    m = RHO * S * C * T
    inertia = flat_plate_inertia(S, C, T, RHO, pitch_axis=0.0)
    assert inertia[0, 0] == pytest.approx(m * (S**2 / 3 + T**2 / 12))
    assert inertia[1, 1] == pytest.approx(m * (C**2 / 3 + T**2 / 12))
    assert inertia[2, 2] == pytest.approx(m * (C**2 + S**2) / 3)
    assert inertia[0, 1] == pytest.approx(m * C * S / 4) and inertia[1, 0] == inertia[0, 1]
    assert inertia[0, 2] == 0 and inertia[1, 2] == 0


def test_flat_plate_matches_brute_force_point_masses():
    n = 40  # midpoint rule: exact for the linear (product) terms, O(1/n²) for the squares
    a = 0.25
    g = (np.arange(n) + 0.5) / n
    x, y, z = np.meshgrid((a - 1 + g) * C, g * S, (g - 0.5) * T, indexing='ij')
    pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=-1)
    m = np.full(len(pts), RHO * S * C * T / len(pts))
    assert np.allclose(
        point_mass_tensor(m, pts), flat_plate_inertia(S, C, T, RHO, a), rtol=1e-3, atol=1e-9
    )


def test_added_mass_closed_form_and_strip_sum():
    rho, e = 1025.0, 8
    m_a = 0.25 * rho * np.pi * C**2 * S / e
    r = (np.arange(e) + 0.5) * S / e
    pts = np.stack([np.full(e, -0.5 * C), r, np.zeros(e)], axis=-1)  # half chord, LE pitch axis
    inertia = added_mass_inertia(S, C, rho, e, pitch_axis=0.0)
    assert np.allclose(inertia, point_mass_tensor(np.full(e, m_a), pts))
    assert inertia[0, 0] == pytest.approx(m_a * np.sum(r**2))
    assert inertia[1, 1] == pytest.approx(e * m_a * C**2 / 4)
    assert inertia[0, 1] == pytest.approx(e * m_a * 0.5 * C * S / 2)


def test_inertia_broadcasts_and_body_transform():
    spans = np.array([0.2, 0.3, 0.4])
    inertia = flat_plate_inertia(spans, 0.05, T, RHO)
    assert inertia.shape == (3, 3, 3)
    R = rotation_matrix(np.array([0.3, -0.2, 0.5]))
    inertia_body = body_inertia(inertia, R)
    assert np.allclose(inertia_body, np.swapaxes(R, -1, -2) @ inertia @ R)
    assert np.allclose(
        np.trace(inertia_body, axis1=-2, axis2=-1), np.trace(inertia, axis1=-2, axis2=-1)
    )
