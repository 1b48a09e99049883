# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

r"""
Recorder benchmark: cost on the graph's real-time factor, zero-loss rate, bytes per message.

Part 1 (graph): kinematics_generator, force_estimator and power_monitor (one process each, like
``wing-model launch --speed max``) for ``--graph-duration`` simulated seconds, alternately without
(A) and with (B) the recorder recording every topic (as ``wing-model mission --record`` does),
A/B/A/B... Both variants start the same way: the graph waits for odometry, and this process
publishes it once the graph (and in B the recorder) is subscribed. Reported: the generator's
realtime factor per run, the mean ratio B/A, the recorder's CPU share, whether the bag holds every
chunk, the load average.

Part 2 (rates): for each target rate, a publisher process sends sensor_msgs/JointState (6 joints)
on 4 topics for ``--seconds`` s while the recorder records them. Reported per rate: sent, achieved
rate, stored, loss, bytes/message of the .mcap, and the recorder's CPU time per wall second.

Part 0 (mission, ``--mission YAML``): ``wing-model mission YAML --speed max`` (1 s chunks = 360
samples, window 16, every node its own process) alternately without (A) and with (B) ``--record``,
A/B/A/B... Reported per run: wall time of the CLI, the generator's realtime factor, the CPU seconds
of all the run's processes, the recorder's own CPU seconds (its ``closed ...`` log line) and
whether the bag holds every chunk; then medians and the median per-pair ratio B/A of the realtime
factors.

Last line with ``--json``: one JSON object.

    .venv/bin/python benchmarks/bench_recorder.py --graph-duration 300 --pairs 3 \
        --rates 4000 8000 12000 16000 --json
    .venv/bin/python benchmarks/bench_recorder.py --mission config/missions/guillemot.yaml \
        --pairs 3 --graph-duration 0 --rates --json
"""

from __future__ import annotations

import argparse
import io
import json
import os
from pathlib import Path
import re
import resource
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np
from wing_model.bag import bag_info, recorder_command
from wing_model.graph.supervisor import Supervisor
from wing_model.graph.topology import GENERATOR, Options, process_specs
from wing_model.ros_env import ensure_ros_environment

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
CHAIN_TOPICS = ['/setpoints', '/estimated_torques', '/joint_power']
FINISHED = re.compile(r'finished: chunks=(\d+) .*realtime_factor=([\d.inf]+) dropped=(\d+)')
PHASE_SWITCH = re.compile(
    r'\[mission_planner\] \[INFO\] \[([\d.]+)\] .*phase \S+ -> \S+ at t=([\d.]+) s'
)
COMPLETE = re.compile(
    r'\[mission_planner\] \[INFO\] \[([\d.]+)\] .*mission COMPLETE: .* over ([\d.]+) s'
)
RECORDER_CPU = re.compile(r'closed .*cpu_s=([\d.]+)(?:, since the first message ([\d.]+))?')

PUBLISHER = r"""
import sys, time
from wing_model.ros_env import ensure_ros_environment; ensure_ros_environment()
import rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
rate, seconds = float(sys.argv[1]), float(sys.argv[2])
rclpy.init(); node = rclpy.create_node('bench_pub')
pubs = [node.create_publisher(JointState, f'/bench/js{i}', QoSProfile(depth=1000))
        for i in range(4)]
while any(p.get_subscription_count() == 0 for p in pubs):
    rclpy.spin_once(node, timeout_sec=0.05)
n = int(rate * seconds / 4); start = time.monotonic()
msg = JointState(name=[f'j{i}' for i in range(6)])
for k in range(n):
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(k * 1000, 10**9)[0], (k * 1000) % 10**9
    msg.position = [0.001 * k + i for i in range(6)]; msg.velocity = [0.1 * i for i in range(6)]
    for p in pubs:
        p.publish(msg)
    time.sleep(max(0.0, start + (k + 1) * 4 / rate - time.monotonic()))
elapsed = time.monotonic() - start
for p in pubs:
    p.wait_for_all_acked(Duration(seconds=30))
print(n * 4, elapsed)
"""


def cpu_seconds(pid: int) -> float:
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def run_rate(rate: float, seconds: float, env: dict, workdir: Path) -> dict:
    out = workdir / f'bench_{int(rate)}'
    rec = subprocess.Popen(
        recorder_command(out, regex='^/bench/', flush_interval=0.5),
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    t0 = time.monotonic()
    pub = subprocess.run(
        [sys.executable, '-c', PUBLISHER, str(rate), str(seconds)],
        env=env,
        capture_output=True,
        text=True,
        timeout=seconds * 10 + 60,
        check=True,
    )
    wall = time.monotonic() - t0
    cpu = cpu_seconds(rec.pid)
    rec.send_signal(signal.SIGINT)
    rec.wait(timeout=60)
    sent, elapsed = pub.stdout.strip().splitlines()[-1].split()
    sent = int(sent)
    info = bag_info(out)
    size = info.size_bytes
    return {
        'rate_hz': rate,
        'sent': sent,
        'achieved_hz': round(sent / float(elapsed)),
        'stored': info.message_count,
        'lost': sent - info.message_count,
        'bytes_per_msg': round(size / max(1, info.message_count), 1),
        'recorder_cpu_share': round(cpu / wall, 3),
    }


class OdomGate:
    """
    An rclpy node in this process that starts the graph.

    Publishes odom at t = 0 and t = duration once the generator and estimator (and, if
    ``recorder``, the recorder on every graph topic) subscribe.
    """

    def __init__(self, domain_id: int):
        ensure_ros_environment()  # before rclpy
        from nav_msgs.msg import Odometry
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from wing_model.nodes import common

        self._common, self._odometry, self._rclpy = common, Odometry, rclpy
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('bench_recorder_gate', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.pub = None

    def spin_until(self, condition, timeout: float, what, abort=lambda: False) -> None:
        deadline = time.monotonic() + timeout
        while not condition():
            if abort():
                raise RuntimeError(
                    f'a node exited while waiting for {what() if callable(what) else what}'
                )
            if time.monotonic() > deadline:
                raise RuntimeError(
                    f'timed out after {timeout} s waiting for {what() if callable(what) else what}'
                )
            self.executor.spin_once(timeout_sec=0.02)

    def recorder_missing(self) -> list[str]:
        """Graph topics the recorder has not subscribed to yet (as this node sees the graph)."""
        return [
            t
            for t in GRAPH_TOPICS
            if not any(
                i.node_name == 'recorder' for i in self.node.get_subscriptions_info_by_topic(t)
            )
        ]

    def start_graph(self, duration: float, recorder: bool, abort) -> None:
        # a fresh transient-local publisher: no odom of an earlier run is replayed
        if self.pub is not None:
            self.node.destroy_publisher(self.pub)
        self.pub = self.node.create_publisher(self._odometry, 'odom', self._common.CHAIN_QOS)
        self.spin_until(
            lambda: self.pub.get_subscription_count() >= 2 + int(recorder),
            120.0,
            'odom subscribers',
            abort,
        )
        if recorder:
            self.spin_until(
                lambda: not self.recorder_missing(),
                60.0,
                lambda: f'the recorder to subscribe to {self.recorder_missing()}',
                abort,
            )
        for t in (0.0, duration):
            msg = self._odometry()
            msg.header.stamp = self._common.time_msg(self._common.seconds_to_ns(t))
            msg.pose.pose.position.z = 25.0
            msg.twist.twist.linear.x = 19.1
            self.pub.publish(msg)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self._rclpy.shutdown(context=self.context)


def run_graph(
    duration: float, record: Path | None, env: dict, gate: OdomGate, recorder_params: dict
) -> dict:
    """One graph run at --speed max; with ``record`` the recorder records every topic into it."""
    generator = {
        'duration': float(duration),
        'speed_factor': 0.0,
        'exit_when_done': True,
        'wait_for_odometry': True,
    }
    parameters = {GENERATOR: generator, 'force_estimator': {'wait_for_odometry': True}}
    if record is not None:
        parameters['recorder'] = {'output': str(record), 'use_sim_time': True, **recorder_params}
    specs = process_specs(Options(record=record is not None), parameters=parameters)
    log = io.StringIO()
    launcher = Supervisor(specs, env=env, output=log)
    load = os.getloadavg()[0]
    recorder_cpu = None
    try:
        launcher.start()
        try:
            gate.start_graph(
                duration,
                record is not None,
                lambda: any(p.poll() is not None for p in launcher.procs.values()),
            )
        except RuntimeError as exc:
            raise RuntimeError(f'{exc}; node output:\n{log.getvalue()}') from None
        t0 = time.monotonic()
        watched = [
            n for n in ('recorder', 'force_estimator', 'power_monitor') if n in launcher.procs
        ]
        cpu0 = {n: cpu_seconds(launcher.procs[n].pid) for n in watched}
        gate.spin_until(
            lambda: launcher.returncode('kinematics_generator') is not None,
            duration + 600,
            'the generator to finish',
        )
        cpu = {
            n: cpu_seconds(launcher.procs[n].pid) - cpu0[n] for n in watched
        }  # still running here
        if record is not None:
            recorder_cpu = cpu['recorder'] / (time.monotonic() - t0)
    finally:
        codes = launcher.stop()
    found = FINISHED.search(log.getvalue())
    if found is None or any(codes.values()):
        raise RuntimeError(f'graph run failed ({codes}):\n{log.getvalue()}')
    result = {
        'recorder': record is not None,
        'realtime_factor': float(found.group(2)),
        'chunks': int(found.group(1)),
        'dropped': int(found.group(3)),
        'load_avg_1min': round(load, 2),
        'estimator_monitor_cpu_s': round(cpu['force_estimator'] + cpu['power_monitor'], 2),
    }
    if record is not None:
        counts = {t: i.count for t, i in bag_info(record).topics.items()}
        result['recorder_cpu_share'] = round(recorder_cpu, 3)
        result['recorder_cpu_s'] = round(cpu['recorder'], 2)
        result['chunk_topics_complete'] = all(
            counts.get(t) == result['chunks'] for t in CHAIN_TOPICS
        )
        result['chunk_topic_counts'] = {t: counts.get(t, 0) for t in CHAIN_TOPICS}
        result['messages'] = sum(counts.values())
        result['bag_bytes'] = bag_info(record).size_bytes
    return result


def graph_ab(duration: float, pairs: int, env: dict, workdir: Path, recorder_params: dict) -> dict:
    """A/B/A/B... runs; returns the runs and the mean realtime factors and their ratio."""
    gate = OdomGate(int(env['ROS_DOMAIN_ID']))
    runs = []
    try:
        for k in range(pairs):
            for record in (None, workdir / f'graph_{k}'):
                r = run_graph(duration, record, env, gate, recorder_params)
                runs.append(r)
                extra = (
                    (
                        f', recorder CPU {100 * r["recorder_cpu_share"]:.1f}% of a '
                        f'core, {r["messages"]} msgs, '
                        f'chunk topics complete: {r["chunk_topics_complete"]}'
                    )
                    if record
                    else ''
                )
                print(
                    f'graph {"B (recorder)" if record else "A (no recorder)"}: realtime factor '
                    f'{r["realtime_factor"]:.1f}x, {r["chunks"]} chunks, dropped {r["dropped"]}, '
                    f'load {r["load_avg_1min"]:.2f}{extra}',
                    flush=True,
                )
    finally:
        gate.close()
    a = np.array([r['realtime_factor'] for r in runs if not r['recorder']])
    b = np.array([r['realtime_factor'] for r in runs if r['recorder']])
    pair_ratios = b / a  # each B against the A run just before it (same machine load, roughly)
    with_rec = [r for r in runs if r['recorder']]
    cpu_ratio = sum(r['recorder_cpu_s'] for r in with_rec) / sum(
        r['estimator_monitor_cpu_s'] for r in with_rec
    )
    summary = {
        'recorder_cpu_over_estimator_monitor_cpu': round(cpu_ratio, 3),
        'rtf_without': round(float(np.mean(a)), 2),
        'rtf_with': round(float(np.mean(b)), 2),
        'ratio_with_over_without': round(float(np.mean(b) / np.mean(a)), 3),
        'pair_ratios': [round(float(x), 3) for x in pair_ratios],
        'median_pair_ratio': round(float(np.median(pair_ratios)), 3),
        'simulated_s': duration,
        'chunk_topics_complete_runs': (
            f'{sum(r["chunk_topics_complete"] for r in runs if r["recorder"])}/{len(b)}'
        ),
        'runs': runs,
    }
    print(
        'graph: realtime factor without recorder '
        f'{summary["rtf_without"]:.1f}x, with '
        f'{summary["rtf_with"]:.1f}x, '
        f'ratio of means {summary["ratio_with_over_without"]:.3f}, '
        f'per-pair ratios {summary["pair_ratios"]} '
        f'(median {summary["median_pair_ratio"]:.3f}); bags with every chunk: '
        f'{summary["chunk_topics_complete_runs"]}; recorder CPU = '
        f'{100 * cpu_ratio:.0f} % of estimator + monitor CPU',
        flush=True,
    )
    return summary


def run_mission(
    mission: str, record: Path | None, env: dict, params: list[str] = (), rerun: Path | None = None
) -> dict:
    r"""
    Run ``wing-model mission`` once, with this command line.

        wing-model mission MISSION --speed max [--record DIR] [--rerun FILE] [--params F ...] \
            --verbose
    """
    cmd = [
        sys.executable,
        '-m',
        'wing_model.cli.main',
        'mission',
        mission,
        '--speed',
        'max',
        '--verbose',
    ]
    for f in params:
        cmd += ['--params', f]
    if record is not None:
        cmd += ['--record', str(record)]
    if rerun is not None:
        cmd += ['--rerun', str(rerun)]
    load = os.getloadavg()[0]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=1800)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = proc.stdout + proc.stderr
    first, done = PHASE_SWITCH.search(out), COMPLETE.search(out)
    # a failed shutdown after COMPLETE (exit 1) is reported, not fatal
    if first is None or done is None:
        raise RuntimeError(
            'mission run failed '
            f'({proc.returncode}):\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}'
        )
    # graph speed from the first phase switch to completion (log stamps are wall time): start-up
    # excluded
    rtf = (float(done.group(2)) - float(first.group(2))) / (
        float(done.group(1)) - float(first.group(1))
    )
    result = {
        'recorder': record is not None,
        'wall_s': round(wall, 2),
        'realtime_factor': round(rtf, 1),
        'load_avg_1min': round(load, 2),
        'exit_code': proc.returncode,
        'cpu_s': round(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime, 2),
    }
    if rerun is not None:
        result['output'] = out  # for the caller's parsing of the bridge's log lines
    if record is not None:
        rec_cpu = RECORDER_CPU.search(proc.stdout + proc.stderr)
        result['recorder_cpu_s'] = float(rec_cpu.group(1)) if rec_cpu else None
        result['recorder_cpu_after_first_message_s'] = (
            float(rec_cpu.group(2)) if rec_cpu and rec_cpu.group(2) else None
        )
        info = bag_info(record)
        counts = {t: i.count for t, i in info.topics.items()}
        result['chunk_topic_counts'] = {t: counts.get(t, 0) for t in [*CHAIN_TOPICS, '/odom']}
        result['chunk_topics_complete'] = len(set(result['chunk_topic_counts'].values())) == 1
        result['messages'] = info.message_count
        result['bag_bytes'] = info.size_bytes
    return result


def pair_medians(a: list[dict], b: list[dict]) -> dict:
    """
    Return the medians of the A and B runs and the per-pair B/A ratios.

    The medians are of realtime factor, wall and CPU of the A (without) and B (with) runs of
    :func:`run_mission`; each per-pair ratio takes a B run against the A run just before it.
    """
    ratios = [rb['realtime_factor'] / ra['realtime_factor'] for ra, rb in zip(a, b, strict=True)]
    out = {
        'pair_rtf_ratios': [round(x, 3) for x in ratios],
        'median_pair_rtf_ratio': round(float(np.median(ratios)), 3),
        'pair_wall_ratios': [
            round(rb['wall_s'] / ra['wall_s'], 3) for ra, rb in zip(a, b, strict=True)
        ],
    }
    for key, name in (
        ('realtime_factor', 'median_rtf_{}'),
        ('wall_s', 'median_wall_{}_s'),
        ('cpu_s', 'median_cpu_{}_s'),
    ):
        out[name.format('without')] = float(np.median([r[key] for r in a]))
        out[name.format('with')] = float(np.median([r[key] for r in b]))
    return out


def mission_ab(mission: str, pairs: int, env: dict, workdir: Path, params: list[str] = ()) -> dict:
    """A/B/A/B... mission runs; medians and the median per-pair realtime-factor ratio."""
    runs = []
    for k in range(pairs):
        for record in (None, workdir / f'mission_{k}'):
            r = run_mission(mission, record, env, params)
            runs.append(r)
            extra = (
                (
                    f', recorder {r["recorder_cpu_s"]} s CPU '
                    f'({r["recorder_cpu_after_first_message_s"]} s after '
                    f'its first message), {r["messages"]} msgs, chunk topics complete: '
                    f'{r["chunk_topics_complete"]}'
                )
                if record
                else ''
            )
            print(
                f'mission {"B (--record)" if record else "A (no recorder)"}: '
                f'wall {r["wall_s"]:.1f} s, realtime '
                f'factor {r["realtime_factor"]:.1f}x, cpu {r["cpu_s"]:.1f} s, '
                f'load {r["load_avg_1min"]:.2f}, '
                f'exit {r["exit_code"]}{extra}',
                flush=True,
            )
    a = [r for r in runs if not r['recorder']]
    b = [r for r in runs if r['recorder']]
    summary = {
        'mission': mission,
        **pair_medians(a, b),
        'median_recorder_cpu_s': float(np.median([r['recorder_cpu_s'] or 0.0 for r in b])),
        'median_recorder_cpu_after_first_message_s': float(
            np.median([r['recorder_cpu_after_first_message_s'] or 0.0 for r in b])
        ),
        'complete_bags': f'{sum(r["chunk_topics_complete"] for r in b)}/{len(b)}',
        'runs': runs,
    }
    print(
        f'mission: median realtime factor without {summary["median_rtf_without"]:.1f}x, with '
        f'{summary["median_rtf_with"]:.1f}x, per-pair ratios {summary["pair_rtf_ratios"]} (median '
        f'{summary["median_pair_rtf_ratio"]:.3f}); median wall '
        f'{summary["median_wall_without_s"]:.1f} s vs '
        f'{summary["median_wall_with_s"]:.1f} s; recorder CPU median '
        f'{summary["median_recorder_cpu_s"]:.2f} s; '
        f'complete bags {summary["complete_bags"]}',
        flush=True,
    )
    return summary


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        '--mission',
        default=None,
        metavar='YAML',
        help='also run the mission A/B part with this mission (name or YAML path), --pairs pairs',
    )
    parser.add_argument(
        '--mission-params',
        action='append',
        default=[],
        metavar='FILE',
        help='ROS 2 parameter file passed to the mission runs '
        '(repeatable), e.g. recorder settings',
    )
    parser.add_argument(
        '--graph-duration',
        type=float,
        default=300.0,
        metavar='S',
        help='simulated seconds per graph run (default 300; 0 = skip the graph part)',
    )
    parser.add_argument('--pairs', type=int, default=3, help='A/B pairs of graph runs (default 3)')
    parser.add_argument(
        '--recorder-param',
        action='append',
        default=[],
        metavar='NAME:=VALUE',
        help='extra recorder parameter for the graph runs (repeatable), e.g. flush_interval:=2.0',
    )
    parser.add_argument(
        '--rates',
        type=float,
        nargs='*',
        default=[4000, 8000, 12000, 16000],
        help='total msg/s (none = skip)',
    )
    parser.add_argument('--seconds', type=float, default=3.0, help='publishing time per rate')
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args()
    env = ensure_ros_environment(dict(os.environ))
    env.setdefault('ROS_DOMAIN_ID', '59')
    env.setdefault('PYTHONUNBUFFERED', '1')
    recorder_params = {}
    for item in args.recorder_param:
        name, _, value = item.partition(':=')
        recorder_params[name] = (
            float(value) if name in ('flush_interval', 'discovery_period') else value
        )
    summary: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        if args.mission:
            summary['mission'] = mission_ab(
                args.mission, args.pairs, env, Path(tmp), args.mission_params
            )
        if args.graph_duration > 0:
            summary['graph'] = graph_ab(
                args.graph_duration, args.pairs, env, Path(tmp), recorder_params
            )
        results = []
        for rate in args.rates:
            r = run_rate(rate, args.seconds, env, Path(tmp))
            results.append(r)
            print(
                f'{r["rate_hz"]:7.0f} msg/s: sent {r["sent"]} (achieved '
                f'{r["achieved_hz"]} msg/s), stored '
                f'{r["stored"]}, lost {r["lost"]}, {r["bytes_per_msg"]} B/msg, '
                f'recorder CPU {100 * r["recorder_cpu_share"]:.1f}% of a core',
                flush=True,
            )
    if results:
        lossless = [r['achieved_hz'] for r in results if r['lost'] == 0]
        summary['max_zero_loss_rate_hz'] = max(lossless) if lossless else 0
        summary['results'] = results
        print(f'highest zero-loss rate achieved: {summary["max_zero_loss_rate_hz"]:.0f} msg/s')
    summary['load_avg'] = [round(x, 2) for x in os.getloadavg()]
    if args.json:
        print(json.dumps(summary))
    return 0


if __name__ == '__main__':
    sys.exit(main())
