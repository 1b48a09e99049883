# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
wing_model: multi-modal flapping-wing model and ROS 2 node graph.

The physics lives in :mod:`wing_model.physics` (numpy only, no ROS import); the
ROS 2 nodes in :mod:`wing_model.nodes` are thin shells around it.
"""

__version__ = '0.1.0'
