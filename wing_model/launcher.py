# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Compatibility names: the supervisor is :mod:`wing_model.graph.supervisor`.

The node list :mod:`wing_model.graph.topology`. New code imports those; nothing is defined here.

``Launcher`` = :class:`~wing_model.graph.supervisor.Supervisor`, ``NodeSpec`` =
:class:`~wing_model.graph.supervisor.ProcessSpec` (one process; the topology's ``NodeSpec`` is one
node of the graph). No ROS import.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from wing_model.graph.supervisor import describe_exit, STARTUP_WAIT, stop_when_exited
from wing_model.graph.supervisor import ProcessSpec as NodeSpec
from wing_model.graph.supervisor import Supervisor as Launcher
from wing_model.graph.topology import launch_specs, shared_files

__all__ = [
    'STARTUP_WAIT',
    'Launcher',
    'NodeSpec',
    'default_params_files',
    'describe_exit',
    'graph_specs',
    'stop_when_exited',
]


def graph_specs(
    params_files: Sequence[Path | str],
    generator_overrides: dict | None = None,
    mock_hardware: bool = False,
) -> list[NodeSpec]:
    """
    ``wing-model launch``'s processes with ``params_files`` in place of the shared config files.

    (:func:`wing_model.graph.topology.launch_specs`).
    """
    return launch_specs((), generator_overrides, mock_hardware=mock_hardware, shared=params_files)


def default_params_files() -> list[Path]:
    """Return the shared config files (:func:`wing_model.graph.topology.shared_files`)."""
    return shared_files()
