"""Missions: YAML schema and loader (:mod:`.model`) and offline mission energy (:mod:`.energy`)."""

from wing_model.mission.model import Gait, Mission, Phase, load_mission, parse_mission, shipped_missions

__all__ = ["Gait", "Mission", "Phase", "load_mission", "parse_mission", "shipped_missions"]
