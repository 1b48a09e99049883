"""Benchmark: the paper's Fig 6 grid (10,000 designs) through cycle_performance, batched vs one call each.

Grid: U ∈ {0.5, 1, 1.5, 2} m/s × f ∈ {1, 1.5, 2, 2.5} Hz × 25 roll amplitudes up to 45° × 25 pitch
amplitudes 0-60°, semi-span 0.4 m, chord 0.1 m, 64 steps, 20 elements, plate inertia + added mass.
The one-design-per-call time is measured on a subset and extrapolated per design.

    python benchmarks/bench_physics.py [--json] [--repeat N] [--single-subset N]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import numpy as np

from wing_model.physics import cycle_performance

WATER = dict(fluid_density=1025.0, cl_max=1.8, cd_max=1.7, wing_thickness=0.005, wing_density=1200.0)


def fig6_grid():
    """The 4 × 4 × 25 × 25 design grid as broadcastable arrays (U, f, φ0, θ0), SI units."""
    return np.meshgrid(np.array([0.5, 1.0, 1.5, 2.0]), np.array([1.0, 1.5, 2.0, 2.5]),
                       np.deg2rad(np.linspace(1.8, 45.0, 25)), np.deg2rad(np.linspace(0.0, 60.0, 25)),
                       indexing="ij")


def run_batch(U, f, phi0, th0, workers=1):
    return cycle_performance(0.4, 0.1, 0.0, phi0, th0, np.pi / 2, f, U, **WATER, n_steps=64, n_elements=20,
                             workers=workers)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    parser.add_argument("--repeat", type=int, default=5, help="batched runs; the best is reported")
    parser.add_argument("--single-subset", type=int, default=300, help="designs timed one call each (>= 200)")
    args = parser.parse_args(argv)
    U, f, phi0, th0 = fig6_grid()
    n = U.size
    run_batch(U, f, phi0, th0)  # warm-up
    times, times_threads = [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        perf = run_batch(U, f, phi0, th0)
        times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        run_batch(U, f, phi0, th0, workers=None)
        times_threads.append(time.perf_counter() - t0)
    wall, wall_threads = min(times), min(times_threads)

    rng = np.random.default_rng(0)
    idx = rng.choice(n, size=min(n, max(200, args.single_subset)), replace=False)
    t0 = time.perf_counter()
    for i in idx:
        run_batch(U.flat[i], f.flat[i], phi0.flat[i], th0.flat[i], workers=1)
    per_design_single = (time.perf_counter() - t0) / len(idx)
    single_total = per_design_single * n

    result = {
        "designs": int(n),
        "n_steps": 64,
        "n_elements": 20,
        "wall_s": round(wall, 4),
        "wall_s_threads_per_cpu": round(wall_threads, 4),
        "designs_per_second": round(n / wall),
        "single_call_s_per_design": round(per_design_single, 6),
        "single_subset": len(idx),
        "single_extrapolated_s": round(single_total, 3),
        "batch_vs_single_ratio": round(single_total / wall, 1),
        "max_thrust_N": round(float(perf.thrust.max()), 3),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
    }
    print(f"Fig 6 grid: {n} designs x 64 steps x 20 elements, inertia + added mass")
    print(f"batched (workers=1): best of {args.repeat} = {wall:.3f} s ({n / wall:,.0f} designs/s); "
          f"one thread per CPU: {wall_threads:.3f} s")
    print(f"one design per call: {per_design_single * 1e3:.3f} ms/design measured on {len(idx)} designs, "
          f"extrapolated to {n}: {single_total:.2f} s")
    print(f"batch vs single: {single_total / wall:.1f}x")
    if args.json:
        print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
