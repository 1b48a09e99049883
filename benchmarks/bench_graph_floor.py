#!/usr/bin/env python3
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The transport floor of the three-node graph: rclpy and Fast DDS alone, no physics.

Three processes stand where bench_graph.py's nodes stand, on the same topics and QoS (the
interfaces table) and the same executor (``WING_MODEL_EXECUTOR`` through ``runner.executor_kind``):
a *source* publishes chunks of setpoint bytes of the generator's shape (``trajectory_codec.encode``
of ``--samples-per-message`` points of config/graph.yaml's six joints at its sample rate) on
``setpoints`` in lock-step (at most ``--window`` unacknowledged), a *relay* republishes each chunk
it takes on ``estimated_torques``, a *sink* republishes it on ``joint_power``, which is the
source's acknowledgement. No decoding, no physics, no diagnostics, no /clock: what is left is the
per-message cost of rclpy's take and publish and of Fast DDS over loopback, the most the graph
could reach on this machine with its messages.

It prints, for the chunk's simulated length (samples / graph.yaml's ``sample_rate``),

* realtime_factor_floor: simulated seconds / wall seconds from the first chunk to the last
  acknowledgement,
* chunks_per_s, and cpu_s_per_sim_s per role (``proc_cpu.py``, start-up included).

Compare with ``bench_graph.py`` at the same ``--samples-per-message`` and ``--window``: the gap is
the graph's own work per chunk. ``--json`` makes the last line one JSON object. Example:
``python benchmarks/bench_graph_floor.py --samples-per-message 40 --window 8 --json``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np
import wing_model.nodes  # noqa: F401 (the ROS environment first)

# isort: split

import rclpy  # noqa: I100
from rclpy.node import Node
from rclpy.task import Future
from wing_model.graph.mission_run import MISSION_SAMPLES_PER_MESSAGE, MISSION_WINDOW
from wing_model.interfaces import trajectory_codec
from wing_model.interfaces.parameter_files import parameters_for
from wing_model.interfaces.stamp_gate import GENERATOR_NODE
from wing_model.nodes import common, runner
from wing_model.paths import config_file

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from proc_cpu import CpuSampler, per_sim_second  # noqa: I100, E402

HOPS = {'relay': ('setpoints', 'estimated_torques'), 'sink': ('estimated_torques', 'joint_power')}


def generator_setup() -> tuple[list[str], float]:
    """Return the generator's joint names and sample rate (Hz) in config/graph.yaml."""
    params = parameters_for([config_file('graph.yaml')], GENERATOR_NODE, required=True)
    return list(params['joint_names']), float(params['sample_rate'])


def chunk_bytes(samples: int, stamp_ns: int, names: list[str], rate_hz: float) -> bytes:
    """Serialize a setpoints chunk of ``samples`` points of ``names`` sampled at ``rate_hz``."""
    offsets = (np.arange(samples) * (1e9 / rate_hz)).astype(np.int64)
    angles = np.sin(np.outer(np.arange(samples), np.linspace(0.1, 0.6, len(names))))
    return trajectory_codec.encode(stamp_ns, names, offsets, [angles, angles, angles, None])


class Hop(Node):
    """A relay or sink: republishes every chunk taken from one topic on the next."""

    def __init__(self, role: str):
        super().__init__(f'floor_{role}')
        source, target = HOPS[role]
        self.out = common.publisher(self, target)
        self.sub = common.subscription(self, source, self.out.publish, raw=True)


def run_source(samples: int, window: int, chunks: int, names: list[str], rate_hz: float) -> dict:
    """Publish ``chunks`` chunks in lock-step; wall time from the first to the last ack."""
    rclpy.init()
    node = rclpy.create_node('floor_source')
    pub = common.publisher(node, 'setpoints')
    payloads = [chunk_bytes(samples, k + 1, names, rate_hz) for k in range(min(chunks, 64))]
    state = {'sent': 0, 'acked': 0, 'start': None, 'end': None}
    finished = Future()

    def send() -> None:
        while state['sent'] < chunks and state['sent'] - state['acked'] < window:
            pub.publish(payloads[state['sent'] % len(payloads)])
            state['sent'] += 1

    def on_ack(_raw: bytes) -> None:
        state['acked'] += 1
        if state['acked'] == chunks:
            state['end'] = time.perf_counter()
            finished.set_result(True)
        else:
            send()

    common.subscription(node, 'joint_power', on_ack, raw=True)
    executor = runner.make_executor(runner.executor_kind())
    executor.add_node(node)
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and not (
        pub.get_subscription_count() and node.count_publishers('joint_power')
    ):
        executor.spin_once(timeout_sec=0.05)
    time.sleep(1.0)  # the relay's and sink's writers matched too
    state['start'] = time.perf_counter()
    send()
    while not finished.done() and time.monotonic() < deadline + 600.0:
        executor.spin_until_future_complete(finished, timeout_sec=0.5)
    node.destroy_node()
    rclpy.shutdown()
    if state['end'] is None:
        raise SystemExit(f'error: only {state["acked"]} of {chunks} chunks came back')
    return {'wall_s': state['end'] - state['start'], 'acked': state['acked']}


def main(argv=None) -> int:
    """Start the relay and sink, run the source here, print the floor."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--role', choices=sorted(HOPS), help=argparse.SUPPRESS)
    parser.add_argument(
        '--samples-per-message', type=int, default=MISSION_SAMPLES_PER_MESSAGE, metavar='N'
    )
    parser.add_argument('--window', type=int, default=MISSION_WINDOW, metavar='N')
    parser.add_argument(
        '--duration', type=float, default=600.0, help='simulated seconds (default 600)'
    )
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args(argv)
    if args.role:  # a hop, run as the graph's nodes are run
        return runner.run_node(lambda: Hop(args.role), [])
    names, rate_hz = generator_setup()
    chunk_s = args.samples_per_message / rate_hz
    chunks = max(1, round(args.duration / chunk_s))
    procs = {
        role: subprocess.Popen(
            [sys.executable, os.path.abspath(__file__), '--role', role],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for role in HOPS
    }
    pids = {f'floor_{role}': p.pid for role, p in procs.items()}
    sampler = CpuSampler(lambda: pids)
    sampler.start()
    try:
        own = time.process_time()
        result = run_source(args.samples_per_message, args.window, chunks, names, rate_hz)
        own = time.process_time() - own  # this process: the source (and the sampler thread)
    finally:
        for p in procs.values():
            p.send_signal(2)
        for p in procs.values():
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
        cpu = sampler.stop()
    cpu['floor_source'] = own
    simulated = chunks * chunk_s
    report = {
        'realtime_factor_floor': round(simulated / result['wall_s'], 1),
        'chunks': chunks,
        'chunks_per_s': round(chunks / result['wall_s'], 1),
        'samples_per_message': args.samples_per_message,
        'window': args.window,
        'executor': runner.executor_kind(),
        'simulated_s': simulated,
        'cpu_s_per_sim_s': per_sim_second(cpu, simulated),
        'loadavg_1min': round(os.getloadavg()[0], 2),
    }
    print(
        f'transport floor {report["realtime_factor_floor"]:.1f}x '
        f'({report["chunks_per_s"]:.0f} chunks/s of {args.samples_per_message} samples, '
        f'window {args.window}, {report["executor"]}); load {report["loadavg_1min"]}'
    )
    if args.json:
        print(json.dumps(report))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
