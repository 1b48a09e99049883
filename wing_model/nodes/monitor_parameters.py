# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The power monitor's parameters: its ParameterSpec table and the shared vehicle constants it reads.

:mod:`wing_model.nodes.power_monitor` declares them; :data:`AERIAL_PARAMETER_OF` maps the
aerial-power model's inputs (paper eq 26) to the constants that give them.
"""

from __future__ import annotations

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from rclpy.parameter import Parameter  # noqa: I100 (after the ROS environment fix)
from wing_model.mission.energy import AERIAL_POWER_INPUTS
from wing_model.nodes import common, vehicle_parameters
from wing_model.nodes.common import ParameterSpec as P

POWER_SOURCES = ('commanded', 'measured')

PARAMETERS = [
    P(
        'power_source',
        Parameter.Type.STRING,
        common.plain_descriptor(
            "'commanded': tau*qdot of estimated_torques; 'measured': "
            'velocity and effort of joint_states (the '
            "actuators or mock_actuator) interpolated at the chunk's sample times",
            read_only=True,
            choices=POWER_SOURCES,
        ),
        lambda v: None if v in POWER_SOURCES else f'use one of {", ".join(POWER_SOURCES)}',
    ),
    common.float_spec('battery_capacity', 'Battery capacity, Ah', 0.0, 1000.0, common.positive),
    common.float_spec(
        'battery_voltage',
        'Battery nominal voltage, V (constant-voltage model)',
        0.0,
        1000.0,
        common.positive,
    ),
    common.float_spec(
        'drivetrain_efficiency',
        'Battery energy per joint energy drawn = 1 / efficiency',
        0.0,
        1.0,
        common.positive,
    ),
    common.float_spec(
        'power_limit',
        'Diagnostics WARN when the cycle-mean total power exceeds this, W',
        0.0,
        1.0e6,
        read_only=False,
    ),
    common.float_spec(
        'stale_timeout',
        'Diagnostics ERROR when no estimated_torques arrived for this long (wall clock), s',
        0.0,
        3600.0,
        common.positive,
        read_only=False,
    ),
    common.float_spec(
        'diagnostics_period',
        'Wall-clock period of /diagnostics, s (also sent at once on a level change)',
        0.0,
        60.0,
        common.positive,
        read_only=False,
    ),
    P(
        'wait_for_odometry',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            'Hold each chunk until an odom stamped >= its stamp arrives; '
            'the medium and speed are those of the '
            'latest odom stamped <= the chunk stamp (as the force estimator)',
            read_only=True,
        ),
    ),
]


#: The keyword arguments of ``vehicle_aerial_power`` (eq 26) -> the shared constants
#: (config/guillemot.yaml, key /**) that give them.
AERIAL_PARAMETER_OF = {
    'mass': 'vehicle.mass',
    'hull_diameter': 'vehicle.hull_diameter',
    'k_induced': 'model.k_induced',
    'cd_profile': 'model.cd_profile',
    'cd_body': 'model.cd_body',
    'rho_air': 'environment.rho_air',
    'g': 'environment.g',
    'profile_power': 'model.profile_power',
}
assert set(AERIAL_PARAMETER_OF) == set(AERIAL_POWER_INPUTS)
PARAMETERS += vehicle_parameters.constants(
    'model.power_mode', 'vehicle.semi_span', 'vehicle.chord', *AERIAL_PARAMETER_OF.values()
)
