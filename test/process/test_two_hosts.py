# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A graph that spans two hosts (root only).

The hosts are two network namespaces joined by a veth pair, addresses only inside them, no route
out; torn down afterwards.

The vehicle host runs the generator, the force estimator and the power monitor; the ground station
the mission planner and the recorder, with the mission client. Discovery as docs/deployment.md says
for two machines: ``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`` and ``ROS_STATIC_PEERS`` = the other
host. The mission gives the same energy as the same mission in one process group, and every chunk
is in the ground station's bag.
"""

from __future__ import annotations

import dataclasses
import json
import os
from pathlib import Path
import shutil
import subprocess
import sys
import uuid

import pytest
from support.bags import REPO
from support.cli import cli, free_test_domain
from support.missions import SHORT_MISSION_CHUNKS
from support.wait import interrupt, reap

pytestmark = pytest.mark.timeout(240)
VEHICLE, GROUND = ('vehicle', '10.231.7.1'), ('ground', '10.231.7.2')
VEHICLE_NODES = {'kinematics_generator', 'force_estimator', 'power_monitor'}
RUNNER = REPO / 'test' / 'support' / 'two_hosts.py'


def _ip(*args: str) -> None:
    subprocess.run(['ip', *args], check=True, capture_output=True, timeout=20)


@pytest.fixture
def two_hosts():
    """
    Yield two network namespaces ``wmt<pid>v`` / ``wmt<pid>g``.

    They are joined by a veth pair on 10.231.7.0/30.
    """
    if os.geteuid() != 0 or shutil.which('ip') is None:
        pytest.skip(
            'two hosts are simulated with network namespaces, which needs root and iproute2'
        )
    tag = f'wmt{os.getpid() % 100000}'
    names = {VEHICLE[0]: f'{tag}v', GROUND[0]: f'{tag}g'}
    try:
        for ns in names.values():
            _ip('netns', 'add', ns)
    except subprocess.CalledProcessError as exc:
        for ns in names.values():
            subprocess.run(['ip', 'netns', 'del', ns], capture_output=True, check=False)
        pytest.skip(f'cannot create network namespaces: {exc.stderr.decode().strip()}')
    try:
        _ip('link', 'add', f'{tag}a', 'type', 'veth', 'peer', 'name', f'{tag}b')
        for (role, address), dev in ((VEHICLE, f'{tag}a'), (GROUND, f'{tag}b')):
            ns = names[role]
            _ip('link', 'set', dev, 'netns', ns)
            _ip('-n', ns, 'addr', 'add', f'{address}/30', 'dev', dev)
            _ip('-n', ns, 'link', 'set', dev, 'up')
            _ip('-n', ns, 'link', 'set', 'lo', 'up')
            _ip(
                '-n', ns, 'route', 'add', '224.0.0.0/4', 'dev', dev
            )  # DDS multicast discovery on the link
        yield names
    finally:
        for ns in names.values():
            subprocess.run(['ip', 'netns', 'pids', ns], capture_output=True, check=False)
            pids = subprocess.run(
                ['ip', 'netns', 'pids', ns], capture_output=True, text=True, check=False
            ).stdout
            for pid in pids.split():
                subprocess.run(['kill', '-9', pid], capture_output=True, check=False)
            subprocess.run(['ip', 'netns', 'del', ns], capture_output=True, check=False)


def _specs_file(path: Path, specs) -> Path:
    path.write_text(
        json.dumps(
            [
                {**dataclasses.asdict(s), 'params_files': [str(f) for f in s.params_files]}
                for s in specs
            ]
        )
    )
    return path


def test_a_mission_across_two_hosts_matches_one_host_and_the_ground_bag_has_every_chunk(
    tmp_path, two_hosts, short_mission
):
    from wing_model.bag import bag_info
    from wing_model.graph.mission_run import build_specs, new_run_id
    from wing_model.mission.model import load_mission

    class Args:
        speed, record, rerun, mock_hardware = 'max', str(tmp_path / 'ground_bag'), None, False

    run_id = new_run_id()
    specs = build_specs(Args, load_mission(short_mission), [], tmp_path, run_id)
    vehicle = _specs_file(tmp_path / 'vehicle.json', [s for s in specs if s.name in VEHICLE_NODES])
    ground = _specs_file(
        tmp_path / 'ground.json', [s for s in specs if s.name not in VEHICLE_NODES]
    )
    domain = free_test_domain()
    base = {
        k: v for k, v in os.environ.items() if not k.startswith(('ROS_', 'FASTRTPS_', 'FASTDDS_'))
    }
    base.update(
        ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET', PYTHONUNBUFFERED='1'
    )
    # rclpy's experimental EventsExecutor crashed (SIGSEGV in its spin) or hung in a QoS event
    # handler at shutdown in 2 of 6 of these cross-host runs in session 11. The shutdown half was
    # run_node's teardown order (fixed in session 12: the executor now lets its node go before
    # destroy_node), and 25 of 25 runs on the EventsExecutor passed after it; the SIGSEGV in the
    # spin is not explained, and this test is about discovery and the numbers across hosts, so it
    # runs the nodes on the SingleThreadedExecutor
    base['WING_MODEL_EXECUTOR'] = 'single'
    procs = {}
    try:
        for (role, _address), (_peer, peer_address), args in (
            (VEHICLE, GROUND, ['vehicle', str(vehicle)]),
            (GROUND, VEHICLE, ['ground', str(ground), str(tmp_path / 'out.json'), run_id]),
        ):
            log = open(tmp_path / f'{role}.log', 'w')  # noqa: SIM115 - closed with the process
            procs[role] = subprocess.Popen(
                ['ip', 'netns', 'exec', two_hosts[role], sys.executable, str(RUNNER), *args],
                env={**base, 'ROS_STATIC_PEERS': peer_address},
                cwd=REPO,
                stdout=log,
                stderr=subprocess.STDOUT,
                text=True,
            )
        procs['ground'].wait(timeout=180)
        interrupt(procs['vehicle'], timeout=30)
    finally:
        reap(*procs.values())
    logs = {role: (tmp_path / f'{role}.log').read_text() for role in procs}
    assert procs['ground'].returncode == 0 and procs['vehicle'].returncode == 0, logs
    out = json.loads((tmp_path / 'out.json').read_text())
    assert out['code'] == 0 and out['report']['state'] == 'COMPLETE', (out, logs)
    assert out['report']['run_id'] == run_id

    one_host = cli(
        ['mission', str(short_mission), '--speed', 'max', '--record', str(tmp_path / 'one_host')],
        {**os.environ, 'ROS_DOMAIN_ID': str(free_test_domain()), 'PYTHONUNBUFFERED': '1'},
        tmp_path,
    )
    assert one_host.returncode == 0, one_host.stderr[-3000:]
    local = json.loads((tmp_path / 'one_host' / 'mission_report.json').read_text())
    for split, alone in zip(out['report']['phases'], local['phases'], strict=True):
        assert split['name'] == alone['name']
        assert split['energy_J'] == pytest.approx(alone['energy_J'], rel=1e-9, abs=1e-9), (
            split,
            alone,
        )
    counts = {t: i.count for t, i in bag_info(tmp_path / 'ground_bag').topics.items()}
    for topic in ('/setpoints', '/estimated_torques', '/joint_power'):
        assert counts.get(topic) == SHORT_MISSION_CHUNKS, counts
    assert uuid.UUID(run_id)
