#!/usr/bin/env python3
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Load benchmark: the graph plus the MCAP recorder at several times the nominal setpoint rate.

For each ``--rates`` value (Hz; nominal 360 = 40 samples per 9 Hz wingbeat) the script runs
``wing-model launch --duration D --speed S`` with ``sample_rate`` overridden
(``samples_per_message`` stays 40, so the chunk rate scales with it) next to a recorder
(``wing_model.bag.recorder_command``) for a bounded wall time, then reads the bag back and prints
per rate:

* realtime_factor: simulated / wall seconds of the generator (its ``finished`` line); < the
  requested speed means the graph could not keep up and slowed down (lock-step: it waits, it does
  not drop),
* lag_s: wall seconds beyond the requested simulated time at the requested speed (end-to-end
  latency growth),
* dropped: chunks the generator counted as never acknowledged,
* recorded / expected setpoints chunks, bag warnings (recorder gaps or lost messages), bag
  readable,
* exit codes (hang = still running after the wall bound, then SIGINT).

``--json`` makes the last line one JSON object. Example:
    python benchmarks/bench_load.py --rates 360 720 1440 2880 --duration 4 --json
"""

from __future__ import annotations

import argparse
import json
import math
import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import tempfile
import time

from wing_model.bag import recorder_command
from wing_model.ros_env import ensure_ros_environment

FINISHED = re.compile(
    r'finished: chunks=(\d+) .*wall=([\d.]+) s realtime_factor=([\d.inf]+) dropped=(\d+)'
)


def _run_one(rate: float, duration: float, speed: str, workdir: Path, env: dict) -> dict:
    params = workdir / f'rate_{rate:g}.yaml'
    params.write_text(f'/**/kinematics_generator:\n  ros__parameters:\n    sample_rate: {rate}\n')
    bag = workdir / f'bag_{rate:g}'
    rec = subprocess.Popen(
        recorder_command(bag), env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    rec.stdout.readline()  # bag open
    speed_value = 0.0 if speed == 'max' else float(speed)
    bound = 30.0 + (3.0 * duration / speed_value if speed_value else 10.0 * duration)
    t0 = time.monotonic()
    launch = subprocess.Popen(
        [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'launch',
            '--duration',
            str(duration),
            '--speed',
            speed,
            '--params',
            str(params),
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    hung = False
    try:
        out, _ = launch.communicate(timeout=bound)
    except subprocess.TimeoutExpired:
        hung = True
        launch.send_signal(signal.SIGINT)
        out, _ = launch.communicate(timeout=60)
    wall = time.monotonic() - t0
    rec.send_signal(signal.SIGINT)
    rec_out, _ = rec.communicate(timeout=60)
    info = subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', 'bag', 'info', str(bag)],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    m = FINISHED.search(out)
    count = re.search(r'Topic: /setpoints \| .*?Count: (\d+)', info.stdout)
    expected = math.ceil(duration * rate / 40 - 1e-9)
    rf = float(m.group(3)) if m else None
    return {
        'sample_rate_hz': rate,
        'chunk_rate_hz': rate / 40,
        'realtime_factor': rf,
        'lag_s': (float(m.group(2)) - duration / speed_value) if m and speed_value else None,
        'dropped': int(m.group(4)) if m else None,
        'expected_chunks': expected,
        'recorded_setpoints': int(count.group(1)) if count else 0,
        'bag_warnings': [line for line in info.stdout.splitlines() if line.startswith('warning:')],
        'bag_readable': info.returncode == 0,
        'launch_exit': launch.returncode,
        'recorder_exit': rec.returncode,
        'hung': hung,
        'wall_s': round(wall, 2),
        'traceback': 'Traceback' in out + rec_out,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--rates', type=float, nargs='+', default=[360.0, 720.0, 1440.0, 2880.0])
    parser.add_argument('--duration', type=float, default=4.0, help='simulated seconds per rate')
    parser.add_argument(
        '--speed', default='1', help="speed factor or 'max' (default 1 = real time)"
    )
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args()
    env = ensure_ros_environment(dict(os.environ))
    env.setdefault('ROS_DOMAIN_ID', '42')
    env['PYTHONUNBUFFERED'] = '1'
    results = []
    with tempfile.TemporaryDirectory(prefix='bench_load_') as tmp:
        for rate in args.rates:
            r = _run_one(rate, args.duration, args.speed, Path(tmp), env)
            results.append(r)
            print(
                f'{rate:7g} Hz ({r["chunk_rate_hz"]:5g} chunks/s): '
                f'realtime_factor={r["realtime_factor"]} '
                f'lag={r["lag_s"] if r["lag_s"] is None else round(r["lag_s"], 2)} '
                f's dropped={r["dropped"]} '
                f'recorded={r["recorded_setpoints"]}/{r["expected_chunks"]} '
                f'warnings={len(r["bag_warnings"])} '
                f'exit={r["launch_exit"]}/{r["recorder_exit"]} '
                f'hung={r["hung"]} wall={r["wall_s"]} s',
                flush=True,
            )
    if args.json:
        print(json.dumps({'speed': args.speed, 'duration_s': args.duration, 'results': results}))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
