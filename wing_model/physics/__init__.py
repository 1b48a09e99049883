# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Pure-numpy physics of the multi-modal wing (no ROS import). See docs/model.md.

Shapes: a leading batch of designs (...), then time T, then blade elements E.
"""

# the aerial model, its own __all__
from wing_model.physics.aerial import *  # noqa: F401, F403
from wing_model.physics.aerial import __all__ as _aerial_all
from wing_model.physics.blade_element import (
    element_flow,
    element_forces,
    ElementFlow,
    heave_velocity,
)
from wing_model.physics.inertia import (
    added_mass_inertia,
    added_pitch_inertia,
    body_inertia,
    DEFAULT_PITCH_AXIS,
    flat_plate_inertia,
    point_mass_tensor,
    strip_midpoints,
)
from wing_model.physics.kinematics import (
    body_angular_acceleration,
    body_angular_velocity,
    harmonic_joint_kinematics,
    joint_axes_wing,
    JointKinematics,
    rotation_matrix,
    to_body,
    wing_angular_acceleration,
    wing_angular_velocity,
)
from wing_model.physics.lift_deficiency import (
    IndicialLiftDeficiency,
    PeriodicLiftDeficiency,
)
from wing_model.physics.performance import (
    cycle_mean,
    cycle_performance,
    cycle_times,
    CyclePerformance,
    DEFAULT_POWER_MODE,
    POWER_MODES,
)
from wing_model.physics.wing import (
    check_hydro_model,
    CoreLoads,
    DEFAULT_HYDRO_MODEL,
    DEFAULT_RETRACTION_MODEL,
    evaluate_wing,
    HYDRO_MODELS,
    mirror_to_port,
    RETRACTION_MODELS,
    wing_core,
    wing_inertia,
    WingLoads,
)

__all__ = [
    'DEFAULT_HYDRO_MODEL',
    'DEFAULT_PITCH_AXIS',
    'DEFAULT_POWER_MODE',
    'DEFAULT_RETRACTION_MODEL',
    'HYDRO_MODELS',
    'POWER_MODES',
    'RETRACTION_MODELS',
    'CoreLoads',
    'CyclePerformance',
    'ElementFlow',
    'IndicialLiftDeficiency',
    'JointKinematics',
    'PeriodicLiftDeficiency',
    'WingLoads',
    'added_mass_inertia',
    'added_pitch_inertia',
    'body_angular_acceleration',
    'body_angular_velocity',
    'body_inertia',
    'check_hydro_model',
    'cycle_mean',
    'cycle_performance',
    'cycle_times',
    'element_flow',
    'element_forces',
    'evaluate_wing',
    'flat_plate_inertia',
    'harmonic_joint_kinematics',
    'heave_velocity',
    'joint_axes_wing',
    'mirror_to_port',
    'point_mass_tensor',
    'rotation_matrix',
    'strip_midpoints',
    'to_body',
    'wing_angular_acceleration',
    'wing_angular_velocity',
    'wing_core',
    'wing_inertia',
    *_aerial_all,
]
