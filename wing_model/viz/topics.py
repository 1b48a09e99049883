# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Which topic is shown how in Rerun: the RunLogger handler of each topic the bridge reads (ROS-free).

The topics, their ROS types and QoS come from the graph's topic table
(:mod:`wing_model.interfaces.topics`, the topics whose readers include ``rerun_bridge``); this
module only adds the presentation: the :class:`wing_model.viz.logger.RunLogger` method that logs a
topic, and handler options. Relative names resolve in the bridge's namespace.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from wing_model.interfaces.topics import read_by, topic


@dataclass(frozen=True)
class Route:
    topic: str
    type_name: str  # 'pkg/msg/Type'
    handler: str  # RunLogger method name
    options: dict = field(default_factory=dict)
    qos: str = 'status'  # the topic's profile name in wing_model.interfaces.qos.PROFILES


def _route(name: str, handler: str, /, **options) -> Route:
    t = topic(name)
    return Route(t.name, t.type, handler, options, t.qos)


#: In logging order (setpoints before the wrenches whose arrows they place).
ROUTES: tuple[Route, ...] = (
    _route('setpoints', 'joint_setpoints'),
    _route('estimated_torques', 'joint_torques'),
    # Fluid loads in base_link_frd. ``anchor``: wing whose plate centre the 3D arrow starts from
    # ('starboard' | 'port' | 'origin'), or None for time series only.
    _route('fluid_wrench/right', 'fluid_wrench', name='right', anchor='starboard'),
    _route('fluid_wrench/left', 'fluid_wrench', name='left', anchor='port'),
    _route('fluid_wrench/total', 'fluid_wrench', name='total', anchor=None),
    _route('joint_power', 'joint_power'),
    _route('power_summary', 'power_summary'),
    _route('battery', 'battery'),
    _route('odom', 'odometry'),
    _route('mission_state', 'mission_state'),
    _route('mission_events', 'mission_events'),
    _route('/diagnostics', 'diagnostics'),
)
if {r.topic for r in ROUTES} != {t.name for t in read_by('rerun_bridge')}:
    raise AssertionError(
        'viz.topics.ROUTES and the rerun_bridge readers of wing_model.interfaces.topics differ'
    )


def route_for(topic: str, routes=ROUTES) -> Route | None:
    """Return the route of ``topic`` (with or without a leading '/'), or None."""
    bare = topic.lstrip('/')
    for route in routes:
        if route.topic.lstrip('/') == bare:
            return route
    return None
