# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Hostile mission YAML.

Every one is a one-line error naming the file, quickly, with little memory.
"""

from __future__ import annotations

import resource
import time

import pytest
from wing_model.bounded_yaml import load_bounded, YamlLimits
from wing_model.cli.main import main
from wing_model.errors import ConfigError
from wing_model.mission import load_mission

PHASE = '{name: cruise, medium: air, speed: 15.0, duration: 10.0}'


def _write(tmp_path, text, name='m.yaml', mode='w'):
    path = tmp_path / name
    if mode == 'wb':
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def _refused(path, *words):
    """
    Check that the mission is refused with one line naming the file and the given words.

    Return the error text.
    """
    with pytest.raises(ConfigError) as err:
        load_mission(path)
    text = str(err.value)
    assert '\n' not in text and str(path) in text
    for word in words:
        assert word in text
    return text


def _billion_laughs():
    lines = ['a0: &a0 [x, x, x, x, x, x, x, x, x, x]']
    for i in range(1, 10):
        refs = ', '.join([f'*a{i - 1}'] * 10)
        lines.append(f'a{i}: &a{i} [{refs}]')
    return '\n'.join(lines) + '\nmission:\n  name: lol\n  phases: *a9\n'


HOSTILE = {
    # nested repeats 10^4 x 10^4: 10^8 phases
    'nested_repeat': (
        'mission:\n  name: big\n  phases:\n    - repeat: 10000\n      phases:\n'
        f'        - repeat: 10000\n          phases: [{PHASE}]\n',
        ('phases', '100,000'),
    ),
    'billion_laughs': (_billion_laughs(), ('expands to more than',)),
    'deep_nesting': (
        'mission:\n  name: deep\n  description: '
        + '[' * 300
        + ']' * 300
        + '\n  phases: ['
        + PHASE
        + ']\n',
        ('nested deeper than 64',),
    ),
    'huge_integer': (
        'mission:\n  name: big\n  phases:\n    - {name: c, medium: air, speed: 15, duration: '
        + '9' * 5000
        + '}\n',
        ('5000 digits',),
    ),
    'duplicate_key': (
        'mission:\n  name: a\n  name: b\n  phases: [' + PHASE + ']\n',
        ("duplicate key 'name'", 'line 3'),
    ),
    'ansi_name': (
        'mission:\n  name: "\\e[31mred\\e[0m"\n  phases: [' + PHASE + ']\n',
        ('control character',),
    ),
    'ansi_phase_name': (
        'mission:\n  name: ok\n  phases:\n    - {name: "a\\x07b", medium: air, speed: 15, '
        'duration: 10}\n',
        ('control character',),
    ),
    'many_aliases': (
        'x: &x 1\nmission:\n  name: ok\n  description: [' + ', '.join(['*x'] * 1001) + ']\n'
        '  phases: [' + PHASE + ']\n',
        ('more than 1000 aliases',),
    ),
}


@pytest.mark.parametrize('case', sorted(HOSTILE))
def test_hostile_mission_is_one_line_error_fast_and_small(tmp_path, case):
    text, words = HOSTILE[case]
    path = _write(tmp_path, text)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.monotonic()
    _refused(path, *words)
    assert (
        time.monotonic() - start < 20
    )  # a bound against a hang, not a speed goal (it takes milliseconds)
    assert (
        resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 200_000
    )  # KiB: no runaway expansion


def test_non_utf8_bytes_name_the_line(tmp_path):
    path = _write(tmp_path, b'mission:\n  name: caf\xe9\n  phases: []\n', mode='wb')
    _refused(path, 'line 2', 'not UTF-8', '0xe9')


def test_oversized_file_is_refused_before_reading_it_all(tmp_path):
    path = tmp_path / 'big.yaml'
    with path.open('w') as f:
        f.write('mission:\n  name: big\n  description: |\n')
        f.write(('    ' + 'x' * 1000 + '\n') * 50_000)  # 50 MB
    _refused(path, 'larger than 1024 KiB')


def test_phase_cap_counts_the_product_of_nested_repeats(tmp_path):
    ok = _write(
        tmp_path,
        'mission:\n  name: ok\n  phases:\n    - repeat: 100\n      phases:\n'
        f'        - repeat: 1000\n          phases: [{PHASE}]\n',
        name='ok.yaml',
    )
    assert len(load_mission(ok).phases) == 100_000
    over = _write(
        tmp_path,
        'mission:\n  name: over\n  phases:\n    - repeat: 100\n      phases:\n'
        f'        - repeat: 1000\n          phases: [{PHASE}, {PHASE}]\n',
        name='over.yaml',
    )
    _refused(over, 'more than 100,000 phases')


def test_legitimate_anchors_and_shipped_missions_still_load(tmp_path):
    path = _write(
        tmp_path,
        'mission:\n  name: ok\n  phases:\n'
        '    - {name: a, medium: water, speed: 1.0, duration: 5.0, gait: &dive {frequency: 2.0}}\n'
        '    - {name: b, medium: water, speed: 1.0, duration: 5.0, gait: *dive}\n',
        name='anchors.yaml',
    )
    assert [p.gait.frequency for p in load_mission(path).phases] == [2.0, 2.0]
    for name in ('guillemot', 'ship_inspection', 'oil_platform', 'littoral_sar'):
        assert load_mission(name).phases


def test_cli_prints_one_line_and_exits_2(tmp_path, capsys):
    path = _write(tmp_path, HOSTILE['nested_repeat'][0])
    assert main(['mission-energy', str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count('\n') == 0 and '100,000' in err


def test_limits_are_parameters_of_the_loader(tmp_path):
    path = _write(tmp_path, 'a: [[[1]]]\n')
    assert load_bounded(path) == {'a': [[[1]]]}
    with pytest.raises(ConfigError, match='nested deeper than 3'):
        load_bounded(path, limits=YamlLimits(max_depth=3))
    with pytest.raises(ConfigError, match='is a directory'):
        load_bounded(tmp_path)
    with pytest.raises(ConfigError, match='not found'):
        load_bounded(tmp_path / 'missing.yaml')
