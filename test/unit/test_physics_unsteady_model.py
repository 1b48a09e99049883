# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The ``unsteady`` hydro model against closed forms (docs/model.md §15).

Garrick's plunge thrust, Theodorsen's pitch lift, the quasi-steady limit, and the indicial
(streamed) form against the periodic one.
"""

from __future__ import annotations

import numpy as np
import pytest
from wing_model.physics import (
    cycle_performance,
    evaluate_wing,
    harmonic_joint_kinematics,
    IndicialLiftDeficiency,
    PeriodicLiftDeficiency,
)
from wing_model.physics.lift_deficiency import theodorsen_interpolated, WAGNER_FIT
from wing_model.physics.unsteady import (
    garrick_plunge_thrust,
    lag_response,
    theodorsen,
    theodorsen_lift,
)
from wing_model.physics.unsteady_loads import suction_weight

RHO, U, CHORD, SPAN = 1000.0, 1.0, 0.1, 0.3
B = CHORD / 2
#: the harmonic law with C_Lmax = C_Dmax = π is thin-aerofoil theory at small incidence
THIN = {
    'cl_max': np.pi, 'cd_max': np.pi, 'fluid_density': RHO, 'wing_thickness': 1e-3,
    'wing_density': 0.0,
}


def _frequency(k):
    return k * U / (2 * np.pi * B)


def test_interpolated_theodorsen_and_the_fitted_lags_match_the_exact_function():
    k = np.logspace(-3, 2, 2001)
    exact = theodorsen(k)
    assert np.max(np.abs(theodorsen_interpolated(k) - exact)) < 1e-6
    assert theodorsen_interpolated(0.0) == 1.0
    rel = np.abs(lag_response(k, WAGNER_FIT) - exact) / np.abs(exact)
    assert rel.max() < 8e-4
    assert sum(a for a, _ in WAGNER_FIT) == pytest.approx(0.5, abs=1e-9)


@pytest.mark.parametrize('k', [0.05, 0.1, 0.2, 0.5, 1.0])
def test_pure_plunge_mean_thrust_is_garricks(k):
    # pure roll, no pitch: each strip plunges with h0 = φ0 r, all at one reduced frequency
    f = _frequency(k)
    omega = 2 * np.pi * f
    phi0 = 0.03 * U / (omega * SPAN)  # tip heave velocity 3 % of U: attached, small amplitude
    n_el = 20
    perf = cycle_performance(
        SPAN, CHORD, 0.0, phi0, 0.0, np.pi / 2, f, U, n_elements=n_el, hydro_model='unsteady',
        **THIN,
    )
    r = (np.arange(n_el) + 0.5) / n_el * SPAN
    dr = SPAN / n_el
    per_strip = garrick_plunge_thrust(k, phi0 * r / B) * 0.5 * RHO * U**2 * CHORD * dr
    garrick = 2 * per_strip.sum()  # both wings
    assert perf.thrust == pytest.approx(garrick, rel=0.02)
    paper = cycle_performance(SPAN, CHORD, 0.0, phi0, 0.0, np.pi / 2, f, U, **THIN)
    assert abs(paper.thrust) < 1e-9 * garrick  # the paper's law has no suction: zero plunge thrust


def _first_harmonic(x, axis=-1):
    n = x.shape[axis]
    phase = np.exp(-2j * np.pi * np.arange(n) / n)
    return 2.0 / n * np.tensordot(x, phase, axes=([axis], [0]))


@pytest.mark.parametrize('k', [0.05, 0.2, 0.5, 1.0, 2.0])
def test_pitch_about_the_quarter_chord_lift_is_theodorsens(k):
    f = _frequency(k)
    n = 256
    t = np.arange(n) / (n * f)
    kin = harmonic_joint_kinematics(t, f, 0.0, np.radians(0.5), phase=0.3)
    loads = evaluate_wing(
        kin, SPAN, CHORD, U, n_elements=10, pitch_axis=0.25, hydro_model='unsteady',
        lift_deficiency=PeriodicLiftDeficiency(f), **THIN,
    )
    lift = _first_harmonic(loads.force_wing[:, 2])
    alpha = _first_harmonic(kin.angle[:, 1])
    pivot = -0.5  # the quarter chord, in half chords aft of mid-chord
    # the plate-acceleration part of the non-circulatory lift, π a k² α, lives in the added-mass
    # inertia of the moment equation, not in the hydrodynamic force
    cl = theodorsen_lift(k, 0.0, alpha, pivot) - np.pi * pivot * k**2 * alpha
    expected = cl * 0.5 * RHO * U**2 * CHORD * SPAN
    assert abs(lift) == pytest.approx(abs(expected), rel=0.02)
    assert np.angle(lift / expected) == pytest.approx(0.0, abs=0.02)


def test_slow_pitch_recovers_the_attached_quasi_steady_lift():
    f = _frequency(1e-3)
    n = 64
    t = np.arange(n) / (n * f)
    theta0 = np.radians(0.5)
    kin = harmonic_joint_kinematics(t, f, 0.0, theta0)
    loads = evaluate_wing(
        kin, SPAN, CHORD, U, pitch_axis=0.25, hydro_model='unsteady',
        lift_deficiency=PeriodicLiftDeficiency(f), **THIN,
    )
    quasi_steady = 2 * np.pi * theta0 * 0.5 * RHO * U**2 * CHORD * SPAN
    assert abs(_first_harmonic(loads.force_wing[:, 2])) == pytest.approx(quasi_steady, rel=0.01)


def test_suction_hands_over_between_ten_and_twenty_degrees_and_never_in_reversed_flow():
    w_x = -np.ones(5)
    lo, hi = np.sin(np.radians([10.0, 20.0])) ** 2
    middle = np.arcsin(np.sqrt((lo + hi) / 2))  # the weight is linear in sin² α
    w_c = np.tan(np.radians([5.0, 10.0, 0.0, 20.0, 40.0]))
    w_c[2] = -np.tan(middle)
    assert suction_weight(w_x, w_c) == pytest.approx([1.0, 1.0, 0.5, 0.0, 0.0])
    assert suction_weight(np.array([0.5]), np.array([0.01]))[0] == 0.0


GAIT = {
    'semi_span': 0.3, 'chord': 0.075, 'retraction': np.radians(20.0), 'roll': np.radians(35.0),
    'pitch': np.radians(30.0), 'phase': np.pi / 2, 'frequency': 1.5, 'speed': 1.0,
}
REAL = {
    'cl_max': 1.8, 'cd_max': 1.7, 'fluid_density': 1025.0, 'wing_thickness': 0.004,
    'wing_density': 1200.0,
}


def test_streamed_indicial_form_converges_to_the_periodic_answer():
    g = GAIT
    periodic = cycle_performance(
        g['semi_span'], g['chord'], g['retraction'], g['roll'], g['pitch'], g['phase'],
        g['frequency'], g['speed'], n_steps=240, hydro_model='unsteady', **REAL,
    )
    fs, per_chunk, cycles = 360.0, 40, 60
    n_cycle = int(fs / g['frequency'])
    deficiency = IndicialLiftDeficiency(1.0 / fs)
    thrust, power = [], []
    for start in range(0, cycles * n_cycle, per_chunk):
        t = (start + np.arange(per_chunk)) / fs
        kin = harmonic_joint_kinematics(
            t, g['frequency'], g['roll'], g['pitch'], g['phase'], g['retraction']
        )
        loads = evaluate_wing(
            kin, g['semi_span'], g['chord'], g['speed'], hydro_model='unsteady',
            lift_deficiency=deficiency, **REAL,
        )
        thrust.append(loads.force_body[:, 0])
        power.append(loads.joint_power[:, :2].sum(axis=-1))
    last = slice(-n_cycle, None)
    assert 2 * np.concatenate(thrust)[last].mean() == pytest.approx(periodic.thrust, rel=5e-3)
    assert 2 * np.concatenate(power)[last].mean() == pytest.approx(periodic.power, rel=5e-3)
    paper = cycle_performance(
        g['semi_span'], g['chord'], g['retraction'], g['roll'], g['pitch'], g['phase'],
        g['frequency'], g['speed'], n_steps=240, **REAL,
    )
    assert abs(paper.thrust - periodic.thrust) > 0.05 * abs(paper.thrust)  # a different model


def test_indicial_filter_is_independent_of_chunking_and_has_the_lag_response():
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.normal(size=(2, 600)), axis=-1)
    whole = IndicialLiftDeficiency(0.01)([x], 25.0)[0]
    chunked = IndicialLiftDeficiency(0.01)
    parts = [chunked([x[:, i:i + 37]], 25.0)[0] for i in range(0, 600, 37)]
    np.testing.assert_allclose(np.concatenate(parts, axis=-1), whole, rtol=1e-12, atol=1e-12)
    # a sinusoid, after the transient: gain and phase of the lag form at k = ω b / U
    rate, fs, f = 20.0, 2000.0, 2.0
    t = np.arange(int(40 * fs)) / fs
    y = IndicialLiftDeficiency(1 / fs)([np.sin(2 * np.pi * f * t)], rate)[0]
    tail = slice(-int(fs / f), None)
    got = _first_harmonic(y[tail]) / _first_harmonic(np.sin(2 * np.pi * f * t[tail]))
    assert got == pytest.approx(lag_response(2 * np.pi * f / rate, WAGNER_FIT), abs=2e-4)


def test_unsteady_needs_a_wake_operator_and_a_known_model_name():
    kin = harmonic_joint_kinematics(np.linspace(0, 1, 8), 1.0, 0.3, 0.2)
    with pytest.raises(ValueError, match='lift_deficiency'):
        evaluate_wing(kin, SPAN, CHORD, U, hydro_model='unsteady', **THIN)
    with pytest.raises(ValueError, match='paper, unsteady'):
        cycle_performance(SPAN, CHORD, 0.0, 0.3, 0.2, 0.0, 1.0, U, hydro_model='vlm', **THIN)


def test_no_fluid_no_hydrodynamic_load():
    f = 1.5
    kin = harmonic_joint_kinematics(np.arange(64) / (64 * f), f, 0.5, 0.4)
    loads = evaluate_wing(
        kin, SPAN, CHORD, U, hydro_model='unsteady', lift_deficiency=PeriodicLiftDeficiency(f),
        **{**THIN, 'fluid_density': 0.0},
    )
    assert np.all(loads.force_wing == 0.0)
