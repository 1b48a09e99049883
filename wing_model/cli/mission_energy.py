# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``wing-model mission-energy``: offline energy of a mission through the physics layer alone."""

from __future__ import annotations

import argparse
import json

from wing_model.cli.model_options import (
    add_model_flags,
    apply_model_flags,
    BOTH_MEDIA,
    model_inputs,
)
from wing_model.config import LIMITS

HELP = 'energy per phase of a mission (offline, physics layer only)'


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        'mission-energy',
        help=HELP,
        description=HELP + '. Air phases: aerial power (eq 26) at the phase speed; water phases: '
        'blade-element actuator power of both wings at the phase gait. See docs/missions.md.',
    )
    parser.add_argument('mission', help=mission_help())
    parser.add_argument(
        '--params', metavar='FILE', help='defaults file (default config/guillemot.yaml)'
    )
    parser.add_argument(
        '--n-steps',
        metavar='N',
        help="samples per wingbeat cycle, integers >= 64 (default: the model's n_steps)",
    )
    add_model_flags(parser, *BOTH_MEDIA)
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.set_defaults(func=run)
    return parser


def mission_help() -> str:
    from wing_model.mission.model import shipped_missions

    return f'shipped mission name ({", ".join(shipped_missions())}) or path to a mission YAML file'


def load(mission_arg: str, params: str | None, args=None):
    """
    (mission, constants) for a mission name/path and an optional defaults file.

    With ``args``, its model flags (:mod:`wing_model.cli.model_options`) override the constants,
    after the mission's own ``vehicle:`` overrides: the command line has the last word.
    """
    from wing_model.config import guillemot_defaults, load_defaults
    from wing_model.mission import load_mission
    from wing_model.mission.energy import mission_constants

    defaults = load_defaults(params) if params else guillemot_defaults()
    mission = load_mission(mission_arg, defaults=defaults)
    constants = mission_constants(mission, defaults)
    return mission, constants if args is None else apply_model_flags(args, constants, *BOTH_MEDIA)


def parse_n_steps(text: str | None) -> int | None:
    if text is None:
        return None
    n = LIMITS['n_steps'].check('--n-steps', text)
    if n < 64:
        from wing_model.errors import UserError

        raise UserError(f'--n-steps: {n} is out of range; allowed integers >= 64')
    return n


def format_table(report: dict) -> str:
    """Table-2-style text: one row per phase, then the total."""
    lines = [
        f'{"phase":<22} {"medium":<6} {"duration s":>11} '
        f'{"distance m":>11} {"power W":>9} {"energy J":>11}'
    ]
    for p in report['phases']:
        lines.append(
            f'{p["name"]:<22} {p["medium"]:<6} {p["duration_s"]:>11.1f} {p["distance_m"]:>11.1f} '
            f'{p["mean_power_W"]:>9.3f} {p["energy_J"]:>11.1f}'
        )
    total_t = sum(p['duration_s'] for p in report['phases'])
    total_d = sum(p['distance_m'] for p in report['phases'])
    lines.append(
        f'{"total":<22} {"":<6} {total_t:>11.1f} {total_d:>11.1f} '
        f'{"":>9} {report["total_energy_J"]:>11.1f}'
    )
    return '\n'.join(lines)


def run(args) -> int:
    from wing_model.mission.energy import mission_energy

    n_steps = parse_n_steps(args.n_steps)
    mission, constants = load(args.mission, args.params, args)
    result = mission_energy(mission, constants=constants, n_steps=n_steps)
    report = result.as_dict()
    if args.json:
        print(json.dumps({**report, 'inputs': model_inputs(constants)}))
    else:
        print(f'mission {mission.name}: {mission.description}')
        print(format_table(report))
        for speed, margin in result.thrust_margin_N.items():
            print(f'swim thrust - body drag at {speed} m/s: {margin:+.3f} N')
    return 0
