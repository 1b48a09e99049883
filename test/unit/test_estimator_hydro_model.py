# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The force estimator's ``model.hydro_model`` parameter: declared, described, validated.

ROS-free of nodes (rclpy parameter objects only); the node itself under ``unsteady`` is
test/process/test_estimator_hydro_model_node.py.
"""

from __future__ import annotations

import pytest
from rclpy.parameter import Parameter
from wing_model.config import parameters_for, read_parameter_file
from wing_model.nodes import common, force_estimator, vehicle_parameters
from wing_model.paths import config_file
from wing_model.physics import HYDRO_MODELS

NAME = 'model.hydro_model'


def _spec():
    (spec,) = [s for s in force_estimator.PARAMETERS if s.name == NAME]
    return spec


def test_the_estimator_declares_the_shared_constant():
    spec = _spec()
    assert spec is vehicle_parameters.CONSTANTS[NAME]
    assert spec.ptype == Parameter.Type.STRING
    d = spec.descriptor
    assert d.read_only  # as every shared model constant: the physics does not change under a run
    assert 'paper' in d.description and 'unsteady' in d.description
    assert d.additional_constraints == "one of 'paper', 'unsteady'"


def test_the_config_gives_every_node_the_default():
    params = parameters_for(
        [read_parameter_file(config_file('guillemot.yaml'))], '/force_estimator'
    )
    assert params[NAME] == 'paper'


@pytest.mark.parametrize('value', HYDRO_MODELS)
def test_the_callback_accepts_the_models(value):
    callback = common.validating_callback(force_estimator.PARAMETERS)
    assert callback([Parameter(NAME, value=value)]).successful


@pytest.mark.parametrize('value', ['theodorsen', 'Paper', ''])
def test_the_callback_refuses_another_word_with_the_allowed_values(value):
    callback = common.validating_callback(force_estimator.PARAMETERS)
    result = callback([Parameter(NAME, value=value)])
    assert not result.successful
    assert result.reason == f'{NAME} = {value!r}: use one of paper, unsteady'


def test_the_check_is_the_one_a_parameter_file_meets_at_start():
    assert _spec().check('unsteady') is None
    assert 'paper, unsteady' in _spec().check('wagner')
