# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Parameter-file loading, guillemot defaults and the shared validators."""

from __future__ import annotations

import math

import pytest
from wing_model.config import (
    ConfigError,
    describe_range,
    flatten_parameters,
    guillemot_defaults,
    Limit,
    LIMITS,
    load_defaults,
    load_parameter_file,
    lookup,
    require_bool,
    require_choice,
    require_int_range,
    require_range,
)
from wing_model.errors import UserError
from wing_model.paths import config_file


def test_require_range_message_and_value():
    assert require_range('--semi-span', 0.5, 0, 5, lo_open=True, unit='m') == 0.5
    assert require_range('--semi-span', '0.25', 0, 5, lo_open=True, unit='m') == 0.25
    with pytest.raises(UserError) as exc:
        require_range('--semi-span', 0.0, 0, 5, lo_open=True, unit='m')
    assert str(exc.value) == '--semi-span: 0.0 is out of range; allowed (0, 5] m'
    with pytest.raises(UserError, match=r'^--x: 5.5 is out of range; allowed \[0, 5\)$'):
        require_range('--x', 5.5, 0, 5, hi_open=True)
    # closed ends accept the end values
    assert require_range('--x', 0, 0, 5) == 0.0 and require_range('--x', 5, 0, 5) == 5.0
    with pytest.raises(UserError, match=r'^--x: 5.0 is out of range'):
        require_range('--x', 5.0, 0, 5, hi_open=True)


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf, 'nan', 'inf', '-inf'])
def test_require_range_rejects_non_finite(bad):
    with pytest.raises(
        UserError, match=r'^--speed: .*(nan|inf) is not a finite number; allowed \(0, inf\) m/s$'
    ):
        require_range('--speed', bad, 0, lo_open=True, unit='m/s')


@pytest.mark.parametrize('bad', ['abc', '', None, True, [1.0]])
def test_require_range_rejects_non_numbers(bad):
    with pytest.raises(UserError, match=r'^p: .* is not a number; allowed \[-1, 1\]$'):
        require_range('p', bad, -1, 1)


def test_error_class_and_single_line():
    with pytest.raises(ConfigError) as exc:
        require_range(
            'f.yaml: vehicle.mass', -2, 0, 10, lo_open=True, unit='kg', error=ConfigError
        )
    assert '\n' not in str(exc.value)
    assert str(exc.value) == 'f.yaml: vehicle.mass: -2.0 is out of range; allowed (0, 10] kg'


def test_int_choice_bool_validators():
    assert require_int_range('--n', '12', 1, 100) == 12
    assert require_int_range('--n', 3, 1) == 3
    with pytest.raises(
        UserError, match=r'^--n: 0 is out of range; allowed integers in \[1, 100\]$'
    ):
        require_int_range('--n', 0, 1, 100)
    for bad in (2.5, '2.5', True, 'x'):
        with pytest.raises(UserError, match='is not an integer'):
            require_int_range('--n', bad, 1, 100)
    assert require_choice('--mode', 'net', ('net', 'positive')) == 'net'
    with pytest.raises(
        UserError, match=r"^--mode: 'gross' is not allowed; allowed net, positive$"
    ):
        require_choice('--mode', 'gross', ('net', 'positive'))
    assert require_bool('p', False) is False
    with pytest.raises(UserError, match='is not a boolean'):
        require_bool('p', 'yes')


def test_limit_and_describe():
    assert describe_range(0, 90, unit='deg') == '[0, 90] deg'
    assert describe_range(0, lo_open=True) == '(0, inf)'
    assert Limit(0, 90, unit='deg').check('--a', '45') == 45.0
    assert LIMITS['n_elements'].check('--n-elements', '20') == 20
    assert LIMITS['n_elements'].describe() == 'integers in [1, 1000]'


def _write(tmp_path, text, name='p.yaml'):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_load_parameter_file_wildcard_and_node(tmp_path):
    path = _write(
        tmp_path,
        '/**:\n  ros__parameters:\n    a: {b: 1, c: 2}\n'
        'gen:\n  ros__parameters:\n    a: {c: 3}\n    d: x\n',
    )
    assert load_parameter_file(path) == {'a': {'b': 1, 'c': 2}}
    assert load_parameter_file(path, node='gen') == {'a': {'b': 1, 'c': 3}, 'd': 'x'}
    assert load_parameter_file(path, node='/other') == {'a': {'b': 1, 'c': 2}}
    assert flatten_parameters(load_parameter_file(path, 'gen')) == {'a.b': 1, 'a.c': 3, 'd': 'x'}
    assert lookup({'a': {'b': 1}}, 'a.b') == 1
    with pytest.raises(ConfigError, match=r'^src: missing key a\.z$'):
        lookup({'a': {'b': 1}}, 'a.z', 'src')


def test_single_node_file_without_wildcard(tmp_path):
    path = _write(tmp_path, 'gen:\n  ros__parameters:\n    rate: 100.0\n')
    assert load_parameter_file(path) == {'rate': 100.0}
    with pytest.raises(ConfigError, match="no entry for node 'other'"):
        load_parameter_file(path, node='other')


@pytest.mark.parametrize(
    'text, match',
    [
        ('a: [1, 2\n', 'invalid YAML at line'),
        ('- 1\n- 2\n', 'expected a mapping'),
        ('', 'expected a mapping'),
        ('/**:\n  params: {}\n', "entry '/\\*\\*' must be a mapping with a 'ros__parameters'"),
        ('/**:\n  ros__parameters: 3\n', 'must be a mapping'),
    ],
)
def test_load_parameter_file_bad_structure(tmp_path, text, match):
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError, match=match) as exc:
        load_parameter_file(path)
    assert str(exc.value).startswith(str(path)) and '\n' not in str(exc.value)


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match=r'nope\.yaml: file not found$'):
        load_parameter_file(tmp_path / 'nope.yaml')


def test_guillemot_defaults_si_values():
    d = guillemot_defaults()
    assert d.vehicle.mass == pytest.approx(0.979)
    assert d.vehicle.semi_span == pytest.approx(0.291)
    # hull diameter is the circle of S_b = 0.00813 m^0.666
    assert math.pi * d.vehicle.hull_diameter**2 / 4 == pytest.approx(
        0.00813 * 0.979**0.666, rel=2e-3
    )
    # span 2 * 0.291 + 0.101 inside the field-guide range 0.61-0.73 m
    assert d.vehicle.span == pytest.approx(0.683) and 0.61 <= d.vehicle.span <= 0.73
    assert d.gait_air.roll_amplitude == pytest.approx(math.radians(31.0))
    assert d.gait_water.phase == pytest.approx(math.pi / 2)
    assert (d.gait_air.frequency, d.gait_air.speed) == (9.0, 19.1)
    assert (d.gait_water.frequency, d.gait_water.speed) == (2.5, 1.5)
    assert d.model.k_induced == 1.2 and d.model.power_mode == 'net' and d.model.n_elements == 20
    assert d.environment.rho_water == 1025.0 and d.environment.rho_air == 1.225
    with pytest.raises(AttributeError):
        d.vehicle.mass = 2.0  # frozen


def _guillemot_text():
    return config_file('guillemot.yaml').read_text()


def test_defaults_file_bad_value_names_file_and_key(tmp_path):
    path = _write(tmp_path, _guillemot_text().replace('mass: 0.979', 'mass: -1.0'))
    with pytest.raises(ConfigError) as exc:
        load_defaults(path)
    assert str(exc.value) == f'{path}: vehicle.mass: -1.0 is out of range; allowed (0, 100] kg'
    path = _write(
        tmp_path, _guillemot_text().replace('power_mode: net', 'power_mode: gross'), 'q.yaml'
    )
    with pytest.raises(ConfigError, match=r"model\.power_mode: 'gross' is not allowed"):
        load_defaults(path)
    path = _write(
        tmp_path,
        _guillemot_text().replace('roll_amplitude_deg: 31.0', 'roll_amplitude_deg: .nan'),
        'r.yaml',
    )
    with pytest.raises(
        ConfigError, match=r'gait_air\.roll_amplitude_deg: nan is not a finite number'
    ):
        load_defaults(path)


def test_defaults_file_missing_key(tmp_path):
    path = _write(tmp_path, _guillemot_text().replace('      chord: 0.078', '      chordx: 0.078'))
    with pytest.raises(ConfigError, match=r': missing key vehicle\.chord$'):
        load_defaults(path)
