# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Time on the graph: integer nanoseconds of simulated time, and the ROS stamp form (no ROS import).

Every stamp and ``time_from_start`` on the graph is an integer number of nanoseconds; a message
holds it as ``builtin_interfaces`` ``sec`` (int32) and ``nanosec`` (uint32, 0 <= nanosec < 1e9).
Sample *i* of a stream at ``sample_rate`` Hz is at :func:`seconds_to_ns` ``(i / sample_rate)``
(docs/interfaces.md).
"""

from __future__ import annotations

import numpy as np

#: Nanoseconds per second (an int: ``x / NS_PER_S`` and ``x * NS_PER_S`` keep float results
#: bit-identical).
NS_PER_S = 1_000_000_000


def seconds_to_ns(t):
    """
    Seconds -> the nearest integer nanosecond (half to even, as ``round``).

    An int for a number, an int64 array for an array.
    """
    if np.ndim(t) == 0:
        return int(round(float(t) * NS_PER_S))
    return np.rint(np.asarray(t, dtype=float) * NS_PER_S).astype(np.int64)


def split_ns(ns: int) -> tuple[int, int]:
    """``(sec, nanosec)`` of a time or duration in ns (nanosec in [0, 1e9), sec rounded down)."""
    ns = int(ns)
    return ns // NS_PER_S, ns % NS_PER_S


def stamp_ns(stamp) -> int:
    """
    Nanoseconds of a builtin_interfaces Time or Duration.

    (anything with ``sec`` and ``nanosec``).
    """
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)
