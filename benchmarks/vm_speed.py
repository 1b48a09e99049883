#!/usr/bin/env python3
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
How fast this machine runs plain Python now: the best of 3 runs of a fixed 2,000,000-step loop.

The shared 2-core VM runs the same code at speeds up to ~2x apart from hour to hour, so the graph
benchmarks' figures of different hours compare only through this figure (or an A/B in one run).
Session 13 saw 233-246 ms in a fast phase and 286 ms in a slow one. ``--json`` makes the last line
``{"loop_ms": ...}``. Example: python benchmarks/vm_speed.py
"""

from __future__ import annotations

import argparse
import json
import time

STEPS = 2_000_000


def loop_seconds() -> float:
    """Wall seconds of one run of the fixed loop (integer arithmetic, no allocation)."""
    start = time.perf_counter()
    total = 0
    for i in range(STEPS):
        total += i * i % 7
    return time.perf_counter() - start


def loop_ms(runs: int = 3) -> float:
    """Return the best of ``runs`` runs of the loop, ms (the benchmarks' ``vm_loop_ms``)."""
    return 1e3 * min(loop_seconds() for _ in range(runs))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument(
        '--json', action='store_true', help='print one JSON object as the last line'
    )
    args = parser.parse_args(argv)
    best_ms = loop_ms()
    print(f'fixed Python loop: {best_ms:.0f} ms (best of 3)')
    if args.json:
        print(json.dumps({'loop_ms': round(best_ms, 1)}))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
