"""ROS 2 nodes: thin shells around :mod:`wing_model.physics`.

Importing this package fixes the ROS environment (loopback discovery, ament prefix)
before any node module imports rclpy.
"""

from wing_model.ros_env import ensure_ros_environment

ensure_ros_environment()
