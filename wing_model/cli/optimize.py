# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``wing-model optimize``: the paper's genetic design search for a mission (offline, no ROS)."""

from __future__ import annotations

import argparse
import json
import math

from wing_model.cli.mission_energy import format_table, load, mission_help, parse_n_steps
from wing_model.cli.model_options import add_model_flags, BOTH_MEDIA, model_inputs
from wing_model.cli.output import Progress
from wing_model.config import POWER_MODES, require_choice, require_int_range
from wing_model.errors import UserError

HELP = 'genetic design search: wing geometry + aquatic gait minimising mission energy'


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        'optimize',
        help=HELP,
        description=HELP + ' subject to aquatic thrust >= body drag at the swimming speed '
        '(scipy differential evolution; --pareto: pymoo NSGA-II aerial vs aquatic energy). '
        'Bounds: docs/missions.md.',
    )
    parser.add_argument('mission', help=mission_help())
    parser.add_argument(
        '--seed', metavar='N', default='0', help='random seed, integers >= 0 (default 0)'
    )
    parser.add_argument(
        '--popsize',
        metavar='N',
        default=None,
        help='differential evolution: population multiplier (default 15); '
        'NSGA-II: population size (default 60)',
    )
    parser.add_argument(
        '--maxiter',
        metavar='N',
        default=None,
        help='maximum generations (default 300; NSGA-II: generations, default 80)',
    )
    parser.add_argument(
        '--pareto',
        action='store_true',
        help='trade-off front between aerial and aquatic energy (NSGA-II)',
    )
    parser.add_argument(
        '--power-mode',
        metavar='MODE',
        default=None,
        help='aquatic joint power: net (mean of signed power, negative power recovered) or '
        'positive (motors that cannot regenerate); default: model.power_mode of the config',
    )
    parser.add_argument(
        '--semi-span',
        metavar=('LO', 'HI'),
        nargs=2,
        default=None,
        help='semi-span bounds in m, 0 < LO <= HI (default 0.15 0.60)',
    )
    parser.add_argument(
        '--chord',
        metavar=('LO', 'HI'),
        nargs=2,
        default=None,
        help='chord bounds in m, 0 < LO <= HI (default 0.04 0.15)',
    )
    parser.add_argument(
        '--fix-gait',
        action='store_true',
        help='pin roll amplitude, pitch amplitude and frequency to gait_water of the config '
        '(geometry and retraction stay free)',
    )
    add_model_flags(parser, *BOTH_MEDIA)
    parser.add_argument(
        '--params', metavar='FILE', help='defaults file (default config/guillemot.yaml)'
    )
    parser.add_argument(
        '--n-steps', metavar='N', help='samples per wingbeat cycle, integers >= 64'
    )
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.set_defaults(func=run)
    return parser


def generation_progress(label: str, total: int, stream=None):
    """
    Return ``(bar, callback)``: the optimisers call ``callback(generation, best_energy_J)``.

    Once per generation.
    """
    bar = Progress(label, total, before='generation ', every=10, leave=False, stream=stream)

    def report(generation: int, best: float) -> None:
        bar.update(
            generation,
            f'best {best:.1f} J' if math.isfinite(best) else 'best no feasible design yet',
        )

    return bar, report


def parse_interval(flag: str, values, default: tuple[float, float]) -> tuple[float, float]:
    """
    (lo, hi) in m from two command-line strings.

    One-line UserError naming ``flag`` otherwise.
    """
    if values is None:
        return default
    try:
        lo, hi = (float(v) for v in values)
    except ValueError:
        raise UserError(
            f'{flag}: {" ".join(values)} is not two numbers; allowed 0 < LO <= HI (m)'
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo <= hi):
        raise UserError(f'{flag}: {lo:g} {hi:g} is out of range; allowed 0 < LO <= HI (m)')
    return lo, hi


def run(args) -> int:
    import dataclasses

    from wing_model.design.optimize import DesignBounds, optimize_design, with_power_mode
    from wing_model.design.pareto import pareto_front

    seed = require_int_range('--seed', args.seed, 0, 2**32 - 1)
    popsize = (
        None if args.popsize is None else require_int_range('--popsize', args.popsize, 4, 1000)
    )
    maxiter = (
        None if args.maxiter is None else require_int_range('--maxiter', args.maxiter, 1, 100000)
    )
    n_steps = parse_n_steps(args.n_steps)
    power_mode = (
        None
        if args.power_mode is None
        else require_choice('--power-mode', args.power_mode, POWER_MODES)
    )
    base = DesignBounds()
    bounds = dataclasses.replace(
        base,
        semi_span=parse_interval('--semi-span', args.semi_span, base.semi_span),
        chord=parse_interval('--chord', args.chord, base.chord),
    )
    mission, constants = load(args.mission, args.params, args)
    constants = with_power_mode(constants, power_mode)
    if args.fix_gait:
        g = constants.gait_water
        bounds = dataclasses.replace(
            bounds,
            roll_amplitude=(g.roll_amplitude,) * 2,
            pitch_amplitude=(g.pitch_amplitude,) * 2,
            frequency=(g.frequency,) * 2,
        )
    if args.pareto:
        gens = maxiter or 80
        bar, progress = generation_progress(f'optimize {mission.name} --pareto', gens)
        try:
            front = pareto_front(
                mission,
                constants,
                bounds=bounds,
                seed=seed,
                pop_size=popsize or 60,
                generations=gens,
                n_steps=n_steps,
                progress=progress,
            )
        finally:
            bar.close()
        if args.json:
            print(
                json.dumps(
                    {
                        'mission': mission.name,
                        'power_mode': constants.model.power_mode,
                        'pareto': [p.as_dict() for p in front],
                        'inputs': model_inputs(constants),
                    }
                )
            )
        else:
            print(
                f'mission {mission.name}: {len(front)} non-dominated designs '
                '(aerial vs aquatic energy)'
            )
            print(
                f'{"aerial J":>10} {"aquatic J":>10} {"total J":>10} {"span m":>7} {"chord m":>7} '
                f'{"retr deg":>8} {"roll deg":>8} {"pitch deg":>9} {"f Hz":>5}'
            )
            for p in front:
                d = p.design
                print(
                    f'{p.aerial_energy_J:>10.1f} {p.aquatic_energy_J:>10.1f} '
                    f'{p.total_energy_J:>10.1f} '
                    f'{d["span_m"]:>7.3f} {d["chord_m"]:>7.3f} {d["retraction_deg"]:>8.1f} '
                    f'{d["roll_amplitude_deg"]:>8.1f} '
                    f'{d["pitch_amplitude_deg"]:>9.1f} {d["frequency_hz"]:>5.2f}'
                )
        return 0
    total = maxiter or 300
    bar, progress = generation_progress(f'optimize {mission.name}', total)
    try:
        result = optimize_design(
            mission,
            constants,
            bounds=bounds,
            seed=seed,
            popsize=popsize or 15,
            maxiter=total,
            n_steps=n_steps,
            progress=progress,
        )
    finally:
        bar.close()
    report = result.as_dict()
    if args.json:
        print(json.dumps({**report, 'inputs': model_inputs(constants)}))
        return 0
    d = report['design']
    print(
        f'mission {mission.name}: optimal design ({result.generations} generations, '
        f'{result.evaluations} designs evaluated, '
        f'{"converged" if result.converged else result.message}, '
        f'power mode {constants.model.power_mode})'
    )
    print(
        f'  span {d["span_m"]:.3f} m (semi-span '
        f'{d["semi_span_m"]:.3f} m), chord {d["chord_m"]:.3f} m, '
        f'retraction {d["retraction_deg"]:.1f} deg'
    )
    print(
        f'  aquatic gait: roll {d["roll_amplitude_deg"]:.1f} deg, '
        f'pitch {d["pitch_amplitude_deg"]:.1f} deg, '
        f'frequency {d["frequency_hz"]:.2f} Hz'
    )
    for speed, thrust in result.thrust_N.items():
        print(
            f'  swim thrust {thrust:.3f} N >= body drag '
            f'{result.drag_N[speed]:.3f} N at {speed} m/s'
        )
    print(format_table(report))
    return 0
