# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Time for ``wing-model optimize <mission>`` to converge (goal: guillemot < 30 s on this machine).

Usage: .venv/bin/python benchmarks/bench_optimize.py [--mission guillemot] [--seeds 0 1 2] [--json]
Prints one line per seed; with --json the last line is one JSON object.
"""

from __future__ import annotations

import argparse
import json
import time

from wing_model.design.optimize import optimize_design
from wing_model.mission import load_mission
from wing_model.mission.energy import mission_constants


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--mission', default='guillemot')
    parser.add_argument('--seeds', type=int, nargs='+', default=[0, 1, 2])
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args()
    mission = load_mission(args.mission)
    constants = mission_constants(mission)
    runs = []
    for seed in args.seeds:
        start = time.perf_counter()
        result = optimize_design(mission, constants, seed=seed)
        wall = time.perf_counter() - start
        d = result.design.as_report(constants.vehicle.hull_diameter)
        runs.append(
            {
                'seed': seed,
                'wall_s': wall,
                'generations': result.generations,
                'designs_evaluated': result.evaluations,
                'converged': result.converged,
                'total_energy_J': result.energy.total_energy_J,
                'span_m': d['span_m'],
            }
        )
        print(
            f'seed {seed}: {wall:.2f} s, {result.generations} '
            f'generations, {result.evaluations} designs, '
            f'converged={result.converged}, energy '
            f'{result.energy.total_energy_J:.1f} J, span '
            f'{d["span_m"]:.3f} m'
        )
    worst = max(r['wall_s'] for r in runs)
    print(f'worst wall time {worst:.2f} s (goal < 30 s)')
    if args.json:
        print(
            json.dumps(
                {
                    'benchmark': 'optimize',
                    'mission': args.mission,
                    'worst_wall_s': worst,
                    'goal_s': 30.0,
                    'runs': runs,
                }
            )
        )
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
