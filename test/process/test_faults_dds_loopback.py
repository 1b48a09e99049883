# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""DDS bound to loopback: every socket of a running graph (and of the CLI) is on 127.0.0.1."""

from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest
from wing_model.ros_env import (
    ensure_ros_environment,
    loopback_profile,
    profile_variable,
    PROFILE_VARIABLES,
    RANGE,
)

WING_MODEL = [sys.executable, '-m', 'wing_model.cli.main']


def _socket_addresses() -> dict[str, str]:
    """
    Return inode -> "proto address:port" of every UDP and TCP socket of this network namespace.

    It covers both IPv4 and IPv6.
    """
    table = {}
    for proto in ('udp', 'udp6', 'tcp', 'tcp6'):
        path = Path('/proc/net') / proto
        if not path.exists():
            continue
        for line in path.read_text().splitlines()[1:]:
            fields = line.split()
            local, inode = fields[1], fields[9]
            host, port = local.split(':')
            if len(host) == 8:  # IPv4, little-endian hex
                addr = '.'.join(str(int(host[i:i + 2], 16)) for i in (6, 4, 2, 0))
            else:  # IPv6: four little-endian 32-bit words
                words = [host[i:i + 8] for i in range(0, 32, 8)]
                raw = ''.join(''.join(w[j:j + 2] for j in (6, 4, 2, 0)) for w in words)
                addr = '::1' if raw == '0' * 31 + '1' else ('::' if raw == '0' * 32 else raw)
            table[inode] = f'{proto} {addr}:{int(port, 16)}'
    return table


def _descendants(pid: int) -> list[int]:
    children = {}
    for entry in Path('/proc').iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / 'stat').read_text().rsplit(')', 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(children.get(p, []))
    return out


def _bound_sockets(pids) -> dict[int, list[str]]:
    table = _socket_addresses()
    found = {}
    for pid in pids:
        try:
            links = [os.readlink(f'/proc/{pid}/fd/{fd}') for fd in os.listdir(f'/proc/{pid}/fd')]
        except OSError:
            continue
        inodes = [link[8:-1] for link in links if link.startswith('socket:[')]
        found[pid] = [table[i] for i in inodes if i in table]
    return found


def _non_loopback(sockets: dict[int, list[str]]) -> list[str]:
    bad = []
    for pid, entries in sockets.items():
        for entry in entries:
            addr = entry.split(' ', 1)[1].rsplit(':', 1)[0]
            if not (addr.startswith('127.') or addr == '::1'):
                bad.append(f'pid {pid}: {entry}')
    return bad


def test_the_loopback_profile_replaces_localhost_unless_the_user_chose():
    assert ensure_ros_environment({})[RANGE] == 'SYSTEM_DEFAULT'
    env = ensure_ros_environment({RANGE: 'LOCALHOST'})
    assert env[profile_variable({})] == str(loopback_profile()) and loopback_profile().is_file()
    # Fast DDS 2 (Jazzy) reads only the old name, Fast DDS 3 (Kilted) warns about it
    assert profile_variable({'ROS_DISTRO': 'jazzy'}) == 'FASTRTPS_DEFAULT_PROFILES_FILE'
    assert profile_variable({'ROS_DISTRO': 'kilted'}) == 'FASTDDS_DEFAULT_PROFILES_FILE'
    jazzy = ensure_ros_environment({'ROS_DISTRO': 'jazzy'})
    assert 'FASTDDS_DEFAULT_PROFILES_FILE' not in jazzy
    assert jazzy['FASTRTPS_DEFAULT_PROFILES_FILE'] == str(loopback_profile())
    assert '127.0.0.1' in loopback_profile().read_text()
    for chosen in (
        {RANGE: 'SUBNET'},
        {RANGE: 'LOCALHOST', 'FASTDDS_DEFAULT_PROFILES_FILE': '/x.xml'},
        {RANGE: 'LOCALHOST', 'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'},
    ):
        env = ensure_ros_environment(dict(chosen))
        assert env[RANGE] == chosen[RANGE] and env.get(
            'FASTDDS_DEFAULT_PROFILES_FILE'
        ) == chosen.get('FASTDDS_DEFAULT_PROFILES_FILE')


@pytest.mark.parametrize(
    'argv',
    [
        ['launch', '--mock-hardware', '--duration', '600', '--speed', '1'],
        ['mission', 'guillemot', '--speed', '1', '--mock-hardware'],
    ],
)
def test_every_socket_of_a_running_graph_is_on_loopback(ros_env, tmp_path, argv):
    if argv[0] == 'mission':
        argv = [*argv, '--rerun', str(tmp_path / 'view.rrd')]
    env = dict(ros_env)
    for name in PROFILE_VARIABLES:
        env.pop(name, None)
    env[RANGE] = (
        'LOCALHOST'  # as a user's shell has it: the CLI applies the loopback profile itself
    )
    proc = subprocess.Popen(
        [*WING_MODEL, *argv],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        sockets, deadline = {}, time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            time.sleep(1.0)
            sockets = _bound_sockets(_descendants(proc.pid))
            # every node (and the CLI's own watcher for a mission) has its DDS sockets open
            if sum(1 for entries in sockets.values() if len(entries) >= 3) >= (
                4 if argv[0] == 'launch' else 6
            ):
                break
        assert proc.poll() is None, proc.communicate()[0][-3000:]
        assert sum(len(v) for v in sockets.values()) >= 12, sockets
        assert _non_loopback(sockets) == [], sockets
    finally:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
