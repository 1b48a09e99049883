# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The kinematics generator's parameters: the ParameterSpec table (descriptors, ranges, checks).

:mod:`wing_model.nodes.kinematics_generator` declares them; the gait's five live parameters are
:data:`GAIT_PARAMETERS`.
"""

from __future__ import annotations

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from rclpy.parameter import Parameter  # noqa: I100 (after the ROS environment fix)
from wing_model.interfaces import validation
from wing_model.nodes import common
from wing_model.nodes.common import ParameterSpec as P

GAIT_PARAMETERS = (
    'frequency',
    'roll_amplitude_deg',
    'pitch_amplitude_deg',
    'phase_deg',
    'retraction_deg',
)


PARAMETERS = [
    P(
        'joint_names',
        Parameter.Type.STRING_ARRAY,
        common.plain_descriptor(
            'Joint names: [left roll, left pitch, left retraction, right '
            'roll, right pitch, right retraction]',
            read_only=True,
        ),
        validation.joint_names_problem,
    ),
    P(
        'sample_rate',
        Parameter.Type.DOUBLE,
        common.float_descriptor('Setpoint sample rate, Hz', 1.0, 100000.0, read_only=True),
        common.positive,
    ),
    P(
        'samples_per_message',
        Parameter.Type.INTEGER,
        common.int_descriptor('Samples per setpoints message (chunk)', 1, 10000, read_only=True),
    ),
    P(
        'frequency',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Wingbeat frequency f, Hz; the stroke phase stays continuous when it changes',
            0.0,
            50.0,
        ),
    ),
    P(
        'roll_amplitude_deg',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Roll amplitude phi_0, degrees (ramped over ramp_time)', 0.0, 90.0
        ),
    ),
    P(
        'pitch_amplitude_deg',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Pitch amplitude theta_0, degrees (ramped over ramp_time)', 0.0, 90.0
        ),
    ),
    P(
        'phase_deg',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Pitch lead psi over roll, degrees (ramped over ramp_time)', -180.0, 180.0
        ),
    ),
    P(
        'retraction_deg',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Wing retraction (sweep) angle, degrees (ramped over ramp_time)', -90.0, 90.0
        ),
    ),
    P(
        'ramp_time',
        Parameter.Type.DOUBLE,
        common.float_descriptor('Duration of amplitude, phase and retraction ramps, s', 0.0, 60.0),
    ),
    P(
        'max_chunks_in_flight',
        Parameter.Type.INTEGER,
        common.int_descriptor(
            'Lock-step window: chunks published but not yet acknowledged on joint_power',
            1,
            common.CHAIN_DEPTH // 2,
        ),
    ),
    P(
        'speed_factor',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Simulated seconds per wall second; 0 = as fast as the window allows', 0.0, 1.0e6
        ),
    ),
    P(
        'duration',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Simulated seconds to produce, then stop; 0 = forever', 0.0, 1.0e7, read_only=True
        ),
    ),
    P(
        'wait_for_odometry',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            'Produce chunk k only once an odom message stamped >= t_k has arrived', read_only=True
        ),
    ),
    P(
        'exit_when_done',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            'Exit (code 0) once the last chunk of `duration` is acknowledged', read_only=True
        ),
    ),
    P(
        'stall_timeout',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Wall seconds without acknowledgement progress while chunks '
            'are in flight before /diagnostics reports '
            'the lock-step stalled (ERROR); STARTUP_STALL_FACTOR times '
            'that before the first acknowledgement',
            0.1,
            3600.0,
            read_only=True,
        ),
        common.positive,
    ),
    P(
        'clock_rate',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Most /clock messages per wall second (always one before chunk 0 and one after the '
            'last chunk); 0 = one before every chunk',
            0.0,
            1.0e6,
            read_only=True,
        ),
    ),
    P(
        'wait_for_subscribers',
        Parameter.Type.STRING_ARRAY,
        common.plain_descriptor(
            'Node names (e.g. recorder, rerun_bridge) whose setpoints '
            'subscriptions must be matched before the '
            "first chunk (at most SUBSCRIBER_TIMEOUT s); [''] = none",
            read_only=True,
        ),
    ),
]
