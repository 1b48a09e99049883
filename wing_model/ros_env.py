# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Environment fixes that must happen before ``import rclpy``.

* DDS must stay on loopback: ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless the user set it.
  That limits discovery, not binding: rmw_fastrtps's LOCALHOST mode still binds UDP sockets to
  0.0.0.0 and to every interface. So a LOCALHOST range (given or defaulted) with Fast DDS and no
  profile file of the user's becomes the shipped profile ``config/fastdds_loopback.xml`` (every
  socket on 127.0.0.1, unicast discovery of this host only) under ``SYSTEM_DEFAULT``, which tells
  rmw to take the transports from that profile. Same discovery, interoperable with plain LOCALHOST
  nodes. Any other range, another RMW or a profile file of the user's is left alone
  (docs/deployment.md). The profile goes into the variable the installed Fast DDS reads
  (:func:`profile_variable`): Fast DDS 2 (Jazzy) knows only ``FASTRTPS_DEFAULT_PROFILES_FILE``,
  Fast DDS 3 (Kilted) reads ``FASTDDS_DEFAULT_PROFILES_FILE`` and warns about the old name.
* The PyPI ROS wheels install message definitions under ``<venv>/share`` but set no
  ``AMENT_PREFIX_PATH``; add the interpreter prefix when it holds an ament index.
"""

from __future__ import annotations

import os
from pathlib import Path
import sys

RANGE = 'ROS_AUTOMATIC_DISCOVERY_RANGE'
PROFILE_VARIABLES = ('FASTDDS_DEFAULT_PROFILES_FILE', 'FASTRTPS_DEFAULT_PROFILES_FILE')
LOOPBACK_PROFILE = 'fastdds_loopback.xml'
FAST_DDS = ('', 'rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp')
#: distributions whose Fast DDS is 2.x (reads only FASTRTPS_DEFAULT_PROFILES_FILE)
FAST_DDS_2_DISTROS = ('humble', 'iron', 'jazzy')


def loopback_profile() -> Path:
    """Return the shipped Fast DDS profile that binds every socket to 127.0.0.1."""
    from wing_model.paths import config_file

    return config_file(LOOPBACK_PROFILE)


def profile_variable(environ: dict | None = None) -> str:
    """
    Return the variable the installed Fast DDS takes its profile file from.

    ``FASTRTPS_DEFAULT_PROFILES_FILE`` for Fast DDS 2 (the ``ros-fastrtps`` wheel, or a sourced
    Humble/Iron/Jazzy), else ``FASTDDS_DEFAULT_PROFILES_FILE`` (Fast DDS 3: Kilted on).
    """
    env = os.environ if environ is None else environ
    distro = env.get('ROS_DISTRO', '').strip().lower()
    if not distro:
        import importlib.metadata  # here: ~45 ms at every node's start-up otherwise

        try:
            importlib.metadata.version('ros-fastrtps')
            return PROFILE_VARIABLES[1]
        except importlib.metadata.PackageNotFoundError:
            return PROFILE_VARIABLES[0]
    return PROFILE_VARIABLES[1] if distro in FAST_DDS_2_DISTROS else PROFILE_VARIABLES[0]


def ensure_ros_environment(environ: dict | None = None) -> dict:
    """Apply the fixes to ``environ`` (default ``os.environ``) in place and return it."""
    env = os.environ if environ is None else environ
    env.setdefault(RANGE, 'LOCALHOST')
    if (
        env[RANGE] in ('', 'LOCALHOST')
        and env.get('RMW_IMPLEMENTATION', '') in FAST_DDS
        and not any(env.get(name) for name in PROFILE_VARIABLES)
    ):
        profile = loopback_profile()
        if profile.is_file():
            env[profile_variable(env)] = str(profile)
            env[RANGE] = 'SYSTEM_DEFAULT'
    prefix = sys.prefix
    if (Path(prefix) / 'share' / 'ament_index').is_dir():
        paths = [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
        if prefix not in paths:
            env['AMENT_PREFIX_PATH'] = os.pathsep.join([*paths, prefix])
    return env
