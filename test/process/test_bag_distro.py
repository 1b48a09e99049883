# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A bag that the graph records names the ROS 2 distribution actually running.

``wing-model mission --record`` on the short mission: ``metadata.yaml``'s ``ros_distro``, the
MCAP ``rosbag2`` metadata record's ``ROS_DISTRO`` and ``wing-model bag info`` all say the
distribution of the installed rclpy (Kilted in ``.venv``, Jazzy in ``.venv-jazzy``:
``.ci/jazzy_check.sh`` sets ``WING_MODEL_EXPECT_ROS_DISTRO=jazzy``, which this test then requires).
"""

from __future__ import annotations

import importlib.metadata
import os
import re

from mcap.reader import make_reader
import pytest
from support.cli import cli
import yaml

pytestmark = pytest.mark.timeout(240)

#: rclpy's major version -> distribution, written out here independently of wing_model's own table
RCLPY_MAJOR = {3: 'humble', 7: 'jazzy', 9: 'kilted'}


def installed_distro() -> str:
    """
    Return the distribution this interpreter runs, as the job and the installed wheels say it.

    ``WING_MODEL_EXPECT_ROS_DISTRO`` (the CI job's promise) or ``ROS_DISTRO`` (a sourced install)
    when set, else a ``ros-<distro>-rclpy`` distribution, else ros-rclpy's major version.
    """
    for variable in ('WING_MODEL_EXPECT_ROS_DISTRO', 'ROS_DISTRO'):
        if value := os.environ.get(variable, '').strip():
            return value
    for dist in importlib.metadata.distributions():
        name = (dist.metadata['Name'] or '').lower().replace('_', '-')
        if m := re.fullmatch(r'ros-([a-z]+)-rclpy', name):
            return m.group(1)
    major = int(importlib.metadata.version('ros-rclpy').split('.')[0])
    return RCLPY_MAJOR[major]


def test_the_recorded_bag_names_the_running_distribution(tmp_path, ros_env, short_mission):
    expected = installed_distro()
    if want := os.environ.get('WING_MODEL_EXPECT_ROS_DISTRO', '').strip():
        # the job's promise holds for the wheels themselves, not only for the variable
        major = int(importlib.metadata.version('ros-rclpy').split('.')[0])
        assert RCLPY_MAJOR.get(major) == want, (major, want)
    record = tmp_path / 'run'
    done = cli(
        ['mission', str(short_mission), '--speed', 'max', '--record', str(record)],
        ros_env,
        tmp_path,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    meta = yaml.safe_load((record / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['ros_distro'] == expected, meta['ros_distro']
    assert meta['message_count'] > 0
    (mcap,) = record.glob('*.mcap')
    with open(mcap, 'rb') as f:
        (entry,) = [m for m in make_reader(f).iter_metadata() if m.name == 'rosbag2']
    assert entry.metadata['ROS_DISTRO'] == expected
    assert f'ros_distro: {expected}' in entry.metadata['serialized_metadata']
    info = cli(['bag', 'info', str(record)], ros_env, tmp_path, timeout=60)
    assert info.returncode == 0, info.stderr
    assert re.search(rf'^ROS Distro: +{expected}$', info.stdout, re.M), info.stdout
