# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``--hydro-model paper|unsteady`` on every command that evaluates the wing.

Also ``model.hydro_model`` in parameter and mission files, and the charts, mission energy and
benchmark it reaches.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
import sys

import pytest
from wing_model.cli.main import main
from wing_model.config import CHOICES, guillemot_defaults

ALLOWED = 'paper, unsteady'
GAIT = ['--roll-amplitude-deg', '30', '--pitch-amplitude-deg', '15', '--frequency', '1.5']
SWIM = (
    'mission:\n  name: swim\n  phases:\n'
    '    - {name: dive, medium: water, speed: 1.0, duration: 10.0,\n'
    '       gait: {frequency: 1.5, roll_amplitude_deg: 30, pitch_amplitude_deg: 15,'
    ' retraction_deg: 20}}\n'
)
#: every command that evaluates the wing, with arguments that keep it short
COMMANDS = [
    ['aquatic'],
    ['chart', 'fig7'],
    ['mission-energy', 'guillemot'],
    ['optimize', 'guillemot'],
    ['reproduce'],
]


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def _one_error_line(capsys) -> str:
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert captured.out == ''
    return lines[0]


def test_the_choice_comes_from_the_physics_layer_and_defaults_to_paper():
    from wing_model.physics import DEFAULT_HYDRO_MODEL, HYDRO_MODELS

    assert CHOICES['hydro_model'] == HYDRO_MODELS == ('paper', 'unsteady')
    assert guillemot_defaults().model.hydro_model == DEFAULT_HYDRO_MODEL == 'paper'


@pytest.mark.parametrize('argv', COMMANDS, ids=lambda a: a[0])
def test_unknown_hydro_model_is_one_line_exit_2(capsys, argv):
    assert main([*argv, '--hydro-model', 'theodorsen']) == 2
    line = _one_error_line(capsys)
    assert '--hydro-model' in line and ALLOWED in line and "'theodorsen'" in line


@pytest.mark.parametrize('argv', COMMANDS, ids=lambda a: a[0])
def test_every_command_lists_the_flag_in_its_help(capsys, argv):
    with pytest.raises(SystemExit) as done:
        main([argv[0], '--help'])
    assert done.value.code == 0
    text = ' '.join(capsys.readouterr().out.split())
    assert '--hydro-model MODEL' in text and f'({ALLOWED})' in text


@pytest.mark.parametrize('model', ['paper', 'unsteady'])
def test_aquatic_echoes_the_flag_in_its_inputs(capsys, model):
    result = _json(capsys, ['aquatic', *GAIT, '--hydro-model', model, '--json'])
    assert result['inputs']['hydro_model'] == model
    assert math.isfinite(result['thrust_N']) and math.isfinite(result['power_W'])


def test_aquatic_text_names_the_hydro_model(capsys):
    assert main(['aquatic', '--hydro-model', 'unsteady']) == 0
    assert 'hydro model unsteady' in capsys.readouterr().out.splitlines()[0]


def test_aquatic_unsteady_gives_another_thrust_than_paper(capsys):
    paper = _json(capsys, ['aquatic', *GAIT, '--json'])
    unsteady = _json(capsys, ['aquatic', *GAIT, '--hydro-model', 'unsteady', '--json'])
    assert paper['inputs']['hydro_model'] == 'paper'
    assert abs(unsteady['thrust_N'] - paper['thrust_N']) > 1e-3 * abs(paper['thrust_N'])
    # the flag changes the hydrodynamics only: everything else it was given is the same
    same = {k: v for k, v in paper['inputs'].items() if k != 'hydro_model'}
    assert same == {k: v for k, v in unsteady['inputs'].items() if k != 'hydro_model'}


def test_aquatic_passes_the_model_to_cycle_performance(capsys):
    from wing_model.physics import cycle_performance

    result = _json(capsys, ['aquatic', *GAIT, '--hydro-model', 'unsteady', '--json'])
    i = result['inputs']
    direct = cycle_performance(
        i['semi_span_m'],
        i['chord_m'],
        i['retraction_rad'],
        i['roll_amplitude_rad'],
        i['pitch_amplitude_rad'],
        i['phase_rad'],
        i['frequency_hz'],
        i['forward_speed_mps'],
        fluid_density=i['fluid_density_kg_m3'],
        cl_max=i['cl_max'],
        cd_max=i['cd_max'],
        wing_thickness=i['wing_thickness_m'],
        wing_density=i['wing_density_kg_m3'],
        n_steps=i['n_steps'],
        n_elements=i['n_elements'],
        hydro_model='unsteady',
    )
    assert result['thrust_N'] == float(direct.thrust)
    assert result['power_W'] == float(direct.power)


@pytest.mark.parametrize('model', ['paper', 'unsteady'])
def test_mission_energy_echoes_the_flag_in_its_inputs(capsys, tmp_path, model):
    mission = tmp_path / 'swim.yaml'
    mission.write_text(SWIM)
    result = _json(capsys, ['mission-energy', str(mission), '--hydro-model', model, '--json'])
    assert result['inputs']['hydro_model'] == model
    assert math.isfinite(result['total_energy_J'])


def test_mission_energy_follows_the_flag_and_the_mission_file(capsys, tmp_path):
    mission = tmp_path / 'swim.yaml'
    mission.write_text(SWIM)
    paper = _json(capsys, ['mission-energy', str(mission), '--json'])
    unsteady = _json(
        capsys, ['mission-energy', str(mission), '--json', '--hydro-model', 'unsteady']
    )
    assert paper['total_energy_J'] != pytest.approx(unsteady['total_energy_J'], rel=1e-6)
    # a mission may choose the model for itself; the command line still has the last word
    mission.write_text(SWIM.replace('  phases:', '  vehicle: {hydro_model: unsteady}\n  phases:'))
    own = _json(capsys, ['mission-energy', str(mission), '--json'])
    assert own['inputs']['hydro_model'] == 'unsteady'
    assert own['total_energy_J'] == pytest.approx(unsteady['total_energy_J'], rel=1e-12)
    back = _json(capsys, ['mission-energy', str(mission), '--json', '--hydro-model', 'paper'])
    assert back['total_energy_J'] == pytest.approx(paper['total_energy_J'], rel=1e-12)


def test_mission_energy_passes_the_model_to_cycle_performance():
    from wing_model.mission import load_mission
    from wing_model.mission.energy import evaluate_batch, mission_constants
    from wing_model.physics import cycle_performance

    seen = []

    def spy(*args, **kwargs):
        seen.append(kwargs['hydro_model'])
        return cycle_performance(*args, **kwargs)

    mission = load_mission('guillemot')
    constants = mission_constants(mission)
    for model in ('paper', 'unsteady'):
        chosen = dataclasses.replace(
            constants, model=dataclasses.replace(constants.model, hydro_model=model)
        )
        evaluate_batch(mission, constants=chosen, _cycle=spy)
        assert seen and set(seen) == {model}
        seen.clear()


@pytest.mark.parametrize('model', ['paper', 'unsteady'])
def test_optimize_echoes_the_flag_in_its_inputs(capsys, tmp_path, model):
    mission = tmp_path / 'swim.yaml'
    mission.write_text(SWIM)
    argv = ['optimize', str(mission), '--json', '--maxiter', '3', '--popsize', '4']
    result = _json(capsys, [*argv, '--hydro-model', model])
    assert result['inputs']['hydro_model'] == model


def test_chart_passes_the_flag_to_the_chart_constants(monkeypatch, tmp_path, capsys):
    from matplotlib.figure import Figure
    from wing_model.cli import chart
    from wing_model.design import charts

    seen = []
    real = chart.compute

    def spy(name, constants, **kwargs):
        seen.append(constants['hydro_model'])
        return real(name, constants, **kwargs)

    monkeypatch.setattr(chart, 'compute', spy)
    monkeypatch.setattr(charts, 'plot_chart', lambda _chart: Figure(figsize=(1, 1)))  # fast
    args = ['chart', 'fig7', '--resolution', '3', '--out', str(tmp_path)]
    assert main([*args, '--hydro-model', 'unsteady']) == 0
    assert main(args) == 0
    assert seen == ['unsteady', 'paper']
    assert (tmp_path / 'fig7.png').is_file()
    capsys.readouterr()


def test_charts_differ_between_hydro_models():
    from wing_model.design.charts import chart_constants, fig6_chart

    base = chart_constants(guillemot_defaults())
    assert base['hydro_model'] == 'paper'
    paper = fig6_chart(base, resolution=3)
    unsteady = fig6_chart({**base, 'hydro_model': 'unsteady'}, resolution=3)
    assert 'hydro model paper' in paper.title and 'hydro model unsteady' in unsteady.title
    assert paper.thrust.shape == unsteady.thrust.shape
    assert not (paper.thrust == unsteady.thrust).all()


def test_parameter_file_with_unknown_hydro_model_is_one_line_exit_2(capsys, tmp_path):
    text = guillemot_defaults().source.read_text()
    assert 'hydro_model: paper' in text
    bad = tmp_path / 'defaults.yaml'
    bad.write_text(text.replace('hydro_model: paper', 'hydro_model: theodorsen'))
    assert main(['aquatic', '--params', str(bad)]) == 2
    line = _one_error_line(capsys)
    assert str(bad) in line and 'model.hydro_model' in line and ALLOWED in line


def test_parameter_file_value_is_used_and_the_flag_overrides_it(capsys, tmp_path):
    text = guillemot_defaults().source.read_text()
    mine = tmp_path / 'defaults.yaml'
    mine.write_text(text.replace('hydro_model: paper', 'hydro_model: unsteady'))
    own = _json(capsys, ['aquatic', '--params', str(mine), '--json'])
    assert own['inputs']['hydro_model'] == 'unsteady'
    flag = _json(capsys, ['aquatic', '--params', str(mine), '--hydro-model', 'paper', '--json'])
    assert flag['inputs']['hydro_model'] == 'paper'


def test_mission_file_with_unknown_hydro_model_is_one_line_exit_2(capsys, tmp_path):
    mission = tmp_path / 'bad.yaml'
    mission.write_text(SWIM.replace('  phases:', '  vehicle: {hydro_model: wagner}\n  phases:'))
    assert main(['mission-energy', str(mission)]) == 2
    line = _one_error_line(capsys)
    assert 'hydro_model' in line and ALLOWED in line


def test_benchmark_takes_the_flag_and_echoes_it(monkeypatch, capsys):
    root = Path(__file__).resolve().parents[2]
    monkeypatch.syspath_prepend(str(root / 'benchmarks'))
    sys.modules.pop('bench_physics', None)
    import bench_physics

    calls = []
    real = bench_physics.run_batch

    def small(U, f, phi0, th0, workers=1, hydro_model='paper'):
        calls.append(hydro_model)
        return real(U, f, phi0, th0, workers=workers, hydro_model=hydro_model)

    grid = bench_physics.fig6_grid()
    monkeypatch.setattr(bench_physics, 'run_batch', small)
    monkeypatch.setattr(bench_physics, 'fig6_grid', lambda: [a[:1, :1, :5, :5] for a in grid])
    argv = ['--json', '--repeat', '1', '--single-subset', '10', '--hydro-model', 'unsteady']
    assert bench_physics.main(argv) == 0
    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert result['hydro_model'] == 'unsteady' and set(calls) == {'unsteady'}
    with pytest.raises(SystemExit) as bad:
        bench_physics.main(['--hydro-model', 'wagner'])
    assert bad.value.code == 2
    assert '--hydro-model' in capsys.readouterr().err
