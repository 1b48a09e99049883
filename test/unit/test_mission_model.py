# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Mission YAML loader: expansion, SI conversion and one-line validation errors."""

from __future__ import annotations

import math
import textwrap

import pytest
from wing_model.config import guillemot_defaults
from wing_model.errors import ConfigError
from wing_model.mission import load_mission, shipped_missions

DEFAULTS = guillemot_defaults()


def write(tmp_path, body: str):
    path = tmp_path / 'm.yaml'
    path.write_text(textwrap.dedent(body))
    return path


def error_of(tmp_path, body: str) -> str:
    path = write(tmp_path, body)
    with pytest.raises(ConfigError) as info:
        load_mission(path, defaults=DEFAULTS)
    message = str(info.value)
    assert '\n' not in message
    assert message.startswith(str(path))
    return message


def test_four_missions_are_shipped_and_load():
    names = shipped_missions()
    assert {'guillemot', 'ship_inspection', 'oil_platform', 'littoral_sar'} <= set(names)
    for name in names:
        mission = load_mission(name)
        assert mission.name == name
        assert {p.medium for p in mission.phases} == {'air', 'water'}


def test_guillemot_expansion_order_distances_and_duration():
    mission = load_mission('guillemot')
    names = [p.name for p in mission.phases]
    assert names[:4] == ['take_off', 'cruise_out', 'plunge', 'dive_1']
    assert names.index('surface_rest_1') == names.index('dive_1') + 1
    assert [n for n in names if n.startswith('dive_')] == [f'dive_{k}' for k in range(1, 7)]
    cruise = mission.phases[1]
    assert cruise.distance == 30000.0
    assert cruise.duration == pytest.approx(30000.0 / 19.1)
    dive = mission.phases[3]
    assert dive.distance == pytest.approx(1.5 * 62.9)
    # about one hour of simulated time, so the ROS graph can replay it in about a minute
    assert 3000.0 < mission.total_duration < 4200.0


def test_gait_degrees_become_radians_and_omitted_keys_take_medium_defaults(tmp_path):
    path = write(
        tmp_path,
        """
        mission:
          name: t
          phases:
            - {name: fly, medium: air, speed: 10.0, duration: 2.0}
            - name: swim
              medium: water
              speed: 1.0
              duration: 3.0
              gait: {roll_amplitude_deg: 30.0, retraction_deg: 45.0}
    """,
    )
    fly, swim = load_mission(path, defaults=DEFAULTS).phases
    assert fly.gait.frequency == DEFAULTS.gait_air.frequency
    assert fly.gait.roll_amplitude == DEFAULTS.gait_air.roll_amplitude
    assert swim.gait.roll_amplitude == pytest.approx(math.pi / 6)
    assert swim.gait.retraction == pytest.approx(math.pi / 4)
    assert swim.gait.pitch_amplitude == DEFAULTS.gait_water.pitch_amplitude
    assert swim.distance == 3.0 and swim.is_swimming and not fly.is_swimming


def test_nested_repeat_names(tmp_path):
    path = write(
        tmp_path,
        """
        mission:
          name: t
          phases:
            - repeat: 2
              phases:
                - {name: a, medium: water, speed: 1.0, duration: 1.0}
                - repeat: 2
                  phases:
                    - {name: b, medium: water, speed: 0.0, duration: 1.0}
    """,
    )
    names = [p.name for p in load_mission(path, defaults=DEFAULTS).phases]
    assert names == ['a_1', 'b_1_1', 'b_1_2', 'a_2', 'b_2_1', 'b_2_2']


PHASES_HEAD = """
    mission:
      name: t
      phases:
        - {name: one, medium: air, speed: 10.0, duration: 1.0}
        - {name: two, medium: air, speed: 10.0, duration: 1.0}
"""


@pytest.mark.parametrize(
    ('third', 'expected'),
    [
        (
            '{name: dive, medium: water, speed: -1.0, duration: 5.0}',
            "phase 3 'dive': key 'speed': -1.0 is out of range; allowed [0, 100] m/s",
        ),
        ('{name: dive, medium: water, duration: 5.0}', "phase 3 'dive': key 'speed' is missing"),
        (
            '{name: dive, medium: water, speed: fast, duration: 5.0}',
            "phase 3 'dive': key 'speed': 'fast' is not a number",
        ),
        (
            '{name: dive, medium: water, speed: 1.0, duration: 5.0, colour: red}',
            "phase 3 'dive': unknown key 'colour'",
        ),
        (
            '{name: dive, medium: lava, speed: 1.0, duration: 5.0}',
            "phase 3 'dive': key 'medium': 'lava' is not allowed",
        ),
        (
            '{name: dive, medium: water, speed: 1.0, duration: 5.0, distance: 5.0}',
            "phase 3 'dive': give exactly one of",
        ),
        ('{name: dive, medium: water, speed: 1.0}', "phase 3 'dive': give exactly one of"),
        (
            '{name: rest, medium: water, speed: 0.0, distance: 5.0}',
            "phase 3 'rest': key 'distance' needs speed > 0",
        ),
        (
            '{name: hover, medium: air, speed: 0.0, duration: 5.0}',
            "phase 3 'hover': key 'speed': 0.0 is out of range",
        ),
        (
            '{name: dive, medium: water, speed: 1.0, duration: 5.0, '
            'gait: {roll_amplitude_deg: 120}}',
            "phase 3 'dive': gait: key 'roll_amplitude_deg': 120.0 is "
            'out of range; allowed [0, 90] deg',
        ),
        (
            '{name: dive, medium: water, speed: 1.0, duration: 5.0, gait: {flap: 1}}',
            "phase 3 'dive': gait: unknown key 'flap'",
        ),
        ('{medium: water, speed: 1.0, duration: 5.0}', "phase 3: key 'name' is missing"),
        ('{repeat: 0, phases: []}', "phase 3 (repeat block): key 'repeat': 0 is out of range"),
        (
            '{repeat: 2, phases: [{name: d, medium: water, speed: true, duration: 1.0}]}',
            "phase 3.1 'd': key 'speed': True is not a number",
        ),
    ],
)
def test_bad_phase_gives_one_line_naming_file_phase_and_key(tmp_path, third, expected):
    message = error_of(tmp_path, PHASES_HEAD + f'        - {third}\n')
    assert expected in message


def test_top_level_errors(tmp_path):
    assert "top-level key 'mission' is missing" in error_of(tmp_path, 'phases: []\n')
    assert "mission: key 'phases' is missing" in error_of(tmp_path, 'mission: {name: x}\n')
    assert "vehicle: key 'mass': -1.0 is out of range" in error_of(
        tmp_path,
        'mission: {name: x, vehicle: {mass: -1.0}, phases: [{name: '
        'a, medium: air, speed: 1, duration: 1}]}\n',
    )
    assert 'appears twice' in error_of(
        tmp_path,
        'mission: {name: x, phases: [{name: a, medium: air, speed: 1, '
        'duration: 1}, {name: a, medium: air, speed: 1, duration: 1}]}\n',
    )
    assert 'not valid YAML' in error_of(tmp_path, 'mission: [\n')


def test_unknown_name_lists_shipped_missions():
    with pytest.raises(ConfigError, match='neither a shipped mission .*guillemot'):
        load_mission('no_such_mission', defaults=DEFAULTS)
