# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The ROS 2 launch file without the launch packages (no PyPI wheels).

Its argument conversion and exit rule (wing_model.graph.launch_arguments), and its actions built
from the topology with stand-in launch classes.
"""

from __future__ import annotations

import runpy
import sys
import types

import pytest
from wing_model.graph.launch_arguments import (
    duration,
    exit_decision,
    generator_parameters,
    speed_factor,
)
from wing_model.paths import share_dir

LAUNCH_FILE = share_dir() / 'launch_scripts' / 'wing_model.launch.py'


@pytest.mark.parametrize(
    'speed, expected',
    [('0', 0.0), ('0.0', 0.0), ('max', 0.0), ('1', 1.0), ('20', 20.0), ('2.5', 2.5), ('1e6', 1e6)],
)
def test_speed_of_either_spelling_is_a_float(speed, expected):
    value = speed_factor(speed)
    assert value == expected and isinstance(value, float)


@pytest.mark.parametrize(
    'text, expected', [('0', 0.0), ('30', 30.0), ('30.0', 30.0), ('0.001', 0.001)]
)
def test_duration_of_either_spelling_is_a_float(text, expected):
    value = duration(text)
    assert value == expected and isinstance(value, float)
    assert generator_parameters(text, '0') == {'duration': expected, 'speed_factor': 0.0}


@pytest.mark.parametrize(
    'function, text, words',
    [
        (speed_factor, 'fast', "speed 'fast' is invalid"),
        (speed_factor, '0.01', 'from 0.1 to 1e+06'),
        (speed_factor, 'nan', 'is invalid'),
        (speed_factor, '-1', 'is invalid'),
        (duration, '1e-12', 'is invalid'),
        (duration, 'inf', 'from 0.001 to 1e+07'),
        (duration, '-3', 'is invalid'),
        (duration, '', 'is invalid'),
    ],
)
def test_bad_launch_arguments_are_one_line(function, text, words):
    with pytest.raises(ValueError) as failure:
        function(text)
    assert words in str(failure.value) and '\n' not in str(failure.value)


def test_a_failed_node_fails_the_launch_and_the_finished_generator_ends_it_cleanly():
    assert exit_decision('force_estimator', 1, False, False) == (
        'fail',
        'force_estimator exited with code 1',
    )
    assert (
        exit_decision('kinematics_generator', 2, True, False)[0] == 'fail'
    )  # refused its parameters
    assert exit_decision('power_monitor', -11, False, False) == (
        'fail',
        'power_monitor exited with signal 11',
    )
    assert exit_decision('kinematics_generator', 0, True, False) == (
        'shutdown',
        'kinematics_generator finished',
    )
    assert exit_decision('power_monitor', 0, False, False) == ('continue', '')
    # while the launch is being stopped every exit is part of the stop
    assert exit_decision('power_monitor', -15, False, True) == ('continue', '')
    assert exit_decision('kinematics_generator', 0, True, True) == ('continue', '')


def test_launch_file_is_guarded():
    ns = runpy.run_path(str(LAUNCH_FILE))
    if ns['LaunchDescription'] is None:
        with pytest.raises(RuntimeError, match='wing-model launch'):
            ns['generate_launch_description']()
    else:  # a full ROS 2 install
        assert ns['generate_launch_description']() is not None


class _Action:
    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class _Configuration(_Action):
    def perform(self, context):
        return context.values[self.args[0]]


def _launch_namespace(monkeypatch) -> dict:
    classes = {
        'launch': ['LaunchDescription'],
        'launch.actions': [
            'DeclareLaunchArgument',
            'EmitEvent',
            'OpaqueFunction',
            'RegisterEventHandler',
        ],
        'launch.event_handlers': ['OnProcessExit'],
        'launch.events': ['Shutdown'],
        'launch.substitutions': [],
        'launch_ros': [],
        'launch_ros.actions': ['Node'],
    }
    for module, names in classes.items():
        fake = types.ModuleType(module)
        for cls in names:
            setattr(fake, cls, type(cls, (_Action,), {}))
        monkeypatch.setitem(sys.modules, module, fake)
    sys.modules['launch.substitutions'].LaunchConfiguration = _Configuration
    return runpy.run_path(str(LAUNCH_FILE))


def test_launch_file_builds_its_nodes_from_the_topology(monkeypatch):
    """
    The launch file's Node actions are the topology's launch nodes.

    Names, executables, files and remaps match, the generator gets float duration and speed
    whichever way they were spelt, and every node has an exit handler: a failure raises (launch
    exits non-zero), the generator's clean end shuts the launch down.
    """
    from wing_model.graph.topology import GENERATOR, GRAPH, Options, params_files

    ns = _launch_namespace(monkeypatch)
    description = ns['generate_launch_description']()
    opaque = next(a for a in description.args[0] if type(a).__name__ == 'OpaqueFunction')
    context = types.SimpleNamespace(
        values={'params': '/x.yaml', 'duration': '30', 'speed': '0', 'namespace': 'r1'},
        is_shutdown=False,
    )
    actions = opaque.kwargs['function'](context)
    nodes = [a for a in actions if type(a).__name__ == 'Node']
    expected = GRAPH.select(Options())
    assert [n.kwargs['name'] for n in nodes] == [s.name for s in expected]
    assert [n.kwargs['executable'] for n in nodes] == [s.module for s in expected]
    for node, spec in zip(nodes, expected, strict=True):
        params = node.kwargs['parameters']
        assert params[: len(params_files(spec)) + 1] == [
            *(str(f) for f in params_files(spec)),
            '/x.yaml',
        ]
        assert (
            node.kwargs['remappings'] == list(spec.remaps.items())
            and node.kwargs['namespace'] == 'r1'
        )
        if spec.name == GENERATOR:
            assert params[-1] == {'duration': 30.0, 'speed_factor': 0.0}
            assert all(isinstance(v, float) for v in params[-1].values())
    handlers = [a.args[0].kwargs for a in actions if type(a).__name__ == 'RegisterEventHandler']
    assert [h['target_action'] for h in handlers] == nodes
    by_name = {h['target_action'].kwargs['name']: h['on_exit'] for h in handlers}
    with pytest.raises(RuntimeError, match='force_estimator exited with code 1'):
        by_name['force_estimator'](types.SimpleNamespace(returncode=1), context)
    assert by_name['power_monitor'](types.SimpleNamespace(returncode=0), context) is None
    shutdown = by_name[GRAPH.ends_run](types.SimpleNamespace(returncode=0), context)
    assert type(shutdown[0]).__name__ == 'EmitEvent'
    with pytest.raises(ValueError, match="speed 'fast' is invalid"):
        opaque.kwargs['function'](
            types.SimpleNamespace(values={**context.values, 'speed': 'fast'})
        )
