# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The short mission of the process tests.

One air and one water phase, 4 s simulated (8 chunks of 180 samples at 360 Hz under ``wing-model
mission``).
"""

from __future__ import annotations

from pathlib import Path
import textwrap

SHORT_MISSION_YAML = """\
mission:
  name: iso_test
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 2.0}
    - {name: swim, medium: water, speed: 1.5, duration: 2.0, depth: 1.0}
"""
SHORT_MISSION_CHUNKS = 8


def write_mission(
    directory: Path, text: str = SHORT_MISSION_YAML, name: str = 'mission.yaml'
) -> Path:
    """``text`` written to ``directory/name``; the path (what ``wing-model mission`` is given)."""
    path = Path(directory) / name
    path.write_text(text)
    return path


def mission_from_text(directory: Path, body: str, defaults=None):
    """
    Return the mission of the YAML text ``body`` (dedented).

    The text is written to ``directory/m.yaml`` and loaded with ``defaults`` (a
    :class:`wing_model.config` constants object; None: the guillemot defaults).
    """
    from wing_model.mission.model import load_mission

    path = write_mission(directory, textwrap.dedent(body), 'm.yaml')
    return load_mission(path) if defaults is None else load_mission(path, defaults=defaults)
