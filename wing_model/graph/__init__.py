# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The node graph as one declaration and one supervisor (no ROS import).

* :mod:`.topology`: every node once (module, parameter files, remaps, start order, readiness, the
  options that include it) and the process lists of ``wing-model launch`` and ``wing-model
  mission``;
* :mod:`.supervisor`: starts a process list, prefixes output, forwards signals, stops on the first
  failure;
* :mod:`.mission_run`: a ``wing-model mission`` run (its parameter files, the graph, the mission
  client).

Layering (docs/architecture.md): physics <- interfaces <- nodes <- graph <- cli. The graph may name
the nodes' modules; no node imports the graph.
"""
