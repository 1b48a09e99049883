"""Which topic is shown how: the one table to adjust when docs/interfaces.md changes (ROS-free).

Each route names a topic (relative names resolve in the bridge's namespace), its ROS type and the
:class:`wing_model.viz.logger.RunLogger` handler that logs it, plus handler options.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Route:
    topic: str
    type_name: str  # 'pkg/msg/Type'
    handler: str  # RunLogger method name
    options: dict = field(default_factory=dict)
    qos: str = "status"  # subscription profile in the bridge: chain | status | diagnostics | latched | events


ROUTES: tuple[Route, ...] = (
    Route("setpoints", "trajectory_msgs/msg/JointTrajectory", "joint_setpoints", qos="chain"),
    Route("estimated_torques", "trajectory_msgs/msg/JointTrajectory", "joint_torques", qos="chain"),
    # Fluid loads in base_link_frd. ``anchor``: wing whose plate centre the 3D arrow starts from
    # ('starboard' | 'port' | 'origin'), or None for time series only.
    Route("fluid_wrench/right", "geometry_msgs/msg/WrenchStamped", "fluid_wrench",
          {"name": "right", "anchor": "starboard"}),
    Route("fluid_wrench/left", "geometry_msgs/msg/WrenchStamped", "fluid_wrench",
          {"name": "left", "anchor": "port"}),
    Route("fluid_wrench/total", "geometry_msgs/msg/WrenchStamped", "fluid_wrench",
          {"name": "total", "anchor": None}),
    Route("joint_power", "trajectory_msgs/msg/JointTrajectory", "joint_power", qos="chain"),
    Route("power_summary", "sensor_msgs/msg/JointState", "power_summary"),
    Route("battery", "sensor_msgs/msg/BatteryState", "battery"),
    Route("odom", "nav_msgs/msg/Odometry", "odometry", qos="chain"),
    Route("mission_state", "diagnostic_msgs/msg/DiagnosticArray", "mission_state", qos="latched"),
    Route("mission_events", "diagnostic_msgs/msg/DiagnosticArray", "mission_events", qos="events"),
    Route("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray", "diagnostics", qos="diagnostics"),
)


def route_for(topic: str, routes=ROUTES) -> Route | None:
    """The route of ``topic`` (with or without a leading '/'), or None."""
    bare = topic.lstrip("/")
    for route in routes:
        if route.topic.lstrip("/") == bare:
            return route
    return None
