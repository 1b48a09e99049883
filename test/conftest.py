"""Shared test set-up: loopback-only DDS and one ROS_DOMAIN_ID per test process."""

from __future__ import annotations

import os

from wing_model.ros_env import ensure_ros_environment

ensure_ros_environment()
# One domain per pytest process so parallel runs cannot cross-talk (ids 1..100 are valid).
os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
