# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The shared vehicle, model and environment constants as ROS parameters.

They come from ``config/guillemot.yaml`` (key ``/**``, so every node sees them). Each node declares
the ones it uses from this one table, so names, units, ranges and descriptions cannot drift apart.
All are read-only: the physics of a running graph does not change under it.
"""

from __future__ import annotations

from rclpy.parameter import Parameter
from wing_model.nodes import common
from wing_model.physics import HYDRO_MODELS, POWER_MODES, RETRACTION_MODELS
from wing_model.physics.aerial import PROFILE_POWER_MODELS

P = common.ParameterSpec


def _choice(name: str, description: str, choices) -> common.ParameterSpec:
    def check(value):
        return None if value in choices else f'use one of {", ".join(choices)}'

    return P(
        name,
        Parameter.Type.STRING,
        common.plain_descriptor(description, read_only=True, choices=choices),
        check,
    )


def _constant(
    name: str, description: str, lo: float, hi: float, check=common.positive
) -> common.ParameterSpec:
    return common.float_spec(name, description, lo, hi, check)


_TABLE = [
    _constant('vehicle.mass', 'Vehicle mass, kg (eq 26 induced power)', 0.0, 1000.0),
    _constant(
        'vehicle.semi_span',
        'Semi-span of one wing, m (aerial span b = 2 semi_span + hull_diameter)',
        0.0,
        10.0,
    ),
    _constant('vehicle.chord', 'Mean wing chord, m (aerial wing area S = b chord)', 0.0, 5.0),
    _constant(
        'vehicle.hull_diameter',
        'Hull diameter, m (frontal area of the parasite power)',
        0.0,
        5.0,
        check=common.non_negative,
    ),
    _constant('vehicle.wing_thickness', 'Flat-plate wing thickness, m', 0.0, 1.0),
    _constant('vehicle.wing_density', 'Flat-plate wing density, kg/m^3', 0.0, 30000.0),
    _constant('model.cl_max', 'Harmonic lift maximum C_Lmax (eq 6)', 0.0, 10.0),
    _constant('model.cd_max', 'Harmonic drag maximum C_Dmax (eq 7)', 0.0, 10.0),
    P(
        'model.n_elements',
        Parameter.Type.INTEGER,
        common.int_descriptor('Blade elements per wing', 1, 1000, read_only=True),
    ),
    _choice(
        'model.retraction_model',
        "How retraction enters the blade elements: 'fold' (the paper's folded "
        "wing, projected span s cos beta) or 'sweep' (tip rotated aft)",
        RETRACTION_MODELS,
    ),
    _choice(
        'model.hydro_model',
        "Blade-element hydrodynamics: 'paper' (quasi-steady, eqs 6-7) or 'unsteady' (the "
        "wake's lift deficiency, Wagner's indicial response carried across chunks)",
        HYDRO_MODELS,
    ),
    _choice(
        'model.power_mode',
        "'net': energy is the integral of signed tau*qdot; 'positive': negative joint power "
        'is not recovered',
        POWER_MODES,
    ),
    _choice(
        'model.profile_power',
        "Profile power of eq 26: 'paper' (eq 24, grows as U^3) or 'pennycuick' "
        '(constant (8.4/AR) P_am)',
        PROFILE_POWER_MODELS,
    ),
    _constant('model.k_induced', 'Induced drag factor k of eq 26', 0.0, 10.0),
    _constant('model.cd_profile', 'Wing profile drag coefficient of eq 26', 0.0, 10.0),
    _constant('model.cd_body', 'Body drag coefficient on the frontal area (eq 26)', 0.0, 10.0),
    _constant('environment.rho_water', 'Water density, kg/m^3', 0.0, 2000.0),
    _constant('environment.rho_air', 'Air density, kg/m^3', 0.0, 10.0),
    _constant('environment.g', 'Gravitational acceleration, m/s^2', 0.0, 100.0),
]
CONSTANTS = {spec.name: spec for spec in _TABLE}


def constants(*names: str) -> list[common.ParameterSpec]:
    """Return the specs of the named constants, in the order given."""
    return [CONSTANTS[name] for name in names]
