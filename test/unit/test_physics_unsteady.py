# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""The unsteady references: Theodorsen's C(k), Jones's Wagner function, Garrick's thrust."""

import numpy as np
import pytest
from scipy.integrate import quad
from wing_model.physics import unsteady

#: C(k) = F + iG as tabulated (Bisplinghoff, Ashley and Halfman, *Aeroelasticity*, 1955).
TABLE = {
    0.1: (0.8319, -0.1723),
    0.2: (0.7276, -0.1886),
    0.5: (0.5979, -0.1507),
    1.0: (0.5394, -0.1003),
}


@pytest.mark.parametrize('k', sorted(TABLE))
def test_theodorsen_matches_the_table(k):
    f, g = TABLE[k]
    c = unsteady.theodorsen(k)
    assert c.real == pytest.approx(f, abs=1e-4)
    assert c.imag == pytest.approx(g, abs=1e-4)


def test_theodorsen_limits_quasi_steady_and_added_mass_only():
    assert unsteady.theodorsen(0.0) == 1.0
    assert unsteady.theodorsen(1e4) == pytest.approx(0.5, abs=1e-4)
    # the lift deficiency grows monotonically from the quasi-steady 1 towards 1/2
    f = unsteady.theodorsen(np.linspace(0.0, 5.0, 200)).real
    assert np.all(np.diff(f) < 0)


def test_theodorsen_refuses_negative_or_infinite_frequency():
    with pytest.raises(ValueError, match='reduced frequency'):
        unsteady.theodorsen([-0.1])
    with pytest.raises(ValueError, match='reduced frequency'):
        unsteady.theodorsen(np.inf)


def test_jones_form_is_within_its_known_accuracy_of_the_exact_function():
    k = np.array([0.05, 0.1, 0.2, 0.5, 1.0])
    exact = unsteady.theodorsen(k)
    error = np.abs(unsteady.theodorsen_jones(k) - exact) / np.abs(exact)
    assert np.all(error < 0.025), error
    assert unsteady.theodorsen_jones(0.0) == 1.0


@pytest.mark.parametrize('k', [0.05, 0.3, 1.0])
def test_indicial_and_frequency_forms_are_one_system(k):
    # C(k) = φ(0) + ∫ φ'(s) e^{-iks} ds: the indicial response carried across chunks has the
    # frequency response of the periodic evaluation
    eps = 1e-6

    def dphi(s):
        return (unsteady.wagner_jones(s + eps) - unsteady.wagner_jones(s - eps)) / (2 * eps)

    re = quad(lambda s: dphi(s) * np.cos(k * s), eps, np.inf, limit=400)[0]
    im = quad(lambda s: -dphi(s) * np.sin(k * s), eps, np.inf, limit=400)[0]
    c = unsteady.wagner_jones(0.0) + re + 1j * im
    assert c == pytest.approx(unsteady.theodorsen_jones(k), abs=1e-5)


def test_wagner_starts_at_half_and_tends_to_one():
    assert unsteady.wagner_jones(0.0) == pytest.approx(0.5)
    assert unsteady.wagner_jones(1e3) == pytest.approx(1.0, abs=1e-12)


def test_garrick_thrust_from_the_table_and_its_quasi_steady_limit():
    f, g = TABLE[0.5]
    assert unsteady.garrick_plunge_thrust(0.5, 0.2) == pytest.approx(
        np.pi * 0.25 * 0.04 * (f**2 + g**2), rel=1e-3
    )
    # thrust grows with the square of the amplitude; at small k it tends to π k² ĥ² (C -> 1)
    assert unsteady.garrick_plunge_thrust(0.5, 0.4) == pytest.approx(
        4 * unsteady.garrick_plunge_thrust(0.5, 0.2)
    )
    assert unsteady.garrick_plunge_thrust(1e-4, 1.0) == pytest.approx(np.pi * 1e-8, rel=1e-3)


def test_theodorsen_lift_limits():
    # quasi-steady: the lift slope 2π, no plunge lift at zero frequency
    assert unsteady.theodorsen_lift(0.0, 0.0, 0.01) == pytest.approx(2 * np.pi * 0.01)
    assert unsteady.theodorsen_lift(0.0, 1.0, 0.0) == 0.0
    # pure plunge: the circulatory part is 2π C(k) times the induced angle i k ĥ; the added mass
    # -π k² ĥ is in quadrature with the plunge velocity
    k, h = 0.4, 0.3
    lift = unsteady.theodorsen_lift(k, h, 0.0)
    assert lift == pytest.approx(-np.pi * k**2 * h + 2j * np.pi * unsteady.theodorsen(k) * k * h)
