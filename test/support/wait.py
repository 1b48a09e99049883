# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The one wait loop for conditions outside ROS (a file appears, a process ends, a port frees).

ROS conditions are waited for with :meth:`support.probe.Probe.spin_until`, which spins while it
waits.
"""

from __future__ import annotations

from collections.abc import Callable
import time


def wait(
    condition: Callable[[], object], timeout: float, what: str, proc=None, poll: float = 0.05
):
    """
    Poll ``condition`` until it returns something truthy, and return that.

    Raise an AssertionError naming ``what`` after ``timeout`` wall seconds, or at once if the
    process ``proc`` (a Popen) exits first.
    """
    deadline = time.monotonic() + timeout
    while not (result := condition()):
        if proc is not None:
            assert proc.poll() is None, f'exited early ({proc.returncode}) waiting for {what}'
        assert time.monotonic() < deadline, f'no {what} within {timeout} s'
        time.sleep(poll)
    return result


def reap(*procs) -> None:
    """
    Kill and wait for every process in ``procs`` (Popen or None) that still runs.

    For a test's ``finally``.
    """
    for proc in procs:
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()


def wait_for_log(path, pattern: str, proc, timeout: float = 60.0):
    """
    Poll the log file ``path`` until the regex ``pattern`` matches; return the first match.

    ``path`` is a process's log, as text. Raise an AssertionError with the log if ``proc`` ends
    first or after ``timeout`` wall seconds.
    """
    import re

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        match = re.search(pattern, path.read_text(errors='replace'))
        if match:
            return match
        assert proc.poll() is None, f'ended early:\n{path.read_text()}'
        time.sleep(0.05)  # polling a log file for a condition (not a fixed wait)
    raise AssertionError(f'no {pattern!r} within {timeout} s:\n{path.read_text()}')


def interrupt(proc, timeout: float = 60.0) -> None:
    """SIGINT ``proc`` if it still runs and wait for it; kill it after ``timeout`` wall seconds."""
    import signal
    import subprocess

    if proc is None or proc.poll() is not None:
        return
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
