# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``--hydro-model`` (and the other model flags) on the graph commands ``launch`` and ``mission``.

A flag beats every parameter file, reaches each node that reads the model config (not the
recorder), and a bad value is one line before any process starts.
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from wing_model.graph.mission_run import build_specs
from wing_model.interfaces.parameter_files import parameters_for
from wing_model.mission.model import load_mission

pytestmark = pytest.mark.timeout(120)


def _args(hydro_model, record=None):
    class Args:
        speed, rerun, mock_hardware = None, None, False
        retraction_model = profile_power = None

    Args.hydro_model, Args.record = hydro_model, record
    return Args


def test_mission_flag_beats_a_user_file_for_every_model_node(tmp_path):
    user = tmp_path / 'user.yaml'
    user.write_text(
        '/**/force_estimator:\n  ros__parameters:\n    model:\n      hydro_model: paper\n'
    )
    guillemot = load_mission('guillemot')
    args = _args('unsteady', record=str(tmp_path / 'bag'))
    specs = {s.name: s for s in build_specs(args, guillemot, [user], tmp_path)}
    for name in ('force_estimator', 'power_monitor', 'kinematics_generator', 'mission_planner'):
        value = parameters_for(specs[name].params_files, '/' + name)['model.hydro_model']
        assert value == 'unsteady', name
    assert 'model.hydro_model' not in parameters_for(specs['recorder'].params_files, '/recorder')
    specs = {s.name: s for s in build_specs(_args(None), guillemot, [user], tmp_path)}
    estimator = parameters_for(specs['force_estimator'].params_files, '/force_estimator')
    assert estimator['model.hydro_model'] == 'paper'  # no flag: the user's file holds


@pytest.mark.parametrize('command', [['launch', '--duration', '1'], ['mission', 'guillemot']])
def test_a_bad_model_flag_is_one_line_exit_2(ros_env, command):
    proc = subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', *command, '--hydro-model', 'vlm'],
        env=ros_env, capture_output=True, text=True, timeout=60,
    )
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and '--hydro-model' in lines[0] and 'paper, unsteady' in lines[0], lines


def test_launch_runs_the_estimator_on_the_flagged_model(ros_env):
    proc = subprocess.run(
        [
            sys.executable, '-m', 'wing_model.cli.main', 'launch', '--duration', '1', '--speed',
            'max', '--hydro-model', 'unsteady',
        ],
        env=ros_env, capture_output=True, text=True, timeout=100,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert 'hydro model unsteady)' in proc.stdout, proc.stdout
