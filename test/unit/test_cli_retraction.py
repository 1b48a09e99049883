# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``--retraction-model fold|sweep`` on every command that evaluates the wing.

Also ``model.retraction_model`` in parameter and mission files.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from wing_model.cli.main import main
from wing_model.config import guillemot_defaults

GAIT = [
    '--chord',
    '0.075',
    '--roll-amplitude-deg',
    '30',
    '--pitch-amplitude-deg',
    '15',
    '--frequency',
    '1.5',
    '--speed',
    '1.0',
]


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_aquatic_folds_by_default_and_sweep_gives_the_swept_wing(capsys):
    from wing_model.physics import cycle_performance

    folded = _json(
        capsys, ['aquatic', '--semi-span', '0.3', '--retraction-deg', '45', *GAIT, '--json']
    )
    assert folded['inputs']['retraction_model'] == 'fold'
    projected = _json(
        capsys,
        [
            'aquatic',
            '--semi-span',
            str(0.3 * math.cos(math.radians(45))),
            '--retraction-deg',
            '0',
            *GAIT,
            '--json',
        ],
    )
    assert folded['thrust_N'] == pytest.approx(projected['thrust_N'], rel=1e-10)
    assert folded['power_W'] == pytest.approx(projected['power_W'], rel=1e-9)
    swept = _json(
        capsys,
        [
            'aquatic',
            '--semi-span',
            '0.3',
            '--retraction-deg',
            '45',
            *GAIT,
            '--retraction-model',
            'sweep',
            '--json',
        ],
    )
    assert swept['inputs']['retraction_model'] == 'sweep'
    i = swept['inputs']
    direct = cycle_performance(
        0.3,
        0.075,
        math.radians(45),
        math.radians(30),
        math.radians(15),
        i['phase_rad'],
        1.5,
        1.0,
        fluid_density=i['fluid_density_kg_m3'],
        cl_max=i['cl_max'],
        cd_max=i['cd_max'],
        wing_thickness=i['wing_thickness_m'],
        wing_density=i['wing_density_kg_m3'],
        retraction_model='sweep',
    )
    assert swept['thrust_N'] == float(direct.thrust) and swept['power_W'] == float(direct.power)
    assert abs(swept['thrust_N'] - folded['thrust_N']) > 0.01 * abs(folded['thrust_N'])


@pytest.mark.parametrize(
    'argv',
    [
        ['aquatic'],
        ['mission-energy', 'guillemot'],
        ['optimize', 'guillemot'],
        ['chart', 'fig7'],
    ],
)
def test_unknown_retraction_model_is_one_line_exit_2(capsys, argv):
    assert main([*argv, '--retraction-model', 'folded']) == 2
    err = capsys.readouterr().err.strip()
    assert '\n' not in err
    assert '--retraction-model' in err and 'fold, sweep' in err


def test_mission_energy_follows_the_flag_and_echoes_it(capsys, tmp_path):
    mission = tmp_path / 'swim.yaml'
    mission.write_text(
        'mission:\n  name: swim\n  phases:\n'
        '    - {name: dive, medium: water, speed: 1.0, duration: 10.0,\n'
        '       gait: {frequency: 1.5, roll_amplitude_deg: 30, pitch_amplitude_deg: 15,'
        ' retraction_deg: 40}}\n'
    )
    fold = _json(capsys, ['mission-energy', str(mission), '--json'])
    sweep = _json(
        capsys, ['mission-energy', str(mission), '--json', '--retraction-model', 'sweep']
    )
    assert (
        fold['inputs']['retraction_model'] == 'fold'
        and sweep['inputs']['retraction_model'] == 'sweep'
    )
    assert fold['total_energy_J'] != pytest.approx(sweep['total_energy_J'], rel=1e-3)
    # a mission may choose the reading for itself; the command line still has the last word
    text = mission.read_text().replace(
        '  phases:', '  vehicle: {retraction_model: sweep}\n  phases:'
    )
    mission.write_text(text)
    own = _json(capsys, ['mission-energy', str(mission), '--json'])
    assert own['total_energy_J'] == pytest.approx(sweep['total_energy_J'], rel=1e-12)
    assert _json(capsys, ['mission-energy', str(mission), '--json', '--retraction-model', 'fold'])[
        'total_energy_J'
    ] == pytest.approx(fold['total_energy_J'], rel=1e-12)


def test_mission_file_with_unknown_retraction_model_is_one_line_exit_2(capsys, tmp_path):
    mission = tmp_path / 'bad.yaml'
    mission.write_text(
        'mission:\n  name: bad\n  vehicle: {retraction_model: bent}\n  phases:\n'
        '    - {name: cruise, medium: air, speed: 15.0, duration: 10.0}\n'
    )
    assert main(['mission-energy', str(mission)]) == 2
    err = capsys.readouterr().err.strip()
    assert '\n' not in err and 'retraction_model' in err and 'fold, sweep' in err


def test_parameter_file_with_unknown_retraction_model_is_one_line_exit_2(capsys, tmp_path):
    text = (
        guillemot_defaults()
        .source.read_text()
        .replace('retraction_model: fold', 'retraction_model: folded')
    )
    bad = tmp_path / 'defaults.yaml'
    bad.write_text(text)
    assert main(['aquatic', '--params', str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert '\n' not in err and 'model.retraction_model' in err and 'fold, sweep' in err


def test_chart_fig7_under_fold_and_sweep_differ_only_with_retraction(tmp_path):
    from wing_model.config import CHOICES
    from wing_model.design.charts import chart_constants, fig7_chart

    assert CHOICES['retraction_model'] == ('fold', 'sweep')
    base = chart_constants(guillemot_defaults())
    fold = fig7_chart(base, resolution=5)
    sweep = fig7_chart({**base, 'retraction_model': 'sweep'}, resolution=5)
    zero = np.isclose(fold.rows.values, 0.0)  # rows: retraction β, columns: semi-span
    assert zero.sum() == 1
    assert np.array_equal(fold.power[zero], sweep.power[zero])
    assert not np.allclose(fold.power[~zero], sweep.power[~zero])
