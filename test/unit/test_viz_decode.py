# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Batch decoding of serialized messages and buffered sending.

Same values as rclpy, same rows whatever the batching (only the Rerun chunking changes).
"""

from __future__ import annotations

import numpy as np
import pytest
from support.viz import write_bag
from wing_model.interfaces import trajectory_codec
from wing_model.viz.convert import convert_bag
from wing_model.viz.decode import decode_batch
from wing_model.viz.readback import data_signature
from wing_model.viz.sinks import open_recording
from wing_model.viz.synthetic import synthetic_run


def _serialized(messages):
    from rclpy.serialization import serialize_message

    by_topic: dict[str, list] = {}
    for topic, msg in messages:
        by_topic.setdefault(topic, []).append((msg, serialize_message(msg)))
    return by_topic


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


@pytest.fixture(scope='module')
def serialized():
    return _serialized(synthetic_run())


def test_trajectory_batch_equals_message_fields(serialized):
    pairs = serialized['joint_power']
    cols = decode_batch('trajectory_msgs/msg/JointTrajectory', [b for _, b in pairs])
    points = [(m, p) for m, _ in pairs for p in m.points]
    t = [_stamp(m) + p.time_from_start.sec * 10**9 + p.time_from_start.nanosec for m, p in points]
    np.testing.assert_array_equal(cols.t, t)
    np.testing.assert_array_equal(
        cols.positions, [list(p.positions) for _, p in points]
    )  # exact: same doubles
    np.testing.assert_array_equal(cols.velocities, [list(p.velocities) for _, p in points])
    assert cols.effort is None and cols.positions.shape == (400, 7)


def test_small_message_batches_equal_message_fields(serialized):
    wrench = decode_batch(
        'geometry_msgs/msg/WrenchStamped', [b for _, b in serialized['fluid_wrench/right']]
    )
    assert wrench.force.tolist() == [[float(k), 0.5, -1.0] for k in range(20)]
    battery = decode_batch('sensor_msgs/msg/BatteryState', [b for _, b in serialized['battery']])
    msgs = [m for m, _ in serialized['battery']]
    np.testing.assert_array_equal(battery.t, [_stamp(m) for m in msgs])
    np.testing.assert_array_equal(
        battery.percentage, np.array([m.percentage for m in msgs], dtype=np.float32)
    )
    assert battery.voltage[0] == np.float32(7.4)
    odom = decode_batch('nav_msgs/msg/Odometry', [b for _, b in serialized['odom']])
    np.testing.assert_array_equal(odom.z, [m.pose.pose.position.z for m, _ in serialized['odom']])
    assert set(odom.vx) == {1.5}
    summary = decode_batch(
        'sensor_msgs/msg/JointState', [b for _, b in serialized['power_summary']]
    )
    assert summary.names[-1] == 'total' and summary.velocity[:, 6].tolist() == [
        float(k) for k in range(20)
    ]


def test_non_uniform_batch_falls_back_with_the_same_values():
    """
    A renamed frame changes the byte layout within the batch.

    Decoded message by message, same numbers.
    """
    from wing_model.viz.synthetic import wrench

    blobs = _serialized(
        [
            ('w', wrench(0, (1.0, 2.0, 3.0), frame='a')),
            ('w', wrench(10, (4.0, 5.0, 6.0), frame='base_link_frd')),
        ]
    )['w']
    cols = decode_batch('geometry_msgs/msg/WrenchStamped', [b for _, b in blobs])
    assert cols.t.tolist() == [0, 10] and cols.force.tolist() == [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]


@pytest.mark.parametrize('n_points', [1, 2, 3, 40])
@pytest.mark.parametrize('frame', ['', 'ab', 'base_link_frd'])
def test_vectorised_trajectory_decoder_equals_pointwise(n_points, frame):
    rng = np.random.default_rng(n_points)
    names = [f'joint_{i}' for i in range(7)]
    fields = [rng.normal(size=(n_points, 7)), None, rng.normal(size=(n_points, 7)), None]
    data = trajectory_codec.encode(
        5_000_000_123, names, rng.integers(0, 10**10, n_points), fields, frame
    )
    assert trajectory_codec.layout(data) is not None  # the vectorised path, not the walk
    a, b = trajectory_codec._walk(data), trajectory_codec.decode(data)
    assert (a.stamp, a.frame_id, a.joint_names) == (b.stamp, b.frame_id, b.joint_names)
    np.testing.assert_array_equal(a.times, b.times)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.accelerations, b.accelerations)
    assert b.velocities is None and b.effort is None


def test_batching_changes_only_the_chunking(tmp_path):
    """
    Message-by-message with a flush per row vs. the default windows.

    Identical rows and times.
    """
    messages = list(synthetic_run())
    write_bag(tmp_path / 'bag', messages)
    results = {}
    for name, kwargs in (('fine', {'window': 1, 'flush_sim_s': 1e-9}), ('coarse', {})):
        target = open_recording('file', tmp_path / f'{name}.rrd', recording_id='same')
        results[name] = convert_bag(tmp_path / 'bag', target.recording, **kwargs)
        target.close()
    assert results['fine'].counts == results['coarse'].counts
    assert results['coarse'].messages == len(messages) == sum(results['coarse'].counts.values())
    # coarse: one call per entity (~100 with the overview/... series) for this 2 s run; fine: per
    # row
    assert results['coarse'].send_calls < results['fine'].send_calls / 5
    fine, coarse = data_signature(tmp_path / 'fine.rrd'), data_signature(tmp_path / 'coarse.rrd')
    assert fine.keys() == coarse.keys()
    for key in fine:
        assert fine[key] == coarse[key], key
