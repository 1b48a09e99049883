# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Where the package's shared files (config/, launch_scripts/) live.

Works for a colcon/ament install (share/wing_model via the ament index), a pip wheel
install (<prefix>/share/wing_model) and an editable/source checkout (the repository).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
import sys

PACKAGE = 'wing_model'
_SOURCE_ROOT = Path(__file__).resolve().parent.parent


@cache
def share_dir() -> Path:
    """Directory holding ``config/`` and ``launch_scripts/`` for this installation."""
    # A source checkout wins so that edits to config/ take effect without reinstalling.
    if (_SOURCE_ROOT / 'package.xml').is_file() and (_SOURCE_ROOT / 'config').is_dir():
        return _SOURCE_ROOT
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory(PACKAGE))
    except Exception:  # noqa: BLE001 - ament index absent or package not registered
        pass
    candidate = Path(sys.prefix) / 'share' / PACKAGE
    if candidate.is_dir():
        return candidate
    return _SOURCE_ROOT


def config_dir() -> Path:
    return share_dir() / 'config'


def config_file(name: str) -> Path:
    """Path of ``config/<name>`` (name may include sub-directories such as ``missions/x.yaml``)."""
    return config_dir() / name
