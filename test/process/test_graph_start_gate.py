# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
kinematics_generator ``wait_for_subscribers``.

Chunk 0 waits until the named observer's setpoints subscription is matched, so an observer that
joins late still sees the run from its first sample.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import rclpy
from support.probe import Probe
from trajectory_msgs.msg import JointTrajectory
from wing_model.nodes import common
from wing_model.paths import config_file


def test_first_chunk_waits_for_the_named_observer(ros_env, tmp_path):
    probe = Probe(int(ros_env['ROS_DOMAIN_ID']))
    overrides = (
        tmp_path / 'gate.yaml'
    )  # node-specific, like graph.yaml's entry (a plain -p would lose to it)
    overrides.write_text(
        '/**/kinematics_generator:\n  ros__parameters:\n    speed_factor: 0.0\n'
        '    wait_for_subscribers: [late_observer]\n'
    )
    cmd = [
        sys.executable,
        '-m',
        'wing_model.nodes.kinematics_generator',
        '--ros-args',
        '--params-file',
        str(config_file('guillemot.yaml')),
        '--params-file',
        str(config_file('graph.yaml')),
        '--params-file',
        str(overrides),
    ]
    proc = subprocess.Popen(
        cmd, env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    try:
        probe.spin_until(
            lambda: probe.subs['setpoints'].get_publisher_count() > 0, 60.0, 'the generator'
        )
        quiet_until = time.monotonic() + 2.0
        probe.spin_until(lambda: time.monotonic() > quiet_until, 5.0, '2 s of waiting')
        assert probe.msgs['setpoints'] == [], 'published before late_observer subscribed'

        late = rclpy.create_node('late_observer', context=probe.context)
        probe.executor.add_node(late)
        seen: list[JointTrajectory] = []
        late.create_subscription(JointTrajectory, 'setpoints', seen.append, common.CHAIN_QOS)
        probe.spin_until(
            lambda: seen and probe.msgs['setpoints'], 60.0, 'setpoints after the observer joined'
        )
        assert common.stamp_ns(seen[0].header.stamp) == 0  # chunk 0: nothing was published before
        assert common.stamp_ns(probe.msgs['setpoints'][0].header.stamp) == 0
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
        probe.close()
    assert proc.returncode == 0, out
