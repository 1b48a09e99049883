"""ROS 2 launch file for full ROS 2 installs: ``ros2 launch wing_model wing_model.launch.py``.

Starts the same three nodes with the same parameter files as ``wing-model launch``. Arguments:
``params:=FILE`` (extra parameter file), ``duration:=SIM_SECONDS``, ``speed:=FACTOR`` (0 = max),
``namespace:=NS``. Importing this file without the ``launch`` / ``launch_ros`` packages (pip installs)
breaks nothing: only :func:`generate_launch_description` needs them.
"""

from __future__ import annotations

try:
    from launch import LaunchDescription
    from launch.actions import DeclareLaunchArgument, EmitEvent, RegisterEventHandler
    from launch.event_handlers import OnProcessExit
    from launch.events import Shutdown
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node
except ImportError:  # pip install without the launch system: use launch_scripts/run_graph.py
    LaunchDescription = None

NODES = ("power_monitor", "force_estimator", "kinematics_generator")


def generate_launch_description():
    if LaunchDescription is None:
        raise RuntimeError("the ROS 2 'launch' and 'launch_ros' packages are not installed: "
                           "use `wing-model launch` or launch_scripts/run_graph.py instead")
    from wing_model.paths import config_file

    files = [str(config_file("guillemot.yaml")), str(config_file("graph.yaml"))]
    args = [
        DeclareLaunchArgument("params", default_value=files[1], description="extra parameter file"),
        DeclareLaunchArgument("duration", default_value="0.0", description="simulated seconds, 0 = forever"),
        DeclareLaunchArgument("speed", default_value="1.0", description="speed factor, 0 = as fast as possible"),
        DeclareLaunchArgument("namespace", default_value="", description="namespace of the whole graph"),
    ]
    nodes = []
    for name in NODES:
        params = [*files, LaunchConfiguration("params")]
        if name == "kinematics_generator":
            params.append({"duration": LaunchConfiguration("duration"),
                           "speed_factor": LaunchConfiguration("speed")})
        nodes.append(Node(package="wing_model", executable=name, name=name, output="screen",
                          namespace=LaunchConfiguration("namespace"), parameters=params))
    # the generator exits 0 once its duration is done: end the launch then
    stop = RegisterEventHandler(OnProcessExit(target_action=nodes[-1], on_exit=[EmitEvent(event=Shutdown())]))
    return LaunchDescription([*args, *nodes, stop])
