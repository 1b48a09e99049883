# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Offline mission energy.

Hand-derived aerial power, physics-consistent water power, deduplication.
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
from wing_model.mission import load_mission
from wing_model.mission.energy import Design, evaluate_batch, mission_constants, mission_energy
from wing_model.physics import cycle_performance

DEFAULTS = guillemot_defaults()
CONTRACT_KEYS = {'name', 'medium', 'duration_s', 'distance_m', 'mean_power_W', 'energy_J'}


mission_file = functools.partial(mission_from_text, defaults=DEFAULTS)


@pytest.fixture
def small(tmp_path):
    return mission_file(
        tmp_path,
        """
        mission:
          name: small
          phases:
            - {name: fly, medium: air, speed: 19.1, distance: 1910.0}
            - repeat: 20
              phases:
                - {name: dive, medium: water, speed: 1.5, duration: 60.0}
                - {name: rest, medium: water, speed: 0.0, duration: 30.0,
                   gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}}
    """,
    )


def hand_aerial_power(u, semi_span, chord, c=DEFAULTS):
    """Eqs 23-25 written out, with b = 2 s + d and S = b c (wing area includes the body strip)."""
    v, m, e = c.vehicle, c.model, c.environment
    b = 2 * semi_span + v.hull_diameter
    induced = 2 * m.k_induced * v.mass**2 * e.g**2 / (math.pi * e.rho_air * u * b**2)
    profile = 0.5 * e.rho_air * (b * chord) * u**3 * m.cd_profile
    parasite = 0.5 * e.rho_air * (math.pi * v.hull_diameter**2 / 4) * u**3 * m.cd_body
    return induced + profile + parasite


def test_air_phase_is_eq26_power_times_duration(small):
    result = mission_energy(small, constants=DEFAULTS)
    fly = result.phases[0]
    assert fly.duration_s == pytest.approx(100.0)
    power = hand_aerial_power(19.1, DEFAULTS.vehicle.semi_span, DEFAULTS.vehicle.chord)
    assert fly.mean_power_W == pytest.approx(power, rel=1e-12)
    assert fly.energy_J == pytest.approx(100.0 * power, rel=1e-12)


def test_water_phase_is_blade_element_power_and_rest_is_zero(small):
    result = mission_energy(small, constants=DEFAULTS)
    v, m, g = DEFAULTS.vehicle, DEFAULTS.model, small.phases[1].gait
    perf = cycle_performance(
        v.semi_span,
        v.chord,
        g.retraction,
        g.roll_amplitude,
        g.pitch_amplitude,
        g.phase,
        g.frequency,
        1.5,
        fluid_density=DEFAULTS.environment.rho_water,
        cl_max=m.cl_max,
        cd_max=m.cd_max,
        wing_thickness=v.wing_thickness,
        wing_density=v.wing_density,
        n_steps=max(64, m.n_steps),
        n_elements=m.n_elements,
        power_mode=m.power_mode,
    )
    dive, rest = result.phases[1], result.phases[2]
    assert dive.mean_power_W == pytest.approx(float(perf.power), rel=1e-12)
    assert dive.energy_J == pytest.approx(60.0 * float(perf.power), rel=1e-12)
    assert rest.mean_power_W == 0.0 and rest.energy_J == 0.0
    assert result.total_energy_J == pytest.approx(sum(p.energy_J for p in result.phases))
    assert [p.name for p in result.phases][-2:] == ['dive_20', 'rest_20']


def test_repeated_dives_cost_one_physics_call_for_a_whole_batch(small):
    calls = []

    def counting(*args, **kwargs):
        calls.append(np.broadcast(*args).shape)
        return cycle_performance(*args, **kwargs)

    design = Design(np.array([0.25, 0.3, 0.35]), 0.07, 0.1, 0.3, 0.2, 2.0)
    batch = evaluate_batch(small, design, constants=DEFAULTS, _cycle=counting)
    assert calls == [(3,)]  # 20 identical dives x 3 designs: one call, one condition
    assert batch.phase_energy.shape == (41, 3)
    assert batch.swim_speeds == (1.5,)
    rho, d, cdb = (
        DEFAULTS.environment.rho_water,
        DEFAULTS.vehicle.hull_diameter,
        DEFAULTS.model.cd_body,
    )
    assert batch.drag[0, 0] == pytest.approx(0.5 * rho * 1.5**2 * math.pi * d**2 / 4 * cdb)


def test_batch_agrees_with_single_designs(small):
    spans = np.array([0.2, 0.3, 0.45])
    freqs = np.array([1.0, 2.0, 3.0])
    batch = evaluate_batch(small, Design(spans, 0.08, 0.2, 0.4, 0.3, freqs), constants=DEFAULTS)
    for k in range(3):
        one = mission_energy(
            small, Design(spans[k], 0.08, 0.2, 0.4, 0.3, freqs[k]), constants=DEFAULTS
        )
        assert batch.total[k] == pytest.approx(one.total_energy_J, rel=1e-12)
        assert batch.aerial[k] + batch.aquatic[k] == pytest.approx(one.total_energy_J, rel=1e-12)
        assert batch.aerial[k] == pytest.approx(
            100.0 * hand_aerial_power(19.1, spans[k], 0.08), rel=1e-12
        )


def test_design_gait_replaces_only_swimming_phases(tmp_path):
    mission = mission_file(
        tmp_path,
        """
        mission:
          name: t
          phases:
            - {name: swim, medium: water, speed: 1.0, duration: 10.0}
            - {name: scull, medium: water, speed: 0.0, duration: 10.0}
    """,
    )
    v = DEFAULTS.vehicle
    lazy = Design(v.semi_span, v.chord, 0.0, 0.2, 0.1, 1.0)
    busy = Design(v.semi_span, v.chord, 0.0, 0.6, 0.1, 3.0)
    a = mission_energy(mission, lazy, constants=DEFAULTS).phases
    b = mission_energy(mission, busy, constants=DEFAULTS).phases
    assert a[0].energy_J != b[0].energy_J  # swimming phase takes the design's gait
    assert a[1].energy_J == b[1].energy_J  # speed-0 water phase keeps its own gait


def test_mission_vehicle_overrides_apply(tmp_path):
    mission = mission_file(
        tmp_path,
        """
        mission:
          name: heavy
          vehicle: {mass: 1.958}
          phases:
            - {name: fly, medium: air, speed: 19.1, duration: 1.0}
    """,
    )
    heavy = mission_constants(mission, DEFAULTS)
    assert heavy.vehicle.mass == 1.958 and heavy.model == DEFAULTS.model
    assert mission_energy(mission, constants=heavy).phases[0].mean_power_W == pytest.approx(
        hand_aerial_power(19.1, heavy.vehicle.semi_span, heavy.vehicle.chord, heavy)
    )


def test_cli_json_matches_library_and_contract(capsys):
    assert main(['mission-energy', 'guillemot', '--json']) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report) >= {'total_energy_J', 'phases'}
    assert all(set(p) == CONTRACT_KEYS for p in report['phases'])
    mission = load_mission('guillemot')
    expected = mission_energy(mission, constants=mission_constants(mission))
    assert report['total_energy_J'] == pytest.approx(expected.total_energy_J, rel=1e-12)
    assert len(report['phases']) == len(mission.phases)


def test_cli_bad_input_exits_2_with_one_line(capsys, tmp_path):
    assert main(['mission-energy', 'no_such_mission']) == 2
    err = capsys.readouterr().err.strip()
    assert '\n' not in err and 'no_such_mission' in err
    assert main(['mission-energy', 'guillemot', '--n-steps', '10']) == 2
    assert '--n-steps' in capsys.readouterr().err
