# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The force estimator under ``model.hydro_model: unsteady``: one wake state across the chunks.

The node is built in this process (no spinning, nothing else on its domain) and fed encoded
``setpoints`` chunks directly; its ``estimated_torques`` must equal :func:`evaluate_wing` on the
same chunks with ONE :class:`IndicialLiftDeficiency` carried from chunk to chunk. A bad value and
``unsteady`` without the generator's chunking are refused at start (one line, exit 2).
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from support.estimator import estimator_builder, loads
from support.nodes import FS, N, NAMES, node_command
import wing_model.nodes  # noqa: F401

# isort: split

from wing_model.errors import ConfigError  # noqa: I100 (after the ROS environment fix)
from wing_model.interfaces import trajectory_codec
from wing_model.interfaces.stamps import seconds_to_ns
from wing_model.paths import config_file
from wing_model.physics import (
    harmonic_joint_kinematics,
    IndicialLiftDeficiency,
    JointKinematics,
)

CHUNKS = 3


def _files(*files) -> list[str]:
    argv = []
    for f in files:
        argv += ['--params-file', str(f)]
    return argv


@pytest.fixture
def build(monkeypatch):
    """Return make(argv tail) -> a ForceEstimator built in this process; shut down after."""
    with estimator_builder(monkeypatch) as make:
        yield make


def _chunks():
    """CHUNKS consecutive setpoint chunks of the guillemot's water stroke (kinematics, stamps)."""
    t = np.arange(CHUNKS * N) / FS
    kin = harmonic_joint_kinematics(t, 2.5, np.radians(20.0), np.radians(23.6))
    out = []
    for k in range(CHUNKS):
        part = slice(k * N, (k + 1) * N)
        one = [np.asarray(a)[part] for a in (kin.angle, kin.rate, kin.accel)]
        out.append((seconds_to_ns(k * N / FS), one))
    return out


def _encode(stamp, one):
    offsets = [seconds_to_ns(i / FS) for i in range(N)]
    fields = [np.concatenate([a, a], axis=1) for a in one]  # (T, 6): left and right alike
    return trajectory_codec.encode(stamp, NAMES, offsets, [*fields, None])


def _expected(node, chunks, filter_per_chunk=False):
    v = node._v
    lift = IndicialLiftDeficiency(sample_period=1.0 / FS)
    efforts = []
    for _stamp, one in chunks:
        if filter_per_chunk:
            lift = IndicialLiftDeficiency(sample_period=1.0 / FS)
        kin = JointKinematics(*(np.stack([a, a]) for a in one))
        wing = loads(
            v,
            kin,
            1.5,
            v['environment.rho_water'],
            hydro_model='unsteady',
            lift_deficiency=lift,
        )
        efforts.append(wing.joint_torque.transpose(1, 0, 2).reshape(N, 6))
    return efforts


def _run_stream(node, chunks):
    sent = []
    node._torque_pub.publish = sent.append  # capture estimated_torques
    for stamp, one in chunks:
        node._on_setpoints(_encode(stamp, one))
    assert node.validator.total_rejected == 0, node.validator.last_problem
    return [trajectory_codec.decode(raw).effort for raw in sent]


GRAPH = [config_file('guillemot.yaml'), config_file('graph.yaml')]


@pytest.fixture
def water(tmp_path):
    """Return the graph's files and one that puts the estimator in water at 1.5 m/s (no odom)."""
    own = tmp_path / 'water.yaml'
    own.write_text(
        '/**/force_estimator:\n  ros__parameters:\n    medium: water\n    forward_speed: 1.5\n'
    )
    return _files(*GRAPH, own)


def test_unsteady_carries_one_wake_state_across_chunks(build, water):
    node = build([*water, '-p', 'model.hydro_model:=unsteady'])
    assert node._medium == 'water' and node._speed == 1.5
    lift = node.lift_deficiency
    assert isinstance(lift, IndicialLiftDeficiency)
    chunks = _chunks()
    got = _run_stream(node, chunks)
    assert node.lift_deficiency is lift  # one instance for the stream (both wings)
    assert len(got) == CHUNKS
    for mine, want in zip(got, _expected(node, chunks), strict=True):
        np.testing.assert_allclose(mine, want, rtol=1e-12, atol=1e-12)
    # the wake of the earlier chunks matters: a fresh filter per chunk gives other torques
    fresh = _expected(node, chunks, filter_per_chunk=True)
    assert not np.allclose(got[-1], fresh[-1], rtol=1e-9, atol=0.0)


def test_paper_makes_no_wake_state_and_differs_from_unsteady(build, water):
    node = build(water)
    assert node._v['model.hydro_model'] == 'paper' and node.lift_deficiency is None
    got = _run_stream(node, _chunks())
    unsteady = _expected(node, _chunks())
    assert not np.allclose(got[0], unsteady[0], rtol=1e-6, atol=0.0)


def test_unsteady_without_the_generator_chunking_is_refused(build, tmp_path):
    own = tmp_path / 'estimator.yaml'
    own.write_text(
        '/**/force_estimator:\n  ros__parameters:\n    medium: water\n    forward_speed: 1.5\n'
        '    added_mass: true\n    gyroscopic: true\n    wait_for_odometry: false\n'
        '    wrench_decimation: 40\n    frame_id: base_link_frd\n'
    )
    with pytest.raises(ConfigError, match="'model.hydro_model' = 'unsteady' needs .*sample_rate"):
        build([*_files(config_file('guillemot.yaml'), own), '-p', 'model.hydro_model:=unsteady'])


def test_a_bad_value_at_start_is_one_line_exit_2(ros_env):
    cmd = node_command('force_estimator', params=['model.hydro_model:=wagner'])
    proc = subprocess.run(
        cmd, env=ros_env, capture_output=True, text=True, timeout=60, check=False
    )
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "'model.hydro_model'" in lines[0] and 'use one of paper, unsteady' in lines[0]


def test_a_medium_change_starts_a_new_wake(build, water):
    node = build([*water, '-p', 'model.hydro_model:=unsteady'])
    chunks = _chunks()
    sent = []
    node._torque_pub.publish = sent.append
    node._on_setpoints(_encode(*chunks[0]))
    node._medium = 'air'  # the vehicle left the water: the water's wake is gone
    node._on_setpoints(_encode(*chunks[1]))
    node._medium = 'water'
    node._on_setpoints(_encode(*chunks[2]))
    got = [trajectory_codec.decode(raw).effort for raw in sent]
    fresh = _expected(node, chunks, filter_per_chunk=True)
    np.testing.assert_allclose(got[2], fresh[2], rtol=1e-12, atol=1e-12)
    carried = _expected(node, chunks)
    assert not np.allclose(got[2], carried[2], rtol=1e-9, atol=0.0)


def test_a_missing_chunk_starts_a_new_wake(build, water):
    node = build([*water, '-p', 'model.hydro_model:=unsteady'])
    chunks = _chunks()
    sent = []
    node._torque_pub.publish = sent.append
    node._on_setpoints(_encode(*chunks[0]))
    node._on_setpoints(_encode(*chunks[2]))  # chunk 1 never came
    assert node.gaps == 1
    got = [trajectory_codec.decode(raw).effort for raw in sent]
    fresh = _expected(node, chunks, filter_per_chunk=True)
    np.testing.assert_allclose(got[1], fresh[2], rtol=1e-12, atol=1e-12)
