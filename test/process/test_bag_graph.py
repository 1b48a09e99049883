# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Record the real node graph, then replay the bag (ROS processes, own domain per test).

* replaying ``setpoints`` + ``/clock`` into a fresh force_estimator + power_monitor (no generator)
  reproduces the recorded ``estimated_torques`` and ``joint_power`` byte for byte (they are
  deterministic functions of the setpoints);
* record -> play -> record of the graph's topics gives identical payloads and per-topic counts.
"""

from __future__ import annotations

import io
import os
import struct
import subprocess
import sys
import time

from conftest import next_domain_id
import pytest
from support.bags import REPO, stop
from wing_model.bag import bag_info, iter_messages, recorder_command
from wing_model.graph.supervisor import ProcessSpec, Supervisor
from wing_model.graph.topology import launch_specs

DURATION = 3.0  # simulated s: chunks at k / 9 s for k = 0 .. 26
CHUNKS = 27
NOT_REPLAYED = 'rosout|parameter_events'  # wall-clock logs and per-process events: not graph data
OUTPUTS = ['/estimated_torques', '/joint_power']


def _env() -> dict:
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(next_domain_id())
    env['PYTHONUNBUFFERED'] = '1'
    return env


def _payloads(bag, topics=None) -> dict[str, list[bytes]]:
    out: dict[str, list[bytes]] = {}
    for topic, _type, _log, _pub, data in iter_messages(bag, topics):
        out.setdefault(topic, []).append(data)
    return out


def _wait_for_counts(bag_dir, wanted: dict[str, int], timeout: float = 60.0) -> None:
    """Until the (flushed, still open) bag holds at least ``wanted`` messages per topic."""
    mcap = bag_dir / f'{bag_dir.name}_0.mcap'
    deadline = time.monotonic() + timeout
    counts: dict = {}
    while time.monotonic() < deadline:
        if mcap.exists() and mcap.stat().st_size > 8:
            counts = {t: i.count for t, i in bag_info(mcap).topics.items()}
            if all(counts.get(t, 0) >= n for t, n in wanted.items()):
                return
        time.sleep(0.1)
    raise AssertionError(f'timed out waiting for {wanted} in {bag_dir}; have {counts}')


def _play(env, bag, *args) -> subprocess.CompletedProcess:
    proc = subprocess.run(
        [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'bag',
            'play',
            str(bag),
            '--rate',
            '4',
            '--wait-for-subscribers',
            '30',
            *args,
        ],
        env=env,
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc


CHUNK_TOPICS = [
    '/setpoints',
    '/estimated_torques',
    '/joint_power',
    '/power_summary',
    '/battery',
    '/fluid_wrench/left',
    '/fluid_wrench/right',
    '/fluid_wrench/total',
]  # one message per chunk
GRAPH_TOPICS = [
    '/setpoints',
    '/estimated_torques',
    '/joint_power',
    '/power_summary',
    '/battery',
    '/fluid_wrench/left',
    '/fluid_wrench/right',
    '/fluid_wrench/total',
    '/diagnostics',
    '/clock',
    '/odom',
]


@pytest.fixture(scope='module')
def graph_bag(tmp_path_factory):
    """
    Return a bag of the full graph (generator, estimator, monitor) for DURATION simulated seconds.

    Both graph nodes wait for odometry; a probe publishes the flow condition (odom at t = 0 and at
    the end) only once the recorder has subscribed to every graph topic, so nothing is missed, not
    even the volatile status topics.
    """
    from support.probe import Probe

    out = tmp_path_factory.mktemp('graph') / 'graph'
    env = _env()
    specs = [
        ProcessSpec(
            'recorder',
            'recorder',
            [],
            {
                'output': str(out),
                'use_sim_time': True,
                'exclude': NOT_REPLAYED,
                'flush_interval': 0.1,
                'discovery_period': 0.05,
            },
        )
    ]
    specs += launch_specs(
        generator={
            'duration': DURATION,
            'speed_factor': 0.0,
            'exit_when_done': True,
            'wait_for_odometry': True,
            'clock_rate': 0.0,  # a /clock before every chunk: log_time is checked against each
        }
    )
    for (
        spec
    ) in specs:  # estimator and monitor pair every chunk with its odometry, as in the replay below
        if spec.name in ('force_estimator', 'power_monitor'):
            spec.parameters['wait_for_odometry'] = True
    log = io.StringIO()
    launcher = Supervisor(specs, env=env, output=log)
    probe = Probe(int(env['ROS_DOMAIN_ID']))
    try:
        launcher.start()
        probe.wait_for_publishers()
        probe.spin_until(
            lambda: all(
                any(
                    i.node_name == 'recorder'
                    for i in probe.node.get_subscriptions_info_by_topic(t)
                )
                for t in GRAPH_TOPICS
            ),
            60.0,
            'the recorder to subscribe to every graph topic',
        )
        # a recorded /diagnostics message (1 Hz wall clock) shows that the power monitor's writers
        # have matched the recorder's readers too (the probe only sees the recorder's side)
        mcap = out / f'{out.name}_0.mcap'
        probe.spin_until(
            lambda: (
                mcap.exists()
                and mcap.stat().st_size > 8
                and (d := bag_info(mcap).topics.get('/diagnostics')) is not None
                and d.count > 0
            ),
            60.0,
            'the recorder to record /diagnostics',
        )
        probe.publish_odom([0.0, DURATION], speed=19.1, altitude=25.0)
        probe.spin_until(
            lambda: launcher.returncode('kinematics_generator') is not None,
            120.0,
            'the generator to finish',
        )
        # the generator ends once the monitor acknowledged its last chunk; the recorder is given
        # the time to take (and flush) what is still queued for it before the graph is stopped
        try:
            _wait_for_counts(out, dict.fromkeys(CHUNK_TOPICS, CHUNKS), timeout=30.0)
        except AssertionError as exc:  # with the recorder's own account of what it missed
            raise AssertionError(f'{exc}\n{log.getvalue()}') from None
    finally:
        probe.close()
        codes = launcher.stop()
    assert codes == dict.fromkeys(codes, 0), log.getvalue()
    assert (out / 'metadata.yaml').exists(), log.getvalue()
    return out


def test_graph_bag_has_every_chunk(graph_bag):
    counts = {t: i.count for t, i in bag_info(graph_bag).topics.items()}
    for topic in CHUNK_TOPICS:
        assert counts[topic] == CHUNKS, counts
    assert counts['/clock'] >= 1
    assert counts['/odom'] == 2
    stamps = [data[4:12] for data in _payloads(graph_bag, ['/setpoints'])['/setpoints']]
    assert len(set(stamps)) == CHUNKS  # distinct chunk stamps, none recorded twice


def test_log_time_is_the_sim_clock_when_taken(graph_bag):
    """
    ``log_time`` = the node clock (``/clock``, use_sim_time) when the recorder took the message.

    So every log_time lies in the simulated run [0, DURATION] (0 before the first ``/clock``), and
    a recorded ``/clock`` message is never stored with a log_time before its own stamp: the
    recorder's clock includes every ``/clock`` it has taken (rclpy's own best-effort, depth-1
    ``/clock`` reader can miss one). A recorder that updated its clock only between executor passes
    fell seconds behind.
    """
    clock_lag = []
    for topic, _type, log_ns, _pub, data in iter_messages(
        graph_bag, ['/clock', '/setpoints', '/joint_power']
    ):
        assert 0 <= log_ns <= DURATION * 1e9, (topic, log_ns)
        if topic == '/clock':
            sec, nsec = struct.unpack_from('<iI', data, 4)
            clock_lag.append(log_ns - (sec * 1_000_000_000 + nsec))
    assert len(clock_lag) >= CHUNKS // 2
    assert min(clock_lag) >= 0, sorted(clock_lag)[:5]


def test_replay_into_estimator_and_monitor_reproduces_torques_and_power(graph_bag, tmp_path):
    env = _env()
    replayed = tmp_path / 'replayed'
    rec = subprocess.Popen(
        recorder_command(
            replayed,
            topics=['/setpoints', *OUTPUTS],
            use_sim_time=True,
            flush_interval=0.1,
            discovery_period=0.05,
        ),
        env=env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    specs = [s for s in launch_specs() if s.name in ('force_estimator', 'power_monitor')]
    assert len(specs) == 2
    topics = ['/setpoints', '/clock']
    # the flow condition came from odometry: replay it too
    if '/odom' in bag_info(graph_bag).topics:
        topics.append('/odom')
        for (
            spec
        ) in specs:  # both pair each chunk with its odometry (the power monitor: eq 26 in air)
            spec.parameters['wait_for_odometry'] = True
    launcher = Supervisor(specs, env=env, output=io.StringIO())
    try:
        launcher.start()
        play = _play(env, graph_bag, '--topics', *topics)
        assert f'/setpoints: {CHUNKS} messages published' in play.stdout
        _wait_for_counts(replayed, dict.fromkeys(OUTPUTS, CHUNKS))
    finally:
        codes = launcher.stop()
        code, log = stop(rec)
    assert codes == {'force_estimator': 0, 'power_monitor': 0}, launcher.output.getvalue()
    assert code == 0, log
    original, again = _payloads(graph_bag, OUTPUTS), _payloads(replayed, OUTPUTS)
    for topic in OUTPUTS:
        assert len(again[topic]) == CHUNKS
        assert again[topic] == original[topic], (
            f'{topic}: replayed payloads differ from the recorded ones'
        )


def test_record_play_record_graph_topics_identical(graph_bag, tmp_path):
    env = _env()
    second = tmp_path / 'second'
    rec = subprocess.Popen(
        recorder_command(
            second,
            exclude=NOT_REPLAYED,
            use_sim_time=True,
            flush_interval=0.1,
            discovery_period=0.05,
        ),
        env=env,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    original = _payloads(graph_bag)
    play = _play(env, graph_bag)
    for topic, msgs in original.items():
        assert f'{topic}: {len(msgs)} messages published' in play.stdout
    code, log = stop(rec)
    assert code == 0, log
    again = _payloads(second)
    assert {t: len(m) for t, m in again.items()} == {t: len(m) for t, m in original.items()}
    assert again == original
    info1, info2 = bag_info(graph_bag), bag_info(second)
    assert {t: i.type_name for t, i in info2.topics.items()} == {
        t: i.type_name for t, i in info1.topics.items()
    }
