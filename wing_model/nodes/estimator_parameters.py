# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The force estimator's parameters: its ParameterSpec table and the vehicle constants it reads.

:mod:`wing_model.nodes.force_estimator` declares them.
"""

from __future__ import annotations

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from rclpy.parameter import Parameter  # noqa: I100 (after the ROS environment fix)
from wing_model.nodes import common, vehicle_parameters
from wing_model.nodes.common import ParameterSpec as P

MEDIA = ('air', 'water')


def _medium(value) -> str | None:
    return None if value in MEDIA else f'use one of {", ".join(MEDIA)}'


PARAMETERS = vehicle_parameters.constants(
    'vehicle.semi_span',
    'vehicle.chord',
    'vehicle.wing_thickness',
    'vehicle.wing_density',
    'model.cl_max',
    'model.cd_max',
    'model.n_elements',
    'model.retraction_model',
    'model.hydro_model',
    'environment.rho_water',
    'environment.rho_air',
) + [
    P(
        'medium',
        Parameter.Type.STRING,
        common.plain_descriptor("Fluid when no odom is used: 'air' or 'water'", choices=MEDIA),
        _medium,
    ),
    common.float_spec(
        'forward_speed',
        'Forward speed through the fluid when no odom is used, m/s',
        -100.0,
        100.0,
        read_only=False,
    ),
    P(
        'added_mass',
        Parameter.Type.BOOL,
        common.plain_descriptor('Include the added-mass inertia (eq 8)', read_only=True),
    ),
    P(
        'gyroscopic',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            'Include the gyroscopic term w x (I w) in the torques', read_only=True
        ),
    ),
    P(
        'wait_for_odometry',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            'Hold each chunk until an odom stamped >= its stamp arrives; '
            'take the flow from the latest odom '
            'stamped <= the chunk stamp',
            read_only=True,
        ),
    ),
    P(
        'wrench_decimation',
        Parameter.Type.INTEGER,
        common.int_descriptor(
            'Samples averaged per fluid_wrench/left|right message (1 = '
            'every sample); must divide the chunk',
            1,
            10000,
        ),
    ),
    P(
        'frame_id',
        Parameter.Type.STRING,
        common.plain_descriptor('Body frame of the wrenches (FRD)', read_only=True),
    ),
]
