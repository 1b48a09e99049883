# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Retraction as the paper's folded wing ("fold") against the swept-tip reading ("sweep").

Also the plate's added pitch inertia (docs/model.md §5-6).
"""

import numpy as np
import pytest
from wing_model.physics import (
    added_pitch_inertia,
    cycle_performance,
    cycle_times,
    evaluate_wing,
    flat_plate_inertia,
    harmonic_joint_kinematics,
    JointKinematics,
    point_mass_tensor,
    rotation_matrix,
    wing_angular_velocity,
    wing_inertia,
)

D = np.deg2rad
WATER = {
    'fluid_density': 1025.0,
    'cl_max': 1.2,
    'cd_max': 1.2,
    'wing_thickness': 0.003,
    'wing_density': 1025.0,
}
PLATE = {'wing_thickness': 0.003, 'wing_density': 1025.0}
RNG = np.random.default_rng(11)


def _retraction_frame(beta):
    """R_β of eq 9 (pitched axes -> wing axes), shape (3, 3)."""
    c, s = np.cos(beta), np.sin(beta)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _designs(n):
    return {
        'semi_span': RNG.uniform(0.15, 0.5, n),
        'chord': RNG.uniform(0.03, 0.12, n),
        'retraction': RNG.uniform(0.05, 1.2, n),
        'roll_amplitude': RNG.uniform(0.1, 0.8, n),
        'pitch_amplitude': RNG.uniform(0.0, 0.9, n),
        'phase': RNG.uniform(1.0, 2.0, n),
        'frequency': RNG.uniform(0.8, 3.0, n),
        'forward_speed': RNG.uniform(0.5, 2.0, n),
    }


def test_both_readings_agree_exactly_without_retraction():
    kin = JointKinematics(
        *(
            np.concatenate([RNG.uniform(-1, 1, (30, 2)) * k, np.zeros((30, 1))], -1)
            for k in (0.8, 6.0, 60.0)
        )
    )
    fold = evaluate_wing(
        kin, 0.35, 0.08, 1.3, 1025.0, cl_max=1.5, cd_max=1.3, **PLATE, pitch_axis=0.1
    )
    sweep = evaluate_wing(
        kin,
        0.35,
        0.08,
        1.3,
        1025.0,
        cl_max=1.5,
        cd_max=1.3,
        **PLATE,
        pitch_axis=0.1,
        retraction_model='sweep',
    )
    for a, b in zip(fold, sweep, strict=True):
        assert np.array_equal(a, b)
    p = {**_designs(20), 'retraction': 0.0}
    assert np.array_equal(
        np.array(cycle_performance(**p, **WATER)),
        np.array(cycle_performance(**p, **WATER, retraction_model='sweep')),
    )


def test_folded_wing_sees_the_flow_of_an_unretracted_wing_of_the_projected_span():
    # every sample: the fluid force and root moment of (s, β) are those of the wing of span s cos β
    # at β = 0, turned by R_β into the retracted wing axes; in body axes they are the same vectors
    s, c, beta = 0.4, 0.09, 0.7
    angles = np.stack([RNG.uniform(-0.8, 0.8, 50), RNG.uniform(-0.8, 0.8, 50), np.zeros(50)], -1)
    rate = np.stack([RNG.uniform(-6, 6, 50), RNG.uniform(-6, 6, 50), np.zeros(50)], -1)
    accel = RNG.uniform(-60, 60, (50, 3)) * [1, 1, 0]
    short = evaluate_wing(
        JointKinematics(angles, rate, accel),
        s * np.cos(beta),
        c,
        1.1,
        1025.0,
        cl_max=1.6,
        cd_max=1.4,
        **PLATE,
        pitch_axis=0.05,
    )
    folded = evaluate_wing(
        JointKinematics(angles + [0, 0, beta], rate, accel),
        s,
        c,
        1.1,
        1025.0,
        cl_max=1.6,
        cd_max=1.4,
        **PLATE,
        pitch_axis=0.05,
    )
    turn = _retraction_frame(beta)
    assert np.allclose(folded.force_body, short.force_body, rtol=1e-12, atol=1e-12)
    assert np.allclose(folded.moment_body, short.moment_body, rtol=1e-12, atol=1e-12)
    assert np.allclose(folded.force_wing, short.force_wing @ turn.T, rtol=1e-12, atol=1e-12)
    assert np.allclose(folded.moment_wing, short.moment_wing @ turn.T, rtol=1e-12, atol=1e-12)


def test_folded_thrust_and_net_power_equal_the_projected_unretracted_wing():
    # net mean power is hydrodynamic only (the inertial part is a kinetic-energy derivative), so it
    # follows the projected span too, though plate and added-mass inertia differ between the two
    # wings
    p = _designs(40)
    folded = cycle_performance(**p, **WATER)
    short = cycle_performance(
        **{**p, 'semi_span': p['semi_span'] * np.cos(p['retraction']), 'retraction': 0.0}, **WATER
    )
    scale = np.abs(short.power).max()
    assert np.allclose(folded.thrust, short.thrust, rtol=1e-10, atol=1e-12)
    assert np.allclose(folded.power, short.power, rtol=1e-9, atol=1e-9 * scale)
    assert not np.allclose(
        folded.peak_pitch_torque, short.peak_pitch_torque
    )  # the inertia is not the same


def test_sweep_reading_differs_from_the_projected_wing():
    p = _designs(10)
    swept = cycle_performance(**p, **WATER, retraction_model='sweep')
    short = cycle_performance(
        **{**p, 'semi_span': p['semi_span'] * np.cos(p['retraction']), 'retraction': 0.0}, **WATER
    )
    assert np.all(np.abs(swept.thrust - short.thrust) > 1e-6 * np.abs(short.thrust).max())


def test_added_pitch_inertia_of_a_strip_is_the_theodorsen_value_about_any_axis():
    # a plate of half chord b pitching about a point a_h half chords aft of mid-chord carries
    # π ρ b⁴ (1/8 + a_h²) per unit span (Theodorsen 1935): the point mass at mid-chord gives the
    # a_h² part
    s, c, rho = 0.3, 0.1, 1025.0
    b = c / 2
    for axis in (0.0, 0.25, 0.5, 0.7):
        added = wing_inertia(s, c, rho, **PLATE, pitch_axis=axis, n_elements=40) - wing_inertia(
            s, c, 0.0, **PLATE, pitch_axis=axis, n_elements=40
        )
        a_h = (axis - 0.5) * c / b
        assert added[1, 1] == pytest.approx(np.pi * rho * b**4 * (1 / 8 + a_h**2) * s, rel=1e-12)
        without = wing_inertia(
            s, c, rho, **PLATE, pitch_axis=axis, added_pitch=False
        ) - wing_inertia(s, c, 0.0, **PLATE, pitch_axis=axis)
        assert added[1, 1] - without[1, 1] == pytest.approx(
            float(added_pitch_inertia(s, c, rho)), rel=1e-12
        )
    # about the quarter chord the strip point mass alone is a third too low
    quarter = wing_inertia(s, c, rho, **PLATE, added_pitch=False) - wing_inertia(
        s, c, 0.0, **PLATE
    )
    assert quarter[1, 1] / (np.pi * rho * b**4 * 3 / 8 * s) == pytest.approx(2 / 3, rel=1e-12)


def test_folded_added_mass_is_the_projected_strips_turned_by_the_retraction():
    # independent construction: point masses ¼ρπc² s cos β / E at (x_h, r_j, 0) over the projected
    # span, plus the strip pitch term about the pitched y axis, all turned into wing axes by R_β
    s, c, rho, beta, n = 0.4, 0.1, 1025.0, 0.6, 16
    span = s * np.cos(beta)
    r = (np.arange(n) + 0.5) / n * span
    points = np.stack([np.full(n, -0.25 * c), r, np.zeros(n)], -1)
    tensor = point_mass_tensor(np.full(n, 0.25 * rho * np.pi * c**2 * span / n), points)
    tensor[1, 1] += np.pi * rho * c**4 * span / 128
    turn = _retraction_frame(beta)
    expected = (
        flat_plate_inertia(s, c, **{'thickness': 0.003, 'density': 1025.0})
        + turn @ tensor @ turn.T
    )
    got = wing_inertia(s, c, rho, **PLATE, n_elements=n, retraction=beta)
    assert np.allclose(got, expected, rtol=1e-12, atol=1e-15)
    swept = wing_inertia(
        s, c, rho, **PLATE, n_elements=n, retraction=beta, retraction_model='sweep'
    )
    assert swept[0, 0] > got[0, 0]  # the swept reading keeps the full-span strips


@pytest.mark.parametrize('model', ['fold', 'sweep'])
def test_inertial_joint_power_is_the_rate_of_kinetic_energy(model):
    # no fluid forces (C_L = C_D = 0) but the added mass kept: Σ τ q̇ must equal d/dt ½ ωᵀ I ω,
    # checked by central finite differences of the kinetic energy along a harmonic stroke at
    # constant β
    f, beta, h = 1.7, 0.5, 1e-5
    t = np.linspace(0.0, 1 / f, 41)
    opts = dict(cl_max=0.0, cd_max=0.0, **PLATE, pitch_axis=0.1, retraction_model=model)
    inertia = wing_inertia(
        0.35, 0.08, 1025.0, **PLATE, pitch_axis=0.1, retraction=beta, retraction_model=model
    )

    def energy(times):
        kin = harmonic_joint_kinematics(times, f, D(35), D(25), D(80), beta)
        w = wing_angular_velocity(kin)
        return 0.5 * np.einsum('...i,ij,...j', w, inertia, w)

    kin = harmonic_joint_kinematics(t, f, D(35), D(25), D(80), beta)
    power = evaluate_wing(kin, 0.35, 0.08, 1.0, 1025.0, **opts).joint_power.sum(-1)
    assert np.allclose(power, (energy(t + h) - energy(t - h)) / (2 * h), rtol=1e-6, atol=1e-6)


def _fig7_grid_cuts(semi_span, model):
    """
    Return the paper's Fig 7 thrust and power cuts of β = 45° (1 m/s, 1.5 Hz, AR 8).

    The cuts are summed over the φ0 × θ0 cells (0–45°, 25 × 25) with positive thrust at both β.
    """
    amp = D(np.linspace(0.0, 45.0, 25))
    runs = [
        cycle_performance(
            semi_span,
            semi_span / 4,
            D(b),
            amp[:, None],
            amp[None, :],
            np.pi / 2,
            1.5,
            1.0,
            **WATER,
            retraction_model=model,
        )
        for b in (0.0, 45.0)
    ]
    both = (runs[0].thrust > 0) & (runs[1].thrust > 0)
    return [
        1 - runs[1].thrust[both].sum() / runs[0].thrust[both].sum(),
        1 - runs[1].power[both].sum() / runs[0].power[both].sum(),
    ]


def test_fold_reproduces_the_papers_retraction_result_and_sweep_does_not():
    # paper: β = 45° cuts thrust 72 % / power 76 % at 0.3 m and 70 % / 76 % at 0.5 m: less thrust
    # than power lost, the gap widening with span
    (t3, p3), (t5, p5) = _fig7_grid_cuts(0.3, 'fold'), _fig7_grid_cuts(0.5, 'fold')
    assert t3 < p3 and t5 < p5
    assert p5 - t5 > p3 - t3
    assert abs(t3 - 0.72) < 0.03 and abs(p3 - 0.76) < 0.03
    assert abs(t5 - 0.70) < 0.03 and abs(p5 - 0.76) < 0.03
    st3, sp3 = _fig7_grid_cuts(0.3, 'sweep')
    assert st3 > sp3  # the swept reading loses more thrust than power


def test_unknown_retraction_model_is_a_one_line_value_error():
    with pytest.raises(ValueError, match='retraction_model.*fold, sweep') as err:
        cycle_performance(
            0.3, 0.07, 0.2, 0.5, 0.3, np.pi / 2, 1.5, 1.0, **WATER, retraction_model='folded'
        )
    assert '\n' not in str(err.value)
    kin = harmonic_joint_kinematics(cycle_times(1.0, 8), 1.0, 0.3, 0.2, np.pi / 2, 0.1)
    with pytest.raises(ValueError, match='retraction_model'):
        evaluate_wing(
            kin, 0.3, 0.07, 1.0, 1025.0, cl_max=1.2, cd_max=1.2, **PLATE, retraction_model='swept'
        )


def test_folded_body_force_matches_rotation_matrix_transform():
    # the body-axis force is Rᵀ F_wing with the full R = R_β R_θ R_φ of eq 9
    kin = harmonic_joint_kinematics(cycle_times(1.5, 16), 1.5, D(30), D(20), D(90), D(40))
    loads = evaluate_wing(kin, 0.3, 0.075, 1.0, 1025.0, cl_max=1.2, cd_max=1.2, **PLATE)
    R = rotation_matrix(kin.angle)
    assert np.allclose(loads.force_body, np.einsum('...ji,...j', R, loads.force_wing))
