#!/usr/bin/env python3
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Benchmark the three-node graph (separate processes) at a realistic setpoint rate.

Runs kinematics_generator, force_estimator and power_monitor through the launcher at ``--speed
max`` for ``--duration`` simulated seconds (40 samples per 9 Hz wingbeat = 360 Hz, graph.yaml) with
a probe node in this process. Messages carry the chunk size and window that ``wing-model mission``
uses (180 samples = 0.5 s, window 16) unless ``--samples-per-message`` / ``--window`` say otherwise
(graph.yaml's one
wingbeat per message: ``--samples-per-message 40 --window 8``). It prints

* realtime_factor: simulated seconds / wall seconds from chunk 0 to the last acknowledgement
  (the generator's own figure),
* latency_median_ms / latency_p99_ms: wall time from a setpoints chunk to its joint_power chunk,
  both as received by the probe (DDS's receive timestamps),
* dropped: chunks the generator counted as never acknowledged, plus setpoint chunks the probe saw
  without a joint_power chunk (``dropped_by_generator``: the first part alone; the probe keeps a
  history for every chunk of the run, so a slow probe does not count as loss),
* cpu_s_per_sim_s: per node name, CPU seconds (user + system) of that node's process per simulated
  second, start-up included, sampled from /proc/<pid>/stat every 0.1 s (``proc_cpu.py``: the
  teardown after the last sample before a node exits is missed),
* harness_cpu_s_per_sim_s: the same for this process (probe, launcher, sampler), which shares the
  graph's cores,
* vm_loop_ms: the machine's speed just before and just after the run (``vm_speed.py``'s loop, best
  of 2, ms): the shared VM runs the same code up to 2x apart from minute to minute.

``--json`` makes the last line one JSON object. Example: python benchmarks/bench_graph.py --json
"""

from __future__ import annotations

import argparse
import io
import json
import math
import os
from pathlib import Path
import re
import sys
import tempfile
import threading
import time

import numpy as np
from wing_model.graph.mission_run import MISSION_SAMPLES_PER_MESSAGE, MISSION_WINDOW
import wing_model.nodes  # noqa: F401
import yaml

# isort: split

from nav_msgs.msg import Odometry  # noqa: I100 (after the ROS environment fix)
import rclpy
from rclpy.context import Context
from wing_model.graph.supervisor import stop_when_exited, Supervisor
from wing_model.graph.topology import GRAPH, launch_specs
from wing_model.interfaces import trajectory_codec
from wing_model.interfaces.parameter_files import parameters_for
from wing_model.interfaces.stamp_gate import GENERATOR_NODE
from wing_model.nodes import common
from wing_model.nodes.intake import RawIntake
from wing_model.paths import config_file
from wing_model.physics import DEFAULT_HYDRO_MODEL, HYDRO_MODELS

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from proc_cpu import CpuSampler, per_sim_second  # noqa: I100, E402
from vm_speed import loop_ms  # noqa: E402

#: Wall seconds the probe lets a burst gather before taking it (fewer wake-ups on the 2 cores).
PROBE_BATCH_S = 0.02


class Probe(threading.Thread):
    """
    Records when each chunk stamp reached this process on setpoints and joint_power.

    The probe is an observer on the graph's 2 cores, so it is made light: its raw subscriptions are
    drained through one wait set (:class:`~wing_model.nodes.intake.RawIntake`, as the recorder
    does), a burst at a time after ``PROBE_BATCH_S``, instead of one executor callback per message.
    The times are DDS's ``received_timestamp`` of each message, so taking them in bursts does not
    blur the latency.
    """

    def __init__(self, domain_id: int, duration: float, chunks: int):
        super().__init__(daemon=True)
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(
            'bench_probe', context=self.context, start_parameter_services=False
        )
        self.seen = {'setpoints': {}, 'joint_power': {}}
        # a history for every chunk of the run: a reader slower than the graph must not overflow
        # (a chain-deep history of 64 did at 300x, counting chunks it missed as dropped)
        self.intake = RawIntake(self.node, depth=chunks + 64, batch_delay=PROBE_BATCH_S)
        for topic in self.seen:
            sub = common.subscription(self.node, topic, _never_called, raw=True, depth=chunks + 64)
            self.intake.add(topic, sub)
        self.odom = self.node.create_publisher(Odometry, 'odom', common.CHAIN_QOS)
        self.duration = duration
        self.stop = threading.Event()

    def run(self):
        sent = False
        while not self.stop.is_set():
            for topic, (raw, info) in self.intake.wait_and_take(0.05):
                wall = info.get('received_timestamp') or time.time_ns()
                self.seen[topic].setdefault(trajectory_codec.decode_stamp(raw), wall * 1e-9)
            if (
                not sent
                and all(s.get_publisher_count() for s in self.intake.subscriptions.values())
                and self.odom.get_subscription_count() >= 2
            ):
                for t in (0.0, self.duration):  # start the graph only once this probe is matched
                    msg = Odometry()
                    msg.header.stamp = common.time_msg(common.seconds_to_ns(t))
                    msg.pose.pose.position.z = 25.0
                    msg.twist.twist.linear.x = 19.1
                    self.odom.publish(msg)
                sent = True
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)


def _never_called(raw) -> None:
    """Do nothing: the probe's subscriptions are taken by its intake, never by an executor."""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        '--duration', type=float, default=120.0, help='simulated seconds (default 120)'
    )
    parser.add_argument(
        '--window',
        type=int,
        default=MISSION_WINDOW,
        help=f'max_chunks_in_flight (default {MISSION_WINDOW}, as wing-model mission)',
    )
    parser.add_argument(
        '--samples-per-message',
        type=int,
        default=MISSION_SAMPLES_PER_MESSAGE,
        help=f'chunk size (default {MISSION_SAMPLES_PER_MESSAGE}, as wing-model mission)',
    )
    parser.add_argument(
        '--hydro-model',
        choices=HYDRO_MODELS,
        default=DEFAULT_HYDRO_MODEL,
        help=f"the force estimator's model.hydro_model (default {DEFAULT_HYDRO_MODEL})",
    )
    parser.add_argument(
        '--json', action='store_true', help='print one JSON object as the last line'
    )
    args = parser.parse_args(argv)

    env = dict(os.environ)
    domain = int(env.setdefault('ROS_DOMAIN_ID', '77'))
    overrides = {
        'duration': args.duration,
        'speed_factor': 0.0,
        'exit_when_done': True,
        'wait_for_odometry': True,
    }
    # the chunking goes into a parameter file every node reads (the estimator's and monitor's stamp
    # gate take it from the generator's entries of their own files; a generator-only override made
    # them refuse every chunk off graph.yaml's 40-sample grid)
    chunking = {
        k: v
        for k, v in (
            ('max_chunks_in_flight', args.window),
            ('samples_per_message', args.samples_per_message),
        )
        if v
    }
    tmp = tempfile.TemporaryDirectory(prefix='bench_graph_')
    user = []
    estimator = {'model': {'hydro_model': args.hydro_model}}
    entries = {'/**/force_estimator': {'ros__parameters': estimator}}
    if chunking:
        entries['/**/kinematics_generator'] = {'ros__parameters': chunking}
    path = Path(tmp.name) / 'bench.yaml'
    path.write_text(yaml.safe_dump(entries))
    user.append(path)
    specs = launch_specs(user, overrides)
    next(s for s in specs if s.name == 'force_estimator').parameters['wait_for_odometry'] = True
    generator = parameters_for([config_file('graph.yaml')], GENERATOR_NODE, required=True)
    samples = args.samples_per_message or int(generator['samples_per_message'])
    chunks = math.ceil(args.duration * float(generator['sample_rate']) / samples)
    vm_before = loop_ms(2)
    harness_start = time.process_time()
    probe = Probe(domain, args.duration, chunks)
    probe.start()
    log = io.StringIO()
    supervisor = Supervisor(specs, env=env, output=log)
    with CpuSampler(lambda: {n: p.pid for n, p in list(supervisor.procs.items())}) as sampler:
        code = supervisor.run(stop_when_exited(GRAPH.ends_run))
    cpu = sampler.stop()
    probe.stop.set()
    probe.join(timeout=10)
    harness_cpu = time.process_time() - harness_start
    tmp.cleanup()
    text = log.getvalue()
    finished = re.search(
        r'finished: chunks=(\d+) .*realtime_factor=([\d.inf]+) dropped=(\d+)', text
    )
    if code != 0 or finished is None:
        print(text, file=sys.stderr)
        print(f'bench_graph: graph failed (exit {code})', file=sys.stderr)
        return 1
    if f'hydro model {args.hydro_model})' not in text:  # the estimator says which it runs
        print(text, file=sys.stderr)
        print(f'bench_graph: the estimator did not run {args.hydro_model}', file=sys.stderr)
        return 1
    sent, acked = probe.seen['setpoints'], probe.seen['joint_power']
    latency = np.array([acked[s] - sent[s] for s in sent if s in acked]) * 1e3
    result = {
        'realtime_factor': float(finished.group(2)),
        'dropped': int(finished.group(3)) + sum(1 for s in sent if s not in acked),
        'dropped_by_generator': int(finished.group(3)),
        'latency_median_ms': float(np.median(latency)),
        'latency_p99_ms': float(np.percentile(latency, 99)),
        'chunks': int(finished.group(1)),
        'simulated_s': args.duration,
        'setpoint_rate_hz': float(generator['sample_rate']),
        'samples_per_message': args.samples_per_message or int(generator['samples_per_message']),
        'hydro_model': args.hydro_model,
        'cpu_s_per_sim_s': per_sim_second(cpu, args.duration),
        'harness_cpu_s_per_sim_s': round(harness_cpu / args.duration, 6),
        'loadavg_1min': round(os.getloadavg()[0], 2),
        'vm_loop_ms': [round(vm_before, 1), round(loop_ms(2), 1)],
    }
    print(
        f'realtime factor {result["realtime_factor"]:.1f}x over {args.duration:g} s simulated, '
        f'{result["chunks"]} chunks, dropped {result["dropped"]}, latency setpoint->power median '
        f'{result["latency_median_ms"]:.2f} ms, p99 '
        f'{result["latency_p99_ms"]:.2f} ms; CPU s per simulated s: '
        + ', '.join(f'{n} {v:.4f}' for n, v in result['cpu_s_per_sim_s'].items())
        + f' (this process: {result["harness_cpu_s_per_sim_s"]:.4f})'
        + f'; load {result["loadavg_1min"]}'
    )
    if args.json:
        print(json.dumps(result))
    return 0


if __name__ == '__main__':
    sys.exit(main())
