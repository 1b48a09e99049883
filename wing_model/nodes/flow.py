# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The flow condition (medium, forward speed) over simulated time, from ``odom`` messages.

The force estimator and the power monitor pair every chunk with the same odometry by one rule: the
latest ``odom`` stamped at or before the chunk; with ``wait`` they also hold the chunk until an
``odom`` stamped at or after it has arrived, so the pairing never depends on arrival order.
"""

from __future__ import annotations

import bisect


def medium_of(altitude: float) -> str:
    """'water' below the surface (odom z < 0), else 'air'."""
    return 'water' if altitude < 0.0 else 'air'


class FlowTimeline:
    """Odometry stamps (ns, sorted) with their (medium, forward speed m/s)."""

    def __init__(self, wait: bool):
        self.wait = wait
        self._stamps: list[int] = []
        self._flow: list[tuple[str, float]] = []

    def add(self, stamp: int, medium: str, speed: float) -> None:
        i = bisect.bisect_right(self._stamps, stamp)
        self._stamps.insert(i, stamp)
        self._flow.insert(i, (medium, float(speed)))

    @property
    def empty(self) -> bool:
        return not self._stamps

    def at(self, stamp: int) -> tuple[str, float] | None:
        """
        (medium, speed) for a chunk stamped ``stamp`` ns.

        None = keep waiting (or nothing known yet).
        """
        if not self._stamps or (self.wait and self._stamps[-1] < stamp):
            return None
        i = bisect.bisect_right(self._stamps, stamp) - 1
        flow = self._flow[max(i, 0)]
        if i > 0:  # odometry older than the chunk is no longer needed (keep the one in use)
            del self._stamps[:i], self._flow[:i]
        return flow
