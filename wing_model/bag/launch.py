# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Command line that starts the recorder node as its own process (for launchers and the CLI)."""

from __future__ import annotations

from pathlib import Path
import sys


def _list_param(values: list[str]) -> str:
    return '[' + ','.join(f"'{v}'" for v in values) + ']'


def recorder_command(
    output: str | Path,
    *,
    topics: list[str] | None = None,
    regex: str = '',
    exclude: str = '',
    flush_interval: float | None = None,
    discovery_period: float | None = None,
    use_sim_time: bool = False,
    python: str | None = None,
) -> list[str]:
    """
    Return the recorder's command line.

    ``[python, -m, wing_model.nodes.recorder, --ros-args, -p, output:=DIR, ...]``.

    Parameters
    ----------
    python
        the interpreter (default: this one).
    output
        bag directory to create.
    topics
        exact topic names to record; empty/None with no ``regex`` means all topics.
    regex
        record topics matching this Python regex (``re.search``).
    exclude
        never record topics matching this regex.
    flush_interval
        wall-clock seconds between chunk flushes (at most this much is lost on
        SIGKILL).
    discovery_period
        wall-clock seconds between topic discovery passes.
    use_sim_time
        stamp log_time with ``/clock`` instead of the system clock.

    """
    cmd = [python or sys.executable, '-m', 'wing_model.nodes.recorder', '--ros-args']
    cmd += ['-p', f'output:={Path(output)}']
    if topics:
        cmd += ['-p', f'topics:={_list_param(topics)}']
    if regex:
        cmd += ['-p', f'regex:={regex}']
    if exclude:
        cmd += ['-p', f'exclude:={exclude}']
    if flush_interval is not None:
        cmd += ['-p', f'flush_interval:={float(flush_interval)}']
    if discovery_period is not None:
        cmd += ['-p', f'discovery_period:={float(discovery_period)}']
    if use_sim_time:
        cmd += ['-p', 'use_sim_time:=true']
    return cmd
