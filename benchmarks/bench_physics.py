# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Benchmark: cycle_performance on the paper's Fig 6 grid (10,000 designs), batched vs one by one.

Grid: U ∈ {0.5, 1, 1.5, 2} m/s × f ∈ {1, 1.5, 2, 2.5} Hz × 25 roll amplitudes up to 45° × 25 pitch
amplitudes 0-60°, semi-span 0.4 m, chord 0.1 m, 64 steps, 20 elements, plate inertia + added mass.

"Batch" is one call of cycle_performance on the whole grid as a user makes it (default ``workers``:
one thread per CPU of this machine); the same call with ``workers=1`` is reported too
(``*_one_thread``). "Single" is the same public function called once per design on a random subset
of the grid (its per-design time is extrapolated to the grid; one design is one chunk, so it never
starts threads); its results must equal the batch's within 1e-9 relative before anything is
printed. Each repeat times the batch (single thread and one thread per CPU, the default) and the
single loop back to back, so that machine load hits both alike; the figures reported are medians
over the repeats, with the load average before and after. ``--hydro-model`` picks the blade-element
hydrodynamics (``paper``, the default, or ``unsteady``: Theodorsen's lift deficiency per harmonic).

    python benchmarks/bench_physics.py [--json] [--repeat N] [--single-subset N]
        [--hydro-model paper|unsteady]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import numpy as np
from wing_model.physics import cycle_performance, DEFAULT_HYDRO_MODEL, HYDRO_MODELS

WATER = {
    'fluid_density': 1025.0,
    'cl_max': 1.8,
    'cd_max': 1.7,
    'wing_thickness': 0.005,
    'wing_density': 1200.0,
}
RTOL = 1e-9  #: batch vs single agreement required, relative


def fig6_grid():
    """Return the 4 × 4 × 25 × 25 design grid as broadcastable arrays (U, f, φ0, θ0), SI units."""
    return np.meshgrid(
        np.array([0.5, 1.0, 1.5, 2.0]),
        np.array([1.0, 1.5, 2.0, 2.5]),
        np.deg2rad(np.linspace(1.8, 45.0, 25)),
        np.deg2rad(np.linspace(0.0, 60.0, 25)),
        indexing='ij',
    )


def run_batch(U, f, phi0, th0, workers=1, hydro_model=DEFAULT_HYDRO_MODEL):
    return cycle_performance(
        0.4,
        0.1,
        0.0,
        phi0,
        th0,
        np.pi / 2,
        f,
        U,
        **WATER,
        n_steps=64,
        n_elements=20,
        workers=workers,
        hydro_model=hydro_model,
    )


def _timed(fn):
    """Run fn(); return (result, wall s, CPU s of this process)."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def check_equal(batch, singles, idx):
    """Raise unless every batch field at idx equals the one-call results within RTOL (relative)."""
    for k, name in enumerate(batch._fields):
        a = getattr(batch, name).reshape(-1)[idx]
        b = np.array([float(s[k]) for s in singles])
        tol = RTOL * np.maximum(np.abs(a), np.abs(b))
        bad = np.abs(a - b) > tol
        if np.any(bad):
            i = int(np.argmax(bad))
            raise AssertionError(
                f'{name}: batch {a[i]!r} != single {b[i]!r} (design {int(idx[i])})'
            )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        '--json', action='store_true', help='print one JSON object as the last line'
    )
    parser.add_argument('--repeat', type=int, default=5, help='repeats; medians are reported')
    parser.add_argument(
        '--single-subset', type=int, default=300, help='designs timed one call each (>= 200)'
    )
    parser.add_argument(
        '--hydro-model',
        choices=HYDRO_MODELS,
        default=DEFAULT_HYDRO_MODEL,
        help=f'blade-element hydrodynamics (default {DEFAULT_HYDRO_MODEL})',
    )
    args = parser.parse_args(argv)
    hydro = args.hydro_model
    U, f, phi0, th0 = fig6_grid()
    n = U.size
    rng = np.random.default_rng(0)
    idx = rng.choice(n, size=min(n, max(200, args.single_subset)), replace=False)
    load_before = os.getloadavg()

    def single_loop():
        return [
            run_batch(U.flat[i], f.flat[i], phi0.flat[i], th0.flat[i], hydro_model=hydro)
            for i in idx
        ]

    perf = run_batch(U, f, phi0, th0, hydro_model=hydro)  # warm-up
    check_equal(perf, single_loop(), idx)
    rows = []
    for _ in range(max(1, args.repeat)):
        perf, wall, cpu = _timed(lambda: run_batch(U, f, phi0, th0, hydro_model=hydro))
        perf_t, wall_t, _ = _timed(
            lambda: run_batch(U, f, phi0, th0, workers=None, hydro_model=hydro)
        )
        singles, wall_s, cpu_s = _timed(single_loop)
        rows.append((wall, cpu, wall_t, wall_s / len(idx), cpu_s / len(idx)))
    check_equal(perf, singles, idx)
    check_equal(perf_t, singles, idx)
    load_after = os.getloadavg()
    wall, cpu, wall_t, single, single_cpu = np.median(np.array(rows), axis=0)
    ratios = [r[3] * n / r[0] for r in rows]
    ratios_t = [r[3] * n / r[2] for r in rows]
    result = {
        'designs': int(n),
        'hydro_model': hydro,
        'n_steps': 64,
        'n_elements': 20,
        'repeats': len(rows),
        'wall_s': round(float(wall_t), 4),
        'designs_per_second': round(n / wall_t),
        'wall_s_one_thread': round(float(wall), 4),
        'cpu_s_one_thread': round(float(cpu), 4),
        'single_call_s_per_design': round(float(single), 7),
        'single_call_cpu_s_per_design': round(float(single_cpu), 7),
        'single_subset': len(idx),
        'single_extrapolated_s': round(float(single * n), 3),
        'batch_vs_single_ratio': round(float(np.median(ratios_t)), 1),
        'batch_vs_single_ratio_min': round(float(min(ratios_t)), 1),
        'batch_vs_single_ratio_one_thread': round(float(np.median(ratios)), 1),
        'batch_vs_single_ratio_one_thread_cpu': round(float(single_cpu * n / cpu), 1),
        'equal_within_rtol': RTOL,
        'loadavg_before': [round(x, 2) for x in load_before],
        'loadavg_after': [round(x, 2) for x in load_after],
        'max_thrust_N': round(float(perf.thrust.max()), 3),
        'cpus': os.cpu_count(),
        'python': platform.python_version(),
        'numpy': np.__version__,
    }
    print(
        f'Fig 6 grid: {n} designs x 64 steps x 20 elements, inertia + '
        f'added mass, hydro model {hydro}; medians of {len(rows)} repeats'
    )
    print(f'load average before {load_before[0]:.2f}, after {load_after[0]:.2f} (1 min)')
    print(
        f'batched (workers=1): {wall:.4f} s wall, {cpu:.4f} s CPU ({n / wall:,.0f} designs/s); '
        f'default workers (one thread per CPU): {wall_t:.4f} s wall'
    )
    print(
        f'one design per call: {single * 1e3:.3f} ms/design wall '
        f'({single_cpu * 1e3:.3f} ms CPU) on {len(idx)} '
        f'designs, extrapolated to {n}: {single * n:.2f} s; results equal within {RTOL:g} relative'
    )
    print(
        'batch (default workers) vs single: '
        f'{np.median(ratios_t):.1f}x (min {min(ratios_t):.1f}x); '
        f'one thread vs single: {np.median(ratios):.1f}x (CPU time {single_cpu * n / cpu:.1f}x)'
    )
    if args.json:
        print(json.dumps(result))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
