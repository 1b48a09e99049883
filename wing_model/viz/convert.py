"""Recorded bag -> Rerun view, through the same :class:`RunLogger` as the live bridge."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wing_model.errors import UserError
from wing_model.viz.geometry import WingGeometry
from wing_model.viz.logger import RunLogger
from wing_model.viz.topics import ROUTES, route_for


@dataclass
class ConversionResult:
    messages: int  # messages logged
    skipped: int  # messages of topics not in the table
    counts: dict


def default_geometry() -> WingGeometry:
    """Geometry from the shipped guillemot defaults (config/guillemot.yaml)."""
    from wing_model.config import guillemot_defaults

    return WingGeometry.from_vehicle(guillemot_defaults().vehicle)


def convert_bag(bag_path: str | Path, recording, geometry: WingGeometry | None = None, *,
                mesh_rate_hz: float = 30.0, force_scale: float = 0.02) -> ConversionResult:
    """Log every routed message of the bag into ``recording`` (an open ``rr.RecordingStream``)."""
    from wing_model.ros_env import ensure_ros_environment

    ensure_ros_environment()
    from wing_model.bag.reader import iter_messages, message_class

    path = Path(bag_path)
    if not path.exists():
        raise UserError(f"bag {str(path)!r}: no such file or directory")
    from rclpy.serialization import deserialize_message

    logger = RunLogger(recording, geometry or default_geometry(), mesh_rate_hz=mesh_rate_hz,
                       force_scale=force_scale, routes=ROUTES)
    classes: dict[str, type] = {}
    logged = skipped = 0
    for topic, type_name, _log_ns, _pub_ns, data in iter_messages(path):
        route = route_for(topic, ROUTES)
        if route is None or route.type_name != type_name:
            skipped += 1
            continue
        cls = classes.get(type_name) or classes.setdefault(type_name, message_class(type_name))
        logger.log_message(topic, deserialize_message(data, cls))
        logged += 1
    logger.close()
    return ConversionResult(logged, skipped, dict(logger.counts))
