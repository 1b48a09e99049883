"""Environment fixes that must happen before ``import rclpy``.

* DDS must stay on loopback: ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless the user set it.
* The PyPI ROS wheels install message definitions under ``<venv>/share`` but set no
  ``AMENT_PREFIX_PATH``; add the interpreter prefix when it holds an ament index.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


def ensure_ros_environment(environ: dict | None = None) -> dict:
    """Apply the fixes to ``environ`` (default ``os.environ``) in place and return it."""
    env = os.environ if environ is None else environ
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    prefix = sys.prefix
    if (Path(prefix) / "share" / "ament_index").is_dir():
        paths = [p for p in env.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
        if prefix not in paths:
            env["AMENT_PREFIX_PATH"] = os.pathsep.join([*paths, prefix])
    return env
