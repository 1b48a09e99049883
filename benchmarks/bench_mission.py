# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
End-to-end wall time of `wing-model mission <mission> --speed max` (goal for guillemot: < 60 s).

Runs the CLI as a subprocess (the whole graph, every node its own process), reads the mission
report and compares each phase's energy with the offline `mission_energy`. Prints the figures; with
--json the last line is one JSON object.

    .venv/bin/python benchmarks/bench_mission.py [--mission guillemot] [--record] [--rerun]
    [--json]

Without --record this is the command a user types, ``wing-model mission <mission> --speed max``,
plus one parameter file that gives the planner a ``report_path`` (no recorder runs; until session
13 a recorder of the small mission_* topics ran to land the report, ~1.6 CPU s of a guillemot
run); --record records the whole bag as ``make demo`` does and reads the report from it; --rerun
also writes a Rerun recording. The load average (1 min) before and after the run is printed:
other processes on this 2-core machine slow the graph down; so is ``vm_loop_ms``, the machine's own
speed just before and after (``vm_speed.py``'s loop, best of 2, ms), since the shared VM runs the
same code up to 2x apart from minute to minute.

JSON (issue 15 contract, the names are kept): ``wall_s`` (the whole CLI), ``simulated_s``,
``energy_rel_error`` (|graph total / offline ``mission-energy`` total - 1|; the worst phase is
``worst_phase_energy_rel_error``) and ``cpu_s_per_sim_s``: per node name, CPU seconds (user +
system) of that node's process per simulated second, start-up included, sampled from
``/proc/<pid>/stat`` every 0.1 s (node processes found as the CLI's children, ``proc_cpu.py``). The
sampling misses what a node spends after the last sample before it exits (its teardown, at most one
interval), so the figures are a little low; ``cpu_s`` (all processes, from the kernel's accounting
of waited-for children) has no such gap.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import resource
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from proc_cpu import per_sim_second, run_sampled  # noqa: E402
from vm_speed import loop_ms  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--mission', default='guillemot')
    parser.add_argument(
        '--record', action='store_true', help='also record the MCAP bag (as make demo does)'
    )
    parser.add_argument('--rerun', action='store_true', help='also write a Rerun recording (.rrd)')
    parser.add_argument('--mock-hardware', action='store_true', help='also run mock_actuator')
    parser.add_argument(
        '--samples-per-message',
        type=int,
        default=None,
        help="override the mission command's chunk size (through a --params file)",
    )
    parser.add_argument(
        '--window', type=int, default=None, help='override max_chunks_in_flight (same way)'
    )
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args()

    from wing_model.config import guillemot_defaults
    from wing_model.mission.energy import mission_constants, mission_energy
    from wing_model.mission.model import load_mission

    mission = load_mission(args.mission)
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / 'run'
        cmd = [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'mission',
            args.mission,
            '--speed',
            'max',
        ]
        if args.record:
            cmd += ['--record', str(run_dir)]
            report_file = run_dir / 'mission_report.json'
            params = ''
        else:  # the goal's command as a user types it: no recorder, the planner writes the report
            report_file = Path(tmp) / 'mission_report.json'
            params = (
                '/**/mission_planner:\n  ros__parameters:\n'
                f'    report_path: {json.dumps(str(report_file))}\n'
            )
        generator = {
            'samples_per_message': args.samples_per_message,
            'max_chunks_in_flight': args.window,
        }
        if any(v is not None for v in generator.values()):
            params += '/**/kinematics_generator:\n  ros__parameters:\n' + ''.join(
                f'    {k}: {v}\n' for k, v in generator.items() if v is not None
            )
        if params:
            (Path(tmp) / 'bench.yaml').write_text(params)
            cmd += ['--params', str(Path(tmp) / 'bench.yaml')]
        if args.rerun:
            cmd += ['--rerun', str(Path(tmp) / 'run.rrd')]
        if args.mock_hardware:
            cmd += ['--mock-hardware']
        vm_before = loop_ms(2)
        load_before = os.getloadavg()[0]
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        result, node_cpu, wall = run_sampled(cmd)
        load_after = os.getloadavg()[0]
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        vm_after = loop_ms(2)
        # CPU of every process of the run (the launcher waits for its nodes, so they count): unlike
        # the wall time it hardly depends on the other load; cpu_s / cores bounds the wall time on
        # an idle machine
        cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
        if result.returncode != 0:
            print(result.stderr[-4000:], file=sys.stderr)
            return 1
        report = json.loads(report_file.read_text())
    offline = mission_energy(
        mission, constants=mission_constants(mission, guillemot_defaults())
    ).as_dict()
    worst = 0.0
    for graph, ref in zip(report['phases'], offline['phases'], strict=True):
        if abs(ref['energy_J']) > 1e-9:
            worst = max(worst, abs(graph['energy_J'] - ref['energy_J']) / abs(ref['energy_J']))
    sim = report['total_duration_s']
    figures = {
        'mission': args.mission,
        'record': args.record,
        'rerun': args.rerun,
        'mock_hardware': args.mock_hardware,
        'chunk_duration_s': report['chunk_duration_s'],
        'wall_s': round(wall, 2),
        'simulated_s': sim,
        'realtime_factor': round(sim / wall, 1),
        'cpu_s': round(cpu, 1),
        'phases': len(report['phases']),
        'total_energy_J': report['total_energy_J'],
        'offline_total_energy_J': offline['total_energy_J'],
        'worst_phase_energy_rel_error': worst,
        'total_energy_rel_error': abs(report['total_energy_J'] / offline['total_energy_J'] - 1.0),
        'energy_rel_error': abs(report['total_energy_J'] / offline['total_energy_J'] - 1.0),
        'cpu_s_per_sim_s': per_sim_second(node_cpu, sim),
        'node_cpu_s': {n: round(v, 2) for n, v in sorted(node_cpu.items())},
        'loadavg_1min_before': round(load_before, 2),
        'loadavg_1min_after': round(load_after, 2),
        'cpus': os.cpu_count(),
        'vm_loop_ms': [round(vm_before, 1), round(vm_after, 1)],
    }
    print(result.stdout)
    for key, value in figures.items():
        print(f'{key:>30}: {value}')
    if args.json:
        print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
