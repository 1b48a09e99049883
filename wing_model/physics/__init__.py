"""Pure-numpy physics of the multi-modal wing (no ROS import). See docs/model.md.

Shapes: a leading batch of designs (...), then time T, then blade elements E.
"""

from wing_model.physics.aerial import *  # noqa: F403  (aerial model, its own __all__)
from wing_model.physics.aerial import __all__ as _aerial_all
from wing_model.physics.blade_element import (
    ElementFlow,
    element_flow,
    element_forces,
    heave_velocity,
)
from wing_model.physics.inertia import (
    DEFAULT_PITCH_AXIS,
    added_mass_inertia,
    added_pitch_inertia,
    body_inertia,
    flat_plate_inertia,
    point_mass_tensor,
    strip_midpoints,
)
from wing_model.physics.kinematics import (
    JointKinematics,
    body_angular_acceleration,
    body_angular_velocity,
    harmonic_joint_kinematics,
    joint_axes_wing,
    rotation_matrix,
    to_body,
    wing_angular_acceleration,
    wing_angular_velocity,
)
from wing_model.physics.performance import (
    DEFAULT_POWER_MODE,
    POWER_MODES,
    CyclePerformance,
    cycle_mean,
    cycle_performance,
    cycle_times,
)
from wing_model.physics.wing import (
    DEFAULT_RETRACTION_MODEL,
    RETRACTION_MODELS,
    CoreLoads,
    WingLoads,
    evaluate_wing,
    mirror_to_port,
    wing_core,
    wing_inertia,
)

__all__ = [
    "DEFAULT_PITCH_AXIS", "DEFAULT_POWER_MODE", "DEFAULT_RETRACTION_MODEL", "POWER_MODES", "RETRACTION_MODELS",
    "CoreLoads", "CyclePerformance", "ElementFlow", "JointKinematics", "WingLoads",
    "added_mass_inertia", "added_pitch_inertia", "body_angular_acceleration", "body_angular_velocity",
    "body_inertia", "cycle_mean", "cycle_performance", "cycle_times", "element_flow", "element_forces",
    "evaluate_wing", "flat_plate_inertia", "harmonic_joint_kinematics", "heave_velocity", "joint_axes_wing",
    "mirror_to_port", "point_mass_tensor", "rotation_matrix", "strip_midpoints", "to_body",
    "wing_angular_acceleration", "wing_angular_velocity", "wing_core", "wing_inertia",
    *_aerial_all,
]
