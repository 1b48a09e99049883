# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The graph's contract without ROS.

Topics, QoS profiles, message codecs, validation, parameter files.

Layering (docs/architecture.md): physics <- interfaces <- nodes <- graph <- cli. Nothing here
imports rclpy or a message package at import time, so the offline tools, the bag and viz code and
the tests can use every rule without a ROS environment.
"""
