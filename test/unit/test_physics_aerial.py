# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Aerial power model (paper eqs 21-26): closed forms against numerics and hand calculations."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar
from wing_model.physics import aerial

CONST = {'k_induced': 1.2, 'cd_profile': 0.026, 'cd_body': 0.10, 'rho_air': 1.225, 'g': 9.81}
GUILLEMOT = (0.979, 0.683, 0.078, 0.101)  # mass kg, span m, chord m, hull diameter m


def test_hand_computed_case():
    # m = 1 kg, b = 1 m, c = 0.1 m, d = 0.1 m, U = 10 m/s, k = 1, rho = 1, g = 10, C_Dpro = 0.02,
    # C_Db = 0.1: P_ind = 2 * 1 * 1 * 100 / (pi * 1 * 10 * 1) = 20/pi
    # P_pro = 0.5 * 1 * (1 * 0.1) * 1000 * 0.02 = 1.0
    # P_par = 0.5 * 1 * (pi * 0.01 / 4) * 1000 * 0.1 = 0.125 pi
    p = aerial.aerial_power(
        10.0, 1.0, 1.0, 0.1, 0.1, k_induced=1.0, cd_profile=0.02, cd_body=0.1, rho_air=1.0, g=10.0
    )
    assert p.induced == pytest.approx(20.0 / math.pi, rel=1e-12)
    assert p.profile == pytest.approx(1.0, rel=1e-12)
    assert p.parasite == pytest.approx(0.125 * math.pi, rel=1e-12)
    assert p.total == pytest.approx(20.0 / math.pi + 1.0 + 0.125 * math.pi, rel=1e-12)
    # A = 200/pi W m/s, B = 0.5 * (0.1 * 0.02 + 0.0025 pi * 0.1) -> U_mp = (A / 3B)^(1/4)
    a_coef, b_coef = 200.0 / math.pi, 0.5 * (0.002 + 0.00025 * math.pi)
    u_mp = aerial.min_power_speed(
        1.0, 1.0, 0.1, 0.1, k_induced=1.0, cd_profile=0.02, cd_body=0.1, rho_air=1.0, g=10.0
    )
    assert u_mp == pytest.approx((a_coef / (3 * b_coef)) ** 0.25, rel=1e-12)


def test_frontal_area_and_wingspan():
    assert aerial.frontal_area(0.2) == pytest.approx(math.pi * 0.01)
    assert aerial.wingspan(0.291, 0.101) == pytest.approx(0.683)


def test_closed_form_matches_numeric_minimiser_guillemot():
    u_closed = aerial.min_power_speed(*GUILLEMOT, **CONST)
    u_numeric = aerial.min_power_speed_numeric(*GUILLEMOT, **CONST)
    assert u_numeric == pytest.approx(float(u_closed), rel=1e-6)
    # A guillemot-sized bird: minimum-power speed in the observed cruise range 13.3-24.7 m/s
    # region.
    assert 10.0 < u_closed < 20.0


@settings(max_examples=40, deadline=None)
@given(
    mass=st.floats(0.2, 5.0),
    span=st.floats(0.2, 3.0),
    chord=st.floats(0.03, 0.5),
    hull=st.floats(0.0, 0.4),
    cd_profile=st.floats(0.005, 0.1),
)
def test_closed_form_is_the_minimum(mass, span, chord, hull, cd_profile):
    const = dict(CONST, cd_profile=cd_profile)
    u_mp = float(aerial.min_power_speed(mass, span, chord, hull, **const))
    u_num = aerial.min_power_speed_numeric(mass, span, chord, hull, **const, bounds=(0.01, 500.0))
    assert u_num == pytest.approx(u_mp, rel=1e-5)
    p = aerial.aerial_power(u_mp, mass, span, chord, hull, **const)
    # At U_mp induced power is exactly three times profile plus parasite power.
    assert p.induced == pytest.approx(3.0 * (p.profile + p.parasite), rel=1e-10)
    # Total power there is lower than 1 % either side.
    for u in (0.99 * u_mp, 1.01 * u_mp):
        assert aerial.aerial_power(u, mass, span, chord, hull, **const).total > p.total


def test_max_range_speed_ratio_and_minimum_of_power_per_distance():
    u_mp = aerial.min_power_speed(*GUILLEMOT, **CONST)
    u_mr = aerial.max_range_speed(*GUILLEMOT, **CONST)
    assert u_mr > u_mp
    assert u_mr / u_mp == pytest.approx(3.0**0.25, rel=1e-12)
    speeds = np.linspace(0.5 * u_mr, 1.5 * u_mr, 2001)
    cost = aerial.aerial_power(speeds, *GUILLEMOT, **CONST).total / speeds
    assert speeds[np.argmin(cost)] == pytest.approx(float(u_mr), abs=speeds[1] - speeds[0])
    # At U_mr the induced and profile+parasite parts of P/U are equal (A/U^2 = B U^2).
    p = aerial.aerial_power(u_mr, *GUILLEMOT, **CONST)
    assert p.induced == pytest.approx(p.profile + p.parasite, rel=1e-10)


def _min_power(mass=GUILLEMOT[0], span=GUILLEMOT[1], chord=GUILLEMOT[2], hull=GUILLEMOT[3]):
    u = aerial.min_power_speed(mass, span, chord, hull, **CONST)
    return aerial.aerial_power(u, mass, span, chord, hull, **CONST)


def test_trends_span_chord_mass_hull():
    spans = np.array([0.4, 0.6, 0.8, 1.0])
    assert np.all(np.diff(_min_power(span=spans).total) < 0)  # longer wings: less power
    chords = np.array([0.05, 0.08, 0.12])
    assert np.all(np.diff(_min_power(chord=chords).total) > 0)  # wider chord: more power
    masses = np.array([0.5, 1.0, 1.5])
    assert np.all(np.diff(_min_power(mass=masses).total) > 0)
    hulls = np.array([0.05, 0.1, 0.2])
    assert np.all(np.diff(_min_power(hull=hulls).total) > 0)


def test_induced_power_quadratic_in_mass_at_fixed_speed():
    p1 = aerial.induced_power(15.0, 0.5, 0.7, k_induced=1.2, rho_air=1.225, g=9.81)
    p3 = aerial.induced_power(15.0, 1.5, 0.7, k_induced=1.2, rho_air=1.225, g=9.81)
    assert p3 / p1 == pytest.approx(9.0, rel=1e-12)
    # Inverse square in span, inverse in speed.
    assert aerial.induced_power(
        15.0, 1.0, 1.4, k_induced=1.2, rho_air=1.225, g=9.81
    ) == pytest.approx(
        aerial.induced_power(15.0, 1.0, 0.7, k_induced=1.2, rho_air=1.225, g=9.81) / 4.0, rel=1e-12
    )
    assert aerial.induced_power(
        30.0, 1.0, 0.7, k_induced=1.2, rho_air=1.225, g=9.81
    ) == pytest.approx(
        aerial.induced_power(15.0, 1.0, 0.7, k_induced=1.2, rho_air=1.225, g=9.81) / 2.0, rel=1e-12
    )


def test_minimum_power_scales_with_mass_to_the_three_halves():
    # P_min = 4 B U_mp^3 with U_mp ~ m^(1/2): tripling mass multiplies minimum power by 3^1.5.
    ratio = _min_power(mass=1.5).total / _min_power(mass=0.5).total
    assert ratio == pytest.approx(3.0**1.5, rel=1e-12)


def test_vectorised_batch_equals_scalar_loop():
    rng = np.random.default_rng(7)
    n = 25
    speed = rng.uniform(5, 30, n)
    mass = rng.uniform(0.3, 2.0, n)
    span = rng.uniform(0.3, 1.2, n)
    chord = rng.uniform(0.04, 0.2, n)
    hull = rng.uniform(0.03, 0.2, n)
    batch = aerial.aerial_power(speed, mass, span, chord, hull, **CONST)
    u_batch = aerial.min_power_speed(mass, span, chord, hull, **CONST)
    r_batch = aerial.max_range_speed(mass, span, chord, hull, **CONST)
    assert batch.total.shape == (n,) and u_batch.shape == (n,)
    for i in range(n):
        one = aerial.aerial_power(speed[i], mass[i], span[i], chord[i], hull[i], **CONST)
        for field in aerial.AerialPower._fields:
            assert getattr(batch, field)[i] == pytest.approx(float(getattr(one, field)), rel=1e-14)
        assert u_batch[i] == pytest.approx(
            float(aerial.min_power_speed(mass[i], span[i], chord[i], hull[i], **CONST)), rel=1e-14
        )
        assert r_batch[i] == pytest.approx(3.0**0.25 * u_batch[i], rel=1e-12)


def test_broadcasting_grid():
    spans = np.linspace(0.4, 1.0, 4)[:, None]
    chords = np.linspace(0.05, 0.15, 3)[None, :]
    u = aerial.min_power_speed(1.0, spans, chords, 0.1, **CONST)
    assert u.shape == (4, 3)
    p = aerial.aerial_power(u, 1.0, spans, chords, 0.1, **CONST)
    assert p.total.shape == (4, 3) and p.parasite.shape == (4, 3)
    np.testing.assert_allclose(p.induced, 3.0 * (p.profile + p.parasite), rtol=1e-10)


# ----------------------------------------------------------------------- profile power conventions

PENNY = dict(CONST, profile_power='pennycuick')
ISSUE = (0.98, 0.71, 0.078, 0.101)  # issue 13: 0.98 kg, 0.71 m span; guillemot chord and hull


def _numeric_min(fun, bounds=(0.1, 200.0)):
    result = minimize_scalar(fun, bounds=bounds, method='bounded', options={'xatol': 1e-10})
    assert result.success
    return float(result.x), float(result.fun)


def _induced_plus_parasite(u, mass, span, hull, const=CONST):
    return float(
        aerial.induced_power(
            u, mass, span, k_induced=const['k_induced'], rho_air=const['rho_air'], g=const['g']
        )
        + aerial.parasite_power(
            u, aerial.frontal_area(hull), cd_body=const['cd_body'], rho_air=const['rho_air']
        )
    )


def test_unknown_profile_power_is_a_value_error():
    calls = [
        lambda pp: aerial.aerial_power(15.0, *GUILLEMOT, **CONST, profile_power=pp),
        lambda pp: aerial.min_power_speed(*GUILLEMOT, **CONST, profile_power=pp),
        lambda pp: aerial.max_range_speed(*GUILLEMOT, **CONST, profile_power=pp),
        lambda pp: aerial.min_power_speed_numeric(*GUILLEMOT, **CONST, profile_power=pp),
    ]
    for call in calls:
        for bad in ('bogus', 'Paper', None, 1):
            with pytest.raises(
                ValueError, match=r'^profile_power: .* is not allowed; allowed paper, pennycuick$'
            ):
                call(bad)
    assert aerial.check_profile_power('pennycuick') == 'pennycuick'
    assert (
        aerial.PROFILE_POWER_MODELS == ('paper', 'pennycuick')
        and aerial.DEFAULT_PROFILE_POWER == 'paper'
    )


def test_paper_mode_unchanged():
    # The paper convention is the default and gives the numbers the model gave before the option
    # existed
    # (docs/model.md §12): U_mp 13.236 m/s, P_min 12.421 W, U_mr 17.420 m/s.
    u_mp = aerial.min_power_speed(*GUILLEMOT, **CONST, profile_power='paper')
    assert u_mp == aerial.min_power_speed(*GUILLEMOT, **CONST)
    assert u_mp == pytest.approx(13.236163154341, rel=1e-11)
    assert aerial.max_range_speed(*GUILLEMOT, **CONST, profile_power='paper') == pytest.approx(
        17.419770358628, rel=1e-11
    )
    p = aerial.aerial_power(u_mp, *GUILLEMOT, **CONST, profile_power='paper')
    assert p == aerial.aerial_power(u_mp, *GUILLEMOT, **CONST)
    assert p.total == pytest.approx(12.421209766733, rel=1e-11)


def test_pennycuick_hand_computed_case():
    # m = 1 kg, b = 1 m, c = 0.1 m (AR 10), d = 0.1 m, k = 1, rho = 1, g = 10, C_Db = 0.1:
    # A = 200/pi, B_par = 0.5 * (pi 0.01 / 4) * 0.1 = pi / 8000, U_am = (A / 3 B_par)^(1/4),
    # P_am = 4 B_par U_am^3, P_pro = (8.4 / 10) P_am at every speed (C_Dpro plays no part).
    const = {'k_induced': 1.0, 'cd_profile': 0.5, 'cd_body': 0.1, 'rho_air': 1.0, 'g': 10.0}
    a_coef, b_par = 200.0 / math.pi, math.pi / 8000.0
    u_am = (a_coef / (3.0 * b_par)) ** 0.25
    p_am = 4.0 * b_par * u_am**3
    assert aerial.absolute_minimum_power(
        1.0, 1.0, 0.1, k_induced=1.0, cd_body=0.1, rho_air=1.0, g=10.0
    ) == pytest.approx(p_am, rel=1e-12)
    p = aerial.aerial_power(
        np.array([5.0, 10.0, 40.0]), 1.0, 1.0, 0.1, 0.1, **const, profile_power='pennycuick'
    )
    np.testing.assert_allclose(p.profile, 0.84 * p_am, rtol=1e-12)
    np.testing.assert_allclose(p.total, p.induced + p.profile + p.parasite, rtol=1e-14)
    assert aerial.min_power_speed(
        1.0, 1.0, 0.1, 0.1, **const, profile_power='pennycuick'
    ) == pytest.approx(u_am, rel=1e-12)


@pytest.mark.parametrize(
    'design', [GUILLEMOT, ISSUE, (0.5, 1.2, 0.05, 0.05), (1.5, 0.4, 0.15, 0.2)]
)
def test_pennycuick_profile_is_constant_fraction_of_absolute_minimum_power(design):
    mass, span, chord, hull = design
    speeds = np.linspace(3.0, 40.0, 9)
    profile = aerial.aerial_power(speeds, *design, **PENNY).profile
    assert profile.shape == speeds.shape
    np.testing.assert_allclose(profile, profile[0], rtol=1e-14)  # independent of U
    # P_am checked against a numeric minimisation of induced + parasite power
    u_am, p_am = _numeric_min(lambda u: _induced_plus_parasite(u, mass, span, hull))
    const = {k: CONST[k] for k in ('k_induced', 'cd_body', 'rho_air', 'g')}
    assert aerial.absolute_minimum_power(mass, span, hull, **const) == pytest.approx(
        p_am, rel=1e-9
    )
    aspect = span**2 / (span * chord)
    assert profile[0] == pytest.approx(8.4 / aspect * p_am, rel=1e-9)
    # Pennycuick's printed coefficient: P_am = 1.05 k^(3/4) (mg)^(3/2) (S_b C_Db)^(1/4) /
    # (rho^(1/2) b^(3/2))
    pennycuick = (
        1.05
        * 1.2**0.75
        * (mass * 9.81) ** 1.5
        * (aerial.frontal_area(hull) * 0.10) ** 0.25
        / (1.225**0.5 * span**1.5)
    )
    assert p_am == pytest.approx(pennycuick, rel=0.005)
    # constant profile power does not move the minimum: U_mp is Pennycuick's U_am
    assert aerial.min_power_speed(*design, **PENNY) == pytest.approx(u_am, rel=1e-7)


@settings(max_examples=40, deadline=None)
@given(
    mass=st.floats(0.2, 5.0),
    span=st.floats(0.2, 3.0),
    chord=st.floats(0.03, 0.5),
    hull=st.floats(0.02, 0.4),
)
def test_pennycuick_closed_forms_against_scipy(mass, span, chord, hull):
    design = (mass, span, chord, hull)
    u_mp = float(aerial.min_power_speed(*design, **PENNY))
    u_num, _ = _numeric_min(
        lambda u: float(aerial.aerial_power(u, *design, **PENNY).total), (0.01, 1000.0)
    )
    assert u_num == pytest.approx(u_mp, rel=1e-6)
    assert aerial.min_power_speed_numeric(
        *design, **PENNY, bounds=(0.01, 1000.0)
    ) == pytest.approx(u_mp, rel=1e-6)
    p = aerial.aerial_power(u_mp, *design, **PENNY)
    assert p.induced == pytest.approx(
        3.0 * p.parasite, rel=1e-10
    )  # the 3:1 rule without profile power
    # maximum-range speed: minimum of P/U, and x = U_mr/U_mp is the root of x^4 - 2 C_pro x - 3
    # (brentq)
    u_mr = float(aerial.max_range_speed(*design, **PENNY))
    u_cost, _ = _numeric_min(
        lambda u: float(aerial.aerial_power(u, *design, **PENNY).total) / u, (0.01, 2000.0)
    )
    assert u_cost == pytest.approx(u_mr, rel=1e-6)
    c_pro = 8.4 * chord / span
    x = brentq(
        lambda x: x**4 - 2.0 * c_pro * x - 3.0,
        1.0,
        3.0**0.25 + (2.0 * c_pro) ** (1.0 / 3.0),
        xtol=1e-15,
    )
    assert u_mr / u_mp == pytest.approx(x, rel=1e-12)
    # at U_mr: 2 B_par U^4 - P_pro U - 2 A = 0, i.e. P_par = P_ind + P_pro / 2 there
    at_mr = aerial.aerial_power(u_mr, *design, **PENNY)
    assert at_mr.parasite == pytest.approx(at_mr.induced + 0.5 * at_mr.profile, rel=1e-10)


def test_max_range_ratio_limit_and_trend():
    assert aerial._max_range_ratio(0.0) == pytest.approx(3.0**0.25, rel=1e-15)  # the paper's ratio
    ratios = aerial._max_range_ratio(np.array([0.0, 0.5, 1.0, 2.0, 10.0]))
    assert np.all(np.diff(ratios) > 0)
    # large C_pro: x^3 ~ 2 C_pro
    assert aerial._max_range_ratio(1e4) == pytest.approx((2e4) ** (1 / 3), rel=1e-4)


def test_issue_13_figure_0_98_kg_0_71_m():
    # Issue 13: 0.98 kg, 0.71 m span, C_D,body 0.10 moves V_mp from 12.9 to about 16.7 m/s.
    # Reproduced with the guillemot chord 0.078 m (S = 0.0554 m^2, paper) and hull 0.101 m (S_b =
    # 0.00801 m^2, close to Pennycuick's 0.00813 m^0.666 = 0.00802 m^2); the Pennycuick V_mp does
    # not depend on the chord.
    paper = float(aerial.min_power_speed(*ISSUE, **CONST))
    penny = float(aerial.min_power_speed(*ISSUE, **PENNY))
    assert paper == pytest.approx(12.9, abs=0.05)
    assert penny == pytest.approx(16.7, abs=0.05)
    chords = np.array([0.05, 0.078, 0.12])
    np.testing.assert_allclose(
        aerial.min_power_speed(0.98, 0.71, chords, 0.101, **PENNY), penny, rtol=1e-14
    )
    # Pennycuick's frontal area formula for 0.98 kg gives the same speed to 0.01 m/s
    d_pennycuick = math.sqrt(4.0 * 0.00813 * 0.98**0.666 / math.pi)
    assert aerial.min_power_speed(0.98, 0.71, 0.078, d_pennycuick, **PENNY) == pytest.approx(
        penny, abs=0.01
    )


def test_pennycuick_vectorised_and_broadcast():
    rng = np.random.default_rng(11)
    n = 20
    speed, mass = rng.uniform(5, 30, n), rng.uniform(0.3, 2.0, n)
    span, chord, hull = (
        rng.uniform(0.3, 1.2, n),
        rng.uniform(0.04, 0.2, n),
        rng.uniform(0.03, 0.2, n),
    )
    batch = aerial.aerial_power(speed, mass, span, chord, hull, **PENNY)
    u_mr = aerial.max_range_speed(mass, span, chord, hull, **PENNY)
    assert batch.profile.shape == (n,) and u_mr.shape == (n,)
    for i in range(n):
        one = aerial.aerial_power(speed[i], mass[i], span[i], chord[i], hull[i], **PENNY)
        assert batch.total[i] == pytest.approx(float(one.total), rel=1e-14)
        assert u_mr[i] == pytest.approx(
            float(aerial.max_range_speed(mass[i], span[i], chord[i], hull[i], **PENNY)), rel=1e-14
        )
    spans = np.linspace(0.4, 1.0, 4)[:, None]
    chords = np.linspace(0.05, 0.15, 3)[None, :]
    u = aerial.max_range_speed(1.0, spans, chords, 0.1, **PENNY)
    p = aerial.aerial_power(u, 1.0, spans, chords, 0.1, **PENNY)
    assert u.shape == (4, 3) and p.profile.shape == (4, 3)
    np.testing.assert_allclose(p.parasite, p.induced + 0.5 * p.profile, rtol=1e-10)


def test_config_choice_reaches_mission_energy_and_fig8():
    import dataclasses

    from wing_model.config import guillemot_defaults
    from wing_model.design import charts
    from wing_model.mission.energy import aerial_phase_power

    base = guillemot_defaults()
    penny = dataclasses.replace(
        base, model=dataclasses.replace(base.model, profile_power='pennycuick')
    )
    v, m = base.vehicle, base.model
    const = {
        'k_induced': m.k_induced,
        'cd_profile': m.cd_profile,
        'cd_body': m.cd_body,
        'rho_air': base.environment.rho_air,
        'g': base.environment.g,
    }
    design = (v.mass, aerial.wingspan(v.semi_span, v.hull_diameter), v.chord, v.hull_diameter)
    for constants, model in ((base, 'paper'), (penny, 'pennycuick')):
        got = aerial_phase_power(19.1, v.semi_span, v.chord, constants)
        assert got == aerial.aerial_power(19.1, *design, **const, profile_power=model)
    chart_const = charts.chart_constants(base)
    paper_chart = charts.fig8_chart(chart_const, resolution=3).power
    penny_chart = charts.fig8_chart(
        {**chart_const, 'profile_power': 'pennycuick'}, resolution=3
    ).power
    assert penny_chart.shape == paper_chart.shape and not np.allclose(penny_chart, paper_chart)
    span, chord = charts.FIG8_SPAN_RANGE[0], charts.FIG8_CHORD_RANGE[0]
    mass, hull = charts.FIG8_MASSES[0], charts.FIG8_HULL_DIAMETERS[0]
    u = aerial.min_power_speed(mass, span, chord, hull, **const, profile_power='pennycuick')
    assert penny_chart[0, 0, 0, 0] == pytest.approx(
        float(
            aerial.aerial_power(
                u, mass, span, chord, hull, **const, profile_power='pennycuick'
            ).total
        ),
        rel=1e-12,
    )
