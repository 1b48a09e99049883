# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Measured power (issue 18): ``power_source: measured`` gives the commanded power.

The power monitor with ``power_source: measured`` (``--mock-hardware``) gives the commanded power
within the tolerance of docs/hardware_interface.md ("Measured power"), run after run.

* Graph: a short mission (one air, one water phase) through ``wing-model mission --mock-hardware``
  twice and once without: per phase, the measured mean power equals the commanded run's within
  0.5 % and ``mission-energy``'s (the physics layer alone) within 1 %, and the two measured runs
  agree exactly.
* Units: the servo's measured ``tau * qd`` against the commanded power for linear loads and the
  guillemot's water and air gaits through the blade-element model; pairing of measured states by
  stamp (:func:`wing_model.power_stream.measured_at`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest
from wing_model.actuator import ServoBank, ServoParams
from wing_model.power_stream import measured_at

MISSION_YAML = """\
mission:
  name: measured_power
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 2.0}
    - {name: swim, medium: water, speed: 1.5, duration: 4.0, depth: 1.0}
"""
TOLERANCE = 0.005  # relative, per water phase of whole strokes (docs/hardware_interface.md)
FS = 360.0
#: config/mock_actuator.yaml's servos (roll, pitch, retraction)
MOCK = ServoParams(
    bandwidth_hz=np.array([40.0, 40.0, 10.0]),
    damping_ratio=0.7071,
    max_velocity=np.array([40.0, 40.0, 5.0]),
    max_effort=np.array([8.0, 2.0, 2.0]),
    inertia=np.array([2.0e-4, 5.0e-5, 1.0e-4]),
)


def _run(tmp_path: Path, env: dict, name: str, *flags: str) -> dict:
    record = tmp_path / name
    result = subprocess.run(
        [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'mission',
            str(tmp_path / 'mission.yaml'),
            '--speed',
            'max',
            '--record',
            str(record),
            *flags,
        ],
        env=env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads((record / 'mission_report.json').read_text())


def test_mock_hardware_power_equals_commanded_and_is_deterministic(tmp_path, ros_env):
    from wing_model.config import guillemot_defaults
    from wing_model.mission.energy import mission_constants, mission_energy
    from wing_model.mission.model import load_mission

    (tmp_path / 'mission.yaml').write_text(MISSION_YAML)
    mission = load_mission(tmp_path / 'mission.yaml')
    offline = mission_energy(
        mission, constants=mission_constants(mission, guillemot_defaults())
    ).as_dict()
    first = _run(tmp_path, ros_env, 'measured1', '--mock-hardware')
    second = _run(tmp_path, ros_env, 'measured2', '--mock-hardware')
    commanded = _run(tmp_path, ros_env, 'commanded')
    names = [p['name'] for p in offline['phases']]
    assert [p['name'] for p in first['phases']] == names == ['cruise', 'swim']
    for meas, again, cmd, ref in zip(
        first['phases'], second['phases'], commanded['phases'], offline['phases'], strict=True
    ):
        # deterministic: every number from stamps and contents, none from the wall clock
        assert (
            again['energy_J'] == meas['energy_J'] and again['mean_power_W'] == meas['mean_power_W']
        )
        assert meas['mean_power_W'] == pytest.approx(cmd['mean_power_W'], rel=TOLERANCE), (
            meas,
            cmd,
        )
        assert meas['mean_power_W'] == pytest.approx(ref['mean_power_W'], rel=0.01), (meas, ref)
    swim = first['phases'][1]
    assert (
        swim['mean_power_W'] > 15.0
    )  # the water gait's ~15.6 W (was -13 W, run-dependent, before the fix)


def _harmonic(frequency: float, amplitude: float, seconds: float = 4.0):
    t = np.arange(0.0, seconds, 1.0 / FS)
    w = 2 * math.pi * frequency
    return (
        t,
        amplitude * np.sin(w * t),
        amplitude * w * np.cos(w * t),
        -amplitude * w * w * np.sin(w * t),
    )


def _measured_and_commanded(bank, t, q, qd, qdd, effort):
    out = bank.step(t, q, qd, qdd, effort)
    steady = t >= 2.0  # whole strokes after the start-up transient
    return (
        (out.effort * out.velocity)[steady].mean(axis=0),
        (effort * qd)[steady].mean(axis=0),
        out,
    )


def test_servo_power_of_linear_loads():
    # a damper takes |H|^2 of the commanded power (1 / (1 + r^4) at zeta 0.707, r = f / bandwidth);
    # inertia and spring loads take none over whole strokes
    t, q, qd, qdd = _harmonic(2.5, 0.35)
    loads = {'damper': 0.1 * qd, 'inertia': 2.0e-3 * qdd, 'spring': 1.0 * q}
    for name, load in loads.items():
        bank = ServoBank(1, ServoParams(bandwidth_hz=40.0, inertia=2.0e-4))
        meas, cmd, out = _measured_and_commanded(
            bank, t, q[:, None], qd[:, None], qdd[:, None], load[:, None]
        )
        if name == 'damper':
            assert meas[0] == pytest.approx(cmd[0] / (1 + (2.5 / 40.0) ** 4), rel=1e-3), name
        else:
            assert abs(meas[0]) < 1e-3 * 0.1 * np.mean(qd**2), (
                name,
                meas,
            )  # < 0.1 % of the damper's
        assert not out.effort_saturated.any()


@pytest.mark.parametrize(
    'medium, gait_name, speed, beta_deg, tolerance',
    [
        ('water', 'gait_water', 1.5, 0.0, TOLERANCE),
        ('water', 'gait_water', 1.5, 20.0, TOLERANCE),
        ('water', 'gait_water', 3.0, 0.0, TOLERANCE),
        (
            'air',
            'gait_air',
            19.1,
            0.0,
            0.03,
        ),  # joint columns only: the phase total in air is eq 26
    ],
)
def test_servo_power_of_the_model_wing(medium, gait_name, speed, beta_deg, tolerance):
    from wing_model.config import guillemot_defaults
    from wing_model.physics import evaluate_wing, harmonic_joint_kinematics

    d = guillemot_defaults()
    g = getattr(d, gait_name)
    t = np.arange(0.0, 4.0, 1.0 / FS)
    kin = harmonic_joint_kinematics(
        t, g.frequency, g.roll_amplitude, g.pitch_amplitude, g.phase, math.radians(beta_deg)
    )
    rho = d.environment.rho_water if medium == 'water' else d.environment.rho_air
    loads = evaluate_wing(
        kin,
        d.vehicle.semi_span,
        d.vehicle.chord,
        speed,
        rho,
        cl_max=d.model.cl_max,
        cd_max=d.model.cd_max,
        wing_thickness=d.vehicle.wing_thickness,
        wing_density=d.vehicle.wing_density,
        n_elements=d.model.n_elements,
    )
    meas, cmd, out = _measured_and_commanded(
        ServoBank(3, MOCK), t, kin.angle, kin.rate, kin.accel, loads.joint_torque
    )
    assert meas.sum() == pytest.approx(cmd.sum(), rel=tolerance), (meas, cmd)
    assert (
        not out.effort_saturated.any() and not out.velocity_saturated.any()
    )  # the mock's limits cover the gait


def test_measured_states_pair_by_stamp_and_count_gaps():
    stamps = np.array(
        [0, 2_777_778, 5_555_556, 8_333_333, 11_111_111]
    )  # 360 Hz, as seconds_to_ns rounds
    states = np.arange(5 * 3 * 2, dtype=float).reshape(5, 3, 2)
    at = measured_at(stamps[1:4], stamps, states, 2 * 2_777_778)
    assert np.array_equal(at.position, states[1:4, 0]) and np.array_equal(
        at.effort, states[1:4, 2]
    )
    assert at.gaps == 0
    # a driver at its own rate: interpolated linearly between the states around each sample
    half = measured_at([1_388_889], stamps, states, 2 * 2_777_778)
    assert half.velocity[0] == pytest.approx(
        states[0, 1] + (states[1, 1] - states[0, 1]) * 1_388_889 / 2_777_778
    )
    assert half.gaps == 0
    # a lost state (three missing): the interpolation across it is counted, as is a time outside
    # the states
    lost = measured_at([5_555_556, 20_000_000], stamps[[0, 4]], states[[0, 4]], 2 * 2_777_778)
    assert lost.gaps == 2
