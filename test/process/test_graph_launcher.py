# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The graph's topology and supervisor and ``wing-model launch``.

Commands, the one node list and who uses it (launch, mission, the ROS 2 launch file, setup.py's
executables, the topic table), dead-node report, bad flags, the guarded launch file, the layering
(no node imports the graph; graph and mission client import no ROS).
"""

from __future__ import annotations

import io
import sys

import pytest
from wing_model.cli.launch import parse_speed
from wing_model.cli.main import main
from wing_model.errors import UserError
from wing_model.graph.supervisor import describe_exit, ProcessSpec, Supervisor
from wing_model.graph.topology import launch_specs, shared_files
from wing_model.paths import share_dir


def test_node_command_line_and_overrides(tmp_path):
    spec = ProcessSpec(
        'gen', 'kinematics_generator', ['a.yaml'], {'duration': 3.0}, {'setpoints': 'sp'}
    )
    cmd = spec.command('/robot', tmp_path / 'o.yaml')
    assert cmd[:3] == [sys.executable, '-m', 'wing_model.nodes.kinematics_generator']
    assert cmd[3:] == [
        '--ros-args',
        '-r',
        '__node:=gen',
        '-r',
        '__ns:=/robot',
        '--params-file',
        'a.yaml',
        '--params-file',
        str(tmp_path / 'o.yaml'),
        '-r',
        'setpoints:=sp',
    ]
    assert '/**/gen:' in spec.overrides_yaml() and 'duration: 3.0' in spec.overrides_yaml()
    names = [s.name for s in launch_specs((), {'speed_factor': 0.0})]
    assert names == ['power_monitor', 'force_estimator', 'kinematics_generator']
    assert describe_exit(-2) == 'code -2 (signal SIGINT)' and describe_exit(3) == 'code 3'


def test_dead_node_is_named_and_the_rest_stopped(ros_env, tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('/**/force_estimator:\n  ros__parameters:\n    medium: lava\n')
    out = io.StringIO()
    specs = [
        ProcessSpec('power_monitor', 'power_monitor', shared_files()),
        ProcessSpec('force_estimator', 'force_estimator', [*shared_files(), bad]),
    ]
    code = Supervisor(specs, env=ros_env, output=out, grace=20.0).run()
    text = out.getvalue()
    assert code == 1, text
    assert 'force_estimator exited with code 2' in text
    assert (
        '[force_estimator] error: force_estimator: parameter '
        "'medium' = 'lava': use one of air, water" in text
    )
    assert 'power_monitor exited' not in text  # stopped by the launcher, cleanly


@pytest.mark.parametrize(
    'argv, message',
    [
        (['launch', '--speed', 'fast'], "--speed 'fast' is invalid"),
        (['launch', '--speed', '-2'], "--speed '-2' is invalid"),
        (['launch', '--duration', '-1'], '--duration -1.0 is invalid'),
        (
            ['launch', '--params', '/nonexistent.yaml'],
            "--params '/nonexistent.yaml': no such file",
        ),
    ],
)
def test_bad_flags_exit_2_with_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and '\n' not in err


def test_parse_speed():
    assert parse_speed('max') == 0.0 and parse_speed('12.5') == 12.5
    with pytest.raises(UserError):
        parse_speed('0')


def test_launch_and_mission_node_lists_come_from_the_one_topology(tmp_path):
    from wing_model.graph.topology import GENERATOR, GRAPH, Options, process_specs, readiness
    from wing_model.paths import config_file

    user = tmp_path / 'user.yaml'
    user.write_text('/**/recorder:\n  ros__parameters:\n    regex: mission_.*\n')
    specs = {s.name: s for s in launch_specs([user], {'duration': 2.0}, mock_hardware=True)}
    assert list(specs) == [
        'mock_actuator',
        'power_monitor',
        'force_estimator',
        'kinematics_generator',
    ]
    assert specs['mock_actuator'].remaps == {'setpoints': 'estimated_torques'}
    # the node's own file after the shared ones, the user's after both (as in wing-model mission)
    assert specs['mock_actuator'].params_files == [
        *shared_files(),
        config_file('mock_actuator.yaml'),
        user,
    ]
    assert specs['power_monitor'].parameters == {
        'power_source': 'measured'
    }  # a flag's effect beats files
    assert specs[GENERATOR].parameters == {'duration': 2.0} and specs[GENERATOR].params_files == [
        *shared_files(),
        user,
    ]
    assert GRAPH.ends_run == GENERATOR

    everything = Options(mission=True, mock_hardware=True, record=True, rerun=True)
    mission = process_specs(everything, user=[user], flags=['speed.yaml'])
    assert [s.name for s in mission] == list(GRAPH.names)  # every node, in start order
    assert [s.name for s in mission] == [
        'recorder',
        'rerun_bridge',
        'mock_actuator',
        'power_monitor',
        'force_estimator',
        'kinematics_generator',
        'mission_planner',
    ]
    assert mission[0].params_files == [user]  # the recorder reads no model configuration
    assert mission[-1].params_files == [
        *shared_files(),
        config_file('mission_planner.yaml'),
        user,
        'speed.yaml',
    ]
    subscribers, services = readiness(mission)
    assert subscribers == {
        'recorder': {'/mission_state'},
        'rerun_bridge': set(GRAPH.node('rerun_bridge').ready.subscribed),
    }
    assert services == [
        'kinematics_generator/set_parameters',
        'mission_planner/start',
        'mission_planner/abort',
    ]


def test_the_other_node_lists_agree_with_the_topology():
    """
    The topic table's node names (the list setup.py reads) are the topology's.

    Every node is also an installed console script of the package.
    """
    import importlib.metadata

    from wing_model.graph.topology import GRAPH
    from wing_model.interfaces import topics

    assert set(topics.NODES) == set(GRAPH.names) == {n.module for n in GRAPH.nodes}
    scripts = {
        e.name: e.value
        for e in importlib.metadata.entry_points(group='console_scripts')
        if e.value.startswith('wing_model.')
    }
    assert {n: f'wing_model.nodes.{n}:main' for n in topics.NODES}.items() <= scripts.items()


def test_the_launcher_module_is_the_graph_under_its_old_names():
    from wing_model.graph import supervisor
    import wing_model.launcher as launcher

    assert (
        launcher.Launcher is supervisor.Supervisor and launcher.NodeSpec is supervisor.ProcessSpec
    )
    assert launcher.default_params_files() == shared_files()
    assert launcher.graph_specs(
        launcher.default_params_files(), {'speed_factor': 0.0}, mock_hardware=True
    ) == launch_specs((), {'speed_factor': 0.0}, mock_hardware=True)


def _module_imports(path) -> set[str]:
    import ast

    out = set()
    for node in ast.walk(ast.parse(path.read_text())):  # also the imports inside functions
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
    return out


def test_no_node_imports_the_graph():
    nodes = sorted((share_dir() / 'wing_model' / 'nodes').glob('*.py'))
    assert nodes
    for path in nodes:
        assert not any(
            m.startswith(('wing_model.graph', 'wing_model.launcher', 'wing_model.cli'))
            for m in _module_imports(path)
        ), path.name


def test_graph_and_mission_client_import_no_ros():
    import subprocess

    code = (
        'import sys\nimport wing_model.graph, '
        'wing_model.graph.topology, wing_model.graph.supervisor\n'
        'import wing_model.graph.mission_run, wing_model.mission, '
        'wing_model.mission.client, wing_model.launcher\n'
        'import wing_model.cli.mission, wing_model.cli.launch\n'
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in "
        "('rclpy', 'std_msgs', 'std_srvs', "
        "'diagnostic_msgs', 'rcl_interfaces', 'wing_model') and "
        "(m.startswith('wing_model.nodes') or "
        "not m.startswith('wing_model')))\nprint(bad)\nraise SystemExit(1 if bad else 0)\n"
    )
    done = subprocess.run(
        [sys.executable, '-c', code], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_children_get_the_parent_death_signal_and_a_child_of_a_dead_parent_exits():
    """
    The supervisor's preexec_fn sets the parent death signal and checks the parent.

    PR_SET_PDEATHSIG = SIGTERM (read back with PR_GET_PDEATHSIG in the child); a child whose parent
    is not the one expected (it died between fork and prctl) exits 1 at once.
    """
    import os
    import signal
    import subprocess

    from wing_model.graph.supervisor import die_with_parent

    read_back = (
        'import ctypes; v = ctypes.c_int(); '
        'ctypes.CDLL(None).prctl(2, ctypes.byref(v)); print(v.value)'
    )
    done = subprocess.run(
        [sys.executable, '-c', read_back],
        preexec_fn=die_with_parent(os.getpid()),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0 and done.stdout.strip() == str(int(signal.SIGTERM)), done.stderr
    orphan = subprocess.run(
        [sys.executable, '-c', "print('ran')"],
        preexec_fn=die_with_parent(os.getpid() + 10**6),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert orphan.returncode == 1 and orphan.stdout == ''


def test_an_exception_in_the_supervisor_still_stops_every_node(ros_env):
    from wing_model.graph.supervisor import catches_sigterm

    out = io.StringIO()
    supervisor = Supervisor(
        [ProcessSpec('power_monitor', 'power_monitor', shared_files())], env=ros_env, output=out
    )

    def fail_once_started(sup) -> bool:
        if catches_sigterm(sup.procs['power_monitor'].pid):
            raise RuntimeError('watcher failed')
        return False

    with pytest.raises(RuntimeError, match='watcher failed'):
        supervisor.run(fail_once_started)
    assert supervisor.returncode('power_monitor') == 0, out.getvalue()
    assert supervisor._spawner is None  # the spawner thread ended once no child was left


def test_on_started_runs_once_every_node_is_started_and_a_failure_stops_them(ros_env):
    out = io.StringIO()
    specs = [
        ProcessSpec('power_monitor', 'power_monitor', shared_files()),
        ProcessSpec('force_estimator', 'force_estimator', shared_files()),
    ]
    supervisor = Supervisor(specs, env=ros_env, output=out)
    seen = []

    def set_up() -> None:
        # every process exists (and may still be importing) when the caller's set-up runs
        seen.append({name: proc.pid for name, proc in supervisor.procs.items()})
        raise RuntimeError('client failed')

    with pytest.raises(RuntimeError, match='client failed'):
        supervisor.run(lambda _sup: False, on_started=set_up)
    assert len(seen) == 1 and set(seen[0]) == {'power_monitor', 'force_estimator'}
    for name in seen[0]:  # stopped, not left running
        assert supervisor.returncode(name) is not None, out.getvalue()
