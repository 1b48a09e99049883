# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``wing-model aquatic``: cycle-averaged thrust and power of one flapping-wing design in water."""

from __future__ import annotations

import argparse
import json
import math

from wing_model.cli.model_options import add_model_flags, apply_model_flags, AQUATIC
from wing_model.config import LIMITS, load_defaults, POWER_MODES, require_choice
from wing_model.paths import config_file

HELP = 'aquatic thrust and power of one wing design over one wingbeat (both wings)'

# (flag, args attribute, LIMITS key, help text); values in the flag's unit (degrees for *-deg).
_NUMBER_FLAGS = [
    ('--semi-span', 'semi_span', 'semi_span', 'wing length root to tip'),
    ('--chord', 'chord', 'chord', 'wing chord'),
    ('--retraction-deg', 'retraction_deg', 'retraction_deg', 'retraction (sweep-back) angle beta'),
    ('--roll-amplitude-deg', 'roll_amplitude_deg', 'roll_amplitude_deg', 'roll amplitude phi_0'),
    (
        '--pitch-amplitude-deg',
        'pitch_amplitude_deg',
        'pitch_amplitude_deg',
        'pitch amplitude theta_0',
    ),
    ('--phase-deg', 'phase_deg', 'phase_deg', 'phase psi of pitch ahead of roll'),
    ('--frequency', 'frequency', 'frequency', 'flapping frequency'),
    ('--speed', 'speed', 'speed', 'forward speed'),
    ('--n-elements', 'n_elements', 'n_elements', 'blade elements per wing'),
    ('--n-steps', 'n_steps', 'n_steps', 'time samples per cycle'),
]
_METAVARS = {'m': 'M', 'deg': 'DEG', 'Hz': 'HZ', 'm/s': 'MPS', '': 'N'}


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        'aquatic',
        help=HELP,
        description=HELP + '. Missing flags take the guillemot water gait and '
        'vehicle (config/guillemot.yaml or --params).',
    )
    # Numbers are read as text and validated in run(): one line naming the flag and range on error.
    for flag, attr, key, text in _NUMBER_FLAGS:
        limit = LIMITS[key]
        parser.add_argument(
            flag,
            dest=attr,
            metavar=_METAVARS.get(limit.unit, 'X'),
            help=f'{text}, {limit.describe()}',
        )
    parser.add_argument(
        '--power-mode',
        metavar='MODE',
        help='net: mean signed shaft power; positive: negative power not recovered '
        f'({", ".join(POWER_MODES)})',
    )
    add_model_flags(parser, *AQUATIC)
    parser.add_argument(
        '--no-added-mass', action='store_true', help='leave out the added-mass inertia'
    )
    parser.add_argument(
        '--no-gyroscopic', action='store_true', help='leave out gyroscopic inertial torques'
    )
    parser.add_argument(
        '--params', metavar='FILE', help='defaults file (default config/guillemot.yaml)'
    )
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.set_defaults(func=run)
    return parser


def resolve_inputs(args) -> dict:
    """All inputs of ``cycle_performance`` in SI/rad, flags over defaults (validated)."""
    from wing_model.physics import DEFAULT_PITCH_AXIS

    defaults = apply_model_flags(
        args,
        load_defaults(args.params if args.params else config_file('guillemot.yaml')),
        *AQUATIC,
    )
    vehicle, model, gait = defaults.vehicle, defaults.model, defaults.gait_water
    # SI fallbacks; a flag given in degrees is converted, a default stays exactly as loaded.
    fallback = {
        'semi_span': vehicle.semi_span,
        'chord': vehicle.chord,
        'retraction_deg': gait.retraction,
        'roll_amplitude_deg': gait.roll_amplitude,
        'pitch_amplitude_deg': gait.pitch_amplitude,
        'phase_deg': gait.phase,
        'frequency': gait.frequency,
        'speed': gait.speed,
        'n_elements': model.n_elements,
        'n_steps': model.n_steps,
    }
    given = {}
    for flag, attr, key, _text in _NUMBER_FLAGS:
        text = getattr(args, attr)
        if text is None:
            given[attr] = fallback[attr]
        else:
            value = LIMITS[key].check(flag, text)
            given[attr] = math.radians(value) if key.endswith('_deg') else value
    power_mode = (
        model.power_mode
        if args.power_mode is None
        else require_choice('--power-mode', args.power_mode, POWER_MODES)
    )
    return {
        'semi_span_m': given['semi_span'],
        'chord_m': given['chord'],
        'retraction_rad': given['retraction_deg'],
        'roll_amplitude_rad': given['roll_amplitude_deg'],
        'pitch_amplitude_rad': given['pitch_amplitude_deg'],
        'phase_rad': given['phase_deg'],
        'frequency_hz': given['frequency'],
        'forward_speed_mps': given['speed'],
        'fluid_density_kg_m3': defaults.environment.rho_water,
        'cl_max': model.cl_max,
        'cd_max': model.cd_max,
        'wing_thickness_m': vehicle.wing_thickness,
        'wing_density_kg_m3': vehicle.wing_density,
        'n_steps': given['n_steps'],
        'n_elements': given['n_elements'],
        'power_mode': power_mode,
        'retraction_model': model.retraction_model,
        'hydro_model': model.hydro_model,
        'added_mass': not args.no_added_mass,
        'added_pitch_inertia': not args.no_added_mass,
        'gyroscopic': not args.no_gyroscopic,
        'pitch_axis_chords': DEFAULT_PITCH_AXIS,
        'params_file': str(defaults.source),
    }


def evaluate(inputs: dict) -> dict:
    """Run ``cycle_performance`` on resolved inputs; the ``wing-model aquatic --json`` object."""
    from wing_model.physics import cycle_performance

    perf = cycle_performance(
        inputs['semi_span_m'],
        inputs['chord_m'],
        inputs['retraction_rad'],
        inputs['roll_amplitude_rad'],
        inputs['pitch_amplitude_rad'],
        inputs['phase_rad'],
        inputs['frequency_hz'],
        inputs['forward_speed_mps'],
        fluid_density=inputs['fluid_density_kg_m3'],
        cl_max=inputs['cl_max'],
        cd_max=inputs['cd_max'],
        wing_thickness=inputs['wing_thickness_m'],
        wing_density=inputs['wing_density_kg_m3'],
        n_steps=inputs['n_steps'],
        n_elements=inputs['n_elements'],
        power_mode=inputs['power_mode'],
        added_mass=inputs['added_mass'],
        gyroscopic=inputs['gyroscopic'],
        pitch_axis=inputs['pitch_axis_chords'],
        added_pitch=inputs['added_pitch_inertia'],
        retraction_model=inputs['retraction_model'],
        hydro_model=inputs['hydro_model'],
    )
    result = {
        'thrust_N': float(perf.thrust),
        'power_W': float(perf.power),
        'roll_power_W': float(perf.roll_power),
        'pitch_power_W': float(perf.pitch_power),
        'peak_roll_torque_Nm': float(perf.peak_roll_torque),
        'peak_pitch_torque_Nm': float(perf.peak_pitch_torque),
    }
    # Further outputs when the physics provides them (not part of the fixed contract).
    for field, key in (
        ('retraction_power', 'retraction_power_W'),
        ('vertical_force', 'vertical_force_N'),
    ):
        if field in perf._fields:
            result[key] = float(getattr(perf, field))
    result['inputs'] = inputs
    return result


def run(args) -> int:
    result = evaluate(resolve_inputs(args))
    if args.json:
        print(json.dumps(result))
        return 0
    i = result['inputs']
    print(
        f'aquatic model (both wings): semi-span {i["semi_span_m"]:g} m, chord {i["chord_m"]:g} m, '
        f'retraction {math.degrees(i["retraction_rad"]):g} deg, '
        f'roll {math.degrees(i["roll_amplitude_rad"]):g} deg, '
        f'pitch {math.degrees(i["pitch_amplitude_rad"]):g} deg, phase '
        f'{math.degrees(i["phase_rad"]):g} deg, '
        f'{i["frequency_hz"]:g} Hz, {i["forward_speed_mps"]:g} m/s, power mode {i["power_mode"]}, '
        f'retraction model {i["retraction_model"]}, hydro model {i["hydro_model"]}'
    )
    rows = [
        ('mean thrust', result['thrust_N'], 'N'),
        ('mean power', result['power_W'], 'W'),
        ('  roll power', result['roll_power_W'], 'W'),
        ('  pitch power', result['pitch_power_W'], 'W'),
        ('peak roll torque', result['peak_roll_torque_Nm'], 'N m'),
        ('peak pitch torque', result['peak_pitch_torque_Nm'], 'N m'),
    ]
    if 'vertical_force_N' in result:
        rows.append(('mean vertical force', result['vertical_force_N'], 'N (+ down)'))
    for label, value, unit in rows:
        print(f'{label:<20} {value:10.4g} {unit}')
    return 0
