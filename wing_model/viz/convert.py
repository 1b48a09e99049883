# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Recorded bag -> Rerun view, through the same :class:`RunLogger` as the live bridge."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wing_model.errors import UserError
from wing_model.viz.geometry import WingGeometry
from wing_model.viz.logger import RunLogger
from wing_model.viz.topics import route_for, ROUTES

WINDOW_MESSAGES = 4000  # messages read before the batch of each topic is decoded and logged


@dataclass
class ConversionResult:
    messages: int  # messages logged
    skipped: int  # messages of other topics (not read) or of a routed topic with another type
    counts: dict
    send_calls: int = 0  # Rerun send_columns calls (chunks of time series)


def default_geometry() -> WingGeometry:
    """Geometry from the shipped guillemot defaults (config/guillemot.yaml)."""
    from wing_model.config import guillemot_defaults

    return WingGeometry.from_vehicle(guillemot_defaults().vehicle)


def _routed_messages(path: Path, topics: list[str]):
    """
    ``(topic, type, log ns, publish ns, bytes)`` of ``topics`` in file order.

    (per topic: the order recorded). Clean files are read through their MCAP summary without the
    log-time merge (a heap compare per message); files without a summary (truncated) through
    :mod:`wing_model.bag.reader`.
    """
    from mcap.reader import make_reader
    from wing_model.bag.reader import iter_messages, resolve_bag

    files, _ = resolve_bag(path)
    for file in files:
        with open(file, 'rb') as f:
            reader = make_reader(f)
            try:
                summary = reader.get_summary()
            except Exception:  # noqa: BLE001 - no readable summary: the tolerant reader below
                summary = None
            if summary is not None and summary.statistics is not None:
                for schema, channel, msg in reader.iter_messages(
                    topics=topics, log_time_order=False
                ):
                    yield (
                        channel.topic,
                        schema.name if schema else '',
                        msg.log_time,
                        msg.publish_time,
                        msg.data,
                    )
                continue
        yield from iter_messages(file, topics=topics)


def convert_bag(
    bag_path: str | Path,
    recording,
    geometry: WingGeometry | None = None,
    *,
    mesh_rate_hz: float = 30.0,
    force_scale: float = 0.02,
    flush_sim_s: float = 10.0,
    window: int = WINDOW_MESSAGES,
    browser=None,
) -> ConversionResult:
    """
    Log every routed message of the bag into ``recording`` (an open ``rr.RecordingStream``).

    Only routed topics are read. Messages are gathered per topic for ``window`` messages, then each
    topic's batch is decoded at once and logged (route-table order); the result does not depend on
    ``window`` or ``flush_sim_s`` (they only change the Rerun chunking). ``browser``: the stream
    of the light browser file (:mod:`wing_model.viz.browser`), written alongside when given.
    """
    from wing_model.bag.reader import bag_info

    path = Path(bag_path)
    if not path.exists():
        raise UserError(f'bag {str(path)!r}: no such file or directory')
    logger = RunLogger(
        recording,
        geometry or default_geometry(),
        mesh_rate_hz=mesh_rate_hz,
        force_scale=force_scale,
        routes=ROUTES,
        flush_sim_s=flush_sim_s,
        browser=browser,
    )
    recorded = bag_info(path).topics
    topics = [t for t in recorded if route_for(t, ROUTES) is not None]
    logged, skipped = 0, sum(info.count for name, info in recorded.items() if name not in topics)
    pending: dict[str, list[bytes]] = {}
    n = 0
    for topic, type_name, _log_ns, _pub_ns, data in _routed_messages(path, topics):
        if route_for(topic, ROUTES).type_name != type_name:
            skipped += 1
            continue
        pending.setdefault(topic, []).append(data)
        logged += 1
        n += 1
        if n >= window:
            logger.log_batches(pending)
            pending, n = {}, 0
    logger.log_batches(pending)
    logger.close()
    return ConversionResult(logged, skipped, dict(logger.counts), logger.buffer.calls)
