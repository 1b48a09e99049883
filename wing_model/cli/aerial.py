# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``wing-model aerial``: power of steady level flight (paper eqs 21-26) for one vehicle."""

from __future__ import annotations

import argparse
import json

from wing_model.cli.model_options import add_model_flags, apply_model_flags
from wing_model.config import LIMITS, load_defaults
from wing_model.paths import config_file

HELP = 'aerial power: minimum-power and maximum-range speeds, power breakdown'


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        'aerial',
        help=HELP,
        description=HELP + '. Missing flags take the guillemot defaults '
        '(config/guillemot.yaml or --params).',
    )
    # Numbers are read as text and validated in run() so that every bad value gives one line
    # naming the flag and the allowed range (argparse's float() would accept nan/inf).
    parser.add_argument('--mass', metavar='KG', help=f'vehicle mass, {LIMITS["mass"].describe()}')
    parser.add_argument(
        '--span',
        metavar='M',
        help=f'wingspan tip to tip, {LIMITS["span"].describe()} '
        '(default 2*semi_span + hull_diameter)',
    )
    parser.add_argument(
        '--chord', metavar='M', help=f'mean wing chord, {LIMITS["chord"].describe()}'
    )
    parser.add_argument(
        '--hull-diameter', metavar='M', help=f'hull diameter, {LIMITS["hull_diameter"].describe()}'
    )
    parser.add_argument(
        '--speed',
        metavar='MPS',
        help=f'airspeed for the power breakdown, {LIMITS["speed"].describe()} '
        '(default: the minimum-power speed)',
    )
    add_model_flags(parser, 'profile_power')
    parser.add_argument(
        '--params', metavar='FILE', help='defaults file (default config/guillemot.yaml)'
    )
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.set_defaults(func=run)
    return parser


def _value(args, attr: str, flag: str, key: str, default: float) -> float:
    text = getattr(args, attr)
    return default if text is None else LIMITS[key].check(flag, text)


def evaluate(
    mass,
    span,
    chord,
    hull_diameter,
    speed,
    *,
    k_induced,
    cd_profile,
    cd_body,
    rho_air,
    g,
    profile_power='paper',
) -> dict:
    """
    Return the result dictionary of ``wing-model aerial --json``.

    (speed None = at the minimum-power speed).
    """
    from wing_model.physics import aerial

    constants = {
        'k_induced': k_induced,
        'cd_profile': cd_profile,
        'cd_body': cd_body,
        'rho_air': rho_air,
        'g': g,
        'profile_power': profile_power,
    }
    geometry = (mass, span, chord, hull_diameter)
    u_mp = float(aerial.min_power_speed(*geometry, **constants))
    u_mr = float(aerial.max_range_speed(*geometry, **constants))
    at_mp = aerial.aerial_power(u_mp, *geometry, **constants)
    at_mr = aerial.aerial_power(u_mr, *geometry, **constants)
    u = u_mp if speed is None else speed
    at_u = aerial.aerial_power(u, *geometry, **constants)
    return {
        'min_power_speed_mps': u_mp,
        'min_power_W': float(at_mp.total),
        'max_range_speed_mps': u_mr,
        'max_range_power_W': float(at_mr.total),
        'speed_mps': float(u),
        'induced_power_W': float(at_u.induced),
        'profile_power_W': float(at_u.profile),
        'parasite_power_W': float(at_u.parasite),
        'total_power_W': float(at_u.total),
        'inputs': {
            'mass_kg': mass,
            'span_m': span,
            'chord_m': chord,
            'hull_diameter_m': hull_diameter,
            'speed_mps': speed,
            **constants,
            'wing_area': span * chord,
            'frontal_area': float(aerial.frontal_area(hull_diameter)),
        },
    }


def run(args) -> int:
    defaults = apply_model_flags(
        args,
        load_defaults(args.params if args.params else config_file('guillemot.yaml')),
        'profile_power',
    )
    vehicle, model, env = defaults.vehicle, defaults.model, defaults.environment
    mass = _value(args, 'mass', '--mass', 'mass', vehicle.mass)
    span = _value(args, 'span', '--span', 'span', vehicle.span)
    chord = _value(args, 'chord', '--chord', 'chord', vehicle.chord)
    hull = _value(args, 'hull_diameter', '--hull-diameter', 'hull_diameter', vehicle.hull_diameter)
    speed = None if args.speed is None else LIMITS['speed'].check('--speed', args.speed)
    profile = model.profile_power
    result = evaluate(
        mass,
        span,
        chord,
        hull,
        speed,
        k_induced=model.k_induced,
        cd_profile=model.cd_profile,
        cd_body=model.cd_body,
        rho_air=env.rho_air,
        g=env.g,
        profile_power=profile,
    )
    result['inputs']['params_file'] = str(defaults.source)
    if args.json:
        print(json.dumps(result))
        return 0
    where = 'minimum-power speed' if speed is None else 'given speed'
    rows = [
        ('minimum-power speed', result['min_power_speed_mps'], 'm/s'),
        ('minimum power', result['min_power_W'], 'W'),
        ('maximum-range speed', result['max_range_speed_mps'], 'm/s'),
        ('power at max-range speed', result['max_range_power_W'], 'W'),
        (f'speed ({where})', result['speed_mps'], 'm/s'),
        ('  induced power', result['induced_power_W'], 'W'),
        ('  profile power', result['profile_power_W'], 'W'),
        ('  parasite power', result['parasite_power_W'], 'W'),
        ('  total power', result['total_power_W'], 'W'),
    ]
    print(
        f'aerial model: mass {mass:g} kg, span {span:g} m, chord {chord:g} m, hull {hull:g} m, '
        f'profile power {profile}'
    )
    for label, value, unit in rows:
        print(f'{label:<28} {value:10.4g} {unit}')
    return 0
