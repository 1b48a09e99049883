# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Shared helpers of the test_viz_* tests: a synthetic run written as a bag, the rerun CLI."""

from __future__ import annotations

from pathlib import Path
import subprocess

from wing_model.viz.sinks import rerun_executable
from wing_model.viz.topics import route_for


def write_bag(bag_dir: Path, messages) -> int:
    """
    Write ``(topic, msg)`` pairs as a rosbag2 MCAP bag (log time = message stamp).

    Return the count.
    """
    from rclpy.serialization import serialize_message
    from wing_model.bag.qos import profile_dict
    from wing_model.bag.writer import BagWriter

    writer = BagWriter(bag_dir)
    n = 0
    for i, (topic, msg) in enumerate(messages):
        route = route_for(topic)
        writer.add_topic(route.topic, route.type_name, [profile_dict()])
        stamp = getattr(getattr(msg, 'header', None), 'stamp', None)
        t = stamp.sec * 1_000_000_000 + stamp.nanosec if stamp is not None else i
        writer.write(route.topic, serialize_message(msg), t + i)
        n += 1
    writer.close()
    return n


def rrd_verify(path: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [rerun_executable(), 'rrd', 'verify', str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
