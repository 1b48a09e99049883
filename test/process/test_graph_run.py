# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The three-node graph, run to a simulated duration.

Topics, types, rates, numbers equal to the physics, and the same numbers from two runs with
different flow-control settings (determinism).
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
from support.probe import Probe
from wing_model.nodes import common
from wing_model.paths import config_file
from wing_model.physics import harmonic_joint_kinematics
from wing_model.physics.wing import evaluate_wing
import yaml

DURATION = 2.0  # s simulated
ODOM_SPEED = 15.0  # m/s, differs from force_estimator's forward_speed: proves odom is used
# The probe drives the start through odom, so it has discovered every publisher before chunk 0.
WAIT_FOR_ODOM = """
/**/kinematics_generator:
  ros__parameters:
    wait_for_odometry: true
/**/force_estimator:
  ros__parameters:
    wait_for_odometry: true
/**/power_monitor:
  ros__parameters:
    wait_for_odometry: true
"""


def _graph_config():
    shared = yaml.safe_load(config_file('guillemot.yaml').read_text())['/**']['ros__parameters']
    graph = yaml.safe_load(config_file('graph.yaml').read_text())
    return shared, {k.split('/')[-1]: v['ros__parameters'] for k, v in graph.items()}


def _run_graph(env, tmp_path, extra_yaml=WAIT_FOR_ODOM):
    """
    Run `wing-model launch --duration 2 --speed max` with a probe attached.

    Return (probe, output).
    """
    probe = Probe(int(env['ROS_DOMAIN_ID']))
    cmd = [
        sys.executable,
        '-m',
        'wing_model.cli.main',
        'launch',
        '--duration',
        str(DURATION),
        '--speed',
        'max',
    ]
    if extra_yaml:
        extra = tmp_path / 'extra.yaml'
        extra.write_text(extra_yaml)
        cmd += ['--params', str(extra)]
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    output = ''
    try:
        probe.wait_for_publishers()
        probe.publish_odom([0.0, DURATION], ODOM_SPEED, altitude=25.0)
        n_chunks = math.ceil(DURATION * 9.0)
        probe.spin_until(
            lambda: len(probe.msgs['joint_power']) >= n_chunks and proc.poll() is not None,
            90.0,
            'the graph to finish',
        )
        end = common.seconds_to_ns((n_chunks * 40 - 1) / 360.0)  # stamp = the chunk's last sample
        probe.spin_until(
            lambda: (
                probe.msgs['battery']
                and common.stamp_ns(probe.msgs['battery'][-1].header.stamp) == end
            ),
            10.0,
            'the last battery message',
        )
    except AssertionError as exc:
        proc.kill()
        raise AssertionError(f'{exc}\n{proc.communicate()[0]}') from None
    finally:
        if proc.poll() is None:
            proc.kill()
        output = output or proc.communicate()[0]
        probe.close()
    assert proc.returncode == 0, output
    return probe, output


@pytest.fixture(scope='module')
def graph_run(tmp_path_factory):
    env = dict(os.environ)
    from conftest import next_domain_id

    env['ROS_DOMAIN_ID'] = str(next_domain_id())
    env['PYTHONUNBUFFERED'] = '1'
    return _run_graph(env, tmp_path_factory.mktemp('run'))


def _points(msgs, field):
    return np.concatenate([np.array([list(getattr(p, field)) for p in m.points]) for m in msgs])


def _times(msgs):
    return np.concatenate(
        [
            [
                common.stamp_ns(m.header.stamp) + common.stamp_ns(p.time_from_start)
                for p in m.points
            ]
            for m in msgs
        ]
    )


def test_topics_types_and_rates(graph_run):
    probe, output = graph_run
    _, nodes = _graph_config()
    gen = nodes['kinematics_generator']
    n, fs = gen['samples_per_message'], gen['sample_rate']
    n_chunks = math.ceil(DURATION * fs / n)
    for topic in ('setpoints', 'estimated_torques', 'joint_power'):
        msgs = probe.msgs[topic]
        assert len(msgs) == n_chunks, topic
        stamps = np.array([common.stamp_ns(m.header.stamp) for m in msgs])
        np.testing.assert_array_equal(
            stamps, [common.seconds_to_ns(k * n / fs) for k in range(n_chunks)]
        )
        assert all(len(m.points) == n for m in msgs)
    setp = probe.msgs['setpoints'][0]
    assert list(setp.joint_names) == gen['joint_names']
    assert all(
        len(p.positions) == len(p.velocities) == len(p.accelerations) == 6 for p in setp.points
    )
    offsets = [common.stamp_ns(p.time_from_start) for p in setp.points]
    np.testing.assert_allclose(np.diff(offsets), 1e9 / fs, atol=1)
    assert list(probe.msgs['joint_power'][0].joint_names) == [*gen['joint_names'], 'total']
    assert probe.msgs['fluid_wrench/total'][-1].header.frame_id == 'base_link_frd'
    # per-wing wrenches: one chunk-mean per chunk at wrench_decimation 40
    assert (
        len(probe.msgs['fluid_wrench/left']) == len(probe.msgs['fluid_wrench/right']) == n_chunks
    )
    assert probe.msgs['/clock'] and probe.msgs['/diagnostics']
    assert 'dropped=0' in output and 'finished: chunks=18' in output


def test_torques_and_power_equal_the_physics(graph_run):
    probe, _ = graph_run
    shared, nodes = _graph_config()
    gen, est, mon = nodes['kinematics_generator'], nodes['force_estimator'], nodes['power_monitor']
    veh, model, envr = shared['vehicle'], shared['model'], shared['environment']
    msgs = probe.msgs['estimated_torques']
    n_samples = len(msgs) * gen['samples_per_message']
    t = np.arange(n_samples) / gen['sample_rate']
    kin = harmonic_joint_kinematics(
        t,
        gen['frequency'],
        math.radians(gen['roll_amplitude_deg']),
        math.radians(gen['pitch_amplitude_deg']),
        math.radians(gen['phase_deg']),
        math.radians(gen['retraction_deg']),
    )
    assert est['forward_speed'] != ODOM_SPEED
    loads = evaluate_wing(
        kin,
        veh['semi_span'],
        veh['chord'],
        ODOM_SPEED,
        envr['rho_air'],
        cl_max=model['cl_max'],
        cd_max=model['cd_max'],
        wing_thickness=veh['wing_thickness'],
        wing_density=veh['wing_density'],
        n_elements=model['n_elements'],
    )
    pos = _points(msgs, 'positions')
    np.testing.assert_allclose(pos[:, :3], kin.angle, atol=1e-12)
    np.testing.assert_allclose(pos[:, 3:], kin.angle, atol=1e-12)
    effort = _points(msgs, 'effort')
    scale = np.max(np.abs(loads.joint_torque))
    np.testing.assert_allclose(effort[:, 3:], loads.joint_torque, rtol=1e-9, atol=1e-12 * scale)
    np.testing.assert_allclose(effort[:, :3], loads.joint_torque, rtol=1e-9, atol=1e-12 * scale)

    power_msgs = probe.msgs['joint_power']
    inst = _points(power_msgs, 'velocities')
    p_right = loads.joint_power
    np.testing.assert_allclose(
        inst[:, 3:6], p_right, rtol=1e-9, atol=1e-12 * np.max(np.abs(p_right))
    )
    np.testing.assert_allclose(
        inst[:, :3], p_right, rtol=1e-9, atol=1e-12 * np.max(np.abs(p_right))
    )
    # odom says air: the total (energy counter, battery) is the aerial model, eq 26, at the odom
    # speed
    from wing_model.config import guillemot_defaults
    from wing_model.mission.energy import aerial_phase_power

    c = guillemot_defaults()
    total = np.full(
        n_samples, aerial_phase_power(ODOM_SPEED, veh['semi_span'], veh['chord'], c).total
    )
    assert 5.0 < total[0] < 50.0
    np.testing.assert_allclose(inst[:, 6], total, rtol=1e-12)
    energy = _points(power_msgs, 'positions')[:, 6]
    times = _times(power_msgs) / 1e9
    assert model['power_mode'] == 'net'
    expected_energy = np.concatenate(
        [[0.0], np.cumsum(0.5 * (total[1:] + total[:-1]) * np.diff(times))]
    )
    np.testing.assert_allclose(energy, expected_energy, rtol=1e-9, atol=1e-12)

    # wingbeat-cycle mean after the last complete beat = mean power over it (40 samples, trapezoid)
    summary = probe.msgs['power_summary'][-1]
    beat = slice(
        n_samples - 41, n_samples
    )  # upward roll zero crossings fall on samples 0, 40, 80, ...
    cycle_mean = np.trapezoid(total[beat], times[beat]) / (times[beat][-1] - times[beat][0])
    assert summary.velocity[6] == pytest.approx(cycle_mean, rel=1e-3)
    assert summary.position[6] == pytest.approx(energy[-1], rel=1e-12)

    battery = probe.msgs['battery'][-1]
    volts, cap = mon['battery_voltage'], mon['battery_capacity']
    assert battery.voltage == pytest.approx(volts)
    assert battery.charge == pytest.approx(
        cap - energy[-1] / mon['drivetrain_efficiency'] / 3600 / volts, rel=1e-6
    )  # float32
    assert battery.percentage == pytest.approx(battery.charge / cap, rel=1e-6)

    # chunk-mean total wrench = mean over the chunk of starboard + mirrored port forces
    wrench = probe.msgs['fluid_wrench/total'][-1]
    k = (common.stamp_ns(wrench.header.stamp) * gen['sample_rate']) // (
        1e9 * gen['samples_per_message']
    )
    sl = slice(int(k) * 40, int(k) * 40 + 40)
    f = loads.force_body[sl]
    expected = np.array([2 * f[:, 0].mean(), 0.0, 2 * f[:, 2].mean()])
    got = np.array([wrench.wrench.force.x, wrench.wrench.force.y, wrench.wrench.force.z])
    np.testing.assert_allclose(got, expected, atol=1e-9 * np.max(np.abs(f)))


def _same_numbers_with(graph_run, ros_env, tmp_path, generator_line: str):
    """
    Run the graph again with one more generator parameter line (YAML ``name: value``).

    Assert it gives graph_run's torques and energies; return its (probe, output).
    """
    first, _ = graph_run
    extra = WAIT_FOR_ODOM.replace(
        'wait_for_odometry: true\n', f'wait_for_odometry: true\n    {generator_line}\n', 1
    )
    second, output = _run_graph(ros_env, tmp_path, extra)
    for topic, field in (('estimated_torques', 'effort'), ('joint_power', 'positions')):
        np.testing.assert_array_equal(
            _points(second.msgs[topic], field), _points(first.msgs[topic], field)
        )
    return second, output


def test_same_numbers_with_other_flow_control(graph_run, ros_env, tmp_path):
    """
    Window 1 instead of graph.yaml's 8 gives the same numbers.

    Lock-step scheduling changes, the torques and energies must not.
    """
    _, output = _same_numbers_with(graph_run, ros_env, tmp_path, 'max_chunks_in_flight: 1')
    assert 'window 1' in output


def test_a_bounded_clock_rate_changes_no_number(graph_run, ros_env, tmp_path):
    """
    ``clock_rate: 2`` (Hz of wall clock) sends ``/clock`` at most that often, not per chunk.

    The run at ``--speed max`` then sees only the clock before chunk 0, at most one more per half
    second of wall time and the final one, on the chunk grid and increasing (fewer than one per
    chunk), and the sim-time nodes give the same torques and energies as graph.yaml's rate.
    """
    second, output = _same_numbers_with(graph_run, ros_env, tmp_path, 'clock_rate: 2.0')
    wall = float(re.search(r'finished: .* wall=([\d.]+) s', output).group(1))
    n_chunks = math.ceil(DURATION * 9.0)
    clocks = [common.stamp_ns(m.clock) for m in second.msgs['/clock']]
    assert 1 <= len(clocks) <= 2 + math.ceil(wall * 2.0) < n_chunks, (clocks, wall)
    # (the final /clock may miss the probe: the generator exits right after it)
    assert clocks == sorted(set(clocks))
    on_grid = {common.seconds_to_ns(k * 40 / 360.0) for k in range(n_chunks + 1)}
    assert set(clocks) <= on_grid, clocks
