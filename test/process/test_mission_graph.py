# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The mission planner driving the real node graph (every node its own process).

* `wing-model mission` on a short custom mission exits 0, prints the report table, writes the bag
  and DIR/mission_report.json, and each phase's energy agrees within 1 % with the offline
  evaluation of the same mission through the physics layer alone (`mission_energy`; air phases: eq
  26 at the phase speed) WITH the configured 0.5 s gait ramps; the recorded setpoint angles never
  jump across any gait change (air -> water, water -> still, still -> water, water -> air) and each
  ramp lies where the planner placed it; the user's --params file overrides the command's chunking.
* A battery too small for the mission aborts it: exit 1 with one line, report with the phases so
  far including the chunk that drained it.
* `~/start` and `~/abort` services with autostart off, driven through
  `wing_model.mission.client.MissionClient` (the client `wing-model mission` follows its runs
  with).
* A bad mission name is refused (exit 2) before anything starts.
* Parameter-file order: user files beat the mission settings, --speed beats user files;
  --mock-hardware.
* A fake driver's /diagnostics ERROR aborts into the safe hold gait (watched through the client).
* The run id: the planner echoes it in mission_state and mission_report; a client with another id
  sees nothing of the run. The progress lines (wing_model.cli.output.Progress).
"""

from __future__ import annotations

from contextlib import contextmanager
import json
import math
from pathlib import Path
import subprocess
import sys

import pytest

MISSION_YAML = """\
mission:
  name: short_test
  description: every kind of gait change (durations multiples of the 0.25 s chunk and of
    0.4 s strokes)
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 2.0}
    - {name: plunge, medium: water, speed: 3.0, duration: 2.0, depth: 1.0,
       gait: {retraction_deg: 20.0}}
    - {name: dive, medium: water, speed: 1.5, duration: 60.0, depth: 20.0,
       gait: {retraction_deg: 20.0}}
    - {name: rest, medium: water, speed: 0.0, duration: 2.0,
       gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0, retraction_deg: 20.0}}
    - {name: swim, medium: water, speed: 1.5, duration: 60.0, depth: 2.0,
       gait: {retraction_deg: 20.0}}
    - {name: take_off, medium: air, speed: 10.0, duration: 2.0}
"""

#: the same mission with a 600 s first phase: still in "cruise" while a test acts on the running
#: graph
LONG_MISSION_YAML = MISSION_YAML.replace('duration: 2.0}', 'duration: 600.0}', 1)
# The chunk size overrides the mission command's own 180 samples (a user --params file is applied
# last): 90 samples = 0.25 s, so graph.yaml's 0.5 s ramp is 2 chunks. The gait ramp stays as
# configured.
CHUNKING = '/**/kinematics_generator:\n  ros__parameters:\n    samples_per_message: 90\n'
SAMPLE_RATE = 360.0
TIMEOUT = 180


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _cli(args: list[str], env: dict, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', 'mission', *args],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=TIMEOUT,
    )


def test_cli_runs_mission_and_energy_matches_offline(tmp_path, ros_env):
    from wing_model.config import guillemot_defaults
    from wing_model.mission.energy import mission_constants, mission_energy
    from wing_model.mission.model import load_mission

    mission_file = _write(tmp_path, 'short.yaml', MISSION_YAML)
    params = _write(tmp_path, 'chunking.yaml', CHUNKING)
    record = tmp_path / 'run'
    result = _cli(
        [str(mission_file), '--speed', 'max', '--record', str(record), '--params', str(params)],
        ros_env,
        tmp_path,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    lines = result.stdout.splitlines()
    assert lines[0] == 'mission short_test: COMPLETE'
    header = lines[1].split()
    assert header[:3] == ['phase', 'medium', 'duration']
    rows = [line.split() for line in lines[2:9]]
    assert [r[0] for r in rows] == [
        'cruise',
        'plunge',
        'dive',
        'rest',
        'swim',
        'take_off',
        'total',
    ]
    assert rows[0][1:4] == ['air', '2.0', '38.2']  # duration 2 s, distance 19.1 * 2 m

    report = json.loads((record / 'mission_report.json').read_text())
    assert (record / 'metadata.yaml').is_file()  # the recorder closed its bag
    assert report['state'] == 'COMPLETE' and report['aborted'] is None
    mission = load_mission(mission_file)
    offline = mission_energy(
        mission, constants=mission_constants(mission, guillemot_defaults())
    ).as_dict()
    assert [p['name'] for p in report['phases']] == [p['name'] for p in offline['phases']]
    assert report['chunk_duration_s'] == pytest.approx(
        0.25
    )  # the user's 90 samples at 360 Hz, not 180
    assert (
        'generator ramp_time 0.5 s' in (record / 'nodes.log').read_text()
    )  # graph.yaml's ramp, not 0
    for graph, ref in zip(report['phases'], offline['phases'], strict=True):
        assert graph['duration_s'] == pytest.approx(ref['duration_s'], rel=1e-9)
        assert graph['distance_m'] == pytest.approx(ref['distance_m'], rel=1e-9)
        if ref['energy_J'] == 0.0:
            # rest: the dive -> rest ramp ends at the boundary, so only the trapezoid from the
            # dive's last sample remains, whose amplitudes are (3x^2 - 2x^3) ~ 9e-5 of the dive's
            # (x = (1/360 s)/0.5 s): power ~ amplitude^2 of < 100 W, times (1/360 s)/2
            assert abs(graph['energy_J']) < 1e-3, graph
        else:
            # air: eq 26 at the phase speed (independent of the gait, so the ramps placed there
            # cost nothing); water: blade-element power through the graph. The dive loses ~0.3 s of
            # full power to its ramp-down, the swim to its ramp-up: ~0.5 % of 60 s each.
            assert graph['energy_J'] == pytest.approx(ref['energy_J'], rel=0.01), (graph, ref)
    # the air phase is eq 26 (about 15.8 W at 19.1 m/s), not the blade-element joint power (about
    # half)
    assert report['phases'][0]['mean_power_W'] == pytest.approx(
        offline['phases'][0]['mean_power_W'], rel=0.01
    )
    assert report['total_energy_J'] == pytest.approx(offline['total_energy_J'], rel=0.01)
    _check_smooth_setpoints(record, mission)
    from wing_model.bag import bag_info

    # the command started the planner only once the recorder subscribed: every chain topic is
    # complete
    topics = bag_info(record).topics
    counts = {
        t: topics[t].count for t in ('/setpoints', '/estimated_torques', '/joint_power', '/odom')
    }
    assert set(counts.values()) == {round(128.0 * SAMPLE_RATE / 90)}, counts


def _check_smooth_setpoints(record: Path, mission) -> None:
    """
    Check the recorded setpoints: every sample of the mission, no angle jump.

    Each ramp must be where it was placed.
    """
    import numpy as np
    from wing_model.bag import iter_messages
    from wing_model.interfaces import trajectory_codec

    chunks = sorted(
        (
            trajectory_codec.decode(raw)
            for _t, _y, _l, _p, raw in iter_messages(record, ['/setpoints'])
        ),
        key=lambda c: c.stamp,
    )
    names = chunks[0].joint_names
    times = np.concatenate([c.times for c in chunks]) / 1e9
    q = np.concatenate([c.positions for c in chunks])
    rate = np.concatenate([c.velocities for c in chunks])
    dt = 1.0 / SAMPLE_RATE
    assert len(times) == round(128.0 * SAMPLE_RATE)  # every sample of the 128 s mission, in order
    assert np.allclose(np.diff(times), dt, atol=2e-9)
    # no jump: |q(t+dt) - q(t)| <= max|dq/dt| dt (mean value theorem); the published velocities are
    # exact derivatives, the 1 % covers a rate peak falling between samples (40 samples per 9 Hz
    # stroke). A step of a gait (ramp_time 0) would jump by up to the amplitude change: 20 deg of
    # retraction against a bound of 0.17 deg, >= 3.7 deg of roll or pitch against bounds of 4.9 and
    # 3.7 deg.
    for j, name in enumerate(names):
        bound = np.max(np.abs(rate[:, j])) * dt * 1.01
        assert np.max(np.abs(np.diff(q[:, j]))) <= bound, (
            name,
            np.max(np.abs(np.diff(q[:, j]))),
            bound,
        )
    roll, pitch, retraction = (
        names.index(f'right_wing_{k}') for k in ('roll', 'pitch', 'retraction')
    )

    def at(t):
        return int(round(t * SAMPLE_RATE))

    water_retraction = mission.phases[1].gait.retraction
    assert mission.phases[0].gait.retraction == 0.0 and water_retraction == pytest.approx(
        math.radians(20.0)
    )
    # air -> water at 2 s: ramp over [1.5, 2.0] s inside the cruise, water gait complete at the
    # boundary
    assert q[at(1.5), retraction] == pytest.approx(0.0, abs=1e-12)
    assert q[at(2.0), retraction] == pytest.approx(water_retraction, abs=1e-12)
    # dive -> rest at 64 s: ramp-down over [63.5, 64] s inside the dive, the rest does not move at
    # all
    assert (
        np.max(np.abs(q[at(63.4):at(63.5), roll])) > 0.5 * mission.phases[2].gait.roll_amplitude
    )
    assert np.all(np.abs(q[at(64.0):at(66.0), [roll, pitch]]) < 1e-12)
    # rest -> swim at 66 s: the ramp-up starts at the boundary, inside the swim
    assert np.max(np.abs(q[at(66.5):at(66.9), roll])) == pytest.approx(
        mission.phases[4].gait.roll_amplitude, rel=1e-3
    )
    # swim -> take_off at 126 s: ramp over [126, 126.5] s inside the air phase
    assert q[at(126.0), retraction] == pytest.approx(water_retraction, abs=1e-12)
    assert q[at(126.5):, retraction] == pytest.approx(0.0, abs=1e-12)


def test_battery_exhaustion_aborts_with_exit_1(tmp_path, ros_env):
    mission_file = _write(tmp_path, 'short.yaml', MISSION_YAML)
    # 0.001 Ah at 7.4 V = 26.6 J: the cruise alone needs more than that
    params = _write(
        tmp_path,
        'tiny_battery.yaml',
        '/**/power_monitor:\n  ros__parameters:\n    battery_capacity: 0.001\n',
    )
    record = tmp_path / 'run'
    tmp = tmp_path / 'tmp'
    tmp.mkdir()
    result = _cli(
        [str(mission_file), '--speed', 'max', '--record', str(record), '--params', str(params)],
        dict(ros_env, TMPDIR=str(tmp)),
        tmp_path,
    )
    assert result.returncode == 1, result.stderr[-3000:]
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith('wing-model mission: aborted: battery exhausted'), last
    # the one line says where the node log is: in the bag directory, so no work directory is left
    # behind
    assert (
        last.endswith(f'(node log: {record / "nodes.log"})') and (record / 'nodes.log').is_file()
    ), last
    assert not list(tmp.iterdir())
    report = json.loads((record / 'mission_report.json').read_text())
    assert report['state'] == 'ABORTED' and report['aborted'].startswith('battery exhausted')
    assert report['total_energy_J'] >= 0.001 * 3600 * 7.4 * 0.99
    assert sum(p['duration_s'] for p in report['phases']) < 8.0
    assert 'mission short_test: ABORTED' in result.stdout


def test_bad_mission_is_refused_before_anything_starts(tmp_path, capsys):
    from wing_model.cli.main import main

    assert main(['mission', 'no_such_mission']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'no_such_mission' in err[0] and 'guillemot' in err[0]
    existing = tmp_path / 'taken'
    existing.mkdir()
    assert main(['mission', 'guillemot', '--record', str(existing)]) == 2
    assert 'already exists' in capsys.readouterr().err


@contextmanager
def _launched_mission(
    tmp_path, ros_env, mission_yaml: str, params_yaml: str, probe_name: str, run_id: str = ''
):
    """
    Launch the mission graph under the supervisor; yield a :class:`MissionClient` on its domain.

    The specs are built with ``build_specs`` as ``wing-model mission`` would (user file last); the
    client follows the run ``run_id`` if given. Afterwards every node must exit 0.
    """
    from wing_model.graph.mission_run import build_specs
    from wing_model.graph.supervisor import Supervisor
    from wing_model.mission.client import MissionClient
    from wing_model.mission.model import load_mission

    class Args:
        speed, record, rerun, mock_hardware = None, None, None, False

    specs = build_specs(
        Args,
        load_mission(_write(tmp_path, 'mission.yaml', mission_yaml)),
        [_write(tmp_path, 'user.yaml', params_yaml)],
        tmp_path,
        run_id,
    )
    log = open(tmp_path / 'nodes.log', 'w')  # noqa: SIM115 - closed below
    supervisor = Supervisor(specs, env=ros_env, output=log)
    client = MissionClient(
        domain_id=int(ros_env['ROS_DOMAIN_ID']), node_name=probe_name, run_id=run_id or None
    )
    try:
        supervisor.start()
        yield client
    finally:
        codes = supervisor.stop()
        log.close()
        client.shutdown()
    assert all(code == 0 for code in codes.values()), (
        codes,
        (tmp_path / 'nodes.log').read_text()[-3000:],
    )


def test_start_and_abort_services(tmp_path, ros_env):
    from wing_model.graph.mission_run import new_run_id
    from wing_model.mission.client import MissionClient

    report_path = tmp_path / 'report.json'
    params = (
        '/**/mission_planner:\n  ros__parameters:\n    autostart: false\n'
        # the command's id beats a user file
        f'    report_path: {report_path}\n    run_id: not-this-one\n'
        '/**/kinematics_generator:\n  ros__parameters:\n    speed_factor: 20.0\n'
    )
    run_id = new_run_id()
    other = MissionClient(
        domain_id=int(ros_env['ROS_DOMAIN_ID']), node_name='other_run', run_id=new_run_id()
    )
    with _launched_mission(
        tmp_path, ros_env, LONG_MISSION_YAML, params, 'service_test', run_id
    ) as client:
        assert client.wait_for(lambda: client.progress().get('state') == 'IDLE', 60.0), (
            client.progress()
        )
        assert client.progress()['run_id'] == run_id
        assert client.wait_until_ready(20.0)  # ~/start and ~/abort are up
        # the planner refuses to start until the generator's parameter service is up
        assert client.wait_for(lambda: client.start().success, 30.0)
        assert client.wait_for(
            lambda: (
                client.progress().get('state') == 'RUNNING'
                and float(client.progress()['sim_time']) > 0.5
            ),
            60.0,
        ), client.progress()
        assert client.start().success is False  # already running
        assert client.abort('test: stop the long cruise').success is True
        assert client.abort_reason == 'test: stop the long cruise'
        assert client.wait_for(
            lambda: client.progress().get('state') == 'ABORTED' and client.is_complete(), 20.0
        ), client.progress()
        assert client.progress()['reason'] == 'abort requested on ~/abort'
        report = client.result()
        assert report == client.reports[-1]
        assert report['state'] == 'ABORTED' and report['phases'][0]['name'] == 'cruise'
        assert report['run_id'] == run_id
        assert 0.0 < report['phases'][0]['duration_s'] < 600.0
        assert json.loads(report_path.read_text()) == report
        assert client.abort().success is False  # already final
        # a client of another run on the same domain saw the states and the report, and took none
        # of them
        assert other.wait_for(lambda: other.foreign >= 2, 10.0), other.foreign
        assert other.progress() == {} and other.result() is None and not other.is_complete()
    other.shutdown()


def _effective(spec, node: str) -> dict:
    """
    Return what ROS would set for ``node`` from the spec's parameter files, flattened.

    The files are matched and ordered as rcl does.
    """
    from wing_model.interfaces.parameter_files import parameters_for

    return parameters_for(spec.params_files, '/' + node)


def test_user_params_override_the_mission_settings_and_speed_flag_wins(tmp_path):
    from wing_model.graph.mission_run import build_specs, MISSION_SAMPLES_PER_MESSAGE
    from wing_model.mission.model import load_mission
    from wing_model.nodes.mission_planner import CHUNKING

    user = _write(
        tmp_path,
        'user.yaml',
        '/**/kinematics_generator:\n  ros__parameters:\n'
        '    samples_per_message: 90\n    speed_factor: 3.0\n    wait_for_odometry: false\n'
        '/**/mission_planner:\n  ros__parameters:\n    autostart: false\n',
    )

    class Args:
        speed, record, rerun, mock_hardware = '7', None, None, False

    specs = {s.name: s for s in build_specs(Args, load_mission('guillemot'), [user], tmp_path)}
    gen = _effective(specs['kinematics_generator'], 'kinematics_generator')
    assert MISSION_SAMPLES_PER_MESSAGE != 90
    assert (
        gen['samples_per_message'] == 90 and gen['wait_for_odometry'] is False
    )  # the user's file wins
    assert gen['speed_factor'] == 7.0  # ... but not over an explicit flag
    planner = _effective(specs['mission_planner'], 'mission_planner')
    assert planner['autostart'] is False and not set(CHUNKING) & set(
        planner
    )  # nothing copies the chunking
    # ... the planner reads the generator's entry of its own files, which the user's file changed
    chunking = _effective(specs['mission_planner'], 'kinematics_generator')
    assert (
        chunking['samples_per_message'] == 90
        and chunking['max_chunks_in_flight'] == gen['max_chunks_in_flight']
    )
    assert _effective(specs['power_monitor'], 'power_monitor')['wait_for_odometry'] is True
    assert 'mock_actuator' not in specs

    Args.speed, Args.mock_hardware = None, True
    specs = {s.name: s for s in build_specs(Args, load_mission('guillemot'), [], tmp_path)}
    assert specs['mock_actuator'].remaps == {'setpoints': 'estimated_torques'}
    assert _effective(specs['mock_actuator'], 'mock_actuator')['bandwidth_hz'] == [
        40.0,
        40.0,
        10.0,
    ]
    assert _effective(specs['power_monitor'], 'power_monitor')['power_source'] == 'measured'
    gen = _effective(specs['kinematics_generator'], 'kinematics_generator')
    assert (
        gen['samples_per_message'] == MISSION_SAMPLES_PER_MESSAGE and gen['speed_factor'] == 1.0
    )  # graph.yaml


def test_actuator_error_on_diagnostics_aborts_into_the_safe_hold(tmp_path, ros_env):
    """A fake driver publishes /diagnostics: OK while the mission runs, then ERROR (e-stop)."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rcl_interfaces.srv import GetParameters
    from wing_model.nodes.common import DIAGNOSTICS_QOS

    params = '/**/kinematics_generator:\n  ros__parameters:\n    speed_factor: 20.0\n'
    with _launched_mission(tmp_path, ros_env, LONG_MISSION_YAML, params, 'fake_driver') as client:
        state = client.progress
        diagnostics = client.node.create_publisher(
            DiagnosticArray, '/diagnostics', DIAGNOSTICS_QOS
        )
        get_params = client.node.create_client(
            GetParameters, 'kinematics_generator/get_parameters'
        )

        def report(level, message):
            diagnostics.publish(
                DiagnosticArray(
                    status=[
                        DiagnosticStatus(
                            level=level, name='/fake_driver: actuator', message=message
                        )
                    ]
                )
            )
            return True

        assert client.wait_for(
            lambda: (
                report(DiagnosticStatus.OK, 'tracking')
                and state().get('state') == 'RUNNING'
                and float(state()['sim_time']) > 0.5
            ),
            60.0,
        ), state()
        # other nodes' ERROR statuses (the power monitor's) are not an actuator's: published first
        # on the same topic, they reach the planner first, and the abort reason must still be the
        # actuator's
        diagnostics.publish(
            DiagnosticArray(
                status=[
                    DiagnosticStatus(
                        level=DiagnosticStatus.ERROR, name='/power_monitor: power', message='x'
                    )
                ]
            )
        )
        # a driver keeps reporting its fault at its diagnostics rate (one lost sample must not hide
        # it)
        assert client.wait_for(
            lambda: (
                report(DiagnosticStatus.ERROR, 'e-stop pressed')
                and state().get('state') == 'ABORTED'
                and client.is_complete()
            ),
            20.0,
        ), state()
        assert state()['reason'].startswith(
            'actuator /fake_driver: actuator reports ERROR: e-stop pressed'
        )
        assert (
            client.result()['aborted'] == state()['reason']
            and client.result()['phases'][0]['name'] == 'cruise'
        )

        # a request sent before discovery matched the client with the generator's service is lost
        assert client.wait_for(get_params.service_is_ready, 20.0)

        def hold_gait():
            future = get_params.call_async(
                GetParameters.Request(
                    names=['roll_amplitude_deg', 'pitch_amplitude_deg', 'retraction_deg']
                )
            )
            if not client.wait_for(future.done, 5.0):  # an answer lost in transport: ask again
                get_params.remove_pending_request(future)
                return None
            return [v.double_value for v in future.result().values]

        assert client.wait_for(
            lambda: hold_gait() == [0.0, 0.0, 45.0], 10.0
        )  # safe_retraction_deg


def test_start_waits_only_for_topics_the_recorder_records(tmp_path):
    """
    With a recorder selection the mission start does not wait for unrecorded topics.

    The selection is made with regex/exclude.
    """
    from wing_model.graph.topology import OBSERVED_TOPICS, recorded_topics

    assert recorded_topics([]) == set(OBSERVED_TOPICS)  # records everything by default
    only = _write(
        tmp_path, 'only.yaml', '/**/recorder:\n  ros__parameters:\n    regex: mission_.*\n'
    )
    assert recorded_topics([only]) == {'/mission_state'}
    exclude = _write(
        tmp_path, 'ex.yaml', '/**:\n  ros__parameters:\n    exclude: joint_power|battery\n'
    )
    assert recorded_topics([exclude]) == set(OBSERVED_TOPICS) - {'/joint_power', '/battery'}


def test_progress_lines_without_a_terminal():
    """
    Plain lines (not a terminal) through wing_model.cli.output.Progress.

    Progress prints the first count, then every 10 %.
    """
    import io

    from wing_model.cli.output import MissionProgress

    stream = io.StringIO()
    progress = MissionProgress(stream)
    progress.update({'state': 'IDLE'})  # nothing before the start
    for i in range(0, 101):
        phase = 'cruise' if i < 50 else 'dive'
        progress.update(
            {
                'state': 'RUNNING',
                'mission': 'm',
                'phase': phase,
                'phase_index': str(int(i >= 50)),
                'phase_count': '2',
                'medium': 'air',
                'progress': str(i / 100),
                'sim_time': str(i / 10),
                'total_duration': '10',
            }
        )
    progress.close()
    lines = stream.getvalue().splitlines()
    assert lines[0] == 'mission m: 0/100 % t=0.0/10.0 s, phase cruise (1/2, air)'
    assert lines[-1] == 'mission m: 100/100 % t=10.0/10.0 s, phase dive (2/2, air)'
    assert [line.split()[2] for line in lines] == [f'{p}/100' for p in (0, 1, *range(10, 101, 10))]
