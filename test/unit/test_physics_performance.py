# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Cycle performance: exact periodic means, inertial power, batching, the paper's Fig 7 trends."""

import numpy as np
import pytest
from wing_model.physics import (
    cycle_performance,
    cycle_times,
    evaluate_wing,
    harmonic_joint_kinematics,
)

D = np.deg2rad
# project defaults (docs/model.md §13): C_Lmax = C_Dmax = 1.2, 3 mm neutrally buoyant plate
WATER = {
    'fluid_density': 1025.0,
    'cl_max': 1.2,
    'cd_max': 1.2,
    'wing_thickness': 0.003,
    'wing_density': 1025.0,
}


def _fig7(semi_span, retraction_deg, roll_deg=45.0, pitch_deg=12.0, **kw):
    """Paper Fig 7 setup: U = 1 m/s, f = 1.5 Hz, aspect ratio 8 (chord = semi_span * 2 / 8)."""
    return cycle_performance(
        semi_span,
        semi_span * 2 / 8,
        D(retraction_deg),
        D(roll_deg),
        D(pitch_deg),
        np.pi / 2,
        1.5,
        1.0,
        **{**WATER, **kw},
    )


def test_cycle_means_equal_full_cycle_evaluation():
    # cycle_performance uses the half-wave symmetry; evaluate the whole wingbeat explicitly instead
    s, c, beta, phi0, th0, psi, f, U = 0.35, 0.06, D(20), D(35), D(25), D(70), 2.0, 1.3
    kin = harmonic_joint_kinematics(cycle_times(f, 64), f, phi0, th0, psi, beta)
    loads = evaluate_wing(kin, s, c, U, **WATER)
    perf = cycle_performance(s, c, beta, phi0, th0, psi, f, U, **WATER)
    assert perf.thrust == pytest.approx(2 * loads.force_body[:, 0].mean())
    assert perf.roll_power == pytest.approx(2 * loads.joint_power[:, 0].mean())
    assert perf.pitch_power == pytest.approx(2 * loads.joint_power[:, 1].mean())
    assert perf.power == pytest.approx(2 * loads.joint_power.sum(-1).mean())
    assert perf.peak_roll_torque == pytest.approx(np.abs(loads.joint_torque[:, 0]).max())
    assert perf.peak_pitch_torque == pytest.approx(np.abs(loads.joint_torque[:, 1]).max())
    pos = cycle_performance(s, c, beta, phi0, th0, psi, f, U, power_mode='positive', **WATER)
    assert pos.power == pytest.approx(2 * np.maximum(loads.joint_power, 0).mean(0).sum())
    odd = cycle_performance(
        s, c, beta, phi0, th0, psi, f, U, n_steps=63, **WATER
    )  # no symmetry shortcut
    assert odd.thrust == pytest.approx(perf.thrust, rel=1e-6)


def test_purely_inertial_cycle_has_zero_net_but_positive_gross_power():
    args = (0.4, 0.1, D(30), D(40), D(30), np.pi / 2, 2.0, 1.0)
    dry = dict(WATER, fluid_density=0.0)
    net = cycle_performance(*args, **dry, added_mass=False)
    gross = cycle_performance(*args, **dry, added_mass=False, power_mode='positive')
    assert net.thrust == 0.0
    assert gross.power > 0.1
    assert abs(net.power) < 1e-9 * gross.power  # kinetic energy returns to its start value


def test_net_power_does_not_depend_on_any_inertia_option():
    # net mean power is fluid power: the inertial power is d/dt ½ωᵀIω and averages to zero,
    # whatever I is
    rng = np.random.default_rng(5)
    n = 30
    p = {
        'semi_span': rng.uniform(0.1, 0.5, n),
        'chord': rng.uniform(0.03, 0.12, n),
        'retraction': rng.uniform(0, 0.8, n),
        'roll_amplitude': rng.uniform(0.1, 0.8, n),
        'pitch_amplitude': rng.uniform(0, 1, n),
        'phase': rng.uniform(1, 2, n),
        'frequency': rng.uniform(1, 3, n),
        'forward_speed': rng.uniform(0.5, 2, n),
    }
    base = cycle_performance(**p, **WATER)
    scale = np.abs(base.power).max()
    for model in ('fold', 'sweep'):
        ref = cycle_performance(**p, **WATER, retraction_model=model)
        for kw in (
            {'added_mass': False},
            {'gyroscopic': False},
            {'added_pitch': False},
            {'wing_density': 5000.0, 'wing_thickness': 0.01},
        ):
            other = cycle_performance(**p, **{**WATER, **kw}, retraction_model=model)
            assert np.allclose(other.power, ref.power, rtol=1e-9, atol=1e-12 * scale)
            assert np.array_equal(other.thrust, ref.thrust)
        # the peak torques and the positive-mode power do depend on the inertia
        heavy = cycle_performance(
            **p,
            **{**WATER, 'wing_density': 5000.0, 'wing_thickness': 0.01},
            retraction_model=model,
        )
        assert np.all(heavy.peak_roll_torque != ref.peak_roll_torque)
        pos = [
            cycle_performance(**p, **w, retraction_model=model, power_mode='positive').power
            for w in (WATER, {**WATER, 'wing_density': 5000.0, 'wing_thickness': 0.01})
        ]
        assert not np.allclose(pos[0], pos[1])


def test_batch_equals_loop_over_designs():
    rng = np.random.default_rng(3)
    n = 25
    p = {
        'semi_span': rng.uniform(0.1, 0.5, n),
        'chord': rng.uniform(0.03, 0.12, n),
        'retraction': rng.uniform(0, 0.8, n),
        'roll_amplitude': rng.uniform(0.1, 0.8, n),
        'pitch_amplitude': rng.uniform(0, 1, n),
        'phase': rng.uniform(1, 2, n),
        'frequency': rng.uniform(1, 3, n),
        'forward_speed': rng.uniform(0.5, 2, n),
    }
    batch = cycle_performance(**p, **WATER)
    for i in range(n):
        one = cycle_performance(**{k: v[i] for k, v in p.items()}, **WATER, workers=1)
        assert np.allclose([f[i] for f in batch], list(one), rtol=1e-12, atol=1e-12)
    grid = cycle_performance(
        0.4,
        0.1,
        0.0,
        D(np.array([20, 40]))[:, None],
        D(np.array([10, 20, 30])),
        np.pi / 2,
        1.5,
        1.0,
        **WATER,
    )
    assert grid.thrust.shape == (2, 3)


def test_fig7_power_rises_with_span():
    power = _fig7(np.array([0.2, 0.3, 0.4, 0.5]), 0.0).power
    assert np.all(np.diff(power) > 0)


def test_sweep_retraction_cuts_power_more_than_thrust_at_small_pitch_amplitude():
    # paper: β = 45° cuts thrust 72 % and power 76 % at 0.3 m semi-span. Under "sweep" (θ0 = 12°)
    # both fall and the power falls by the larger fraction; docs/model.md explains why this
    # reverses at large θ0.
    base, ret = (
        _fig7(0.3, 0.0, retraction_model='sweep'),
        _fig7(0.3, 45.0, retraction_model='sweep'),
    )
    thrust_cut = 1 - ret.thrust / base.thrust
    power_cut = 1 - ret.power / base.power
    assert 0 < thrust_cut < power_cut < 1


def test_sweep_retraction_at_best_thrust_pitch_costs_pitch_power():
    # the "sweep" reading's disagreement with the paper: at the thrust-maximising pitch amplitude
    # the swept wing pitches about the rolled y' axis, not its span, and the pitch joint's work
    # outweighs the roll-power saving
    pitch = D(np.linspace(0, 60, 61))
    base = _fig7(0.3, 0.0, pitch_deg=np.rad2deg(pitch), retraction_model='sweep')
    ret = _fig7(0.3, 45.0, pitch_deg=np.rad2deg(pitch), retraction_model='sweep')
    i, j = np.argmax(base.thrust), np.argmax(ret.thrust)
    assert ret.pitch_power[j] > base.pitch_power[i]
    assert 1 - ret.power[j] / base.power[i] < 1 - ret.thrust[j] / base.thrust[i]


@pytest.mark.parametrize(
    'kw, word',
    [
        ({'power_mode': 'gross'}, 'power_mode'),
        ({'n_steps': 1}, 'n_steps'),
        ({'n_elements': 0}, 'n_elements'),
    ],
)
def test_bad_options_raise_one_line_value_error(kw, word):
    with pytest.raises(ValueError, match=word) as err:
        cycle_performance(0.4, 0.1, 0, 0.5, 0.3, np.pi / 2, 1.5, 1.0, **WATER, **kw)
    assert '\n' not in str(err.value)
