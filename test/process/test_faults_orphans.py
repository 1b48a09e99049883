# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Issue 18, children die with their parent.

SIGKILL of ``wing-model launch`` / ``mission`` ends every node (PR_SET_PDEATHSIG, SIGTERM: the
recorder still closes its bag) and frees the domain; nodes started from a thread that then ended
live on until their process dies (the signal follows the forking thread).
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys

import pytest
from support.cli import cli, gone
from support.wait import reap, wait
from wing_model.graph import domain as dom

pytestmark = pytest.mark.timeout(240)


# ----------------------------------------------------------------------- children die with parents
def _started_pids(text: str) -> dict[str, int]:
    return {
        name: int(pid)
        for name, pid in re.findall(r'\[launcher\] started (\w+) \(pid (\d+)\)', text)
    }


@pytest.mark.parametrize('command', ['launch', 'mission'])
def test_sigkill_of_the_cli_ends_every_node_and_frees_the_domain(tmp_path, ros_env, command):
    bag = tmp_path / 'bag'
    argv = (
        ['launch', '--mock-hardware']
        if command == 'launch'
        else ['mission', 'guillemot', '--speed', '1', '--record', str(bag), '--verbose']
    )
    expected = 4 if command == 'launch' else 5
    log = tmp_path / 'out.log'
    with log.open('w') as out:
        runner = subprocess.Popen(
            [sys.executable, '-m', 'wing_model.cli.main', *argv],
            env=dict(ros_env, TMPDIR=str(tmp_path)),
            stdout=out,
            stderr=subprocess.STDOUT,
            text=True,
        )
    try:
        wait(
            lambda: len(_started_pids(log.read_text())) == expected,
            60,
            'every node started',
            runner,
        )
        if command == 'mission':
            wait(
                lambda: re.search(r'mission guillemot started: phase', log.read_text()),
                90,
                'the start',
                runner,
            )
            wait(lambda: 'subscribed to /setpoints' in log.read_text(), 60, 'the recorder', runner)
        else:
            wait(lambda: 'estimating loads' in log.read_text(), 90, 'the force estimator', runner)
        pids = _started_pids(log.read_text())
        assert not any(gone(pid) for pid in pids.values())
        os.kill(runner.pid, signal.SIGKILL)
        runner.wait(timeout=10)
        try:
            wait(lambda: all(gone(pid) for pid in pids.values()), 40, 'every node to end')
        except AssertionError as exc:
            alive = [name for name, pid in pids.items() if not gone(pid)]
            for name in alive:  # no orphan outlives the test; their stacks are in the log
                os.kill(pids[name], signal.SIGKILL)
            survivors = f'still running 40 s after SIGKILL: {alive}'
            raise AssertionError(f'{survivors}\n{log.read_text()}') from exc
    finally:
        reap(runner)
    text = log.read_text()
    assert 'Traceback' not in text
    domain = int(ros_env['ROS_DOMAIN_ID'])
    wait(lambda: not dom.dds_in_use(domain), 20, "the domain's ports to be released")
    # SIGTERM from the kernel: the recorder closed its bag as on a normal stop
    if command == 'mission':
        assert (bag / 'metadata.yaml').is_file()
        info = cli(['bag', 'info', str(bag)], ros_env, tmp_path, timeout=60)
        assert info.returncode == 0, info.stdout + info.stderr


CHILD = """\
import sys, threading, time
from wing_model.graph.supervisor import ProcessSpec, Supervisor
from wing_model.graph.topology import shared_files
supervisor = Supervisor(
    [ProcessSpec("kinematics_generator", "kinematics_generator", shared_files())],
    output=sys.stdout,
)
starter = threading.Thread(target=supervisor.start)
starter.start()
starter.join()
print("starter thread ended", flush=True)
time.sleep(600)
"""


def test_nodes_outlive_the_thread_that_started_them_and_die_with_their_process(tmp_path, ros_env):
    """
    PR_SET_PDEATHSIG follows the forking thread.

    The supervisor's own spawner thread forks, so a node started from a short-lived thread keeps
    running; a SIGKILL of the process ends it.
    """
    log = tmp_path / 'out.log'
    with log.open('w') as out:
        parent = subprocess.Popen(
            [sys.executable, '-c', CHILD], env=ros_env, stdout=out, stderr=subprocess.STDOUT
        )
    try:
        wait(lambda: 'starter thread ended' in log.read_text(), 60, 'the starter thread', parent)
        (pid,) = _started_pids(log.read_text()).values()
        wait(
            lambda: 'samples/message' in log.read_text(), 90, 'the node running', parent
        )  # constructed after
        assert not gone(pid)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        wait(lambda: gone(pid), 40, 'the node to end')
    finally:
        reap(parent)
