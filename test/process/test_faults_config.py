# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Malformed YAML, missing keys and out-of-range values for every config and CLI entry point.

One error line, exit code 2, no traceback (real processes, as a user runs them).
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from wing_model.paths import config_file
import yaml

pytestmark = pytest.mark.timeout(90)
MALFORMED = 'vehicle: {semi_span: [0.3,\n'


def _defaults(tmp_path, kind: str):
    """
    Return a guillemot.yaml variant: 'malformed', 'missing' or 'range'.

    'missing' has no vehicle.semi_span, 'range' has semi_span < 0.
    """
    path = tmp_path / f'guillemot_{kind}.yaml'
    if kind == 'malformed':
        path.write_text(MALFORMED)
        return path, path.name
    data = yaml.safe_load(config_file('guillemot.yaml').read_text())
    vehicle = data['/**']['ros__parameters']['vehicle']
    if kind == 'missing':
        del vehicle['semi_span']
    else:
        vehicle['semi_span'] = -0.3
    path.write_text(yaml.safe_dump(data))
    return path, 'semi_span'


def _run(argv, env, timeout=60) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, *argv], env=env, capture_output=True, text=True, timeout=timeout
    )


def _assert_one_line_exit_2(proc, *words):
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert 'Traceback' not in proc.stdout + proc.stderr
    errors = [line for line in lines if 'error' in line]
    assert len(errors) == 1, proc.stderr
    for w in words:
        assert w in errors[0], (w, errors[0])


OFFLINE = {
    'aquatic': [],
    'aerial': [],
    'mission-energy': ['guillemot'],
    'optimize': ['guillemot', '--maxiter', '1', '--popsize', '4'],
    'chart': ['fig6', '--resolution', '3'],
}


@pytest.mark.parametrize('kind', ['malformed', 'missing', 'range'])
@pytest.mark.parametrize('command', list(OFFLINE))
def test_offline_commands_bad_defaults_file(tmp_path, ros_env, command, kind):
    path, word = _defaults(tmp_path, kind)
    argv = ['-m', 'wing_model.cli.main', command, *OFFLINE[command], '--params', str(path)]
    if command == 'chart':
        argv += ['--out', str(tmp_path / 'charts')]
    _assert_one_line_exit_2(_run(argv, ros_env), word)


GRAPH_RANGE = '/**/kinematics_generator:\n  ros__parameters:\n    sample_rate: -5.0\n'
GRAPH_TYPE = '/**/force_estimator:\n  ros__parameters:\n    medium: lava\n'
NOT_PARAMS = 'kinematics_generator: [1, 2]\n'


@pytest.mark.parametrize(
    'text, words',
    [
        (MALFORMED, ['--params', 'invalid YAML']),
        (NOT_PARAMS, ['--params', 'ros__parameters']),
        (GRAPH_RANGE, ['kinematics_generator', 'sample_rate']),
        (GRAPH_TYPE, ['force_estimator', 'medium', 'lava']),
        (None, ['--params', 'no such file']),
    ],
)
def test_launch_bad_params(tmp_path, ros_env, text, words):
    path = tmp_path / 'extra.yaml'
    if text is not None:
        path.write_text(text)
    proc = _run(
        [
            '-m',
            'wing_model.cli.main',
            'launch',
            '--duration',
            '0.5',
            '--speed',
            'max',
            '--params',
            str(path),
        ],
        ros_env,
        timeout=80,
    )
    _assert_one_line_exit_2(proc, *words)


@pytest.mark.parametrize(
    'argv_tail, words',
    [
        (['launch', '--duration', '-1'], ['--duration']),
        (['launch', '--speed', '0'], ['--speed']),
        (['mission', 'no_such_mission'], ['no_such_mission']),
        (['bag', 'info', '{tmp}/missing_bag'], ['missing_bag']),
        (['bag', 'info', '{tmp}/garbage.mcap'], ['garbage.mcap', 'MCAP']),
        (['view', '{tmp}/garbage.mcap'], ['garbage.mcap']),
    ],
)
def test_cli_bad_arguments(tmp_path, ros_env, argv_tail, words):
    (tmp_path / 'garbage.mcap').write_text('not a bag\n')
    argv = ['-m', 'wing_model.cli.main', *(a.format(tmp=tmp_path) for a in argv_tail)]
    _assert_one_line_exit_2(_run(argv, ros_env), *words)


@pytest.mark.parametrize(
    'mission_text, words',
    [
        (MALFORMED, ['YAML']),
        ('mission: {name: x}\n', ['phases']),
        (
            'mission:\n  name: x\n  phases:\n    - {name: a, medium: '
            'lava, speed: 1.0, duration: 1.0}\n',
            ['lava'],
        ),
        (
            'mission:\n  name: x\n  phases:\n    - {name: a, medium: '
            'air, speed: -3.0, duration: 1.0}\n',
            ['speed'],
        ),
    ],
)
def test_mission_bad_mission_file(tmp_path, ros_env, mission_text, words):
    path = tmp_path / 'm.yaml'
    path.write_text(mission_text)
    _assert_one_line_exit_2(
        _run(['-m', 'wing_model.cli.main', 'mission', str(path)], ros_env), *words
    )


def test_mission_bad_params_file(tmp_path, ros_env):
    path = tmp_path / 'p.yaml'
    path.write_text(MALFORMED)
    proc = _run(
        ['-m', 'wing_model.cli.main', 'mission', 'guillemot', '--params', str(path)], ros_env
    )
    _assert_one_line_exit_2(proc, 'p.yaml')


NODES = [
    'kinematics_generator',
    'force_estimator',
    'power_monitor',
    'mock_actuator',
    'mission_planner',
]


@pytest.mark.parametrize('kind', ['malformed', 'missing_file', 'range'])
@pytest.mark.parametrize('node', NODES)
def test_node_bad_params_file(tmp_path, ros_env, node, kind):
    path = tmp_path / 'node.yaml'
    if kind == 'malformed':
        path.write_text(MALFORMED)
    elif kind == 'range':
        path.write_text(f'/**/{node}:\n  ros__parameters:\n    {_RANGE[node]}\n')
    files = [
        config_file(n)
        for n in ('guillemot.yaml', 'graph.yaml', 'mock_actuator.yaml', 'mission_planner.yaml')
    ]
    argv = ['-m', f'wing_model.nodes.{node}', '--ros-args']
    for f in [*files, path]:
        argv += ['--params-file', str(f)]
    words = {
        'malformed': ['node.yaml', 'YAML'],
        'missing_file': ['node.yaml', 'not found'],
        'range': [_RANGE[node].split(':')[0]],
    }[kind]
    _assert_one_line_exit_2(_run(argv, ros_env), *words)


_RANGE = {
    'kinematics_generator': 'samples_per_message: 0',
    'force_estimator': 'wrench_decimation: -2',
    'power_monitor': 'battery_capacity: -1.0',
    'mock_actuator': 'damping_ratio: -0.5',
    'mission_planner': 'max_chunks_in_flight: 0',
}


@pytest.mark.parametrize(
    'node, override, name',
    [
        ('rerun_bridge', 'batch_period:=30.0', 'batch_period'),  # above the descriptor's 10 s
        ('rerun_bridge', 'web_port:=abc', 'web_port'),  # wrong type
        ('recorder', 'flush_interval:=100.0', 'flush_interval'),
        ('recorder', 'max_cache:=0', 'max_cache'),
    ],
)
def test_observer_parameter_out_of_its_descriptor_is_one_line(
    tmp_path, ros_env, node, override, name
):
    """
    The bridge and the recorder declare with code defaults.

    A -p value that rclpy's own descriptor check refuses must still be one error line and exit 2
    (not rclpy's traceback), and write no output.
    """
    out = tmp_path / ('out.rrd' if node == 'rerun_bridge' else 'out')
    argv = ['-m', f'wing_model.nodes.{node}', '--ros-args', '-p', f'output:={out}', '-p', override]
    _assert_one_line_exit_2(_run(argv, ros_env), name)
    assert not out.exists()
