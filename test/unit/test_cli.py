# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model aquatic`` and ``wing-model aerial``.

JSON contract, defaults, one-line user errors.
"""

from __future__ import annotations

import json
import math
import subprocess

import pytest
from support.cli import console_script
from wing_model.cli.main import main
from wing_model.config import guillemot_defaults

WING_MODEL = console_script(
    'wing-model'
)  # beside the interpreter (pip) or in lib/wing_model (colcon)

AQUATIC_KEYS = {
    'thrust_N',
    'power_W',
    'roll_power_W',
    'pitch_power_W',
    'peak_roll_torque_Nm',
    'peak_pitch_torque_Nm',
    'inputs',
}
AQUATIC_INPUT_KEYS = {
    'semi_span_m',
    'chord_m',
    'retraction_rad',
    'roll_amplitude_rad',
    'pitch_amplitude_rad',
    'phase_rad',
    'frequency_hz',
    'forward_speed_mps',
    'fluid_density_kg_m3',
    'cl_max',
    'cd_max',
    'wing_thickness_m',
    'wing_density_kg_m3',
    'n_steps',
    'n_elements',
    'power_mode',
    'added_mass',
    'gyroscopic',
    'pitch_axis_chords',
}
AERIAL_KEYS = {
    'min_power_speed_mps',
    'min_power_W',
    'max_range_speed_mps',
    'induced_power_W',
    'profile_power_W',
    'parasite_power_W',
    'inputs',
}
AERIAL_INPUT_KEYS = {
    'mass_kg',
    'span_m',
    'chord_m',
    'hull_diameter_m',
    'k_induced',
    'cd_profile',
    'cd_body',
    'rho_air',
    'g',
    'wing_area',
    'frontal_area',
}


def run_json(capsys, argv):
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.count('\n') == 1  # exactly one JSON object on one line
    return json.loads(out)


# --------------------------------------------------------------------------- aerial


def test_aerial_defaults_json(capsys):
    from wing_model.physics import aerial

    result = run_json(capsys, ['aerial', '--json'])
    assert AERIAL_KEYS <= result.keys() and AERIAL_INPUT_KEYS <= result['inputs'].keys()
    d = guillemot_defaults()
    inp = result['inputs']
    assert inp['mass_kg'] == d.vehicle.mass and inp['span_m'] == pytest.approx(2 * 0.291 + 0.101)
    assert inp['k_induced'] == 1.2 and inp['rho_air'] == 1.225 and inp['g'] == 9.81
    assert inp['wing_area'] == pytest.approx(inp['span_m'] * inp['chord_m'])
    assert inp['frontal_area'] == pytest.approx(math.pi * inp['hull_diameter_m'] ** 2 / 4)
    const = {k: inp[k] for k in ('k_induced', 'cd_profile', 'cd_body', 'rho_air', 'g')}
    geometry = (inp['mass_kg'], inp['span_m'], inp['chord_m'], inp['hull_diameter_m'])
    u_mp = float(aerial.min_power_speed(*geometry, **const))
    assert result['min_power_speed_mps'] == u_mp
    assert result['max_range_speed_mps'] == pytest.approx(3**0.25 * u_mp, rel=1e-12)
    # without --speed the breakdown is at the minimum-power speed: the 3:1 rule holds
    assert result['induced_power_W'] == pytest.approx(
        3 * (result['profile_power_W'] + result['parasite_power_W'])
    )
    assert result['min_power_W'] == pytest.approx(
        result['induced_power_W'] + result['profile_power_W'] + result['parasite_power_W']
    )


def test_aerial_flags_and_speed(capsys):
    result = run_json(
        capsys,
        [
            'aerial',
            '--mass',
            '1.0',
            '--span',
            '1',
            '--chord',
            '0.1',
            '--hull-diameter',
            '0.1',
            '--speed',
            '10',
            '--json',
        ],
    )
    inp = result['inputs']
    assert (inp['mass_kg'], inp['span_m'], inp['chord_m'], inp['hull_diameter_m']) == (
        1.0,
        1.0,
        0.1,
        0.1,
    )
    # hand computation with the file's constants: P_pro = 0.5 rho (b c) U^3 C_Dpro
    assert result['speed_mps'] == 10.0
    assert result['profile_power_W'] == pytest.approx(
        0.5 * 1.225 * 0.1 * 1000 * inp['cd_profile'], rel=1e-12
    )
    assert result['induced_power_W'] == pytest.approx(
        2 * 1.2 * 9.81**2 / (math.pi * 1.225 * 10.0), rel=1e-12
    )
    assert result['parasite_power_W'] == pytest.approx(
        0.5 * 1.225 * math.pi * 0.01 / 4 * 1000 * inp['cd_body'], rel=1e-12
    )


def test_aerial_profile_power_flag(capsys):
    # default: the config's model.profile_power (paper), echoed in inputs
    assert (
        run_json(capsys, ['aerial', '--json'])['inputs']['profile_power']
        == guillemot_defaults().model.profile_power
    )
    result = run_json(capsys, ['aerial', '--profile-power', 'pennycuick', '--json'])
    assert result['inputs']['profile_power'] == 'pennycuick'
    # constant profile power: at U_mp induced is three times parasite power (profile left out of
    # the 3:1 rule)
    assert result['induced_power_W'] == pytest.approx(3 * result['parasite_power_W'], rel=1e-10)
    proc = subprocess.run(
        [str(WING_MODEL), 'aerial', '--profile-power', 'bogus'],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 2 and proc.stdout == ''
    assert proc.stderr.splitlines() == [
        "wing-model aerial: error: --profile-power: 'bogus' is not "
        'allowed; allowed paper, pennycuick'
    ]


def test_aerial_table(capsys):
    assert main(['aerial']) == 0
    out = capsys.readouterr().out
    assert 'minimum-power speed' in out and 'maximum-range speed' in out and 'induced power' in out


# --------------------------------------------------------------------------- aquatic


def test_aquatic_json_equals_cycle_performance(capsys):
    from wing_model.physics import cycle_performance

    result = run_json(
        capsys,
        [
            'aquatic',
            '--semi-span',
            '0.3',
            '--chord',
            '0.08',
            '--retraction-deg',
            '20',
            '--roll-amplitude-deg',
            '30',
            '--pitch-amplitude-deg',
            '15',
            '--phase-deg',
            '90',
            '--frequency',
            '2',
            '--speed',
            '1.2',
            '--n-elements',
            '12',
            '--n-steps',
            '32',
            '--json',
        ],
    )
    assert AQUATIC_KEYS <= result.keys() and AQUATIC_INPUT_KEYS <= result['inputs'].keys()
    inp = result['inputs']
    assert inp['semi_span_m'] == 0.3 and inp['chord_m'] == 0.08
    assert inp['retraction_rad'] == pytest.approx(math.radians(20), rel=1e-15)
    assert inp['roll_amplitude_rad'] == pytest.approx(math.radians(30), rel=1e-15)
    assert inp['phase_rad'] == pytest.approx(math.pi / 2, rel=1e-15)
    assert (inp['n_elements'], inp['n_steps'], inp['power_mode']) == (12, 32, 'net')
    d = guillemot_defaults()
    assert (
        inp['fluid_density_kg_m3'] == d.environment.rho_water and inp['cl_max'] == d.model.cl_max
    )
    direct = cycle_performance(
        0.3,
        0.08,
        math.radians(20),
        math.radians(30),
        math.radians(15),
        math.pi / 2,
        2.0,
        1.2,
        fluid_density=d.environment.rho_water,
        cl_max=d.model.cl_max,
        cd_max=d.model.cd_max,
        wing_thickness=d.vehicle.wing_thickness,
        wing_density=d.vehicle.wing_density,
        n_steps=32,
        n_elements=12,
        power_mode='net',
        added_mass=True,
        gyroscopic=True,
    )
    assert result['thrust_N'] == pytest.approx(float(direct.thrust), rel=1e-12, abs=1e-15)
    assert result['power_W'] == pytest.approx(float(direct.power), rel=1e-12, abs=1e-15)
    assert result['roll_power_W'] == pytest.approx(float(direct.roll_power), rel=1e-12, abs=1e-15)
    assert result['pitch_power_W'] == pytest.approx(
        float(direct.pitch_power), rel=1e-12, abs=1e-15
    )
    assert result['peak_roll_torque_Nm'] == pytest.approx(
        float(direct.peak_roll_torque), rel=1e-12
    )
    assert result['peak_pitch_torque_Nm'] == pytest.approx(
        float(direct.peak_pitch_torque), rel=1e-12
    )


def test_aquatic_defaults_are_the_water_gait(capsys):
    result = run_json(capsys, ['aquatic', '--json'])
    d = guillemot_defaults()
    inp, gait = result['inputs'], d.gait_water
    assert inp['frequency_hz'] == 2.5 and inp['forward_speed_mps'] == 1.5
    assert (
        inp['roll_amplitude_rad'] == gait.roll_amplitude
        and inp['pitch_amplitude_rad'] == gait.pitch_amplitude
    )
    assert inp['semi_span_m'] == d.vehicle.semi_span and inp['n_elements'] == d.model.n_elements
    assert result['thrust_N'] > 0  # the default guillemot water gait swims forward


def test_aquatic_switches_change_the_result(capsys):
    base = run_json(capsys, ['aquatic', '--json'])
    positive = run_json(capsys, ['aquatic', '--power-mode', 'positive', '--json'])
    assert positive['inputs']['power_mode'] == 'positive'
    assert (
        positive['power_W'] >= base['power_W']
    )  # discarding regenerated power cannot lower the mean
    no_am = run_json(capsys, ['aquatic', '--no-added-mass', '--json'])
    assert no_am['inputs']['added_mass'] is False
    assert no_am['peak_roll_torque_Nm'] != base['peak_roll_torque_Nm']
    assert no_am['thrust_N'] == pytest.approx(
        base['thrust_N'], rel=1e-12
    )  # inertia does not change thrust


def test_aquatic_table(capsys):
    assert main(['aquatic', '--n-steps', '16', '--n-elements', '5']) == 0
    out = capsys.readouterr().out
    assert 'mean thrust' in out and 'mean power' in out


# --------------------------------------------------------------------------- errors and help

BAD_INPUTS = [
    ('aquatic', '--semi-span', '-0.2', 'out of range'),
    ('aquatic', '--semi-span', '0', 'out of range'),
    ('aquatic', '--chord', 'nan', 'not a finite number'),
    ('aquatic', '--chord', 'inf', 'not a finite number'),
    ('aquatic', '--roll-amplitude-deg', '95', 'out of range'),
    ('aquatic', '--pitch-amplitude-deg', '-5', 'out of range'),
    ('aquatic', '--retraction-deg', 'NaN', 'not a finite number'),
    ('aquatic', '--phase-deg', '200', 'out of range'),
    ('aquatic', '--frequency', '0', 'out of range'),
    ('aquatic', '--speed', '0', 'out of range'),
    ('aquatic', '--speed', '-1.5', 'out of range'),
    ('aquatic', '--speed', 'fast', 'not a number'),
    ('aquatic', '--n-elements', '0', 'out of range'),
    ('aquatic', '--n-steps', '2.5', 'not an integer'),
    ('aquatic', '--power-mode', 'gross', 'not allowed'),
    ('aerial', '--mass', '0', 'out of range'),
    ('aerial', '--span', '-1', 'out of range'),
    ('aerial', '--chord', '-inf', 'not a finite number'),
    ('aerial', '--hull-diameter', '-0.1', 'out of range'),
    ('aerial', '--speed', 'nan', 'not a finite number'),
]


@pytest.mark.parametrize('command, flag, value, what', BAD_INPUTS)
def test_bad_input_one_line_exit_2(capsys, command, flag, value, what):
    assert main([command, f'{flag}={value}']) == 2  # "=" form: argparse takes "-inf" for an option
    captured = capsys.readouterr()
    assert captured.out == ''
    lines = captured.err.splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith(f'wing-model {command}: error: {flag}: ')
    assert what in lines[0]
    assert 'allowed' in lines[0]


@pytest.mark.parametrize('command', ['aquatic', 'aerial'])
def test_bad_params_file(tmp_path, capsys, command):
    missing = tmp_path / 'missing.yaml'
    assert main([command, '--params', str(missing)]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [f'wing-model {command}: error: {missing}: file not found']
    broken = tmp_path / 'broken.yaml'
    broken.write_text('/**: [\n')
    assert main([command, '--params', str(broken)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and str(broken) in err[0] and 'invalid YAML' in err[0]


def test_params_file_values_are_used(tmp_path, capsys):
    from wing_model.paths import config_file

    heavy = tmp_path / 'heavy.yaml'
    heavy.write_text(
        config_file('guillemot.yaml').read_text().replace('mass: 0.979', 'mass: 1.958')
    )
    base = run_json(capsys, ['aerial', '--json'])
    doubled = run_json(capsys, ['aerial', '--params', str(heavy), '--json'])
    assert doubled['inputs']['mass_kg'] == 1.958
    # U_mp ~ m^(1/2): doubling mass raises the minimum-power speed by sqrt(2)
    assert doubled['min_power_speed_mps'] == pytest.approx(
        math.sqrt(2) * base['min_power_speed_mps'], rel=1e-12
    )


@pytest.mark.parametrize(
    'command, flag', [('aquatic', '--roll-amplitude-deg'), ('aerial', '--hull-diameter')]
)
def test_help(capsys, command, flag):
    with pytest.raises(SystemExit) as exc:
        main([command, '--help'])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert flag in out and '--json' in out and '--params' in out


def test_console_script_subprocess():
    proc = subprocess.run(
        [str(WING_MODEL), 'aerial', '--mass', '0.5', '--json'],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    result = json.loads(proc.stdout)
    assert result['inputs']['mass_kg'] == 0.5 and AERIAL_KEYS <= result.keys()
    proc = subprocess.run(
        [str(WING_MODEL), 'aquatic', '--frequency', 'nan'],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        'wing-model aquatic: error: --frequency: nan is not a finite number; allowed (0, 100] Hz'
    ]
    assert 'Traceback' not in proc.stderr
