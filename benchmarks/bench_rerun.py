# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Cost of the live rerun_bridge on the graph's real-time factor, and bag -> .rrd conversion speed.

1. Bridge cost on the mission (``--mission``, default guillemot; ``--pairs`` A/B pairs, 0 = skip):
   ``wing-model mission NAME --speed max`` alternately without (A) and with (B) ``--rerun FILE``
   (the mission starts only once the bridge subscribes to the chain topics, so B logs the whole
   run). RTF = simulated seconds / wall seconds from the planner's first phase switch to COMPLETE
   (log stamps); bridge cost = 1 − median per-pair RTF(B)/RTF(A). Also the bridge's own CPU (its
   ``closed:`` log line) and the rows it logged against the samples the generator published.
1b. Bridge cost on the bare graph with graph.yaml's one-wingbeat messages (``--duration`` > 0):
   ``wing-model launch --duration D --speed max`` alone and with a ``rerun_bridge`` (mode file)
   started first, alternating, ``--repeat`` times each; RTF as the kinematics_generator reports it.
   This launch is not gated: a bridge that matches late logs fewer rows (reported).
2. Conversion: the graph run at --speed 20 recorded by the recorder node, converted with
   ``wing-model view``'s code path (:func:`wing_model.viz.convert.convert_bag`); messages/s, MB,
   and a linear extrapolation (by the bag's simulated span) to the guillemot mission's simulated
   length (``--mission-s``, default 3732 s).

Usage::

    python benchmarks/bench_rerun.py [--mission guillemot] [--pairs 3] [--duration 0]
        [--repeat 2] [--json]

The last line is one JSON object with --json. Goals: bridge cost < 10 %, full-mission conversion <
10 s. Set ROS_DOMAIN_ID (default 37) to a free domain; the machine's load average is printed with
the figures.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time

RTF = re.compile(r'realtime_factor=([0-9.]+)')
BRIDGE_CPU = re.compile(
    r'\[rerun_bridge\].*closed: (\d+) messages logged, process cpu_s=([\d.]+), '
    r'since the first batch ([\d.]+)'
)


def _launch(duration: float, env: dict, speed: str = 'max') -> float:
    """Run the graph to ``duration`` at ``speed``; the generator's real-time factor."""
    cmd = [
        sys.executable,
        '-m',
        'wing_model.cli.main',
        'launch',
        '--duration',
        str(duration),
        '--speed',
        speed,
    ]
    result = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3600)
    found = RTF.findall(result.stdout)
    if result.returncode != 0 or not found:
        raise SystemExit(
            f'{" ".join(cmd)} failed '
            f'({result.returncode}):\n{result.stdout[-2000:]}{result.stderr[-2000:]}'
        )
    return float(found[-1])


def _start(cmd: list[str], env: dict, ready: str) -> subprocess.Popen:
    """Start a node and wait until its log shows ``ready`` (its subscriptions exist)."""
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    for line in proc.stderr:
        if ready in line:
            break
    if proc.poll() is not None:
        raise SystemExit(f'{" ".join(cmd)} exited with {proc.returncode}')
    time.sleep(1.0)  # let discovery announce the subscriptions before the graph starts
    return proc


def _stop(proc: subprocess.Popen) -> None:
    proc.send_signal(signal.SIGINT)
    proc.stderr.read()
    if proc.wait(timeout=120) != 0:
        raise SystemExit(f'node exited with {proc.returncode}')


def mission_ab(mission: str, pairs: int, env: dict, workdir: Path) -> dict:
    """A/B/A/B... ``wing-model mission`` runs without and with ``--rerun``; per-pair RTF ratios."""
    from bench_recorder import pair_medians, run_mission
    import numpy as np
    from wing_model.viz.readback import read_scalars

    runs = []
    for k in range(pairs):
        for rrd in (None, workdir / f'mission_{k}.rrd'):
            r = run_mission(mission, None, env, rerun=rrd)
            if rrd is not None:
                found = BRIDGE_CPU.search(r.pop('output', ''))
                r['bridge_messages'] = int(found.group(1)) if found else None
                r['bridge_cpu_s'] = float(found.group(2)) if found else None
                r['bridge_cpu_after_first_batch_s'] = float(found.group(3)) if found else None
                r['roll_rows'] = len(read_scalars(rrd, 'plots/joint_angle/roll')[0])
                r['rrd_mb'] = round(rrd.stat().st_size / 1e6, 1)
                rrd.unlink()
            else:
                r.pop('output', None)
            runs.append(r)
            print(
                f'mission {"B (--rerun)" if rrd else "A"}: wall '
                f'{r["wall_s"]:.1f} s, realtime factor '
                f'{r["realtime_factor"]:.1f}x, cpu {r["cpu_s"]:.1f} s, load '
                f'{r["load_avg_1min"]:.2f}'
                + (
                    f', bridge {r["bridge_cpu_s"]} s CPU '
                    f'({r["bridge_cpu_after_first_batch_s"]} s after its '
                    f'first batch), {r["roll_rows"]} roll rows'
                    if rrd
                    else ''
                ),
                flush=True,
            )
    a = [r for r in runs if 'roll_rows' not in r]
    b = [r for r in runs if 'roll_rows' in r]
    summary = {'mission': mission, **pair_medians(a, b)}
    summary.update(
        {
            'bridge_cost_percent': round(100.0 * (1.0 - summary['median_pair_rtf_ratio']), 1),
            'median_bridge_cpu_after_first_batch_s': float(
                np.median([r['bridge_cpu_after_first_batch_s'] or 0.0 for r in b])
            ),
            'roll_rows': [r['roll_rows'] for r in b],
            'runs': runs,
        }
    )
    print(
        f'mission: median realtime factor without {summary["median_rtf_without"]:.1f}x, with '
        f'{summary["median_rtf_with"]:.1f}x, per-pair ratios '
        f'{summary["pair_rtf_ratios"]}: bridge cost '
        f'{summary["bridge_cost_percent"]} %',
        flush=True,
    )
    return summary


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        '--mission', default='guillemot', help='mission for the A/B part (name or YAML path)'
    )
    parser.add_argument(
        '--pairs', type=int, default=3, help='mission A/B pairs (0 = skip that part)'
    )
    parser.add_argument(
        '--duration',
        type=float,
        default=0.0,
        help='simulated seconds per bare-graph run (0 = skip that part)',
    )
    parser.add_argument(
        '--repeat',
        type=int,
        default=2,
        help='bare-graph runs with and without the bridge (each), and conversion repeats',
    )
    parser.add_argument(
        '--convert-duration',
        type=float,
        default=300.0,
        help='simulated seconds of the bag recorded for the conversion part',
    )
    parser.add_argument(
        '--mission-s', type=float, default=3732.0, help='simulated length to extrapolate to'
    )
    parser.add_argument(
        '--json', action='store_true', help='print one JSON object as the last line'
    )
    args = parser.parse_args()

    from wing_model.ros_env import ensure_ros_environment

    env = ensure_ros_environment(dict(os.environ))
    env.setdefault('ROS_DOMAIN_ID', '37')
    env['PYTHONUNBUFFERED'] = '1'
    py = [sys.executable, '-m']
    load_before = os.getloadavg()[0]
    figures: dict = {}
    with tempfile.TemporaryDirectory(prefix='bench_rerun_') as tmp:
        tmp = Path(tmp)
        if args.pairs > 0:
            figures['mission'] = mission_ab(args.mission, args.pairs, env, tmp)
        if args.duration > 0:
            from wing_model.viz.readback import read_scalars

            plain, bridged, rows = [], [], []
            for k in range(args.repeat):
                plain.append(_launch(args.duration, env))
                out = tmp / f'live{k}.rrd'
                bridge = _start(
                    [*py, 'wing_model.nodes.rerun_bridge', '--ros-args', '-p', f'output:={out}'],
                    env,
                    'topics to Rerun',
                )
                bridged.append(_launch(args.duration, env))
                _stop(bridge)
                rows.append(len(read_scalars(out, 'plots/joint_angle/roll')[0]))
            rtf_plain, rtf_bridge = statistics.median(plain), statistics.median(bridged)
            figures['graph'] = {
                'duration_sim_s': args.duration,
                'rtf_without_bridge': plain,
                'rtf_with_bridge': bridged,
                'bridge_cost_percent': round(100.0 * (1.0 - rtf_bridge / rtf_plain), 1),
                'bridge_rows_logged': rows,
                'samples_published': int(round(args.duration * 360)),
                'live_rrd_mb': round((tmp / 'live0.rrd').stat().st_size / 1e6, 2),
            }
        from wing_model.bag.launch import recorder_command

        recorder = _start(
            recorder_command(tmp / 'bag', flush_interval=0.5, discovery_period=0.2),
            env,
            'recording into',
        )
        _launch(
            args.convert_duration, env, speed='20'
        )  # throttled: the recorder discovers every topic in time
        _stop(recorder)
        from wing_model.bag.reader import bag_info
        from wing_model.viz.convert import convert_bag
        from wing_model.viz.sinks import open_recording

        info = bag_info(tmp / 'bag')
        bag_sim_s = (
            info.topics['/setpoints'].count * 40 / 360.0
        )  # graph.yaml: 40 samples at 360 Hz per chunk
        convert_walls = []
        for _ in range(args.repeat):
            target = open_recording('file', tmp / 'offline.rrd')
            t0 = time.perf_counter()
            result = convert_bag(tmp / 'bag', target.recording)
            target.close()
            convert_walls.append(time.perf_counter() - t0)
        offline_mb = (tmp / 'offline.rrd').stat().st_size / 1e6
    wall = min(convert_walls)
    scale = args.mission_s / bag_sim_s
    figures.update(
        {
            'load_average_1min': [round(load_before, 2), round(os.getloadavg()[0], 2)],
            'bag_messages': info.message_count,
            'bag_sim_s': round(bag_sim_s, 1),
            'convert_wall_s': [round(w, 3) for w in convert_walls],
            'convert_messages_per_s': round(info.message_count / wall),
            'convert_send_calls': result.send_calls,
            'offline_rrd_mb': round(offline_mb, 2),
            'extrapolated_mission_s': args.mission_s,
            'extrapolated_convert_wall_s': round(wall * scale, 1),
            'extrapolated_rrd_mb': round(offline_mb * scale),
        }
    )
    for key, value in figures.items():
        print(f'{key:30s} {value}')
    if args.json:
        print(json.dumps(figures))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
