# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The parameter files each node reads by default, by file name in config/ (no ROS import).

One table for both ways a node starts: in a graph (:mod:`wing_model.graph.topology` builds every
process's ``--params-file`` list from it, then adds the command's and the user's files) and alone
(``ros2 run wing_model <node>`` with no ``--params-file``: :func:`wing_model.nodes.runner.run_node`
passes these files from the installed share directory, :func:`wing_model.paths.config_file`).
"""

from __future__ import annotations

from wing_model.interfaces.topics import NODES

#: The shared model configuration every model node reads first, in order (later files win).
SHARED = ('guillemot.yaml', 'graph.yaml')
#: A node's own files, read after the shared ones.
OWN = {
    'mock_actuator': ('mock_actuator.yaml',),
    'mission_planner': ('mission_planner.yaml',),
}
#: Nodes that read no model configuration (only the user's files): the recorder.
WITHOUT_MODEL_CONFIG = frozenset({'recorder'})


def reads_model_config(node: str) -> bool:
    """Tell whether ``node`` (one of :data:`~wing_model.interfaces.topics.NODES`) reads SHARED."""
    return node not in WITHOUT_MODEL_CONFIG


def default_files(node: str) -> tuple[str, ...]:
    """
    Return the config/ file names ``node`` reads when nothing else is given, in order.

    Raises KeyError for a name that is not one of the graph's nodes.
    """
    if node not in NODES:
        raise KeyError(f'no node {node!r} (known: {", ".join(NODES)})')
    if not reads_model_config(node):
        return ()
    return SHARED + OWN.get(node, ())
