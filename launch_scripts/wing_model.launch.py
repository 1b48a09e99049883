# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
ROS 2 launch file for full ROS 2 installs.

``ros2 launch wing_model wing_model.launch.py [ARG:=VALUE ...]``.

Starts the nodes of ``wing-model launch`` (without ``--mock-hardware``) as the topology declares
them (:data:`wing_model.graph.topology.GRAPH`: start order, parameter files, remaps).

Launch arguments:

* ``params:=FILE``: an extra ROS 2 parameter file, applied to every node after its own files
  (default: the shipped ``graph.yaml`` again, i.e. nothing extra).
* ``duration:=SIM_SECONDS``: simulated seconds the generator produces, then the launch ends; ``0``
  (the default) = forever. ``30`` and ``30.0`` are the same (converted to a float before it reaches
  the node).
* ``speed:=FACTOR``: simulated seconds per wall second, 0.1 to 1e6, or ``0`` / ``max`` = as fast as
  possible; default 1.
* ``namespace:=NS``: the namespace of the whole graph (default none).

The launch ends cleanly when the topology's ``ends_run`` node (the generator, after its duration)
exits 0; any node that exits non-zero while the launch is not being stopped ends it with an error
(non-zero exit of ``ros2 launch``), not a clean shutdown. The argument conversion and that decision
are :mod:`wing_model.graph.launch_arguments` (tested without the launch packages). Importing this
file without ``launch`` / ``launch_ros`` (pip installs) breaks nothing: only
:func:`generate_launch_description` needs them.
"""

from __future__ import annotations

import functools

try:
    from launch import LaunchDescription
    from launch.actions import (
        DeclareLaunchArgument,
        EmitEvent,
        OpaqueFunction,
        RegisterEventHandler,
    )
    from launch.event_handlers import OnProcessExit
    from launch.events import Shutdown
    from launch.substitutions import LaunchConfiguration
    from launch_ros.actions import Node
except ImportError:  # pip install without the launch system: use launch_scripts/run_graph.py
    LaunchDescription = None

ARGUMENTS = ('params', 'duration', 'speed', 'namespace')


def generate_launch_description():
    if LaunchDescription is None:
        raise RuntimeError(
            "the ROS 2 'launch' and 'launch_ros' packages are not installed: "
            'use `wing-model launch` or launch_scripts/run_graph.py instead'
        )
    from wing_model.graph.topology import shared_files

    args = [
        DeclareLaunchArgument(
            'params', default_value=str(shared_files()[-1]), description='extra parameter file'
        ),
        DeclareLaunchArgument(
            'duration', default_value='0', description='simulated seconds, 0 = forever'
        ),
        DeclareLaunchArgument(
            'speed', default_value='1', description='speed factor, 0 or max = as fast as possible'
        ),
        DeclareLaunchArgument(
            'namespace', default_value='', description='namespace of the whole graph'
        ),
    ]
    return LaunchDescription([*args, OpaqueFunction(function=graph_actions)])


def graph_actions(context):
    """
    Return the nodes and their exit handlers, with the launch arguments' values.

    (known only at launch time).
    """
    from wing_model.graph.launch_arguments import generator_parameters
    from wing_model.graph.topology import GENERATOR, GRAPH, Options, params_files

    values = {name: LaunchConfiguration(name).perform(context) for name in ARGUMENTS}
    generator = generator_parameters(
        values['duration'], values['speed']
    )  # ValueError: one line, launch fails
    actions = []
    for spec in GRAPH.select(Options()):
        params = [str(f) for f in params_files(spec)] + [values['params']]
        if spec.name == GENERATOR:
            params.append(generator)
        node = Node(
            package='wing_model',
            executable=spec.module,
            name=spec.name,
            output='screen',
            namespace=values['namespace'],
            parameters=params,
            remappings=list(spec.remaps.items()),
        )
        actions.append(node)
        actions.append(
            RegisterEventHandler(
                OnProcessExit(
                    target_action=node,
                    on_exit=functools.partial(on_node_exit, spec.name, spec.ends_run),
                )
            )
        )
    return actions


def on_node_exit(name: str, ends_run: bool, event, context):
    """
    End the launch: cleanly when the run-ending node is done.

    With an error when a node failed.
    """
    from wing_model.graph.launch_arguments import exit_decision

    what, why = exit_decision(
        name, event.returncode, ends_run, bool(getattr(context, 'is_shutdown', False))
    )
    if what == 'fail':  # an exception in a handler makes `ros2 launch` exit non-zero
        raise RuntimeError(why)
    if what == 'shutdown':
        return [EmitEvent(event=Shutdown(reason=why))]
    return None
