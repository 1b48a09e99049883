# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The mock actuator's parameters: the ParameterSpec table (descriptors, ranges, per-joint checks).

:mod:`wing_model.nodes.mock_actuator` declares them. A per-joint array takes 3 values (roll, pitch,
retraction; both sides) or 6 (left then right).
"""

from __future__ import annotations

import math

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from rclpy.parameter import Parameter  # noqa: I100 (after the ROS environment fix)
from wing_model.interfaces import validation
from wing_model.nodes import common
from wing_model.nodes.common import ParameterSpec as P


def _per_joint(positive: bool):
    def check(value) -> str | None:
        values = list(value)
        if len(values) not in (3, 6):
            return 'give 3 values (roll, pitch, retraction; both sides) or 6 (left then right)'
        if not all(math.isfinite(x) for x in values):
            return 'every value must be finite'
        if positive and not all(x > 0 for x in values):
            return "every value must be > 0 (use a large number for 'no limit')"
        return None

    return check


def _doubles(name, description, positive=True):
    return P(
        name,
        Parameter.Type.DOUBLE_ARRAY,
        common.plain_descriptor(description, read_only=True),
        _per_joint(positive),
    )


def _f(name, description, lo, hi, check=common.positive, read_only=True):
    return common.float_spec(name, description, lo, hi, check, read_only=read_only)


PARAMETERS = [
    P(
        'joint_names',
        Parameter.Type.STRING_ARRAY,
        common.plain_descriptor(
            'Joint names, as the setpoints carry them (left roll, pitch, retraction, right ...)',
            read_only=True,
        ),
        validation.joint_names_problem,
    ),
    _doubles(
        'bandwidth_hz',
        'Closed-loop servo bandwidth (natural frequency, -3 dB at damping 0.707), Hz',
    ),
    _f('damping_ratio', 'Closed-loop damping ratio zeta of every servo', 0.0, 10.0),
    _doubles('max_velocity', 'Joint speed limit, rad/s'),
    _doubles('max_effort', 'Motor torque limit, N m'),
    _doubles('inertia', 'Effective inertia about each joint (rotor + wing), kg m^2'),
    _f(
        'delay',
        'Transport delay between setpoint and servo, s (rounded to whole samples)',
        0.0,
        1.0,
        common.non_negative,
    ),
    _f(
        'noise_position',
        'Measurement noise standard deviation, rad',
        0.0,
        1.0,
        common.non_negative,
    ),
    _f(
        'noise_velocity',
        'Measurement noise standard deviation, rad/s',
        0.0,
        100.0,
        common.non_negative,
    ),
    _f(
        'noise_effort',
        'Measurement noise standard deviation, N m',
        0.0,
        100.0,
        common.non_negative,
    ),
    P(
        'seed',
        Parameter.Type.INTEGER,
        common.int_descriptor('Seed of the noise generator', 0, 2**31 - 1, read_only=True),
    ),
    _f(
        'setpoint_timeout',
        'Watchdog: hold after this long without a valid setpoint chunk (wall clock), s',
        0.0,
        60.0,
        read_only=False,
    ),
    P(
        'use_safe_pose',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            'On timeout and e-stop go to safe_pose_deg (true) or hold '
            'the last measured position (false)'
        ),
    ),
    _doubles(
        'safe_pose_deg',
        'Safe pose, degrees (3: roll, pitch, retraction of both sides, or 6)',
        False,
    ),
    _f(
        'hold_rate',
        'joint_states rate while holding without setpoints (wall clock), Hz',
        0.0,
        1000.0,
    ),
    _f(
        'diagnostics_period',
        'Wall-clock period of /diagnostics, s (also sent at once on a change)',
        0.0,
        60.0,
        read_only=False,
    ),
]
