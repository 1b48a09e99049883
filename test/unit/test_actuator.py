# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""ServoBank (wing_model.actuator): numbers derivable by hand from the model in its docstring."""

from __future__ import annotations

import math

import numpy as np
import pytest
from wing_model.actuator import Noise, ServoBank, ServoParams


def _sine_fit(t, y, f):
    """Amplitude and phase (rad) of y ~ a sin(2 pi f t + phase)."""
    basis = np.stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)], axis=1)
    (s, c), *_ = np.linalg.lstsq(basis, y, rcond=None)
    return math.hypot(s, c), math.atan2(c, s)


@pytest.mark.parametrize('ratio, gain', [(1.0, 1 / math.sqrt(2)), (0.5, None), (2.0, None)])
def test_frequency_response_is_the_second_order_low_pass(ratio, gain):
    # |H(j r w)| = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2), zeta = 1/sqrt(2): 1/sqrt(2) at r = 1
    zeta, bw, fs, amp = 1 / math.sqrt(2), 8.0, 2000.0, 0.4
    f = ratio * bw
    expected_gain = 1 / math.sqrt((1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2)
    if gain is not None:
        assert expected_gain == pytest.approx(gain)
    expected_phase = -math.atan2(2 * zeta * ratio, 1 - ratio**2)
    bank = ServoBank(1, ServoParams(bandwidth_hz=bw, damping_ratio=zeta))
    t = np.arange(0, 3.0, 1 / fs)
    w = 2 * np.pi * f
    out = bank.step(t, amp * np.sin(w * t)[:, None], (amp * w * np.cos(w * t))[:, None])
    tail = t > 2.0  # transients decay as exp(-zeta w_n t): e^-71 after 2 s
    a, phase = _sine_fit(t[tail], out.position[tail, 0], f)
    assert a / amp == pytest.approx(expected_gain, rel=2e-3)
    assert phase == pytest.approx(expected_phase, abs=2e-3)


def test_speed_limit_gives_a_constant_slope_ramp():
    # a 1 rad step with max_velocity 2 rad/s: the joint moves at exactly 2 rad/s in between
    bank = ServoBank(1, ServoParams(bandwidth_hz=20.0, max_velocity=2.0), initial_position=[0.0])
    t = np.arange(1, 1001) / 1000.0
    out = bank.step(t, np.ones((1000, 1)))
    mid = (out.position[:, 0] > 0.2) & (out.position[:, 0] < 0.6)
    assert np.allclose(out.velocity[mid, 0], 2.0)
    assert np.max(np.abs(out.velocity)) <= 2.0
    assert out.velocity_saturated[0] == np.count_nonzero(np.abs(out.velocity[:, 0]) >= 2.0) > 100
    assert out.position[-1, 0] == pytest.approx(1.0, abs=1e-3)


def test_torque_limit_caps_effort_and_acceleration():
    # step from rest, no load (tau_ff = 0): the start accelerates at max_effort / inertia exactly
    inertia, tmax = 2e-3, 0.05
    bank = ServoBank(
        1, ServoParams(bandwidth_hz=30.0, max_effort=tmax, inertia=inertia), initial_position=[0.0]
    )
    dt = 1e-4
    t = np.arange(1, 201) * dt
    out = bank.step(t, np.full((200, 1), 0.5), effort=np.zeros((200, 1)))
    assert np.max(np.abs(out.effort)) == pytest.approx(tmax)
    assert out.effort[0, 0] == pytest.approx(tmax)
    # the first sample is the start (nothing integrated), so sample 9 is 9 intervals later
    assert out.velocity[9, 0] == pytest.approx(tmax / inertia * 9 * dt, rel=1e-9)
    unlimited = ServoBank(
        1, ServoParams(bandwidth_hz=30.0, inertia=inertia), initial_position=[0.0]
    )
    free = unlimited.step(t, np.full((200, 1), 0.5), effort=np.zeros((200, 1)))
    # unclipped start torque = I w^2 * 0.5 = 2e-3 * (60 pi)^2 * 0.5 = 35.5 N m
    assert free.effort[0, 0] == pytest.approx(inertia * (60 * math.pi) ** 2 * 0.5, rel=1e-9)


def test_ramp_lags_by_two_zeta_v_over_w_and_reports_the_feed_forward_torque():
    # position-only servo: on a ramp of speed v the steady error is e = 2 zeta v / w (a_des = 0),
    # so the motor torque is the feed-forward torque of the setpoint motion
    bw, zeta = 10.0, 0.8
    bank = ServoBank(2, ServoParams(bandwidth_hz=bw, damping_ratio=zeta))
    t = np.arange(0, 2000) / 1000.0
    v = np.array([0.5, -0.25])
    pos = t[:, None] * v
    ff = np.tile([0.3, -0.1], (2000, 1))
    out = bank.step(t, pos, np.tile(v, (2000, 1)), np.zeros_like(pos), ff)
    w = 2 * math.pi * bw
    assert np.allclose(pos[-1] - out.position[-1], 2 * zeta * v / w, rtol=1e-6)
    assert np.allclose(out.velocity[-1], v, rtol=1e-6)
    assert np.allclose(out.effort[-1], [0.3, -0.1], rtol=1e-6)


def test_delay_shifts_the_response_by_whole_samples():
    t = np.arange(0, 400) / 400.0
    ref = np.sin(2 * np.pi * 2 * t)[:, None] * np.array([[0.3, 0.1]])
    plain = ServoBank(2, ServoParams(bandwidth_hz=15.0)).step(t, ref)
    late = ServoBank(2, ServoParams(bandwidth_hz=15.0), delay_samples=7).step(t, ref)
    # the delayed servo sees the first sample for 7 samples (at rest) then the same inputs, 7
    # later; the undelayed one starts at rest on the first sample too, so the outputs are shifted
    # copies
    shifted = ServoBank(2, ServoParams(bandwidth_hz=15.0)).step(t[:-7] + 7 / 400.0, ref[:-7])
    assert np.allclose(late.position[:7], ref[0])
    assert np.allclose(late.position[7:], shifted.position, atol=1e-12)
    assert not np.allclose(late.position[7:], plain.position[7:], atol=1e-3)


def test_chunking_does_not_change_results_and_noise_is_seeded():
    t = np.arange(0, 360) / 360.0
    ref = np.sin(2 * np.pi * 9 * t)[:, None] * np.linspace(0.1, 0.6, 6)
    noise = Noise(position=0.01, velocity=0.1, effort=0.001, seed=42)
    params = ServoParams(bandwidth_hz=25.0, max_velocity=5.0, max_effort=0.2)
    whole = ServoBank(6, params, delay_samples=3, noise=noise).step(t, ref)
    bank = ServoBank(6, params, delay_samples=3, noise=noise)
    parts = [bank.step(t[i:i + 40], ref[i:i + 40]) for i in range(0, 360, 40)]
    for field in ('position', 'velocity', 'effort'):
        assert np.array_equal(
            np.concatenate([getattr(p, field) for p in parts]), getattr(whole, field)
        )
    clean = ServoBank(6, params, delay_samples=3).step(t, ref)
    err = whole.position - clean.position
    assert np.std(err) == pytest.approx(0.01, rel=0.1)
    other = ServoBank(6, params, delay_samples=3, noise=Noise(position=0.01, seed=43)).step(t, ref)
    assert not np.allclose(other.position, whole.position)


def test_hold_settles_on_the_target_with_zero_velocity():
    bank = ServoBank(3, ServoParams(bandwidth_hz=10.0, max_velocity=4.0))
    t = np.arange(0, 40) / 360.0
    bank.step(t, np.tile([0.5, -0.2, 0.1], (40, 1)))
    out = bank.hold(np.arange(40, 1440) / 360.0, [0.0, 0.1, 0.0])
    assert np.allclose(out.position[-1], [0.0, 0.1, 0.0], atol=1e-6)
    assert np.allclose(out.velocity[-1], 0.0, atol=1e-5)


@pytest.mark.parametrize(
    'field, value', [('bandwidth_hz', 0.0), ('max_effort', -1.0), ('inertia', math.nan)]
)
def test_bad_parameters_are_refused_with_the_name(field, value):
    with pytest.raises(ValueError, match=field):
        ServoBank(6, ServoParams(**{field: value}))
