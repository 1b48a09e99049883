# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Missions: YAML schema and loader (:mod:`.model`) and offline mission energy (:mod:`.energy`)."""

from wing_model.mission.model import (
    Gait,
    load_mission,
    Mission,
    parse_mission,
    Phase,
    shipped_missions,
)

__all__ = ['Gait', 'Mission', 'Phase', 'load_mission', 'parse_mission', 'shipped_missions']
