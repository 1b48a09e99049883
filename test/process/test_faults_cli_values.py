# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Issue 18, CLI values and what a failed mission leaves.

Values outside their ranges are one line, exit 2, nothing started; the extremes accepted finish; a
node refusing its configuration in a mission is its own one line, exit 2; an aborted mission
without ``--record`` keeps its node log and names it (with ``--record`` the log is in the bag
directory and no work directory is left: test_mission_graph.py).
"""

from __future__ import annotations

from pathlib import Path
import re
import time

import pytest
from support.cli import cli
from wing_model.cli.main import main

pytestmark = pytest.mark.timeout(240)


@pytest.mark.parametrize(
    'argv, message',
    [
        (
            ['mission', 'guillemot', '--speed', '1e7'],
            "--speed '1e7' is invalid: use a factor from 0.1 to 1e+06",
        ),
        (['mission', 'guillemot', '--speed', '1e-300'], "--speed '1e-300' is invalid"),
        (['mission', 'guillemot', '--speed', 'nan'], "--speed 'nan' is invalid"),
        (['mission', 'guillemot', '--speed', 'inf'], "--speed 'inf' is invalid"),
        (['launch', '--speed', '1e-300'], "--speed '1e-300' is invalid"),
        (['launch', '--speed', '0.01'], "--speed '0.01' is invalid"),
        (['launch', '--speed', '1e7'], "--speed '1e7' is invalid"),
        (
            ['launch', '--duration', '1e-12'],
            '--duration 1e-12 is invalid: use simulated seconds from 0.001 to 1e+07',
        ),
        (['launch', '--duration', '1e8'], '--duration 100000000.0 is invalid'),
        (['launch', '--duration', 'nan'], '--duration nan is invalid'),
        (['launch', '--duration', 'inf'], '--duration inf is invalid'),
        (['launch', '--namespace', 'a b'], "--namespace 'a b' is invalid"),
        (['launch', '--namespace', '1robot'], "--namespace '1robot' is invalid"),
        (['launch', '--namespace', '/robot/'], "--namespace '/robot/' is invalid"),
    ],
)
def test_cli_values_out_of_range_are_one_line_exit_2(capsys, argv, message):
    start = time.monotonic()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and '\n' not in err and 'Traceback' not in err, err
    assert time.monotonic() - start < 10  # nothing started


def test_a_node_refusing_its_configuration_in_a_mission_is_one_line_exit_2(tmp_path, ros_env):
    """
    A --params value outside a node's range gives the node's own one line and exit 2.

    It used to be exit 1, generic.
    """
    params = tmp_path / 'fast.yaml'
    params.write_text('/**/kinematics_generator:\n  ros__parameters:\n    speed_factor: 1.0e7\n')
    tmp = tmp_path / 'tmp'
    tmp.mkdir()
    done = cli(
        ['mission', 'guillemot', '--params', str(params)], dict(ros_env, TMPDIR=str(tmp)), tmp_path
    )
    assert done.returncode == 2, done.stderr[-3000:]
    line = done.stderr.strip()
    assert (
        '\n' not in line
        and line.startswith('wing-model mission: error: ')
        and 'speed_factor' in line
    ), line
    assert 'Traceback' not in done.stdout + done.stderr and not list(tmp.iterdir())


def test_the_extremes_accepted_finish(tmp_path, ros_env):
    """
    The smallest --duration and the largest --speed are accepted and end (exit 0).

    So does --speed max.
    """
    done = cli(['launch', '--duration', '0.001', '--speed', '1e6'], ros_env, tmp_path, timeout=120)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr
    assert 'finished: chunks=1 ' in done.stdout and 'stop condition reached' in done.stdout
    assert 'Traceback' not in done.stdout


# -------------------------------------------------------------------------------- aborted missions
def test_an_aborted_mission_names_its_node_log(tmp_path, ros_env, short_mission):
    """
    Without --record the work directory stays and the one line names it.

    The work directory holds the only node log. With --record the log is in the bag directory and
    nothing is left in TMPDIR.
    """
    mission = short_mission
    params = tmp_path / 'tiny_battery.yaml'
    params.write_text('/**/power_monitor:\n  ros__parameters:\n    battery_capacity: 0.0001\n')
    tmp = tmp_path / 'tmp'
    tmp.mkdir()
    done = cli(
        ['mission', str(mission), '--speed', 'max', '--params', str(params)],
        dict(ros_env, TMPDIR=str(tmp)),
        tmp_path,
    )
    assert done.returncode == 1, done.stderr[-3000:]
    last = done.stderr.strip().splitlines()[-1]
    match = re.fullmatch(
        r'wing-model mission: aborted: battery exhausted.* \(node log: (\S+)\)', last
    )
    assert match, last
    kept = Path(match.group(1))
    assert kept.is_file() and kept.parent.parent == tmp and '[mission_planner]' in kept.read_text()
    assert [p.name for p in tmp.iterdir()] == [kept.parent.name]


@pytest.fixture
def read_only_dir(tmp_path):
    """Yield a read-only tmpfs (root only: skipped otherwise)."""
    from support.disks import small_tmpfs

    with small_tmpfs(tmp_path / 'ro', '64k', read_only=True) as path:
        yield path


@pytest.mark.parametrize(
    'argv, message',
    [
        (
            ['mission', 'guillemot', '--rerun', '{ro}/x.rrd'],
            "--rerun '{ro}/x.rrd': directory '{ro}' is not writable",
        ),
        (
            ['mission', 'guillemot', '--record', '{ro}/bag'],
            "--record '{ro}/bag': directory '{ro}' is not writable",
        ),
        (
            ['bag', 'record', '{ro}/bag', '--duration', '1'],
            "error: recorder: bag output '{ro}/bag': cannot create "
            'directory (Read-only file system)',
        ),
    ],
)
def test_outputs_on_a_read_only_file_system_are_one_line_exit_2(
    tmp_path, read_only_dir, ros_env, argv, message
):
    run = cli([a.format(ro=read_only_dir) for a in argv], ros_env, tmp_path, timeout=60)
    err = run.stderr.strip()
    assert (
        run.returncode == 2
        and message.format(ro=read_only_dir) in err
        and len(err.splitlines()) == 1
    ), err


def test_the_rerun_bridge_refuses_an_output_it_cannot_write(tmp_path, read_only_dir, ros_env):
    """
    The node itself refuses an output it cannot write: one ``error:`` line, exit 2.

    Such an output comes e.g. from an ``output`` in a user's --params file.
    """
    import subprocess
    import sys

    from support.bags import REPO

    params = tmp_path / 'bridge.yaml'
    params.write_text(f'rerun_bridge:\n  ros__parameters:\n    output: {read_only_dir}/x.rrd\n')
    run = subprocess.run(
        [
            sys.executable,
            '-m',
            'wing_model.nodes.rerun_bridge',
            '--ros-args',
            '--params-file',
            str(params),
        ],
        env=ros_env,
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert run.returncode == 2, run.stdout + run.stderr
    assert (
        run.stderr.strip()
        == f"error: rerun_bridge: rerun output '{read_only_dir}/x.rrd': directory "
        f"'{read_only_dir}' is not writable"
    ), run.stderr
