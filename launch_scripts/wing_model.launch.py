"""ROS 2 launch file for full ROS 2 installs: ``ros2 launch wing_model wing_model.launch.py``.

Starts the nodes of ``wing-model launch`` (without ``--mock-hardware``) as the topology declares them
(:data:`wing_model.graph.topology.GRAPH`: start order, parameter files, remaps), each with
``params:=FILE`` after its files, the generator also with ``duration:=SIM_SECONDS`` and ``speed:=FACTOR``
(0 = max); ``namespace:=NS`` for the whole graph. The launch ends when the topology's ``ends_run`` node
(the generator, after its duration) exits. Importing this file without the ``launch`` / ``launch_ros``
packages (pip installs) breaks nothing: only :func:`generate_launch_description` needs them.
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


def generate_launch_description():
    if LaunchDescription is None:
        raise RuntimeError("the ROS 2 'launch' and 'launch_ros' packages are not installed: "
                           "use `wing-model launch` or launch_scripts/run_graph.py instead")
    from wing_model.graph.topology import GENERATOR, GRAPH, Options, params_files, shared_files

    args = [
        DeclareLaunchArgument("params", default_value=str(shared_files()[-1]), description="extra parameter file"),
        DeclareLaunchArgument("duration", default_value="0.0", description="simulated seconds, 0 = forever"),
        DeclareLaunchArgument("speed", default_value="1.0", description="speed factor, 0 = as fast as possible"),
        DeclareLaunchArgument("namespace", default_value="", description="namespace of the whole graph"),
    ]
    nodes, ends = [], None
    for spec in GRAPH.select(Options()):
        params = [str(f) for f in params_files(spec)] + [LaunchConfiguration("params")]
        if spec.name == GENERATOR:
            params.append({"duration": LaunchConfiguration("duration"), "speed_factor": LaunchConfiguration("speed")})
        node = Node(package="wing_model", executable=spec.module, name=spec.name, output="screen",
                    namespace=LaunchConfiguration("namespace"), parameters=params,
                    remappings=list(spec.remaps.items()))
        nodes.append(node)
        if spec.ends_run:
            ends = node
    # the generator exits 0 once its duration is done: end the launch then
    stop = RegisterEventHandler(OnProcessExit(target_action=ends, on_exit=[EmitEvent(event=Shutdown())]))
    return LaunchDescription([*args, *nodes, stop])
