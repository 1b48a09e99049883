# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The graph's topic table.

Every topic, its type, QoS profile, rate, publishers and readers (no ROS import).

The one source of the topics: the nodes create their publishers and subscriptions from it
(``wing_model.nodes.common.publisher`` / ``subscription``), the Rerun bridge's routes take their
types and QoS from it, and the topic table of docs/interfaces.md is :func:`markdown_table` (checked
by test/unit/test_interfaces_topics.py). Names are relative (resolved in the graph's namespace)
except ``/clock`` and ``/diagnostics``. ``publishers`` and ``readers`` name the graph's nodes
(:data:`NODES`) and, in words, the parties outside it (a hardware driver, ``wing-model mission``,
monitoring, an operator or a test). The recorder records every topic it sees (by default).
"""

from __future__ import annotations

from dataclasses import dataclass

from wing_model.interfaces.qos import PROFILES, Qos

#: The graph's nodes (module wing_model.nodes.<name>, default node name <name>).
NODES = (
    'kinematics_generator',
    'force_estimator',
    'power_monitor',
    'mission_planner',
    'mock_actuator',
    'recorder',
    'rerun_bridge',
)
DRIVER, MISSION_CLI, MONITORING, OPERATOR = (
    'hardware driver',
    '`wing-model mission`',
    'monitoring',
    'operator / test',
)


@dataclass(frozen=True)
class Topic:
    """
    One row of the table.

    ``qos``: a key of :data:`wing_model.interfaces.qos.PROFILES`; ``rate``: the nominal rate in
    words (simulated time unless it says wall clock); ``nominal_hz``: that rate with the shipped
    configuration (None = on events).
    """

    name: str
    type: str  # noqa: A003 ('pkg/msg/Type')
    qos: str
    rate: str
    nominal_hz: float | None
    publishers: tuple[str, ...]
    readers: tuple[str, ...]

    @property
    def profile(self) -> Qos:
        return PROFILES[self.qos]

    @property
    def bare(self) -> str:
        """Return the name without a leading '/'."""
        return self.name.lstrip('/')


def _t(name, type_name, qos, rate, hz, publishers, readers) -> Topic:
    return Topic(name, type_name, qos, rate, hz, tuple(publishers), tuple(readers))


_TRAJECTORY = 'trajectory_msgs/msg/JointTrajectory'
_WRENCH = 'geometry_msgs/msg/WrenchStamped'
_DIAGNOSTICS = 'diagnostic_msgs/msg/DiagnosticArray'
_VIEW = ('recorder', 'rerun_bridge')

TOPICS: tuple[Topic, ...] = (
    _t(
        '/clock',
        'rosgraph_msgs/msg/Clock',
        'clock',
        'one per chunk (9 Hz), at most `clock_rate` (100) per wall s, + final',
        9.0,
        ['kinematics_generator'],
        ['every use_sim_time node', 'recorder'],
    ),
    _t(
        'setpoints',
        _TRAJECTORY,
        'chain',
        'one per chunk: `sample_rate / N` (9 Hz), N points',
        9.0,
        ['kinematics_generator'],
        ['force_estimator', 'mock_actuator', *_VIEW, DRIVER],
    ),
    _t(
        'estimated_torques',
        _TRAJECTORY,
        'chain',
        'one per setpoints chunk, same stamp and points',
        9.0,
        ['force_estimator'],
        ['power_monitor', *_VIEW, DRIVER],
    ),
    _t(
        'fluid_wrench/left',
        _WRENCH,
        'status',
        '`sample_rate / wrench_decimation` (default 9 Hz)',
        9.0,
        ['force_estimator'],
        _VIEW,
    ),
    _t(
        'fluid_wrench/right',
        _WRENCH,
        'status',
        '`sample_rate / wrench_decimation` (default 9 Hz)',
        9.0,
        ['force_estimator'],
        _VIEW,
    ),
    _t('fluid_wrench/total', _WRENCH, 'status', 'one per chunk', 9.0, ['force_estimator'], _VIEW),
    _t(
        'joint_power',
        _TRAJECTORY,
        'chain',
        'one per chunk, same stamp and points',
        9.0,
        ['power_monitor'],
        ['kinematics_generator', 'mission_planner', *_VIEW],
    ),
    _t(
        'power_summary',
        'sensor_msgs/msg/JointState',
        'status',
        'one per chunk',
        9.0,
        ['power_monitor'],
        _VIEW,
    ),
    _t(
        'battery',
        'sensor_msgs/msg/BatteryState',
        'status',
        'one per chunk',
        9.0,
        ['power_monitor'],
        ['mission_planner', *_VIEW],
    ),
    _t(
        'odom',
        'nav_msgs/msg/Odometry',
        'chain',
        'one per chunk when used',
        9.0,
        ['mission_planner', OPERATOR],
        ['kinematics_generator', 'force_estimator', 'power_monitor', *_VIEW],
    ),
    _t(
        '/diagnostics',
        _DIAGNOSTICS,
        'diagnostics',
        '1 Hz wall clock per node + at once on a change',
        1.0,
        ['kinematics_generator', 'force_estimator', 'power_monitor', 'mock_actuator', DRIVER],
        ['mission_planner', *_VIEW, MONITORING],
    ),
    _t(
        'estop',
        'std_msgs/msg/Bool',
        'latched',
        'on change',
        None,
        [OPERATOR],
        ['kinematics_generator', 'mock_actuator', 'recorder', DRIVER],
    ),
    _t(
        'joint_states',
        'sensor_msgs/msg/JointState',
        'joint_states',
        'one per setpoint sample (360 Hz)',
        360.0,
        ['mock_actuator', DRIVER],
        ['power_monitor', 'recorder'],
    ),
    _t(
        'mission_state',
        _DIAGNOSTICS,
        'latched',
        'on change + 5 Hz wall clock',
        5.0,
        ['mission_planner'],
        [*_VIEW, MISSION_CLI],
    ),
    _t(
        'mission_events', _DIAGNOSTICS, 'events', 'one per event', None, ['mission_planner'], _VIEW
    ),
    _t(
        'mission_report',
        'std_msgs/msg/String',
        'latched',
        'once, at the end',
        None,
        ['mission_planner'],
        ['recorder', MISSION_CLI],
    ),
)
BY_NAME: dict[str, Topic] = {t.bare: t for t in TOPICS}


def topic(name: str) -> Topic:
    """Return the row of ``name`` (leading '/' optional); KeyError naming the known topics."""
    try:
        return BY_NAME[name.lstrip('/')]
    except KeyError:
        raise KeyError(
            f'topic {name!r} is not in wing_model.interfaces.topics ({", ".join(BY_NAME)})'
        ) from None


def published_by(node: str) -> list[Topic]:
    return [t for t in TOPICS if node in t.publishers]


def read_by(node: str) -> list[Topic]:
    return [t for t in TOPICS if node in t.readers]


def short_type(type_name: str) -> str:
    """``pkg/msg/Type`` -> ``pkg/Type`` (the docs' spelling)."""
    pkg, _, name = type_name.split('/')
    return f'{pkg}/{name}'


def markdown_table() -> str:
    """Return the topic table of docs/interfaces.md, one row per topic."""
    rows = [
        '| topic | type | publishers → readers | rate (simulated time) | QoS |',
        '|---|---|---|---|---|',
    ]
    for t in TOPICS:
        profile = (
            f'**{t.qos}**' if t.qos in ('chain', 'status') else f'{t.qos}: {t.profile.description}'
        )
        rows.append(
            f'| `{t.name}` | {short_type(t.type)} | '
            f'{", ".join(t.publishers)} → {", ".join(t.readers)} '
            f'| {t.rate} | {profile} |'
        )
    return '\n'.join(rows)
