# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Detect lost, missed or out-of-order messages while recording (ROS-free).

Checks per topic, per publisher (DDS writer gid):

* Publication sequence numbers (1 for a writer's first message): a jump of n > 1 between two
  recorded messages means n - 1 messages the publisher sent never reached the recorder (``lost``);
  a first recorded message with sequence s > 1 means the s - 1 messages before it were sent before
  the recorder matched the publisher (``missed before its first``: a topic discovered late, or a
  recorder started beside a running graph after the transient-local history moved on). Together
  they are the topic's gap count.
* For types whose first field is a ``std_msgs/Header`` or ``builtin_interfaces/Time`` (stamp read
  straight from the CDR bytes, no deserialization): stamps going backwards, and steps larger than
  ``gap_factor``
  times the median step of that topic. A late start is also placed in stamps: the publisher's first
  message lay about (missed x median step) before the first recorded stamp, i.e. at the graph's
  start (the generator's chunk 0). Where no sequence numbers arrive (an RMW without them), a
  stamped topic whose first recorded stamp lies more than ``gap_factor`` median steps after the
  earliest first stamp of the recording's other topics (on the same time base: simulated time or
  wall clock) counts the steps in between as missed before its first.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import struct

import numpy as np

#: Stamps below this (about 3 years in ns) are simulated time from 0; above, wall clock since the
#: epoch.
_WALL_CLOCK_NS = 10**17


def cdr_stamp_ns(data: bytes) -> int | None:
    """Stamp (ns) of a CDR message whose first field is a Time/Header; None if too short."""
    if len(data) < 12:
        return None
    fmt = '<iI' if data[1] & 1 else '>iI'  # encapsulation id 0x0001 = CDR little endian
    sec, nsec = struct.unpack_from(fmt, data, 4)
    return sec * 1_000_000_000 + nsec


@dataclass
class _Publisher:
    """One writer of a topic, as seen by the recorder."""

    last_seq: int | None = None
    missed: int = 0  # sent before its first recorded message (its first sequence number - 1)
    first_stamp: int | None = None
    last_stamp: int | None = None


@dataclass
class _TopicGaps:
    stamped: bool
    publishers: dict = field(default_factory=dict)  # gid bytes -> _Publisher
    lost: int = 0  # sequence jumps between recorded messages
    missed: int = 0  # before each publisher's first recorded message
    backwards: int = 0
    steps: list = field(default_factory=list)
    sequenced: bool = False  # any message carried a publication sequence number


class GapTracker:
    """
    Per-topic gap book-keeping.

    ``gap_factor`` is dimensionless (multiples of the median step).
    """

    def __init__(self, gap_factor: float = 5.0):
        self.gap_factor = float(gap_factor)
        self.topics: dict[str, _TopicGaps] = {}
        self._notices: list[str] = []

    def add_topic(self, topic: str, stamped: bool) -> None:
        self.topics.setdefault(topic, _TopicGaps(stamped))

    def on_message(self, topic: str, data: bytes, publisher: bytes, sequence: int | None) -> None:
        """Account one received message (``sequence``: DDS publication sequence number or None)."""
        t = self.topics[topic]
        key = bytes(publisher)
        pub = t.publishers.get(key)
        if pub is None:
            pub = t.publishers[key] = _Publisher()
        if sequence is not None and sequence > 0:
            t.sequenced = True
            last = pub.last_seq
            if last is None:
                if sequence > 1:
                    pub.missed = sequence - 1
                    t.missed += sequence - 1
                    self._notices.append(
                        f'{topic}: the first message recorded from a publisher is its '
                        f'number {sequence}: {sequence - 1} sent before the recorder matched it'
                    )
                pub.last_seq = sequence
            elif sequence > last:
                if sequence > last + 1:
                    t.lost += sequence - last - 1
                pub.last_seq = sequence
        if t.stamped:
            stamp = cdr_stamp_ns(data)
            if stamp is not None:
                if pub.last_stamp is None:
                    pub.first_stamp = stamp
                elif stamp < pub.last_stamp:
                    t.backwards += 1
                else:
                    t.steps.append(stamp - pub.last_stamp)
                pub.last_stamp = stamp

    def pop_notices(self) -> list[str]:
        """Lines about late starts found since the last call (for a live log)."""
        out, self._notices = self._notices, []
        return out

    # ------------------------------------------------------------------ evaluation
    def median_step(self, topic: str) -> float | None:
        """Median positive stamp step (ns) of a stamped topic; None with fewer than 3 steps."""
        steps = np.asarray(self.topics[topic].steps, dtype=np.int64)
        positive = steps[steps > 0]
        return float(np.median(positive)) if positive.size >= 3 else None

    def stamp_gaps(self, topic: str) -> int:
        """Return the number of stamp steps larger than gap_factor x median positive step."""
        median = self.median_step(topic)
        if median is None:
            return 0
        steps = np.asarray(self.topics[topic].steps, dtype=np.int64)
        return int(np.count_nonzero(steps > self.gap_factor * median))

    def _first_stamp(self, t: _TopicGaps) -> int | None:
        stamps = [p.first_stamp for p in t.publishers.values() if p.first_stamp is not None]
        return min(stamps) if stamps else None

    def _start_estimate(self, name: str) -> int | None:
        """
        Where the topic's first message (of any publisher) lay in stamps.

        First recorded stamp minus the missed messages times the median step (ns); None for an
        unstamped topic or too few steps.
        """
        t = self.topics[name]
        median = self.median_step(name) if t.stamped else None
        if median is None:
            return None
        starts = [
            p.first_stamp - p.missed * median
            for p in t.publishers.values()
            if p.first_stamp is not None
        ]
        if not starts:
            return None
        start = int(round(min(starts)))
        return (
            max(0, start) if self._first_stamp(t) >= 0 else start
        )  # an irregular topic: not before 0

    def _missed_by_stamps(self) -> dict[str, tuple[int, int, int]]:
        """
        Return the topics without sequence numbers that started late.

        Late against the recording's earliest start on the same time base: ``{topic: (about how
        many missed, reference start ns, first stamp ns)}``.
        """
        starts = {n: s for n in self.topics if (s := self._start_estimate(n)) is not None}
        out = {}
        for name, t in self.topics.items():
            if t.sequenced or name not in starts:
                continue
            first, median = self._first_stamp(t), self.median_step(name)
            wall = first >= _WALL_CLOCK_NS
            same_base = [
                s for n, s in starts.items() if n != name and (s >= _WALL_CLOCK_NS) == wall
            ]
            if not same_base:
                continue
            reference = min(same_base)
            if first - reference > self.gap_factor * median:
                out[name] = (int(round((first - reference) / median)), reference, first)
        return out

    def missed(self, topic: str) -> int:
        """
        Messages of ``topic`` sent before its first recorded one.

        (sequence numbers; else stamps).
        """
        t = self.topics[topic]
        if t.sequenced:
            return t.missed
        return self._missed_by_stamps().get(topic, (0, 0, 0))[0]

    def report(self) -> dict[str, str]:
        """One line per topic that has a detected problem."""
        by_stamps = self._missed_by_stamps()
        out = {}
        for name, t in self.topics.items():
            parts = []
            first = self._first_stamp(t)
            if t.missed:
                where = ''
                start = self._start_estimate(name)
                if start is not None and first is not None:
                    where = (
                        f' (stamps from about {start / 1e9:.3f} s; recorded from '
                        f'{first / 1e9:.3f} s)'
                    )
                parts.append(f'{t.missed} missed before its first recorded message{where}')
            elif name in by_stamps:
                n, reference, first = by_stamps[name]
                parts.append(
                    f'about {n} missed before its first recorded message (recorded from '
                    f"{first / 1e9:.3f} s; the recording's first topic from "
                    f'{reference / 1e9:.3f} s)'
                )
            if t.lost:
                parts.append(f'{t.lost} lost (publisher sequence gaps)')
            if t.backwards:
                parts.append(f'{t.backwards} stamps went backwards')
            if n := self.stamp_gaps(name) if t.stamped else 0:
                parts.append(f'{n} stamp gaps > {self.gap_factor:g}x median period')
            if parts:
                out[name] = '; '.join(parts)
        return out

    def custom_data(self) -> dict[str, str]:
        """
        Return the totals for the custom data of ``metadata.yaml`` (strings, as rosbag2 requires).

        ``lost_messages`` counts every message known not to be in the bag (sequence gaps and those
        sent before each topic's first recorded one); ``missed_at_start`` the latter alone.
        """
        missed = sum(self.missed(n) for n in self.topics)
        lost = sum(t.lost for t in self.topics.values()) + missed
        back = sum(t.backwards for t in self.topics.values())
        gaps = sum(self.stamp_gaps(n) for n, t in self.topics.items() if t.stamped)
        report = self.report()
        return {
            'wing_model.lost_messages': str(lost),
            'wing_model.missed_at_start': str(missed),
            'wing_model.stamps_backwards': str(back),
            'wing_model.stamp_gaps': str(gaps),
            'wing_model.gap_report': '; '.join(f'{k}: {v}' for k, v in sorted(report.items()))
            or 'none',
        }
