# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Design optimiser: analytic optimum of an aerial-only mission.

Grid check with the thrust constraint.
"""

from __future__ import annotations

import functools
import json
import math

import numpy as np
import pytest
from support.missions import mission_from_text
from wing_model.cli.main import main
from wing_model.config import guillemot_defaults
from wing_model.design.optimize import (
    DesignBounds,
    MissionEvaluator,
    optimize_design,
    with_power_mode,
)
from wing_model.design.pareto import pareto_front
from wing_model.errors import UserError
from wing_model.mission import load_mission
from wing_model.mission.energy import Design, mission_constants, mission_energy

C = guillemot_defaults()
DEG45 = math.radians(45.0)


mission_file = functools.partial(mission_from_text, defaults=C)


def test_aerial_only_optimum_matches_closed_form(tmp_path):
    # P(s, c) = A / b^2 + B b c + parasite, b = 2 s + d, S = b c: P rises with c (optimum at the
    # lower bound) and dP/db = -2 A / b^3 + B c = 0 gives b^3 = 2 A / (B c).
    u = 19.1
    mission = mission_file(
        tmp_path,
        f"""
        mission:
          name: air_only
          phases: [{{name: fly, medium: air, speed: {u}, duration: 100.0}}]
    """,
    )
    v, m, e = C.vehicle, C.model, C.environment
    c_lo = 0.05
    a = 2 * m.k_induced * v.mass**2 * e.g**2 / (math.pi * e.rho_air * u)
    b = 0.5 * e.rho_air * u**3 * m.cd_profile
    s_opt = ((2 * a / (b * c_lo)) ** (1 / 3) - v.hull_diameter) / 2
    bounds = DesignBounds(semi_span=(0.1, 1.5), chord=(c_lo, 0.2))
    assert 0.1 < s_opt < 1.5
    result = optimize_design(mission, C, bounds=bounds, seed=1)
    assert result.design.semi_span == pytest.approx(s_opt, rel=5e-3)
    assert result.design.chord == pytest.approx(c_lo, rel=5e-3)
    assert result.thrust_N == {} and result.feasible


@pytest.fixture
def swim_mission(tmp_path):
    return mission_file(
        tmp_path,
        """
        mission:
          name: swim
          phases:
            - {name: fly, medium: air, speed: 19.1, distance: 5000.0}
            - {name: swim, medium: water, speed: 1.5, duration: 300.0}
    """,
    )


def test_constrained_optimum_beats_a_brute_force_grid(swim_mission):
    # Two free variables (pitch amplitude, frequency); the rest pinned by equal bounds.
    pinned = {
        'semi_span': (0.3, 0.3),
        'chord': (0.08, 0.08),
        'retraction': (0.0, 0.0),
        'roll_amplitude': (math.radians(25.0), math.radians(25.0)),
    }
    bounds = DesignBounds(pitch_amplitude=(0.0, DEG45), frequency=(0.5, 4.0), **pinned)
    result = optimize_design(swim_mission, C, bounds=bounds, seed=3)
    assert result.feasible
    pitch, freq = np.meshgrid(np.linspace(0.0, DEG45, 61), np.linspace(0.5, 4.0, 61))
    n = pitch.size
    x = np.array(
        [
            np.full(n, 0.3),
            np.full(n, 0.08),
            np.zeros(n),
            np.full(n, math.radians(25.0)),
            pitch.ravel(),
            freq.ravel(),
        ]
    )
    ev = MissionEvaluator(swim_mission, C)
    energy, margin = ev.energy(x), ev.thrust_margin(x)[0]
    feasible = margin >= 0
    assert feasible.any() and not feasible.all()  # the constraint is active on this grid
    best_grid = energy[feasible].min()
    assert result.energy.total_energy_J <= best_grid * (1 + 1e-9)
    assert result.energy.total_energy_J >= best_grid * 0.97  # and the grid is not far off


def test_guillemot_optimum_respects_bounds_and_thrust_constraint():
    mission = load_mission('guillemot')
    constants = mission_constants(mission)
    bounds = DesignBounds()
    generations = []
    result = optimize_design(
        mission,
        constants,
        bounds=bounds,
        seed=0,
        progress=lambda g, best: generations.append((g, best)),
    )
    for name, (lo, hi) in zip(
        ('semi_span', 'chord', 'retraction', 'roll_amplitude', 'pitch_amplitude', 'frequency'),
        bounds.as_list(),
        strict=True,
    ):
        assert lo <= getattr(result.design, name) <= hi
    for angle in (
        result.design.retraction,
        result.design.roll_amplitude,
        result.design.pitch_amplitude,
    ):
        assert angle <= DEG45
    assert result.feasible
    assert result.thrust_N['1.5'] >= result.drag_N['1.5']
    assert result.converged
    assert generations and generations[-1][0] == result.generations
    # both cruise legs fly the same distance at the same speed with the same wing
    energy = {p.name: p.energy_J for p in result.energy.phases}
    assert energy['cruise_out'] == pytest.approx(energy['cruise_back'])


def test_same_seed_same_design(swim_mission):
    bounds = DesignBounds(semi_span=(0.2, 0.4))
    a = optimize_design(swim_mission, C, bounds=bounds, seed=7, maxiter=20)
    b = optimize_design(swim_mission, C, bounds=bounds, seed=7, maxiter=20)
    assert a.design == b.design


def test_pareto_front_is_non_dominated_and_feasible(swim_mission):
    front = pareto_front(swim_mission, C, seed=0, pop_size=24, generations=15)
    assert front
    aerial = [p.aerial_energy_J for p in front]
    aquatic = [p.aquatic_energy_J for p in front]
    assert aerial == sorted(aerial)
    assert all(aquatic[i] >= aquatic[i + 1] for i in range(len(front) - 1))
    ev = MissionEvaluator(swim_mission, C)
    for p in front:
        d = p.design
        x = np.array(
            [
                [d['semi_span_m']],
                [d['chord_m']],
                [math.radians(d['retraction_deg'])],
                [math.radians(d['roll_amplitude_deg'])],
                [math.radians(d['pitch_amplitude_deg'])],
                [d['frequency_hz']],
            ]
        )
        assert ev.thrust_margin(x)[0, 0] >= 0.0


def test_cli_optimize_json_contract(capsys, tmp_path):
    path = tmp_path / 'm.yaml'
    path.write_text(
        'mission: {name: s, phases: [{name: fly, medium: air, speed: 15.0, duration: 10.0},'
        ' {name: swim, medium: water, speed: 1.0, duration: 10.0}]}\n'
    )
    assert main(['optimize', str(path), '--json', '--seed', '2', '--maxiter', '30']) == 0
    out = capsys.readouterr()
    report = json.loads(out.out)
    assert {
        'span_m',
        'chord_m',
        'retraction_deg',
        'roll_amplitude_deg',
        'pitch_amplitude_deg',
        'frequency_hz',
    } <= set(report['design'])
    assert report['design']['span_m'] == pytest.approx(
        2 * report['design']['semi_span_m'] + C.vehicle.hull_diameter
    )
    assert [p['name'] for p in report['phases']] == ['fly', 'swim']
    assert report['total_energy_J'] == pytest.approx(sum(p['energy_J'] for p in report['phases']))
    assert 'generation' in out.err  # plain progress lines when stderr is not a TTY
    assert main(['optimize', str(path), '--seed', '-1']) == 2
    assert '--seed' in capsys.readouterr().err


def test_positive_power_mode_costs_at_least_net_for_the_same_designs(swim_mission):
    # Same designs, two power modes: the mean of max(P, 0) per joint is >= the mean of P, so the
    # water energy can only rise; the aerial energy does not depend on the mode. At the bird's 2.5
    # Hz gait the wing's inertia returns power in part of the stroke, so "positive" costs strictly
    # more there.
    g = C.gait_water
    x = np.array(
        [
            [0.291, 0.5],
            [0.078, 0.06],
            [0.0, 0.3],
            [g.roll_amplitude, math.radians(10.0)],
            [g.pitch_amplitude, math.radians(10.0)],
            [g.frequency, 0.7],
        ]
    )
    net = MissionEvaluator(swim_mission, with_power_mode(C, 'net')).objectives(x)
    pos = MissionEvaluator(swim_mission, with_power_mode(C, 'positive')).objectives(x)
    np.testing.assert_allclose(pos[0], net[0], rtol=1e-12)
    assert np.all(pos[1] >= net[1])
    assert pos[1, 0] > net[1, 0] * 1.01
    assert with_power_mode(C, None) is C
    with pytest.raises(UserError, match='power_mode'):
        with_power_mode(C, 'gross')


def test_cli_power_mode_and_geometry_bounds(capsys, tmp_path):
    path = tmp_path / 'm.yaml'
    path.write_text(
        'mission: {name: s, phases: [{name: fly, medium: air, speed: 15.0, duration: 10.0},'
        ' {name: swim, medium: water, speed: 1.0, duration: 10.0}]}\n'
    )
    args = [
        'optimize',
        str(path),
        '--json',
        '--seed',
        '1',
        '--maxiter',
        '30',
        '--semi-span',
        '0.3',
        '0.35',
        '--chord',
        '0.078',
        '0.1',
    ]
    assert main(args + ['--power-mode', 'positive']) == 0
    report = json.loads(capsys.readouterr().out)
    d = report['design']
    assert 0.3 <= d['semi_span_m'] <= 0.35 and 0.078 <= d['chord_m'] <= 0.1
    assert report['optimizer']['power_mode'] == 'positive'
    assert report['constraints']['feasible']
    # the reported energy is the positive-mode energy of the reported design
    design = Design(
        d['semi_span_m'],
        d['chord_m'],
        math.radians(d['retraction_deg']),
        math.radians(d['roll_amplitude_deg']),
        math.radians(d['pitch_amplitude_deg']),
        d['frequency_hz'],
    )
    mission = load_mission(path, defaults=C)
    expect = mission_energy(
        mission, design, constants=with_power_mode(C, 'positive')
    ).total_energy_J
    assert report['total_energy_J'] == pytest.approx(expect, rel=1e-9)
    for bad, flag in (
        (['--power-mode', 'gross'], '--power-mode'),
        (['--chord', '0.1', '0.05'], '--chord'),
        (['--semi-span', '0', '0.3'], '--semi-span'),
        (['--chord', 'a', 'b'], '--chord'),
    ):
        assert main(['optimize', str(path), *bad]) == 2
        err = capsys.readouterr().err
        assert flag in err and 'Traceback' not in err and len(err.strip().splitlines()) == 1


def test_cli_fix_gait_pins_the_configured_water_gait(capsys, tmp_path):
    path = tmp_path / 'm.yaml'
    path.write_text(
        'mission: {name: s, phases: [{name: fly, medium: air, speed: 15.0, duration: 10.0},'
        ' {name: swim, medium: water, speed: 1.0, duration: 10.0}]}\n'
    )
    assert (
        main(['optimize', str(path), '--json', '--seed', '0', '--maxiter', '20', '--fix-gait'])
        == 0
    )
    d = json.loads(capsys.readouterr().out)['design']
    g = C.gait_water
    assert d['roll_amplitude_deg'] == pytest.approx(math.degrees(g.roll_amplitude))
    assert d['pitch_amplitude_deg'] == pytest.approx(math.degrees(g.pitch_amplitude))
    assert d['frequency_hz'] == pytest.approx(g.frequency)
