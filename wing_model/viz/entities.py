# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Entity paths and colours of the Rerun view (the layout the blueprint and the tests rely on)."""

from __future__ import annotations

DOFS = ('roll', 'pitch', 'retraction')
#: JointTrajectory joint order (kinematics_generator ``joint_names``): left roll, pitch,
#: retraction, right roll, pitch, retraction. Reordered to [side, dof] with sides (starboard =
#: right, port = left).
JOINT_INDEX = ((3, 4, 5), (0, 1, 2))
SIDE_LABELS = ('right (starboard)', 'left (port)')

BODY = 'body'
HULL = 'body/hull'
WING = {'starboard': 'body/wing_starboard', 'port': 'body/wing_port'}
PLATE = {side: f'{path}/plate' for side, path in WING.items()}
TIPS = 'body/wing_tips'
SURFACE = 'body/water_surface'
FORCES = 'body/forces'
STATUS = 'status'

ANGLE = {dof: f'plots/joint_angle/{dof}' for dof in DOFS}  # rad, [starboard, port]
TORQUE = {dof: f'plots/motor_torque/{dof}' for dof in DOFS}  # N m, [starboard, port]
FLUID_FORCE = 'plots/fluid_force'  # /<name>: N, [x, y, z] body FRD
THRUST = 'plots/thrust'  # /<name>: N, force x
POWER = 'plots/power'  # /<field>: W
ENERGY = 'plots/energy'  # /<field>: J
BATTERY = 'plots/battery'  # /state_of_charge (0..1), /voltage V, /current A
SPEED = 'plots/forward_speed'  # m/s
DEPTH = 'plots/depth'  # m, = -odom z (positive under water)

EVENTS = 'events'
EVENTS_MISSION = 'events/mission'
EVENTS_MEDIUM = 'events/medium'
EVENTS_DIAGNOSTICS = 'events/diagnostics'

JOINT_POWER = {dof: f'plots/power/joint/{dof}' for dof in DOFS}  # W, [starboard, port]
SERIES_NAMES = {
    p: list(SIDE_LABELS) for p in (*ANGLE.values(), *TORQUE.values(), *JOINT_POWER.values())
}
XYZ_NAMES = ['X (forward)', 'Y (starboard)', 'Z (down)']

AIR_COLOR = (200, 200, 210, 255)
WATER_HULL_COLOR = (40, 90, 160, 255)
WATER_COLOR = (30, 120, 200, 90)
WING_COLOR = {'starboard': (60, 180, 75, 255), 'port': (230, 25, 75, 255)}
SIDE_COLORS = [
    WING_COLOR['starboard'],
    WING_COLOR['port'],
]  # series colours of [starboard, port] plots
SIDE_ENVELOPE_COLORS = [
    (150, 215, 155, 255),
    (240, 150, 170, 255),
]  # overview min / max of those plots
FORCE_COLOR = (255, 165, 0, 255)
DIAG_LEVELS = {0: 'INFO', 1: 'WARN', 2: 'ERROR', 3: 'DEBUG'}
