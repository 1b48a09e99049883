# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""The real graph (wing-model launch, 6 s in real time) with the rerun_bridge writing an .rrd."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys

import numpy as np
import pytest
from support.viz import rrd_verify
from support.wait import reap
from wing_model.viz import entities as ent
from wing_model.viz.readback import read_scalars

# 6 s simulated (real time): longer than one 3 s Fast DDS participant announcement period, so an
# estimator the bridge missed at first is still discovered while it runs (the wrenches are
# transient-local: a late match still gets them). config/graph.yaml's sample_rate.
DURATION, RATE = 6.0, 360.0
ROLL0, FREQ = (
    math.radians(31.0),
    9.0,
)  # graph.yaml roll_amplitude_deg, frequency (no ramp at the start)


@pytest.fixture(scope='module')
def graph_rrd(tmp_path_factory):
    from conftest import next_domain_id

    env = dict(os.environ, PYTHONUNBUFFERED='1', ROS_DOMAIN_ID=str(next_domain_id()))
    work = tmp_path_factory.mktemp('viz_graph')
    out = work / 'graph.rrd'
    # the generator's first chunk waits until its setpoints writer has matched the bridge's reader:
    # a bridge discovered late (a loaded machine) would otherwise miss a short run
    gate = work / 'gate.yaml'
    gate.write_text(
        '/**/kinematics_generator:\n  ros__parameters:\n    wait_for_subscribers: [rerun_bridge]\n'
    )
    bridge = subprocess.Popen(
        [
            sys.executable,
            '-m',
            'wing_model.nodes.rerun_bridge',
            '--ros-args',
            '-p',
            f'output:={out}',
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # at --speed max the run would be over before discovery matched the bridge: run in real
        # time
        for line in bridge.stderr:  # subscriptions exist once it says so
            if 'logging' in line and 'topics to Rerun' in line:
                break
        assert bridge.poll() is None, 'bridge exited before subscribing'
        launch = subprocess.run(
            [
                sys.executable,
                '-m',
                'wing_model.cli.main',
                'launch',
                '--duration',
                str(DURATION),
                '--speed',
                '1',
                '--params',
                str(gate),
            ],
            env=env,
            capture_output=True,
            text=True,
            timeout=80,
        )
        assert launch.returncode == 0, launch.stdout[-2000:] + launch.stderr[-2000:]
        bridge.send_signal(signal.SIGINT)
        _, err = bridge.communicate(timeout=30)
    finally:
        reap(bridge)
    assert bridge.returncode == 0, err
    return out, launch.stderr[-3000:] + err[-2000:]


def test_graph_rrd_verifies(graph_rrd):
    result = rrd_verify(graph_rrd[0])
    assert result.returncode == 0, result.stderr


def test_graph_rrd_holds_every_published_sample_with_the_gait_values(graph_rrd):
    """
    setpoints: φ = φ0 sin(2π f t) on both sides (graph.yaml gait, no ramp at t = 0).

    One row per sample at t = i / 360 s, every sample of the 6 s run (the generator waited for the
    bridge).
    """
    path, logs = graph_rrd
    t, roll = read_scalars(path, ent.ANGLE['roll'])
    n = int(DURATION * RATE)
    i = np.rint(t * RATE / 1e9).astype(int)
    assert len(t) == n, f'{len(t)} of {n} samples logged'
    np.testing.assert_array_equal(i, np.arange(n))  # no gap, no duplicate
    expected = ROLL0 * np.sin(
        2 * math.pi * FREQ * i / RATE
    )  # exact sample times (stamps are ns-rounded)
    np.testing.assert_allclose(roll[:, 0], expected, atol=1e-9)
    np.testing.assert_allclose(roll[:, 1], expected, atol=1e-9)
    _, thrust = read_scalars(path, f'{ent.THRUST}/total')
    assert len(thrust) >= n // 40 // 2, logs  # one fluid wrench per 40-sample chunk
