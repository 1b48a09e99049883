# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Streaming gait: the harmonic law, phase continuity across frequency changes, smooth ramps."""

import math

import numpy as np
import pytest
from wing_model.gait import GaitTarget, StreamingGait

FS = 360.0


def _concat(gait, n_chunks, n):
    chunks = [gait.next_chunk(n) for _ in range(n_chunks)]
    return (np.concatenate([c.times for c in chunks]),) + tuple(
        np.concatenate([getattr(c, f) for c in chunks]) for f in ('angle', 'rate', 'accel')
    )


def test_constant_gait_is_paper_harmonic_law():
    target = GaitTarget.from_degrees(9.0, 30.0, 20.0, 90.0, 10.0)
    t, angle, rate, accel = _concat(StreamingGait(target, FS), 5, 40)
    w = 2 * math.pi * 9.0
    phi0, th0, psi = math.radians(30), math.radians(20), math.radians(90)
    assert t[1] - t[0] == pytest.approx(1 / FS)
    np.testing.assert_allclose(angle[:, 0], phi0 * np.sin(w * t), atol=1e-12)
    np.testing.assert_allclose(angle[:, 1], th0 * np.sin(w * t + psi), atol=1e-12)
    np.testing.assert_allclose(angle[:, 2], math.radians(10.0), atol=1e-15)
    np.testing.assert_allclose(rate[:, 0], phi0 * w * np.cos(w * t), atol=1e-10)
    np.testing.assert_allclose(accel[:, 1], -th0 * w * w * np.sin(w * t + psi), atol=1e-8)
    np.testing.assert_array_equal(rate[:, 2], 0.0)


def test_chunk_size_does_not_change_the_samples():
    target = GaitTarget.from_degrees(2.5, 40.0, 30.0, 80.0, 0.0)
    a = _concat(StreamingGait(target, FS), 4, 30)
    b = _concat(StreamingGait(target, FS), 12, 10)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(x, y, atol=1e-12)


def test_frequency_change_keeps_phase_continuous():
    gait = StreamingGait(GaitTarget.from_degrees(9.0, 30.0, 0.0, 90.0, 0.0), FS, ramp_time=0.5)
    before = gait.next_chunk(37)  # stop mid-stroke on purpose
    p_end = 2 * math.pi * 9.0 * 37 / FS
    gait.set_target(GaitTarget.from_degrees(2.5, 30.0, 0.0, 90.0, 0.0))
    after = gait.next_chunk(40)
    k = np.arange(40)
    expected = math.radians(30) * np.sin(p_end + 2 * math.pi * 2.5 * k / FS)
    np.testing.assert_allclose(after.angle[:, 0], expected, atol=1e-12)
    # no jump: the step across the boundary is no bigger than the largest in-stroke step at 9 Hz
    step = abs(after.angle[0, 0] - before.angle[-1, 0])
    assert step <= math.radians(30) * 2 * math.pi * 9.0 / FS + 1e-12


def test_amplitude_ramp_is_smooth_and_reaches_target():
    gait = StreamingGait(GaitTarget.from_degrees(0.0, 0.0, 0.0, 0.0, 0.0), FS, ramp_time=0.25)
    gait.next_chunk(10)
    t0 = gait.next_time
    gait.set_target(GaitTarget.from_degrees(0.0, 0.0, 0.0, 0.0, 20.0))
    t, angle, rate, accel = _concat(gait, 3, 60)
    beta = angle[:, 2]
    u = np.clip((t - t0) / 0.25, 0, 1)
    np.testing.assert_allclose(beta, math.radians(20) * (3 * u**2 - 2 * u**3), atol=1e-12)
    assert beta[-1] == pytest.approx(math.radians(20))
    assert np.max(np.abs(np.diff(beta))) < math.radians(20) * 1.5 / (0.25 * FS) + 1e-12
    # rates are the derivative of the angles (central differences)
    np.testing.assert_allclose(
        np.gradient(beta, t)[1:-1], rate[1:-1, 2], atol=0.03
    )  # kink in accel


def test_ramped_roll_rate_and_accel_match_finite_differences():
    gait = StreamingGait(
        GaitTarget.from_degrees(3.0, 10.0, 5.0, 60.0, 0.0), 20000.0, ramp_time=0.2
    )
    gait.next_chunk(100)
    gait.set_target(GaitTarget.from_degrees(3.0, 40.0, 25.0, 120.0, 0.0))
    c = gait.next_chunk(3000)
    d_angle = np.gradient(c.angle, c.times, axis=0)
    d_rate = np.gradient(c.rate, c.times, axis=0)
    np.testing.assert_allclose(d_angle[2:-2], c.rate[2:-2], atol=1e-4 * np.max(np.abs(c.rate)))
    np.testing.assert_allclose(d_rate[2:-2], c.accel[2:-2], atol=2e-3 * np.max(np.abs(c.accel)))


def test_rejects_bad_arguments():
    with pytest.raises(ValueError):
        StreamingGait(GaitTarget(1.0, 0, 0, 0, 0), 0.0)
    with pytest.raises(ValueError):
        StreamingGait(GaitTarget(1.0, 0, 0, 0, 0), FS).next_chunk(0)
