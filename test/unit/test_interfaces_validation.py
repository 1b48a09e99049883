# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Input validation and the diagnostics convention of wing_model.interfaces.

ROS-free: no process, no rclpy.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from wing_model.interfaces import diagnostics, stamped_codec, trajectory_codec, validation
from wing_model.interfaces.stamps import NS_PER_S, seconds_to_ns, split_ns, stamp_ns

NAMES = ['l_roll', 'l_pitch', 'l_ret', 'r_roll', 'r_pitch', 'r_ret']


def _chunk(n=5, names=NAMES, fields=(1, 1, 1, 0), offsets=None, mutate=None):
    values = [np.full((n, len(names)), 0.5) if present else None for present in fields]
    if mutate:
        mutate(values)
    offsets = np.arange(n) * 1000 if offsets is None else offsets
    return trajectory_codec.decode(trajectory_codec.encode(NS_PER_S, names, offsets, values))


def test_valid_chunk_passes():
    assert (
        validation.trajectory_problem(_chunk(), n_joints=6, required=('positions', 'velocities'))
        is None
    )
    assert validation.trajectory_problem(_chunk(), expected_names=NAMES) is None


@pytest.mark.parametrize(
    ('chunk', 'kwargs', 'kind'),
    [
        (lambda: _chunk(n=0), {}, 'empty'),
        (lambda: _chunk(names=NAMES[:5]), {'n_joints': 6}, 'names'),
        (lambda: _chunk(names=[*NAMES[:5], 'x']), {'expected_names': NAMES}, 'names'),
        (lambda: _chunk(names=['a', 'a', 'b', 'c', 'd', 'e']), {}, 'names'),
        (
            lambda: _chunk(fields=(1, 0, 0, 0)),
            {'required': ('positions', 'velocities')},
            'lengths',
        ),
        (lambda: _chunk(mutate=lambda v: v[2].__setitem__((3, 1), math.nan)), {}, 'non_finite'),
        (lambda: _chunk(mutate=lambda v: v[0].__setitem__((0, 0), -math.inf)), {}, 'non_finite'),
        (lambda: _chunk(offsets=np.array([0, 10, 10, 20, 30])), {}, 'stamp'),
        (lambda: _chunk(offsets=np.array([-5, 10, 20, 30, 40])), {}, 'stamp'),
    ],
)
def test_invalid_chunks_are_refused_with_their_kind(chunk, kwargs, kind):
    problem = validation.trajectory_problem(chunk(), **kwargs)
    assert problem is not None and validation._kind(problem) == kind, problem


def test_ragged_optional_field_is_refused():
    """
    An optional field present in some points only is refused.

    The docs allow it empty in every point or full.
    """
    from rclpy.serialization import serialize_message
    from test_graph_cdr import build_trajectory

    pos = np.zeros((3, 6))
    msg = build_trajectory(0, NAMES, [0, 1, 2], pos, None, None, None)
    msg.points[1].effort = [1.0] * 6
    traj = trajectory_codec.decode(serialize_message(msg))
    assert traj.effort is None and traj.lengths['effort'] == (0, 6)
    problem = validation.trajectory_problem(traj)
    assert problem == 'effort: lengths [0, 6] per point, expected 6 in every point'


def test_joint_state_and_odometry_checks():
    state = SimpleNamespace(
        name=NAMES, position=np.zeros(6), velocity=np.zeros(6), effort=np.zeros(0)
    )
    assert validation.joint_state_problem(state, n_joints=6) is None
    assert 'effort' in validation.joint_state_problem(state, required=('position', 'effort'))
    state.velocity = np.array([0, 0, math.nan, 0, 0, 0])
    assert validation._kind(validation.joint_state_problem(state)) == 'non_finite'
    values = np.zeros(stamped_codec.ODOMETRY_VALUES)
    values[6] = 1.0  # orientation w
    odom = stamped_codec.OdometryArrays(0, 'odom', 'base_link_frd', values)
    assert validation.odometry_problem(odom) is None
    values[3 + 4 + 7] = math.inf  # a pose covariance entry
    assert validation._kind(validation.odometry_problem(odom)) == 'non_finite'
    assert 'inf' in validation.odometry_problem(odom)
    assert validation.joint_names_problem(NAMES) is None
    assert validation.joint_names_problem(NAMES[:5]) and validation.joint_names_problem(
        [*NAMES[:5], '']
    )


def test_input_validator_orders_stamps_and_counts():
    v = validation.InputValidator()
    assert (
        v.accept('odom', None, 10)
        and not v.accept('odom', None, 10)
        and not v.accept('odom', None, 5)
    )
    assert v.accept('odom', None, 11)
    assert not v.accept('setpoints', 'no points')
    _, problem = validation.decode_problem(trajectory_codec.decode, b'\x00\x01\x00\x00\x07')
    assert not v.accept('setpoints', problem)
    values = dict(v.diagnostic_values())
    assert values['rejected_inputs'] == '4' and values['rejected/odom/stamp'] == '2'
    assert values['rejected/setpoints/empty'] == '1' and values['rejected/setpoints/other'] == '1'
    assert values['accepted/odom'] == '2' and '4 invalid input(s) rejected' in v.summary()


def test_diagnostic_status_convention():
    s = diagnostics.status(
        '/ns/power_monitor',
        'power_monitor',
        'power',
        b'\x01',
        'warm',
        [('chunks', 3), ('x', 1.5)],
        7,
    )
    assert s == diagnostics.Status(
        '/ns/power_monitor: power',
        diagnostics.WARN,
        'warm',
        'wing_model/power_monitor',
        (('chunks', '3'), ('x', '1.5')),
        7,
    )
    assert (
        diagnostics.aspect_of(s.name) == 'power' and diagnostics.level_of(2) == diagnostics.ERROR
    )


def test_time_helpers():
    assert seconds_to_ns(1 / 360) == 2_777_778 and seconds_to_ns(0.5e-9) == 0  # half to even
    np.testing.assert_array_equal(
        seconds_to_ns(np.arange(4) / 360.0), [seconds_to_ns(i / 360.0) for i in range(4)]
    )
    assert (
        split_ns(-1) == (-1, NS_PER_S - 1)
        and stamp_ns(SimpleNamespace(sec=2, nanosec=5)) == 2 * NS_PER_S + 5
    )
