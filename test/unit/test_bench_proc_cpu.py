# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The /proc CPU parser of benchmarks/proc_cpu.py.

Benchmarks are not a package: the module is imported by path.
"""

from __future__ import annotations

import os

import pytest
from support.scripts import load_script


@pytest.fixture(scope='module')
def proc_cpu():
    return load_script('benchmarks/proc_cpu.py', 'bench_proc_cpu')


def test_parse_stat_counts_fields_after_the_last_parenthesis(proc_cpu):
    # a command name with a space and a ')' must not shift utime (14) and stime (15)
    text = '4242 (py (x) y) S 1 4242 4242 0 -1 4194560 500 0 0 0 123 45 0 0 20 0 3 0 100 1000 50\n'
    assert proc_cpu.parse_stat(text) == (123, 45)


def test_own_process_cpu_is_read(proc_cpu):
    value = proc_cpu.cpu_seconds(os.getpid())
    assert value is not None and value >= 0.0
    assert proc_cpu.cpu_seconds(2**22 + 12345) is None  # above pid_max: no such process


def test_node_name_from_remap(proc_cpu):
    cmd = [
        'python',
        '-m',
        'wing_model.nodes.recorder',
        '--ros-args',
        '-r',
        '__node:=recorder',
        '-r',
        '__ns:=/a',
    ]
    assert proc_cpu.node_name(cmd) == 'recorder'
    assert proc_cpu.node_name(['python', '-c', 'pass']) is None


def test_sampler_keeps_last_reading(proc_cpu):
    sampler = proc_cpu.CpuSampler(lambda: {'me': os.getpid()}, interval=0.01)
    sampler.sample()
    assert set(sampler.stop()) == {'me'}
    assert proc_cpu.per_sim_second({'me': 2.0}, 4.0) == {'me': 0.5}
    assert proc_cpu.per_sim_second({'me': 2.0}, 0.0) == {}
