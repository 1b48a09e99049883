# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""The moment-based blade loads (linear_flow_loads) against the element-by-element reference."""

import numpy as np
import pytest
from wing_model.physics.blade_element import (
    element_forces,
    ElementFlow,
    inverse_speed_moments,
    linear_flow_loads,
)

S, C, X_CP, RHO, CL, CD, E = 0.4, 0.1, 0.01, 1025.0, 1.8, 1.7, 20


def _reference(a_x, b_x, a_z, b_z):
    """
    Sum the loads element by element with element_forces (the module formula).

    V comes from its own sqrt.
    """
    xi = (np.arange(E) + 0.5) / E
    flow = ElementFlow(
        a_x[..., None] + b_x[..., None] * xi, a_z[..., None] + b_z[..., None] * xi, S * xi, X_CP
    )
    dfx, dfz = element_forces(flow, C, S / E, RHO, CL, CD)
    r = S * xi
    return np.array(
        [dfx.sum(-1), dfz.sum(-1), (r * dfz).sum(-1), -X_CP * dfz.sum(-1), -(r * dfx).sum(-1)]
    )


def _fast(a_x, b_x, a_z, b_z, rows_per_chunk=4096):
    xi = (np.arange(E) + 0.5) / E
    (fx, fy, fz), (mx, my, mz) = linear_flow_loads(
        a_x, b_x, a_z, b_z, xi, S, C, X_CP, RHO, CL, CD, rows_per_chunk=rows_per_chunk
    )
    assert fy == 0.0
    return np.array([fx, fz, mx, my, mz])


def test_random_linear_flows_match_element_sums():
    rng = np.random.default_rng(7)
    a_x, b_x, a_z, b_z = rng.normal(size=(4, 3000))
    ref = _reference(a_x, b_x, a_z, b_z)
    fast = _fast(a_x, b_x, a_z, b_z, rows_per_chunk=700)  # several blocks, a ragged last one
    scale = np.abs(ref).max(axis=1, keepdims=True)
    assert np.all(np.abs(fast - ref) <= 1e-11 * scale)


def test_flow_vanishing_at_an_element_stays_accurate():
    # w = b (ξ − ξ_10): zero at the 11th midpoint, so 1/V is floored there
    b_x, b_z = np.array([-1.0, 0.3, 2.0]), np.array([2.0, -1.1, 1e-3])
    xi_10 = (10 + 0.5) / E
    a_x, a_z = -b_x * xi_10, -b_z * xi_10
    ref = _reference(a_x, b_x, a_z, b_z)
    fast = _fast(a_x, b_x, a_z, b_z)
    assert np.all(np.isfinite(fast))
    scale = np.abs(ref).max(axis=1, keepdims=True)
    assert np.all(np.abs(fast - ref) <= 1e-9 * scale)


def test_no_flow_gives_zero_loads():
    z = np.zeros(4)
    assert np.array_equal(_fast(z, z, z, z), np.zeros((5, 4)))


def test_steady_flow_at_pitch_by_hand():
    # uniform flow of speed U at angle of attack θ: F_x = −q S C_D (1 − cos 2θ)... in wing axes
    U, theta = 1.5, 0.3
    w_x, w_z = -U * np.cos(theta), U * np.sin(theta)
    fast = _fast(np.array([w_x]), np.zeros(1), np.array([w_z]), np.zeros(1))[:, 0]
    k = RHO * C * S
    # element formula per unit ρ c dr, summed: F_x = k (C_D − C_L) w_x w_z²/U, F_z = k w_z (C_L
    # w_x² + C_D w_z²)/U
    assert fast[0] == pytest.approx(k * (CD - CL) * w_x * w_z**2 / U, rel=1e-13)
    assert fast[1] == pytest.approx(k * w_z * (CL * w_x**2 + CD * w_z**2) / U, rel=1e-13)
    assert fast[2] == pytest.approx(
        S / 2 * fast[1], rel=1e-13
    )  # uniform load: centre of pressure at mid-span


def test_inverse_speed_moments_by_hand():
    xi = np.array([0.25, 0.75])
    m = inverse_speed_moments(np.array(4.0), np.array(0.0), np.array(12.0), xi)  # V² = 4 + 12 ξ²
    v = np.sqrt(4.0 + 12.0 * xi**2)
    assert m.shape == (5,)
    assert np.allclose(m, [np.sum(xi**n / v) for n in range(5)], rtol=1e-14)


def test_scratch_recycles_buffers_per_chunk():
    from wing_model.physics.scratch import Scratch

    take = Scratch()
    take.start((4, 3))
    a, b = take(), take(2)
    assert a.shape == (4, 3) and b.shape == (2, 4, 3) and not np.shares_memory(a, b)
    take.start((4, 2))  # next (smaller) chunk: the same buffers, in the same order
    a2, b2 = take(), take(2)
    assert np.shares_memory(a, a2) and np.shares_memory(b, b2) and a2.shape == (4, 2)


def test_threaded_chunks_equal_single_thread():
    from wing_model.physics import cycle_performance

    rng = np.random.default_rng(5)
    n = 1500  # three chunks at 64 steps
    args = (
        rng.uniform(0.1, 0.5, n),
        0.1,
        rng.uniform(0, 0.8, n),
        rng.uniform(0.1, 0.8, n),
        rng.uniform(0, 1, n),
        np.pi / 2,
        1.5,
        rng.uniform(0.5, 2, n),
    )
    water = {
        'fluid_density': RHO,
        'cl_max': CL,
        'cd_max': CD,
        'wing_thickness': 0.005,
        'wing_density': 1200.0,
    }
    one = cycle_performance(*args, **water, workers=1)
    two = cycle_performance(*args, **water, workers=2)
    for x, y in zip(one, two, strict=True):
        assert np.array_equal(x, y)
    with pytest.raises(ValueError, match='workers=0'):
        cycle_performance(*args, **water, workers=0)
