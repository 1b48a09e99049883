#!/usr/bin/env python3
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Whether the observers (recorder, Rerun bridge) keep a paced mission on speed, losing nothing.

Runs ``wing-model mission NAME --speed FACTOR --verbose`` four times: no observer (baseline), with
``--record DIR``, with ``--rerun FILE.rrd``, with both. Per run:

* ``achieved_rtf`` = simulated seconds / wall seconds from the planner's first phase switch to
  mission COMPLETE (the planner's log stamps, start-up excluded; as bench_recorder / bench_rerun
  measure it), ``achieved_rtf_ratio`` = achieved_rtf / FACTOR;
* ``lost``: chunks missing from the bag and from the .rrd, compared with the chunks the mission
  produced (its simulated span / chunk duration, from the mission report: every one of them went
  through the whole chain, the planner completes only on the last one's ``joint_power``). The bag:
  ``setpoints``, ``estimated_torques`` and ``joint_power`` messages stamped inside the mission
  (``wing_model.bag.iter_messages``, stamps from the raw CDR). The .rrd (``rerun.chunk.RrdReader``,
  as ``wing_model.viz.readback``): the rows of ``plots/joint_angle/roll`` (setpoints),
  ``plots/motor_torque/roll`` (estimated_torques) and ``plots/power/joint/roll`` (joint_power)
  inside the mission, one per sample, in whole chunks (missing rows / samples per chunk, rounded
  up). Chunks the generator produced ahead of the mission's end are not counted either way.
* ``cpu_s_per_sim_s``: per node, CPU seconds (user + system) of its process per simulated second,
  start-up included, from ``/proc/<pid>/stat`` every 0.1 s (``proc_cpu.py``; misses a node's
  teardown after the last sample); ``observer_cpu_s_per_sim_s`` is the observers' part (recorder +
  rerun_bridge).

JSON (last line with ``--json``): ``recorder``, ``bridge``, ``both`` (each with
``achieved_rtf_ratio``, ``lost`` and ``cpu_s_per_sim_s`` of the observer), ``baseline``,
``worst_rtf_ratio`` and ``total_lost`` over the three observer runs, ``goal_met`` (worst ratio
>= 0.97 and nothing lost), the load average.

    .venv/bin/python benchmarks/bench_observers.py --speed 100 --json
    # a generated 600 s mission:
    .venv/bin/python benchmarks/bench_observers.py --speed 20 --short-s 600 --json

``--short-s S`` runs a generated mission of S simulated seconds instead (guillemot-like speeds: air
cruise, plunge, dive, take-off from water, cruise), for speeds where the full guillemot (3,732 s)
takes too long.
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from proc_cpu import per_sim_second, run_sampled  # noqa: E402

PHASE_SWITCH = re.compile(
    r'\[mission_planner\] \[INFO\] \[([\d.]+)\] .*phase \S+ -> \S+ at t=([\d.]+) s'
)
COMPLETE = re.compile(
    r'\[mission_planner\] \[INFO\] \[([\d.]+)\] .*mission COMPLETE: .* over ([\d.]+) s'
)
CHAIN = ('setpoints', 'estimated_torques', 'joint_power')
RRD_ENTITIES = {
    'setpoints': 'plots/joint_angle/roll',
    'estimated_torques': 'plots/motor_torque/roll',
    'joint_power': 'plots/power/joint/roll',
}
OBSERVERS = ('recorder', 'rerun_bridge')
GOAL_RATIO = 0.97


def short_mission(seconds: float) -> str:
    """
    Return a mission of ``seconds`` simulated seconds.

    Its phases: air, plunge, dive, take-off, air (guillemot speeds).
    """
    part = seconds / 10.0
    return (
        'mission:\n  name: bench_short\n  phases:\n'
        f'    - {{name: cruise_out, medium: air, speed: 19.1, duration: {3 * part:g}}}\n'
        f'    - {{name: plunge, medium: water, speed: 1.5, duration: {part:g}, depth: 1.0}}\n'
        f'    - {{name: dive, medium: water, speed: 1.5, duration: {2 * part:g}, depth: 10.0}}\n'
        f'    - {{name: take_off, medium: air, speed: 12.0, duration: {part:g}}}\n'
        f'    - {{name: cruise_back, medium: air, speed: 19.1, duration: {3 * part:g}}}\n'
    )


def bag_lost(bag: Path, chunks: int, end_ns: int) -> dict[str, int]:
    """Per chain topic: chunks stamped inside the mission ([0, end_ns)) missing from the bag."""
    from wing_model.bag.reader import iter_messages
    from wing_model.interfaces import trajectory_codec

    seen: dict[str, set[int]] = {t: set() for t in CHAIN}
    for topic, _type, _log, _pub, data in iter_messages(
        bag, topics=[f'/{t}' for t in CHAIN], log_time_order=False
    ):
        stamp = trajectory_codec.decode_stamp(data)
        if stamp < end_ns:
            seen[topic.lstrip('/')].add(stamp)
    return {t: max(0, chunks - len(s)) for t, s in seen.items()}


def rrd_lost(rrd: Path, chunks: int, samples: int, end_ns: int) -> dict[str, int]:
    """
    Return, per chain topic, the chunks inside the mission that are missing from the .rrd.

    The chunks are counted from the missing sample rows, rounded up.
    """
    import pyarrow.compute as pc
    from rerun.chunk import RrdReader
    from wing_model.viz.logger import TIMELINE

    want = {'/' + e: t for t, e in RRD_ENTITIES.items()}
    rows = dict.fromkeys(CHAIN, 0)
    for chunk in RrdReader(rrd).stream():
        topic = want.get(chunk.entity_path)
        if topic is None or chunk.is_static or TIMELINE not in chunk.timeline_names:
            continue
        batch = chunk.to_record_batch()
        if 'Scalars:scalars' not in batch.schema.names:
            continue
        t = pc.cast(batch.column(TIMELINE), 'int64')
        inside = pc.and_(pc.is_valid(batch.column('Scalars:scalars')), pc.less(t, end_ns))
        rows[topic] += int(pc.sum(pc.cast(inside, 'int64')).as_py() or 0)
    return {t: max(0, math.ceil((chunks * samples - rows[t]) / samples)) for t in CHAIN}


def run(
    mission: str,
    speed: float,
    record: Path | None,
    rerun: Path | None,
    report_dir: Path,
    env: dict,
) -> dict:
    cmd = [
        sys.executable,
        '-m',
        'wing_model.cli.main',
        'mission',
        mission,
        '--speed',
        f'{speed:g}',
        '--verbose',
        '--record',
        str(record if record is not None else report_dir),
    ]
    params = None
    # the report still lands in the run directory; record only the small mission_* topics
    if record is None:
        params = report_dir.with_suffix('.yaml')
        params.write_text('/**/recorder:\n  ros__parameters:\n    regex: mission_.*\n')
        cmd += ['--params', str(params)]
    if rerun is not None:
        cmd += ['--rerun', str(rerun)]
    load = os.getloadavg()[0]
    proc, cpu, wall = run_sampled(cmd, env=env)
    out = proc.stdout + proc.stderr
    first, done = PHASE_SWITCH.search(out), COMPLETE.search(out)
    if first is None or done is None:
        raise SystemExit(
            f'{" ".join(cmd)} failed '
            f'({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}'
        )
    rtf = (float(done.group(2)) - float(first.group(2))) / (
        float(done.group(1)) - float(first.group(1))
    )
    report = json.loads(((record or report_dir) / 'mission_report.json').read_text())
    sim, dt = report['total_duration_s'], report['chunk_duration_s']
    chunks = int(round(sim / dt))
    end_ns = int(round(sim * 1e9))
    result = {
        'achieved_rtf': round(rtf, 2),
        'achieved_rtf_ratio': round(rtf / speed, 4),
        'wall_s': round(wall, 1),
        'simulated_s': sim,
        'chunks': chunks,
        'exit_code': proc.returncode,
        'load_avg_1min': round(load, 2),
    }
    if record is None:  # the recorder of the report only: not an observer of the chain
        cpu.pop('recorder', None)
    per_node = per_sim_second(cpu, sim)
    result['node_cpu_s_per_sim_s'] = per_node
    observers = {n: v for n, v in per_node.items() if n in OBSERVERS}
    result['cpu_s_per_sim_s'] = observers
    result['observer_cpu_s_per_sim_s'] = round(sum(observers.values()), 6)
    lost: dict[str, dict[str, int]] = {}
    if record is not None:
        lost['bag'] = bag_lost(record, chunks, end_ns)
    if rerun is not None:
        lost['rrd'] = rrd_lost(rerun, chunks, int(round(dt * 360.0)), end_ns)
        result['rrd_mb'] = round(rerun.stat().st_size / 1e6, 1)
    result['lost_by_topic'] = lost
    result['lost'] = sum(sum(v.values()) for v in lost.values())
    return result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        '--speed', type=float, required=True, help='target real-time factor (wing-model --speed)'
    )
    parser.add_argument(
        '--mission', default='guillemot', help='mission name or YAML path (default guillemot)'
    )
    parser.add_argument(
        '--short-s',
        type=float,
        default=0.0,
        metavar='S',
        help='run a generated mission of S simulated seconds instead of --mission',
    )
    parser.add_argument(
        '--json', action='store_true', help='print one JSON object as the last line'
    )
    args = parser.parse_args(argv)
    if args.speed <= 0:
        parser.error('--speed must be > 0 (this benchmark is about paced runs)')

    from wing_model.ros_env import ensure_ros_environment

    env = ensure_ros_environment(dict(os.environ))
    env.setdefault('PYTHONUNBUFFERED', '1')
    load_before = os.getloadavg()[0]
    figures: dict = {'speed': args.speed}
    with tempfile.TemporaryDirectory(prefix='bench_observers_') as tmp:
        tmp = Path(tmp)
        mission = args.mission
        if args.short_s > 0:
            (tmp / 'short.yaml').write_text(short_mission(args.short_s))
            mission = str(tmp / 'short.yaml')
            figures['mission'] = f'generated {args.short_s:g} s (short_mission)'
        else:
            figures['mission'] = mission
        variants = {
            'baseline': (None, None),
            'recorder': (tmp / 'bag_rec', None),
            'bridge': (None, tmp / 'bridge.rrd'),
            'both': (tmp / 'bag_both', tmp / 'both.rrd'),
        }
        for name, (record, rerun) in variants.items():
            r = run(mission, args.speed, record, rerun, tmp / f'report_{name}', env)
            figures[name] = r
            print(
                f'{name:>8}: achieved {r["achieved_rtf"]:.1f}x of '
                f'{args.speed:g}x (ratio {r["achieved_rtf_ratio"]:.3f}), '
                f'lost {r["lost"]} {r["lost_by_topic"] or ""}, observer CPU '
                f'{r["observer_cpu_s_per_sim_s"]:.4f} s/sim s '
                f'{r["cpu_s_per_sim_s"] or ""}, wall {r["wall_s"]} s, load {r["load_avg_1min"]}',
                flush=True,
            )
    watched = [figures[k] for k in ('recorder', 'bridge', 'both')]
    figures['worst_rtf_ratio'] = min(r['achieved_rtf_ratio'] for r in watched)
    figures['total_lost'] = sum(r['lost'] for r in watched)
    figures['goal_met'] = figures['worst_rtf_ratio'] >= GOAL_RATIO and figures['total_lost'] == 0
    figures['load_average_1min'] = [round(load_before, 2), round(os.getloadavg()[0], 2)]
    print(
        f'worst RTF ratio {figures["worst_rtf_ratio"]:.3f} (goal >= {GOAL_RATIO}), total lost '
        f'{figures["total_lost"]}: goal {"met" if figures["goal_met"] else "not met"}; load '
        f'{figures["load_average_1min"][0]} -> {figures["load_average_1min"][1]}'
    )
    if args.json:
        print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    sys.exit(main())
