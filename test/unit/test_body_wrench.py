# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Window means of both wings' body wrenches (:func:`wing_model.physics.body_wrench`)."""

from __future__ import annotations

import numpy as np
from wing_model.physics.body_wrench import window_wrenches


def _loads(k=3, n=12, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(k, 2, n, 3)), rng.normal(size=(k, 2, n, 3))


def test_windows_are_the_sample_means_and_the_total_is_the_chunk_mean():
    force, moment = _loads()
    got = window_wrenches(force, moment, 4)
    assert got.force.shape == (3, 2, 3, 3) and got.total_force.shape == (3, 3)
    star = force[:, 1].reshape(3, 3, 4, 3).mean(axis=2)
    np.testing.assert_allclose(got.force[:, 1], star, rtol=1e-14, atol=1e-15)
    # port: (x, -y, z) of the force, (-x, y, -z) of the moment, of the starboard-frame loads
    port_f = force[:, 0].mean(axis=1) * [1.0, -1.0, 1.0]
    port_m = moment[:, 0].mean(axis=1) * [-1.0, 1.0, -1.0]
    np.testing.assert_allclose(
        got.total_force, port_f + force[:, 1].mean(axis=1), rtol=1e-13, atol=1e-14
    )
    np.testing.assert_allclose(
        got.total_moment, port_m + moment[:, 1].mean(axis=1), rtol=1e-13, atol=1e-14
    )


def test_two_equal_wings_cancel_sideways_and_in_roll_and_yaw():
    force, moment = _loads(k=2, n=8, seed=1)
    force[:, 0], moment[:, 0] = force[:, 1], moment[:, 1]  # the same flapping on both sides
    got = window_wrenches(force, moment, 8)
    np.testing.assert_allclose(got.total_force[:, 1], 0.0, atol=1e-15)  # no side force
    np.testing.assert_allclose(got.total_moment[:, [0, 2]], 0.0, atol=1e-15)  # no roll, no yaw
    np.testing.assert_allclose(got.total_force[:, 0], 2 * force[:, 1, :, 0].mean(axis=1))


def test_a_window_that_does_not_divide_the_chunk_is_the_whole_chunk():
    force, moment = _loads(k=1, n=10)
    got = window_wrenches(force, moment, 4)
    assert got.force.shape == (1, 2, 1, 3)
    np.testing.assert_allclose(got.force[0, 1, 0], force[0, 1].mean(axis=0), rtol=1e-14)
