"""Detect lost or out-of-order messages while recording (ROS-free).

Two independent checks per topic:

* DDS publication sequence numbers per publisher (gid): a jump of n > 1 means n - 1 messages the
  publisher sent never reached the recorder.
* For types whose first field is a ``std_msgs/Header`` or ``builtin_interfaces/Time`` (stamp read
  straight from the CDR bytes, no deserialization): stamps going backwards, and steps larger than
  ``gap_factor`` times the median step of that topic.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, field

import numpy as np


def cdr_stamp_ns(data: bytes) -> int | None:
    """Stamp (ns) of a CDR message whose first field is a Time/Header; None if too short."""
    if len(data) < 12:
        return None
    fmt = "<iI" if data[1] & 1 else ">iI"  # encapsulation id 0x0001 = CDR little endian
    sec, nsec = struct.unpack_from(fmt, data, 4)
    return sec * 1_000_000_000 + nsec


@dataclass
class _TopicGaps:
    stamped: bool
    last_seq: dict = field(default_factory=dict)
    lost: int = 0
    backwards: int = 0
    steps: list = field(default_factory=list)
    last_stamp: int | None = None


class GapTracker:
    """Per-topic gap book-keeping; ``gap_factor`` is dimensionless (multiples of the median step)."""

    def __init__(self, gap_factor: float = 5.0):
        self.gap_factor = float(gap_factor)
        self.topics: dict[str, _TopicGaps] = {}

    def add_topic(self, topic: str, stamped: bool) -> None:
        self.topics.setdefault(topic, _TopicGaps(stamped))

    def on_message(self, topic: str, data: bytes, publisher: bytes, sequence: int | None) -> None:
        """Account one received message (``sequence``: DDS publication sequence number or None)."""
        t = self.topics[topic]
        if sequence is not None and sequence > 0:
            key = bytes(publisher)
            last = t.last_seq.get(key)
            if last is not None and sequence > last + 1:
                t.lost += sequence - last - 1
            t.last_seq[key] = sequence
        if t.stamped:
            stamp = cdr_stamp_ns(data)
            if stamp is not None:
                if t.last_stamp is not None:
                    if stamp < t.last_stamp:
                        t.backwards += 1
                    else:
                        t.steps.append(stamp - t.last_stamp)
                t.last_stamp = stamp

    def stamp_gaps(self, topic: str) -> int:
        """Number of stamp steps larger than gap_factor x median positive step."""
        steps = np.asarray(self.topics[topic].steps, dtype=np.int64)
        positive = steps[steps > 0]
        if positive.size < 3:
            return 0
        return int(np.count_nonzero(steps > self.gap_factor * np.median(positive)))

    def report(self) -> dict[str, str]:
        """One line per topic that has a detected problem."""
        out = {}
        for name, t in self.topics.items():
            parts = []
            if t.lost:
                parts.append(f"{t.lost} lost (publisher sequence gaps)")
            if t.backwards:
                parts.append(f"{t.backwards} stamps went backwards")
            if n := self.stamp_gaps(name) if t.stamped else 0:
                parts.append(f"{n} stamp gaps > {self.gap_factor:g}x median period")
            if parts:
                out[name] = "; ".join(parts)
        return out

    def custom_data(self) -> dict[str, str]:
        """Totals for ``metadata.yaml`` custom_data (string values, as rosbag2 requires)."""
        lost = sum(t.lost for t in self.topics.values())
        back = sum(t.backwards for t in self.topics.values())
        gaps = sum(self.stamp_gaps(n) for n, t in self.topics.items() if t.stamped)
        report = self.report()
        return {
            "wing_model.lost_messages": str(lost),
            "wing_model.stamps_backwards": str(back),
            "wing_model.stamp_gaps": str(gaps),
            "wing_model.gap_report": "; ".join(f"{k}: {v}" for k, v in sorted(report.items())) or "none",
        }
