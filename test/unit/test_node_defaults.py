# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""A node started alone (``ros2 run wing_model <node>``) reads the files a graph run gives it."""

from pathlib import Path
import re

import pytest
from wing_model.graph.topology import GRAPH, params_files
from wing_model.interfaces import node_files
from wing_model.interfaces.parameter_files import params_files_in
from wing_model.interfaces.topics import NODES
from wing_model.nodes import common, runner
from wing_model.nodes.recorder import default_output


@pytest.mark.parametrize('node', NODES)
def test_defaults_are_the_files_a_graph_run_starts_the_node_with(node):
    graph_files = [str(f) for f in params_files(GRAPH.node(node))]
    assert common.default_paths(node) == graph_files
    assert all(Path(f).is_file() for f in graph_files)


@pytest.mark.parametrize('node', [n for n in NODES if n != 'recorder'])
def test_a_command_line_without_files_gets_them_after_its_own_arguments(node):
    argv = ['prog', '--ros-args', '-p', 'speed:=2.0', '--log-level', 'warn']
    out = runner.with_default_files(argv, node)
    assert out[: len(argv)] == argv  # the user's arguments first, untouched
    assert out[len(argv)] == '--ros-args'
    assert params_files_in(out) == common.default_paths(node)
    names = [Path(f).name for f in params_files_in(out)]
    assert names[:2] == ['guillemot.yaml', 'graph.yaml']


def test_own_files_follow_the_shared_ones():
    assert node_files.default_files('mission_planner') == (
        'guillemot.yaml',
        'graph.yaml',
        'mission_planner.yaml',
    )
    assert node_files.default_files('recorder') == ()


def test_a_command_line_with_any_parameter_file_is_left_as_it_is(tmp_path):
    mine = tmp_path / 'mine.yaml'
    argv = ['prog', '--ros-args', '--params-file', str(mine)]
    assert runner.with_default_files(argv, 'kinematics_generator') == argv
    # a --params-file after '--' is not a ROS argument: defaults are still added
    plain = ['prog', '--ros-args', '--', '--params-file', str(mine)]
    assert len(params_files_in(runner.with_default_files(plain, 'kinematics_generator'))) == 2


def test_the_recorder_gets_no_files_and_a_rosbag2_style_directory():
    assert runner.with_default_files(['prog'], 'recorder') == ['prog']
    name = default_output(0.0)
    assert re.fullmatch(r'wing_model_\d{4}_\d{2}_\d{2}-\d{2}_\d{2}_\d{2}', name), name


def test_an_unknown_node_name_is_refused_by_the_table_and_falls_back_to_shared_files():
    with pytest.raises(KeyError, match='no node'):
        node_files.default_files('renamed_generator')
    assert [Path(f).name for f in common.default_paths('renamed_generator')] == list(
        node_files.SHARED
    )
