# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Per-node CPU of a running graph, sampled from ``/proc/<pid>/stat`` (shared by the benchmarks).

Each node process's user + system time (``utime`` + ``stime``, fields 14 and 15 of
``/proc/<pid>/stat``, in clock ticks of ``os.sysconf("SC_CLK_TCK")``, usually 10 ms) is read every
``interval`` seconds (default 0.1 s) by a background thread; the last reading before a process
disappears is kept. Nodes are found either from a name -> pid mapping (``Supervisor.procs`` in the
benchmark's own process) or as the children of a CLI process (``/proc/<pid>/task/*/children``),
named by their ``__node:=NAME`` remap.

What the method misses: the CPU a node spends after the last sample before it exits (its teardown:
up to one interval of work, typically the final flush/close and interpreter shutdown), CPU of
threads that already exited is included (the kernel folds them into the process's counters), CPU of
the node's own children is not (nodes start none). Readings are in whole clock ticks, so a figure
is accurate to about ±0.01 s per process plus what the last interval missed. A node that starts and
exits between two samples is not seen at all.
"""

from __future__ import annotations

from collections.abc import Callable
import os
from pathlib import Path
import subprocess
import tempfile
import threading
import time

CLK_TCK = os.sysconf('SC_CLK_TCK')


def parse_stat(text: str) -> tuple[int, int]:
    """
    (utime, stime) in clock ticks from the text of ``/proc/<pid>/stat``.

    The second field (the command name in parentheses) may hold spaces and parentheses, so the
    fields are counted from the last ``)``.
    """
    rest = text.rsplit(')', 1)[1].split()
    # rest[0] is field 3 (state); utime and stime are fields 14 and 15
    return int(rest[11]), int(rest[12])


def cpu_seconds(pid: int) -> float | None:
    """User + system CPU seconds of ``pid`` so far, or None if it is gone."""
    try:
        utime, stime = parse_stat(Path(f'/proc/{pid}/stat').read_text())
    except (OSError, IndexError, ValueError):
        return None
    return (utime + stime) / CLK_TCK


def node_name(cmdline: list[str]) -> str | None:
    """Return the node name of a node's command line (its ``__node:=NAME`` remap), or None."""
    for arg in cmdline:
        if arg.startswith('__node:='):
            return arg.split(':=', 1)[1]
    return None


def children(pid: int) -> list[int]:
    """Return the child pids of ``pid`` (every thread's ``children`` file)."""
    out: list[int] = []
    try:
        tasks = list(Path(f'/proc/{pid}/task').iterdir())
    except OSError:
        return out
    for task in tasks:
        try:
            out += [int(c) for c in (task / 'children').read_text().split()]
        except OSError:
            continue
    return out


def node_children(pid: int) -> dict[str, int]:
    """
    Map node name -> pid for the node processes that are children of ``pid``.

    ``pid`` is e.g. the ``wing-model`` CLI.
    """
    found: dict[str, int] = {}
    for child in children(pid):
        try:
            cmdline = (
                Path(f'/proc/{child}/cmdline').read_bytes().decode(errors='replace').split('\0')
            )
        except OSError:
            continue
        name = node_name(cmdline)
        if name is not None:
            found.setdefault(name, child)
    return found


class CpuSampler(threading.Thread):
    """
    Samples the CPU of the processes ``find()`` returns (name -> pid) every ``interval`` s.

    ``cpu_s`` holds, per name, the last reading taken while the process was alive. Use as a context
    manager (or ``start()`` / ``stop()``).
    """

    def __init__(self, find: Callable[[], dict[str, int]], interval: float = 0.1):
        super().__init__(daemon=True)
        self.find, self.interval = find, interval
        self.cpu_s: dict[str, float] = {}
        self.pids: dict[str, int] = {}
        self._halt = threading.Event()

    def sample(self) -> None:
        try:
            current = dict(self.find())
        # e.g. a dict changed size while the supervisor starts nodes
        except (
            OSError,
            RuntimeError,
        ):
            current = {}
        for name, pid in current.items():
            if self.pids.get(name) not in (None, pid):
                continue  # keep the first process seen under a name
            self.pids[name] = pid
        for name, pid in self.pids.items():
            value = cpu_seconds(pid)
            if value is not None:
                self.cpu_s[name] = value

    def run(self) -> None:
        while not self._halt.is_set():
            self.sample()
            self._halt.wait(self.interval)

    def stop(self) -> dict[str, float]:
        self._halt.set()
        if self.is_alive():
            self.join(timeout=5)
        return dict(self.cpu_s)

    def __enter__(self) -> CpuSampler:
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def per_sim_second(cpu_s: dict[str, float], simulated_s: float) -> dict[str, float]:
    """CPU seconds per simulated second, per name, rounded to 6 decimals."""
    if simulated_s <= 0:
        return {}
    return {name: round(value / simulated_s, 6) for name, value in sorted(cpu_s.items())}


def run_sampled(
    cmd: list[str], env: dict | None = None, timeout: float = 3600.0, interval: float = 0.1
) -> tuple[subprocess.CompletedProcess, dict[str, float], float]:
    """
    Run ``cmd`` capturing its output while sampling the CPU of its node children.

    ``cmd`` is e.g. ``wing-model mission ...``; its node children are found with
    :func:`node_children`. Return (completed process, node name -> CPU s, wall s).
    """
    with tempfile.TemporaryFile('w+') as out, tempfile.TemporaryFile('w+') as err:
        t0 = time.monotonic()
        proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=err, text=True)
        sampler = CpuSampler(lambda: node_children(proc.pid), interval)
        sampler.start()
        try:
            code = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            raise
        finally:
            cpu = sampler.stop()
        wall = time.monotonic() - t0
        out.seek(0)
        err.seek(0)
        return subprocess.CompletedProcess(cmd, code, out.read(), err.read()), cpu, wall
