# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Issue 18, two runs on one machine (process tests where processes are involved).

* The domain probe: UDP ports of a domain's block in /proc/net, the run claim (atomic bind), the
  suite's reservations, the pick of a free domain when ROS_DOMAIN_ID is unset, the refusal (one
  line, exit 2) when another run holds the domain or a wing_model graph is live on it,
  ``--share-domain``; bad ROS_DOMAIN_ID / WING_MODEL_DOMAIN_RANGE.
* Two ``wing-model mission`` runs at once with ROS_DOMAIN_ID unset: each says which domain it
  picked, they differ, both complete and each bag holds only its own run's setpoints.
* A run sharing a domain on purpose with a graph whose planner has a latched COMPLETE report of
  another run prints its own report, not that one (the run id).
"""

from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time

import pytest
from support.cli import cli, free_test_domain, range_env
from support.missions import SHORT_MISSION_CHUNKS
from support.wait import wait
from wing_model.cli.main import main
from wing_model.errors import UserError
from wing_model.graph import domain as dom

pytestmark = pytest.mark.timeout(240)


# --------------------------------------------------------------------------------------- the probe
def test_ports_of_a_domain_are_read_from_proc_net(tmp_path):
    d = 5
    udp = tmp_path / 'udp'
    udp.write_text(
        '  sl  local_address rem_address   st tx_queue rx_queue tr '
        'tm->when retrnsmt   uid  timeout inode\n'
        f'   1: 0100007F:{dom.port_of(d, 12):04X} 00000000:0000 07 '
        '00000000:00000000 00:00000000 00000000  0 0 4242 2\n'
        f'   2: 00000000:{dom.port_of(d + 1, 3):04X} 00000000:0000 07 '
        '00000000:00000000 00:00000000 00000000  0 0 77 2\n'
    )
    ports = dom.bound_udp_ports([udp, tmp_path / 'missing'])
    assert ports == {dom.port_of(d, 12): 4242, dom.port_of(d + 1, 3): 77}
    assert dom.used_offsets(d, ports) == {12} and dom.dds_in_use(d, ports)
    assert dom.used_offsets(d + 1, ports) == {3} and not dom.dds_in_use(
        d + 1, ports
    )  # a claim is not DDS
    assert dom.used_offsets(d + 2, ports) == set()

    # a live socket on a DDS port of a free domain makes it used; the pick skips it
    d = free_test_domain()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(('127.0.0.1', dom.port_of(d, 20)))
        assert 20 in dom.used_offsets(d) and dom.dds_in_use(d)
        taken = dom.free_domain(d, d)
        assert taken is None
    assert not dom.used_offsets(d)


def test_the_claim_is_exclusive_and_a_set_domain_that_is_held_is_refused():
    d = free_test_domain()
    first = dom.claim(d)
    assert first is not None and dom.claim(d) is None  # bind is the atomic test
    try:
        with pytest.raises(UserError) as refused:
            dom.run_domain({'ROS_DOMAIN_ID': str(d)})
        text = str(refused.value)
        assert (
            f'ROS_DOMAIN_ID={d} is taken' in text
            and f'pid {os.getpid()}' in text
            and '--share-domain' in text
        )
        assert '\n' not in text
        shared = dom.run_domain({'ROS_DOMAIN_ID': str(d)}, share=True)
        assert shared.claim is None and shared.domain == d and 'holds it' in shared.shared
        assert 'shared on purpose' in shared.describe()
    finally:
        first.close()
    with dom.run_domain({'ROS_DOMAIN_ID': str(d)}) as mine:  # free again: claimed by this run
        assert mine.claim is not None and not mine.picked and dom.claim(d) is None
    again = dom.claim(d)  # the run's claim went with it
    assert again is not None
    again.close()


def test_the_suites_domains_are_probed_and_reserved():
    """
    Test that test/conftest.py's next_domain_id probes and reserves the suite's domains.

    It takes a domain with nothing bound but this suite's own reservation (7403 + 250 d), so a
    parallel suite probing the same range skips it; a busy domain is skipped.
    """
    from conftest import next_domain_id

    d = next_domain_id()
    assert dom.used_offsets(d) == {dom.RESERVE_CLAIM} and dom.claim(d, dom.RESERVE_CLAIM) is None
    assert not dom.dds_in_use(d)
    lo, hi = dom.domain_range({dom.RANGE_VARIABLE: range_env()})
    assert lo <= d <= hi
    run = dom.claim(d)  # a command run on the suite's domain still gets its run claim
    assert run is not None
    run.close()


def test_an_unset_domain_picks_a_free_one_and_two_picks_differ():
    env_a, env_b = ({dom.RANGE_VARIABLE: range_env()} for _ in range(2))
    with dom.run_domain(env_a) as a, dom.run_domain(env_b) as b:
        assert a.picked and b.picked and a.domain != b.domain
        assert env_a['ROS_DOMAIN_ID'] == str(a.domain) and env_b['ROS_DOMAIN_ID'] == str(b.domain)
        assert f'running on free domain {a.domain}' in a.describe()
        lo, hi = dom.domain_range(env_a)
        assert lo <= a.domain <= hi and lo <= b.domain <= hi
    assert dom.DEFAULT_RANGE == (0, 101) and dom.domain_range({}) == (0, 101)


@pytest.mark.parametrize(
    'env, message',
    [
        ({'ROS_DOMAIN_ID': 'abc'}, "ROS_DOMAIN_ID='abc' is invalid: use an integer 0-232"),
        ({'ROS_DOMAIN_ID': '233'}, "ROS_DOMAIN_ID='233' is invalid"),
        ({'ROS_DOMAIN_ID': '-1'}, "ROS_DOMAIN_ID='-1' is invalid"),
        ({'WING_MODEL_DOMAIN_RANGE': '9-2'}, "WING_MODEL_DOMAIN_RANGE='9-2' is invalid"),
        ({'WING_MODEL_DOMAIN_RANGE': '1-300'}, "WING_MODEL_DOMAIN_RANGE='1-300' is invalid"),
        ({'WING_MODEL_DOMAIN_RANGE': 'x'}, "WING_MODEL_DOMAIN_RANGE='x' is invalid"),
    ],
)
def test_bad_domain_settings_are_one_line_exit_2(monkeypatch, capsys, env, message):
    monkeypatch.delenv('ROS_DOMAIN_ID', raising=False)
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    for argv in (['launch', '--duration', '1'], ['mission', 'guillemot']):
        start = time.monotonic()
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and '\n' not in err, err
        assert time.monotonic() - start < 10  # refused before anything started


# ------------------------------------------------------------------------------ two runs, one host
def test_two_runs_with_the_domain_unset_pick_different_domains_and_stay_apart(
    tmp_path, short_mission
):
    mission = short_mission
    env = {k: v for k, v in os.environ.items() if k != 'ROS_DOMAIN_ID'}
    env.update(PYTHONUNBUFFERED='1', TMPDIR=str(tmp_path), **{dom.RANGE_VARIABLE: range_env()})
    runs = [
        subprocess.Popen(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'mission',
                str(mission),
                '--speed',
                'max',
                '--record',
                str(tmp_path / f'bag{i}'),
            ],
            env=env,
            cwd=tmp_path,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for i in range(2)
    ]
    outputs = [run.communicate(timeout=200) for run in runs]
    domains = []
    for run, (out, err) in zip(runs, outputs, strict=True):
        assert run.returncode == 0, err[-3000:]
        assert out.splitlines()[0] == 'mission iso_test: COMPLETE', out
        picked = re.search(r'ROS_DOMAIN_ID unset: running on free domain (\d+)', err)
        assert picked, err
        domains.append(int(picked.group(1)))
    assert domains[0] != domains[1]
    from wing_model.bag import bag_info

    # each bag holds its own run's chunks only (shared, it held both generators')
    for i in range(2):
        topics = bag_info(tmp_path / f'bag{i}').topics
        counts = {
            t: topics[t].count
            for t in ('/setpoints', '/estimated_torques', '/joint_power', '/odom')
        }
        assert counts == dict.fromkeys(counts, SHORT_MISSION_CHUNKS), (
            i,
            counts,
        )  # and none lost at the end
    assert not list(
        tmp_path.glob('wing_model_mission_*')
    )  # completed runs leave no work directory


class _OtherPlanner:
    """
    Stand-in for another run's planner on a domain.

    Node ``mission_planner`` with a latched COMPLETE ``mission_state`` and ``mission_report`` of
    mission "guillemot" (as a previous run leaves them).
    """

    def __init__(self, domain: int, run_id: str | None):
        import wing_model.nodes  # noqa: F401

        # isort: split

        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        import rclpy
        from rclpy.context import Context
        from rclpy.signals import SignalHandlerOptions
        from std_msgs.msg import String
        from wing_model.nodes.mission_planner import LATCHED_QOS

        self.context = Context()
        rclpy.init(
            args=[],
            context=self.context,
            domain_id=domain,
            signal_handler_options=SignalHandlerOptions.NO,
        )
        self.node = rclpy.create_node('mission_planner', context=self.context)
        values = {
            'state': 'COMPLETE',
            'mission': 'guillemot',
            'phase': 'rest',
            'phase_index': '0',
            'phase_count': '1',
            'medium': 'water',
            'progress': '1.0',
            'sim_time': '0.0',
            'total_duration': '0.0',
            'reason': '',
        }
        report = {
            'mission': 'guillemot',
            'state': 'COMPLETE',
            'aborted': None,
            'phases': [],
            'total_energy_J': 0.0,
            'total_duration_s': 0.0,
        }
        if run_id is not None:
            values['run_id'] = report['run_id'] = run_id
        state = DiagnosticArray(
            status=[
                DiagnosticStatus(
                    name='mission_planner: mission',
                    message='COMPLETE',
                    values=[KeyValue(key=k, value=v) for k, v in values.items()],
                )
            ]
        )
        self.node.create_publisher(DiagnosticArray, 'mission_state', LATCHED_QOS).publish(state)
        self.node.create_publisher(String, 'mission_report', LATCHED_QOS).publish(
            String(data=json.dumps(report))
        )

    def close(self) -> None:
        self.node.destroy_node()
        self.context.shutdown()


@pytest.mark.parametrize('other_run_id', [None, '0' * 32], ids=['no-run-id', 'other-run-id'])
def test_a_run_on_a_domain_with_another_runs_report_refuses_or_shares_on_purpose(
    tmp_path, ros_env, other_run_id, short_mission
):
    mission = short_mission
    domain = int(ros_env['ROS_DOMAIN_ID'])
    other = _OtherPlanner(domain, other_run_id)
    try:
        refused = cli(['mission', str(mission), '--speed', 'max'], ros_env, tmp_path)
        assert refused.returncode == 2, refused.stderr[-3000:]
        line = refused.stderr.strip()
        assert (
            '\n' not in line
            and f'ROS_DOMAIN_ID={domain} is taken' in line
            and '/mission_planner' in line
        ), line
        assert '--share-domain' in line
        # on purpose: the watcher takes only its own run's report (before the run id it printed the
        # other planner's "mission guillemot: COMPLETE ... total 0.0 J" at once)
        shared = cli(
            ['mission', str(mission), '--speed', 'max', '--share-domain'],
            dict(ros_env, TMPDIR=str(tmp_path)),
            tmp_path,
        )
    finally:
        other.close()
    assert shared.returncode == 0, shared.stderr[-3000:]
    assert shared.stdout.splitlines()[0] == 'mission iso_test: COMPLETE', shared.stdout
    assert f'ROS domain {domain}, shared on purpose (--share-domain)' in shared.stderr
    total = next(line for line in shared.stdout.splitlines() if line.startswith('total')).split()
    assert (
        float(total[1]) == pytest.approx(4.0) and float(total[-1]) > 0.0
    )  # this run's 4 s, not 0 s and 0 J


def test_a_live_graph_or_run_on_a_set_domain_is_refused_with_one_line(tmp_path, ros_env):
    """
    A live run or graph on a set domain refuses another run there with one line.

    Another ``wing-model launch`` (it holds the run claim) and a graph started without the CLI
    (found by the node look-up) both refuse a run on their domain.
    """
    from wing_model.graph.supervisor import ProcessSpec, Supervisor
    from wing_model.graph.topology import shared_files

    log = tmp_path / 'launch.log'
    with log.open('w') as out:
        launch = subprocess.Popen(
            [sys.executable, '-m', 'wing_model.cli.main', 'launch'],
            env=ros_env,
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
        )
    other_env = dict(ros_env, ROS_DOMAIN_ID=str(free_test_domain()))
    graph_log = open(tmp_path / 'graph.log', 'w')  # noqa: SIM115 - closed below
    graph = Supervisor(
        [ProcessSpec('kinematics_generator', 'kinematics_generator', shared_files())],
        env=other_env,
        output=graph_log,
    )
    try:
        graph.start()
        wait(lambda: 'started kinematics_generator' in log.read_text(), 60, 'launch', launch)
        wait(
            lambda: 'samples/message' in (tmp_path / 'graph.log').read_text(), 60, 'the bare graph'
        )
        held = cli(['mission', 'guillemot'], ros_env, tmp_path, timeout=60)
        assert held.returncode == 2
        line = held.stderr.strip()
        assert (
            '\n' not in line
            and f'another run, wing-model launch (pid {launch.pid}), holds it' in line
        ), line
        found = cli(['launch', '--duration', '1'], other_env, tmp_path, timeout=60)
        assert found.returncode == 2
        line = found.stderr.strip()
        assert (
            '\n' not in line and 'a wing_model graph is live on it (/kinematics_generator)' in line
        ), line
    finally:
        launch.send_signal(signal.SIGINT)
        launch.wait(timeout=60)
        graph.stop()
        graph_log.close()
    assert launch.returncode == 0, log.read_text()[-3000:]
