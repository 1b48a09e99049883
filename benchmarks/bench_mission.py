"""End-to-end wall time of `wing-model mission <mission> --speed max` (goal for guillemot: < 60 s).

Runs the CLI as a subprocess (the whole graph, every node its own process), reads the report from the
bag directory and compares each phase's energy with the offline `mission_energy`. Prints the figures;
with --json the last line is one JSON object.

    .venv/bin/python benchmarks/bench_mission.py [--mission guillemot] [--record] [--json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="guillemot")
    parser.add_argument("--record", action="store_true", help="also record the MCAP bag (as make demo does)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    from wing_model.config import guillemot_defaults
    from wing_model.mission.energy import mission_constants, mission_energy
    from wing_model.mission.model import load_mission

    mission = load_mission(args.mission)
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        cmd = [sys.executable, "-m", "wing_model.cli.main", "mission", args.mission, "--speed", "max",
               "--record", str(run_dir)]
        if not args.record:  # the report still lands in run_dir; record only the small topics
            params = Path(tmp) / "small_bag.yaml"
            params.write_text("/**/recorder:\n  ros__parameters:\n    regex: mission_.*\n")
            cmd += ["--params", str(params)]
        t0 = time.monotonic()
        result = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.monotonic() - t0
        if result.returncode != 0:
            print(result.stderr[-4000:], file=sys.stderr)
            return 1
        report = json.loads((run_dir / "mission_report.json").read_text())
    offline = mission_energy(mission, constants=mission_constants(mission, guillemot_defaults())).as_dict()
    worst = 0.0
    for graph, ref in zip(report["phases"], offline["phases"], strict=True):
        if abs(ref["energy_J"]) > 1e-9:
            worst = max(worst, abs(graph["energy_J"] - ref["energy_J"]) / abs(ref["energy_J"]))
    sim = report["total_duration_s"]
    figures = {
        "mission": args.mission, "record": args.record, "wall_s": round(wall, 2), "simulated_s": sim,
        "realtime_factor": round(sim / wall, 1), "phases": len(report["phases"]),
        "total_energy_J": report["total_energy_J"], "offline_total_energy_J": offline["total_energy_J"],
        "worst_phase_energy_rel_error": worst,
    }
    print(result.stdout)
    for key, value in figures.items():
        print(f"{key:>30}: {value}")
    if args.json:
        print(json.dumps(figures))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
