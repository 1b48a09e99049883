# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Aerial power model: steady level flight, paper eqs 21-26 (Pennycuick-style drag breakdown).

Every function is pure and broadcasts over numpy arrays: any argument may be a scalar or an
array, and the result has the broadcast shape of the arguments (a 0-d result is returned as a
numpy float). SI units throughout.

Notation: U airspeed [m/s], m mass [kg], b wingspan tip to tip [m], S = b c wing area [m^2],
AR = b^2 / S = b / c aspect ratio, S_b body frontal area [m^2]. Total power is written

    P(U) = A/U + B U^3 + P_0,   A = 2 k m^2 g^2 / (pi rho b^2)   (induced power = A / U)

and the keyword ``profile_power`` (one of :data:`PROFILE_POWER_MODELS`) chooses how profile
power depends on airspeed:

* ``"paper"`` (eq 24, the default): P_pro = 1/2 rho S U^3 C_Dpro, so B = 1/2 rho (S C_Dpro + S_b
  C_Db) and P_0 = 0. P is minimal at U_mp = (A / (3B))^(1/4), where induced power is exactly three
  times profile plus parasite power, and P/U (energy per distance) at U_mr = (A / B)^(1/4) =
  3^(1/4) U_mp.
* ``"pennycuick"`` (Pennycuick 2008, *Modelling the Flying Bird*, and his Flight program): profile
  power does not change with airspeed, P_pro = P_0 = C_pro P_am with the profile power ratio
  C_pro = X1 / AR (X1 = 8.4, :data:`PROFILE_POWER_CONSTANT`) and the absolute minimum power
  P_am = min_U (A/U + B U^3) = 4 B U_am^3, U_am = (A / (3B))^(1/4), here with B = 1/2 rho S_b C_Db
  (induced + parasite only; ``cd_profile`` is not used). A constant does not move the minimum of P,
  so U_mp = U_am. The minimum of P/U = A/U^2 + B U^2 + P_0/U solves 2 B U^4 - P_0 U - 2 A = 0; with
  U = x U_mp this is x^4 - 2 C_pro x - 3 = 0, whose one positive root (Ferrari's method, resolvent
  cubic y^3 + 3 y - C_pro^2 / 2 = 0) is

      y = 2 sinh(asinh(C_pro^2 / 4) / 3),   x = (sqrt(2 y) + sqrt(4 sqrt(y^2 + 3) - 2 y)) / 2,

  and U_mr = x U_mp (x = 3^(1/4) for C_pro = 0; x grows with C_pro, i.e. with a lower aspect
  ratio).

The paper numbers two equations (22); its C_D-Bod (eq 22b) and C_D-Par (eq 25) are the same
coefficient, called ``cd_body`` here. The physics functions raise ``ValueError`` for an unknown
``profile_power``; the CLI and configuration validate the word first and report a one-line error.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = [
    'DEFAULT_PROFILE_POWER',
    'PROFILE_POWER_CONSTANT',
    'PROFILE_POWER_MODELS',
    'AerialPower',
    'absolute_minimum_power',
    'aerial_power',
    'aspect_ratio',
    'check_profile_power',
    'frontal_area',
    'induced_power',
    'max_range_speed',
    'min_power_speed',
    'min_power_speed_numeric',
    'parasite_power',
    'pennycuick_profile_power',
    'profile_power',
    'wingspan',
]

#: How profile power depends on airspeed: "paper" (eq 24, ½ρSU³C_Dpro) or "pennycuick" (Flight:
#: constant)
PROFILE_POWER_MODELS = ('paper', 'pennycuick')
DEFAULT_PROFILE_POWER = 'paper'
#: Pennycuick's profile power constant X1: profile power ratio C_pro = X1 / AR (Pennycuick 2008;
#: Flight)
PROFILE_POWER_CONSTANT = 8.4


class AerialPower(NamedTuple):
    """Power components of steady level flight [W], each of the broadcast shape of the inputs."""

    induced: np.ndarray
    profile: np.ndarray
    parasite: np.ndarray
    total: np.ndarray


def check_profile_power(profile_power) -> str:
    """
    Return ``profile_power`` if it is one of :data:`PROFILE_POWER_MODELS`.

    Else raise ``ValueError``.

    Parameters
    ----------
    profile_power
        profile power convention, a string ("paper" or "pennycuick").

    Returns
    -------
        ``profile_power`` unchanged.

    Raises
    ------
        ValueError: naming ``profile_power`` and the allowed values.

    """
    if not isinstance(profile_power, str) or profile_power not in PROFILE_POWER_MODELS:
        raise ValueError(
            f'profile_power: {profile_power!r} is not allowed; '
            f'allowed {", ".join(PROFILE_POWER_MODELS)}'
        )
    return profile_power


def wingspan(semi_span, hull_diameter):
    """
    Tip-to-tip span of a vehicle whose two wings attach to the sides of its hull.

    Parameters
    ----------
    semi_span
        length of one wing from its root joint to the tip [m], any shape.
    hull_diameter
        hull diameter [m], broadcastable with ``semi_span``.

    Returns
    -------
        ``2 * semi_span + hull_diameter`` [m]: the span b of eqs 21/23 (Pennycuick counts the body
        strip between the wing roots as part of the span and of the wing area).

    """
    return 2.0 * np.asarray(semi_span, dtype=float) + np.asarray(hull_diameter, dtype=float)


def frontal_area(hull_diameter):
    """
    Frontal area of a circular hull, S_b = pi d^2 / 4.

    Parameters
    ----------
    hull_diameter
        hull diameter d [m], any shape.

    Returns
    -------
        S_b [m^2], same shape.

    """
    d = np.asarray(hull_diameter, dtype=float)
    return np.pi * d**2 / 4.0


def aspect_ratio(span, chord):
    """
    Aspect ratio AR = b^2 / S of a wing of area S = b c, i.e. b / c.

    Parameters
    ----------
    span
        wingspan b tip to tip [m], any shape.
    chord
        mean chord c [m], broadcastable.

    Returns
    -------
        AR [-], broadcast shape.

    """
    return np.asarray(span, dtype=float) / np.asarray(chord, dtype=float)


def induced_power(speed, mass, span, *, k_induced, rho_air, g):
    """
    Induced power, eq 23: P_ind = 2 k m^2 g^2 / (pi rho U b^2).

    Parameters
    ----------
    speed
        airspeed U [m/s] (> 0), any shape.
    mass
        vehicle mass m [kg], broadcastable.
    span
        wingspan b tip to tip [m], broadcastable.
    k_induced
        induced drag factor k [-] (1.2 for birds).
    rho_air
        air density [kg/m^3].
    g
        gravitational acceleration [m/s^2].

    Returns
    -------
        P_ind [W], broadcast shape of the arguments.

    """
    u = np.asarray(speed, dtype=float)
    m = np.asarray(mass, dtype=float)
    b = np.asarray(span, dtype=float)
    return 2.0 * k_induced * m**2 * g**2 / (np.pi * rho_air * u * b**2)


def profile_power(speed, wing_area, *, cd_profile, rho_air):
    """
    Profile power of the wings as the paper has it, eq 24: P_pro = 1/2 rho S U^3 C_Dpro.

    The ``"pennycuick"`` convention is :func:`pennycuick_profile_power`; :func:`aerial_power`
    chooses between the two with its ``profile_power`` keyword.

    Parameters
    ----------
    speed
        airspeed U [m/s], any shape.
    wing_area
        wing area S [m^2], broadcastable.
    cd_profile
        profile drag coefficient C_Dpro [-] (on wing area).
    rho_air
        air density [kg/m^3].

    Returns
    -------
        P_pro [W], broadcast shape.

    """
    u = np.asarray(speed, dtype=float)
    return 0.5 * rho_air * np.asarray(wing_area, dtype=float) * u**3 * cd_profile


def parasite_power(speed, frontal_area, *, cd_body, rho_air):
    """
    Parasite power of the body, eq 25: P_par = 1/2 rho S_b U^3 C_Db.

    Parameters
    ----------
    speed
        airspeed U [m/s], any shape.
    frontal_area
        body frontal area S_b [m^2], broadcastable.
    cd_body
        body drag coefficient C_Db [-] (on frontal area; C_D-Bod = C_D-Par in the paper).
    rho_air
        air density [kg/m^3].

    Returns
    -------
        P_par [W], broadcast shape.

    """
    u = np.asarray(speed, dtype=float)
    return 0.5 * rho_air * np.asarray(frontal_area, dtype=float) * u**3 * cd_body


def _induced_coefficient(mass, span, *, k_induced, rho_air, g):
    """Return a [W m/s] of induced power A / U."""
    m = np.asarray(mass, dtype=float)
    b = np.asarray(span, dtype=float)
    return 2.0 * k_induced * m**2 * g**2 / (np.pi * rho_air * b**2)


def absolute_minimum_power(mass, span, hull_diameter, *, k_induced, cd_body, rho_air, g):
    """
    Pennycuick's absolute minimum power P_am: the minimum over U of induced + parasite power.

    P_am = 4 B U_am^3 = (4 / 3^(3/4)) A^(3/4) B^(1/4) with A = 2 k m^2 g^2 / (pi rho b^2),
    B = 1/2 rho S_b C_Db and U_am = (A / (3B))^(1/4) (Pennycuick's 1.05 k^(3/4) (mg)^(3/2) (S_b
    C_Db)^(1/4) / (rho^(1/2) b^(3/2))). Needs S_b C_Db > 0.

    Parameters
    ----------
    mass
        vehicle mass m [kg], any shape.
    span
        wingspan b tip to tip [m], broadcastable.
    hull_diameter
        hull diameter [m], broadcastable; frontal area pi d^2 / 4.
    k_induced
        induced drag factor k [-].
    cd_body
        body drag coefficient on frontal area [-].
    rho_air
        air density [kg/m^3].
    g
        gravitational acceleration [m/s^2].

    Returns
    -------
        P_am [W], broadcast shape.

    """
    a_coef = _induced_coefficient(mass, span, k_induced=k_induced, rho_air=rho_air, g=g)
    b_par = 0.5 * rho_air * frontal_area(hull_diameter) * cd_body
    return 4.0 / 3.0**0.75 * a_coef**0.75 * b_par**0.25


def pennycuick_profile_power(mass, span, chord, hull_diameter, *, k_induced, cd_body, rho_air, g):
    """
    Profile power in Pennycuick's convention: independent of airspeed, P_pro = (X1 / AR) P_am.

    X1 = :data:`PROFILE_POWER_CONSTANT` = 8.4, AR = b / c (:func:`aspect_ratio`), P_am from
    :func:`absolute_minimum_power` (Pennycuick 2008, *Modelling the Flying Bird*; Flight program).

    Parameters
    ----------
    mass
        vehicle mass m [kg], any shape.
    span
        wingspan b tip to tip [m], broadcastable.
    chord
        mean wing chord c [m], broadcastable; wing area S = b c.
    hull_diameter
        hull diameter [m], broadcastable.
    k_induced, cd_body, rho_air, g
        as in :func:`absolute_minimum_power`.

    Returns
    -------
        P_pro [W], broadcast shape of the arguments (no airspeed).

    """
    p_am = absolute_minimum_power(
        mass, span, hull_diameter, k_induced=k_induced, cd_body=cd_body, rho_air=rho_air, g=g
    )
    return PROFILE_POWER_CONSTANT / aspect_ratio(span, chord) * p_am


def _profile_component(
    speed, mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g, model
):
    """Profile power [W] in the convention ``model`` (already checked)."""
    if model == 'paper':
        wing_area = np.asarray(span, dtype=float) * np.asarray(chord, dtype=float)
        return profile_power(speed, wing_area, cd_profile=cd_profile, rho_air=rho_air)
    return pennycuick_profile_power(
        mass,
        span,
        chord,
        hull_diameter,
        k_induced=k_induced,
        cd_body=cd_body,
        rho_air=rho_air,
        g=g,
    )


def aerial_power(
    speed,
    mass,
    span,
    chord,
    hull_diameter,
    *,
    k_induced,
    cd_profile,
    cd_body,
    rho_air,
    g,
    profile_power=DEFAULT_PROFILE_POWER,
):
    """
    Total power of steady level flight, eq 26, with its components.

    Parameters
    ----------
    speed
        airspeed U [m/s] (> 0), any shape.
    mass
        vehicle mass [kg], broadcastable.
    span
        wingspan tip to tip [m], broadcastable.
    chord
        mean wing chord [m], broadcastable; wing area S = span * chord.
    hull_diameter
        hull diameter [m], broadcastable; frontal area pi d^2 / 4.
    k_induced
        induced drag factor [-].
    cd_profile
        wing profile drag coefficient [-] (used by ``"paper"`` only).
    cd_body
        body drag coefficient on frontal area [-].
    rho_air
        air density [kg/m^3].
    g
        gravitational acceleration [m/s^2].
    profile_power
        ``"paper"`` (eq 24, P_pro ∝ U^3) or ``"pennycuick"`` (constant (8.4/AR)
        P_am).

    Returns
    -------
        AerialPower(induced, profile, parasite, total) [W], each of the broadcast shape.

    Raises
    ------
        ValueError: ``profile_power`` is not one of :data:`PROFILE_POWER_MODELS`.

    """
    model = check_profile_power(profile_power)
    p_ind = induced_power(speed, mass, span, k_induced=k_induced, rho_air=rho_air, g=g)
    p_pro = _profile_component(
        speed,
        mass,
        span,
        chord,
        hull_diameter,
        k_induced=k_induced,
        cd_profile=cd_profile,
        cd_body=cd_body,
        rho_air=rho_air,
        g=g,
        model=model,
    )
    p_par = parasite_power(speed, frontal_area(hull_diameter), cd_body=cd_body, rho_air=rho_air)
    p_ind, p_pro, p_par = np.broadcast_arrays(p_ind, p_pro, p_par)
    total = p_ind + p_pro + p_par
    # [()] turns 0-d arrays into numpy floats and leaves n-d arrays alone.
    return AerialPower(p_ind[()], p_pro[()], p_par[()], total[()])


def _power_coefficients(
    mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g, model
):
    """Return A [W m/s] and B [W s^3/m^3] of P(U) = A/U + B U^3 + P_0 (module docstring)."""
    a_coef = _induced_coefficient(mass, span, k_induced=k_induced, rho_air=rho_air, g=g)
    parasite = frontal_area(hull_diameter) * cd_body
    if model == 'paper':
        parasite = (
            parasite + np.asarray(span, dtype=float) * np.asarray(chord, dtype=float) * cd_profile
        )
    return a_coef, 0.5 * rho_air * parasite


def _max_range_ratio(c_pro):
    """Positive root x of x^4 - 2 c x - 3 = 0 (U_mr / U_mp with constant profile power c P_am)."""
    y = 2.0 * np.sinh(np.arcsinh(np.asarray(c_pro, dtype=float) ** 2 / 4.0) / 3.0)
    return 0.5 * (np.sqrt(2.0 * y) + np.sqrt(4.0 * np.sqrt(y**2 + 3.0) - 2.0 * y))


def min_power_speed(
    mass,
    span,
    chord,
    hull_diameter,
    *,
    k_induced,
    cd_profile,
    cd_body,
    rho_air,
    g,
    profile_power=DEFAULT_PROFILE_POWER,
):
    """
    Minimum-power speed in closed form, U_mp = (A / (3B))^(1/4) (dP/dU = 0 of eq 26).

    With ``"pennycuick"`` B holds parasite drag only (constant profile power does not move the
    minimum): U_mp is Pennycuick's U_am.

    Parameters
    ----------
    mass, span, chord, hull_diameter
        as in :func:`aerial_power` [kg, m, m, m], broadcastable.
    k_induced, cd_profile, cd_body, rho_air, g, profile_power
        as in :func:`aerial_power`.

    Returns
    -------
        U_mp [m/s], broadcast shape of the geometric arguments.

    Raises
    ------
        ValueError: unknown ``profile_power``.

    """
    a_coef, b_coef = _power_coefficients(
        mass,
        span,
        chord,
        hull_diameter,
        k_induced=k_induced,
        cd_profile=cd_profile,
        cd_body=cd_body,
        rho_air=rho_air,
        g=g,
        model=check_profile_power(profile_power),
    )
    return (a_coef / (3.0 * b_coef)) ** 0.25


def max_range_speed(
    mass,
    span,
    chord,
    hull_diameter,
    *,
    k_induced,
    cd_profile,
    cd_body,
    rho_air,
    g,
    profile_power=DEFAULT_PROFILE_POWER,
):
    """
    Maximum-range speed (minimum of P/U, energy per distance), closed form.

    ``"paper"``: U_mr = (A / B)^(1/4) = 3^(1/4) U_mp. ``"pennycuick"``: U_mr = x U_mp with x the
    positive root of x^4 - 2 C_pro x - 3 = 0, C_pro = 8.4 / AR (Ferrari; module docstring).

    Parameters
    ----------
    mass, span, chord, hull_diameter
        as in :func:`aerial_power` [kg, m, m, m], broadcastable.
    k_induced, cd_profile, cd_body, rho_air, g, profile_power
        as in :func:`aerial_power`.

    Returns
    -------
        U_mr [m/s], broadcast shape of the geometric arguments.

    Raises
    ------
        ValueError: unknown ``profile_power``.

    """
    model = check_profile_power(profile_power)
    a_coef, b_coef = _power_coefficients(
        mass,
        span,
        chord,
        hull_diameter,
        k_induced=k_induced,
        cd_profile=cd_profile,
        cd_body=cd_body,
        rho_air=rho_air,
        g=g,
        model=model,
    )
    if model == 'paper':
        return (a_coef / b_coef) ** 0.25
    c_pro = PROFILE_POWER_CONSTANT / aspect_ratio(span, chord)
    return _max_range_ratio(c_pro) * (a_coef / (3.0 * b_coef)) ** 0.25


def min_power_speed_numeric(
    mass,
    span,
    chord,
    hull_diameter,
    *,
    k_induced,
    cd_profile,
    cd_body,
    rho_air,
    g,
    profile_power=DEFAULT_PROFILE_POWER,
    bounds=(0.1, 200.0),
    xatol=1e-9,
):
    """
    Find the minimum-power speed numerically (bounded Brent search on eq 26).

    It confirms the closed form.

    Parameters
    ----------
    mass, span, chord, hull_diameter
        scalars [kg, m, m, m] (one design; loop for a batch).
    k_induced, cd_profile, cd_body, rho_air, g, profile_power
        as in :func:`aerial_power`.
    bounds
        (lowest, highest) airspeed searched [m/s].
    xatol
        absolute tolerance on the speed [m/s].

    Returns
    -------
        U_mp [m/s] as a float.

    Raises
    ------
        ValueError: unknown ``profile_power``.
        RuntimeError: if the minimiser does not converge.

    """
    check_profile_power(profile_power)

    def total(u: float) -> float:
        return float(
            aerial_power(
                u,
                mass,
                span,
                chord,
                hull_diameter,
                k_induced=k_induced,
                cd_profile=cd_profile,
                cd_body=cd_body,
                rho_air=rho_air,
                g=g,
                profile_power=profile_power,
            ).total
        )

    # imported here: scipy.optimize costs every node that imports the physics ~0.3 s at start-up
    from scipy.optimize import minimize_scalar

    result = minimize_scalar(total, bounds=bounds, method='bounded', options={'xatol': xatol})
    if not result.success:
        raise RuntimeError(f'minimum-power search did not converge: {result.message}')
    return float(result.x)
