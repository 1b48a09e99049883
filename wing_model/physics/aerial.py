"""Aerial power model: steady level flight, paper eqs 21-26 (Pennycuick-style drag breakdown).

Every function is pure and broadcasts over numpy arrays: any argument may be a scalar or an
array, and the result has the broadcast shape of the arguments (a 0-d result is returned as a
numpy float). SI units throughout.

Notation: U airspeed [m/s], m mass [kg], b wingspan tip to tip [m], S = b c wing area [m^2],
S_b body frontal area [m^2]. With

    A = 2 k m^2 g^2 / (pi rho b^2)            (induced power = A / U)
    B = 1/2 rho (S C_Dpro + S_b C_Db)         (profile + parasite power = B U^3)

the total power P(U) = A/U + B U^3 is minimal at U_mp = (A / (3B))^(1/4), where induced power is
exactly three times profile plus parasite power, and P/U (energy per distance) is minimal at
U_mr = (A / B)^(1/4) = 3^(1/4) U_mp. The paper numbers two equations (22); its C_D-Bod (eq 22b)
and C_D-Par (eq 25) are the same coefficient, called ``cd_body`` here.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import minimize_scalar

__all__ = [
    "DEFAULT_PROFILE_POWER",
    "PROFILE_POWER_MODELS",
    "AerialPower",
    "aerial_power",
    "frontal_area",
    "induced_power",
    "max_range_speed",
    "min_power_speed",
    "min_power_speed_numeric",
    "parasite_power",
    "profile_power",
    "wingspan",
]

#: How profile power depends on airspeed: "paper" (eq 24, ½ρSU³C_Dpro) or "pennycuick" (Flight: constant)
PROFILE_POWER_MODELS = ("paper", "pennycuick")
DEFAULT_PROFILE_POWER = "paper"


class AerialPower(NamedTuple):
    """Power components of steady level flight [W], each of the broadcast shape of the inputs."""

    induced: np.ndarray
    profile: np.ndarray
    parasite: np.ndarray
    total: np.ndarray


def wingspan(semi_span, hull_diameter):
    """Tip-to-tip span of a vehicle whose two wings attach to the sides of its hull.

    Args:
        semi_span: length of one wing from its root joint to the tip [m], any shape.
        hull_diameter: hull diameter [m], broadcastable with ``semi_span``.

    Returns:
        ``2 * semi_span + hull_diameter`` [m]: the span b of eqs 21/23 (Pennycuick counts the body
        strip between the wing roots as part of the span and of the wing area).
    """
    return 2.0 * np.asarray(semi_span, dtype=float) + np.asarray(hull_diameter, dtype=float)


def frontal_area(hull_diameter):
    """Frontal area of a circular hull, S_b = pi d^2 / 4.

    Args:
        hull_diameter: hull diameter d [m], any shape.

    Returns:
        S_b [m^2], same shape.
    """
    d = np.asarray(hull_diameter, dtype=float)
    return np.pi * d**2 / 4.0


def induced_power(speed, mass, span, *, k_induced, rho_air, g):
    """Induced power, eq 23: P_ind = 2 k m^2 g^2 / (pi rho U b^2).

    Args:
        speed: airspeed U [m/s] (> 0), any shape.
        mass: vehicle mass m [kg], broadcastable.
        span: wingspan b tip to tip [m], broadcastable.
        k_induced: induced drag factor k [-] (1.2 for birds).
        rho_air: air density [kg/m^3].
        g: gravitational acceleration [m/s^2].

    Returns:
        P_ind [W], broadcast shape of the arguments.
    """
    u = np.asarray(speed, dtype=float)
    m = np.asarray(mass, dtype=float)
    b = np.asarray(span, dtype=float)
    return 2.0 * k_induced * m**2 * g**2 / (np.pi * rho_air * u * b**2)


def profile_power(speed, wing_area, *, cd_profile, rho_air):
    """Profile power of the wings, eq 24: P_pro = 1/2 rho S U^3 C_Dpro.

    Args:
        speed: airspeed U [m/s], any shape.
        wing_area: wing area S [m^2], broadcastable.
        cd_profile: profile drag coefficient C_Dpro [-] (on wing area).
        rho_air: air density [kg/m^3].

    Returns:
        P_pro [W], broadcast shape.
    """
    u = np.asarray(speed, dtype=float)
    return 0.5 * rho_air * np.asarray(wing_area, dtype=float) * u**3 * cd_profile


def parasite_power(speed, frontal_area, *, cd_body, rho_air):
    """Parasite power of the body, eq 25: P_par = 1/2 rho S_b U^3 C_Db.

    Args:
        speed: airspeed U [m/s], any shape.
        frontal_area: body frontal area S_b [m^2], broadcastable.
        cd_body: body drag coefficient C_Db [-] (on frontal area; C_D-Bod = C_D-Par in the paper).
        rho_air: air density [kg/m^3].

    Returns:
        P_par [W], broadcast shape.
    """
    u = np.asarray(speed, dtype=float)
    return 0.5 * rho_air * np.asarray(frontal_area, dtype=float) * u**3 * cd_body


def aerial_power(speed, mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g):
    """Total power of steady level flight, eq 26, with its components.

    Args:
        speed: airspeed U [m/s] (> 0), any shape.
        mass: vehicle mass [kg], broadcastable.
        span: wingspan tip to tip [m], broadcastable.
        chord: mean wing chord [m], broadcastable; wing area S = span * chord.
        hull_diameter: hull diameter [m], broadcastable; frontal area pi d^2 / 4.
        k_induced: induced drag factor [-].
        cd_profile: wing profile drag coefficient [-].
        cd_body: body drag coefficient on frontal area [-].
        rho_air: air density [kg/m^3].
        g: gravitational acceleration [m/s^2].

    Returns:
        AerialPower(induced, profile, parasite, total) [W], each of the broadcast shape.
    """
    wing_area = np.asarray(span, dtype=float) * np.asarray(chord, dtype=float)
    p_ind = induced_power(speed, mass, span, k_induced=k_induced, rho_air=rho_air, g=g)
    p_pro = profile_power(speed, wing_area, cd_profile=cd_profile, rho_air=rho_air)
    p_par = parasite_power(speed, frontal_area(hull_diameter), cd_body=cd_body, rho_air=rho_air)
    p_ind, p_pro, p_par = np.broadcast_arrays(p_ind, p_pro, p_par)
    total = p_ind + p_pro + p_par
    # [()] turns 0-d arrays into numpy floats and leaves n-d arrays alone.
    return AerialPower(p_ind[()], p_pro[()], p_par[()], total[()])


def _power_coefficients(mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g):
    """A [W m/s] and B [W s^3/m^3] of P(U) = A/U + B U^3 (see the module docstring)."""
    m = np.asarray(mass, dtype=float)
    b = np.asarray(span, dtype=float)
    a_coef = 2.0 * k_induced * m**2 * g**2 / (np.pi * rho_air * b**2)
    b_coef = 0.5 * rho_air * (b * np.asarray(chord, dtype=float) * cd_profile
                              + frontal_area(hull_diameter) * cd_body)
    return a_coef, b_coef


def min_power_speed(mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g):
    """Minimum-power speed in closed form, U_mp = (A / (3B))^(1/4) (dP/dU = 0 of eq 26).

    Args:
        mass, span, chord, hull_diameter: as in :func:`aerial_power` [kg, m, m, m], broadcastable.
        k_induced, cd_profile, cd_body, rho_air, g: as in :func:`aerial_power`.

    Returns:
        U_mp [m/s], broadcast shape of the geometric arguments.
    """
    a_coef, b_coef = _power_coefficients(mass, span, chord, hull_diameter, k_induced=k_induced,
                                         cd_profile=cd_profile, cd_body=cd_body, rho_air=rho_air, g=g)
    return (a_coef / (3.0 * b_coef)) ** 0.25


def max_range_speed(mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g):
    """Maximum-range speed (minimum of P/U, energy per distance), U_mr = (A / B)^(1/4) = 3^(1/4) U_mp.

    Args:
        as :func:`min_power_speed`.

    Returns:
        U_mr [m/s], broadcast shape of the geometric arguments.
    """
    a_coef, b_coef = _power_coefficients(mass, span, chord, hull_diameter, k_induced=k_induced,
                                         cd_profile=cd_profile, cd_body=cd_body, rho_air=rho_air, g=g)
    return (a_coef / b_coef) ** 0.25


def min_power_speed_numeric(mass, span, chord, hull_diameter, *, k_induced, cd_profile, cd_body, rho_air, g,
                            bounds=(0.1, 200.0), xatol=1e-9):
    """Minimum-power speed found numerically (bounded Brent search on eq 26), to confirm the closed form.

    Args:
        mass, span, chord, hull_diameter: scalars [kg, m, m, m] (one design; loop for a batch).
        k_induced, cd_profile, cd_body, rho_air, g: as in :func:`aerial_power`.
        bounds: (lowest, highest) airspeed searched [m/s].
        xatol: absolute tolerance on the speed [m/s].

    Returns:
        U_mp [m/s] as a float.

    Raises:
        RuntimeError: if the minimiser does not converge.
    """

    def total(u: float) -> float:
        return float(aerial_power(u, mass, span, chord, hull_diameter, k_induced=k_induced,
                                  cd_profile=cd_profile, cd_body=cd_body, rho_air=rho_air, g=g).total)

    result = minimize_scalar(total, bounds=bounds, method="bounded", options={"xatol": xatol})
    if not result.success:
        raise RuntimeError(f"minimum-power search did not converge: {result.message}")
    return float(result.x)
