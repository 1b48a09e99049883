# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Live rerun_bridge: a published run gives an .rrd that verifies and equals offline conversion."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from support.viz import rrd_verify, write_bag
from wing_model.cli.main import main as cli_main
from wing_model.viz import entities as ent
from wing_model.viz.browser import browser_path
from wing_model.viz.readback import data_signature, entity_paths, read_scalars
from wing_model.viz.synthetic import synthetic_run
from wing_model.viz.topics import ROUTES


def _wait(condition, timeout: float, what: str, proc=None) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if proc is not None and proc.poll() is not None:
            raise AssertionError(
                f'{what}: bridge exited with {proc.returncode}: {proc.stderr.read()}'
            )
        if time.monotonic() > deadline:
            raise AssertionError(f'{what}: not within {timeout} s')
        time.sleep(0.02)


def start_bridge(env: dict, out, *extra: str) -> subprocess.Popen:
    cmd = [
        sys.executable,
        '-m',
        'wing_model.nodes.rerun_bridge',
        '--ros-args',
        '-p',
        f'output:={out}',
        '-p',
        'recording_id:=test_run',
        *extra,
    ]
    return subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def publish_run(domain_id: int, messages, proc) -> None:
    """Publish ``messages`` chunk by chunk once the bridge subscribes, then wait for all acks."""
    import rclpy
    import rclpy.duration
    from wing_model.bag.reader import message_class
    from wing_model.nodes.rerun_bridge import QOS

    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    try:
        node = rclpy.create_node('viz_test_publisher', context=context)
        pubs = {
            r.topic: node.create_publisher(message_class(r.type_name), r.topic, QOS[r.qos])
            for r in ROUTES
        }
        _wait(
            lambda: all(p.get_subscription_count() > 0 for p in pubs.values()),
            60,
            'bridge subscriptions',
            proc,
        )
        for i, (topic, msg) in enumerate(messages):
            pubs[topic].publish(msg)
            if topic == 'mission_state' or i == len(messages) - 1:  # end of a chunk
                for p in pubs.values():
                    assert p.wait_for_all_acked(rclpy.duration.Duration(seconds=30))
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


@pytest.fixture(scope='module')
def live_and_offline(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('viz_bridge')
    messages = list(synthetic_run())
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    from conftest import next_domain_id

    env['ROS_DOMAIN_ID'] = str(next_domain_id())
    live = tmp / 'live.rrd'
    proc = start_bridge(env, live)
    try:
        publish_run(int(env['ROS_DOMAIN_ID']), messages, proc)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    write_bag(tmp / 'bag', messages)
    offline = tmp / 'offline.rrd'
    assert cli_main(['view', str(tmp / 'bag'), '--out', str(offline)]) == 0
    return live, offline, messages


def test_live_rrd_verifies(live_and_offline):
    result = rrd_verify(live_and_offline[0])
    assert result.returncode == 0, result.stderr


def test_live_values_equal_topic_values(live_and_offline):
    live, _, messages = live_and_offline
    q = np.array([p.positions for topic, m in messages if topic == 'setpoints' for p in m.points])
    t, v = read_scalars(live, ent.ANGLE['retraction'])
    assert len(t) == len(q) == 400
    np.testing.assert_allclose(v, q[:, [5, 2]], atol=1e-12)


def test_live_and_offline_give_the_same_data(live_and_offline):
    live, offline, _ = live_and_offline
    a, b = data_signature(live), data_signature(offline)
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == b[key], key


def test_live_browser_file_equals_the_offline_one(live_and_offline):
    live, offline, _ = live_and_offline
    light = browser_path(live)  # browser_output 'auto': beside the output
    assert rrd_verify(light).returncode == 0
    assert not [p for p in entity_paths(light) if p.startswith('plots/')]
    assert data_signature(light) == data_signature(browser_path(offline))


def test_bad_browser_output_parameter_exits_2(ros_env, tmp_path):
    proc = start_bridge(ros_env, tmp_path / 'x.rrd', '-p', 'browser_output:=x.txt')
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2
    assert 'browser_output' in err and "expected '' or a path ending in .rrd" in err


def test_bad_mode_parameter_exits_2(ros_env, tmp_path):
    proc = start_bridge(ros_env, tmp_path / 'x.rrd', '-p', 'mode:=hologram')
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2
    assert 'mode' in err and 'hologram' in err and 'allowed: file, spawn, connect, web' in err
