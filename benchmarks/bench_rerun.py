"""Cost of the live rerun_bridge on the graph, and bag -> .rrd conversion speed.

1. ``wing-model mission M --speed max --record A`` (no bridge) and the same with ``--rerun R.rrd``:
   bridge cost = wall(with bridge) / wall(without) − 1 (real-time factor = sim seconds / wall seconds).
2. ``wing-model view A --out B.rrd`` on the recorded bag: messages per second and total time.

Usage: python benchmarks/bench_rerun.py [--mission guillemot] [--json]
The last line is one JSON object with --json. Goals: bridge cost < 10 %, full-mission conversion < 10 s.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _run(cmd: list[str], env: dict) -> float:
    t0 = time.perf_counter()
    result = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if result.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({result.returncode}):\n{result.stderr[-2000:]}")
    return wall


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="guillemot", help="shipped mission name (default guillemot)")
    parser.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    args = parser.parse_args()

    from wing_model.ros_env import ensure_ros_environment

    env = ensure_ros_environment(dict(os.environ))
    env.setdefault("ROS_DOMAIN_ID", "37")
    cli = [sys.executable, "-m", "wing_model.cli.main"]
    with tempfile.TemporaryDirectory(prefix="bench_rerun_") as tmp:
        tmp = Path(tmp)
        wall_plain = _run([*cli, "mission", args.mission, "--speed", "max", "--record", str(tmp / "plain")], env)
        wall_bridge = _run([*cli, "mission", args.mission, "--speed", "max", "--record", str(tmp / "bridged"),
                            "--rerun", str(tmp / "live.rrd")], env)
        from wing_model.bag.reader import bag_info
        from wing_model.viz.convert import convert_bag
        from wing_model.viz.sinks import open_recording

        info = bag_info(tmp / "plain")
        sim_s = (info.end_ns - info.start_ns) / 1e9 if info.start_ns is not None else float("nan")
        target = open_recording("file", tmp / "offline.rrd")
        t0 = time.perf_counter()
        result = convert_bag(tmp / "plain", target.recording)
        target.close()
        wall_convert = time.perf_counter() - t0
        live_mb = (tmp / "live.rrd").stat().st_size / 1e6
        offline_mb = (tmp / "offline.rrd").stat().st_size / 1e6
    figures = {
        "mission": args.mission,
        "bag_messages": info.message_count,
        "bag_span_s": round(sim_s, 3),
        "graph_wall_s_without_bridge": round(wall_plain, 3),
        "graph_wall_s_with_bridge": round(wall_bridge, 3),
        "bridge_cost_percent": round(100.0 * (wall_bridge / wall_plain - 1.0), 1),
        "convert_wall_s": round(wall_convert, 3),
        "convert_messages_per_s": round((result.messages + result.skipped) / wall_convert),
        "live_rrd_mb": round(live_mb, 2),
        "offline_rrd_mb": round(offline_mb, 2),
    }
    for key, value in figures.items():
        print(f"{key:32s} {value}")
    if args.json:
        print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
