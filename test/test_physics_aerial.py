"""Aerial power model (paper eqs 21-26): closed forms against numerics and hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wing_model.physics import aerial

CONST = dict(k_induced=1.2, cd_profile=0.026, cd_body=0.10, rho_air=1.225, g=9.81)
GUILLEMOT = (0.979, 0.683, 0.078, 0.101)  # mass kg, span m, chord m, hull diameter m


def test_hand_computed_case():
    # m = 1 kg, b = 1 m, c = 0.1 m, d = 0.1 m, U = 10 m/s, k = 1, rho = 1, g = 10, C_Dpro = 0.02, C_Db = 0.1:
    # P_ind = 2 * 1 * 1 * 100 / (pi * 1 * 10 * 1) = 20/pi
    # P_pro = 0.5 * 1 * (1 * 0.1) * 1000 * 0.02 = 1.0
    # P_par = 0.5 * 1 * (pi * 0.01 / 4) * 1000 * 0.1 = 0.125 pi
    p = aerial.aerial_power(10.0, 1.0, 1.0, 0.1, 0.1, k_induced=1.0, cd_profile=0.02, cd_body=0.1,
                            rho_air=1.0, g=10.0)
    assert p.induced == pytest.approx(20.0 / math.pi, rel=1e-12)
    assert p.profile == pytest.approx(1.0, rel=1e-12)
    assert p.parasite == pytest.approx(0.125 * math.pi, rel=1e-12)
    assert p.total == pytest.approx(20.0 / math.pi + 1.0 + 0.125 * math.pi, rel=1e-12)
    # A = 200/pi W m/s, B = 0.5 * (0.1 * 0.02 + 0.0025 pi * 0.1) -> U_mp = (A / 3B)^(1/4)
    a_coef, b_coef = 200.0 / math.pi, 0.5 * (0.002 + 0.00025 * math.pi)
    u_mp = aerial.min_power_speed(1.0, 1.0, 0.1, 0.1, k_induced=1.0, cd_profile=0.02, cd_body=0.1,
                                  rho_air=1.0, g=10.0)
    assert u_mp == pytest.approx((a_coef / (3 * b_coef)) ** 0.25, rel=1e-12)


def test_frontal_area_and_wingspan():
    assert aerial.frontal_area(0.2) == pytest.approx(math.pi * 0.01)
    assert aerial.wingspan(0.291, 0.101) == pytest.approx(0.683)


def test_closed_form_matches_numeric_minimiser_guillemot():
    u_closed = aerial.min_power_speed(*GUILLEMOT, **CONST)
    u_numeric = aerial.min_power_speed_numeric(*GUILLEMOT, **CONST)
    assert u_numeric == pytest.approx(float(u_closed), rel=1e-6)
    # A guillemot-sized bird: minimum-power speed in the observed cruise range 13.3-24.7 m/s region.
    assert 10.0 < u_closed < 20.0


@settings(max_examples=40, deadline=None)
@given(mass=st.floats(0.2, 5.0), span=st.floats(0.2, 3.0), chord=st.floats(0.03, 0.5),
       hull=st.floats(0.0, 0.4), cd_profile=st.floats(0.005, 0.1))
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
    assert aerial.induced_power(15.0, 1.0, 1.4, k_induced=1.2, rho_air=1.225, g=9.81) == pytest.approx(
        aerial.induced_power(15.0, 1.0, 0.7, k_induced=1.2, rho_air=1.225, g=9.81) / 4.0, rel=1e-12)
    assert aerial.induced_power(30.0, 1.0, 0.7, k_induced=1.2, rho_air=1.225, g=9.81) == pytest.approx(
        aerial.induced_power(15.0, 1.0, 0.7, k_induced=1.2, rho_air=1.225, g=9.81) / 2.0, rel=1e-12)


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
        assert u_batch[i] == pytest.approx(float(aerial.min_power_speed(mass[i], span[i], chord[i], hull[i],
                                                                        **CONST)), rel=1e-14)
        assert r_batch[i] == pytest.approx(3.0**0.25 * u_batch[i], rel=1e-12)


def test_broadcasting_grid():
    spans = np.linspace(0.4, 1.0, 4)[:, None]
    chords = np.linspace(0.05, 0.15, 3)[None, :]
    u = aerial.min_power_speed(1.0, spans, chords, 0.1, **CONST)
    assert u.shape == (4, 3)
    p = aerial.aerial_power(u, 1.0, spans, chords, 0.1, **CONST)
    assert p.total.shape == (4, 3) and p.parasite.shape == (4, 3)
    np.testing.assert_allclose(p.induced, 3.0 * (p.profile + p.parasite), rtol=1e-10)
