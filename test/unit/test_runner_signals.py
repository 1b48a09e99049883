# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
run_node's signal wake-up (issue 15): a signal reaches the wakers from a thread at once.

Under the EventsExecutor the main thread waits in C++, where no Python signal handler runs; the
wake-up pipe is what stops an idle node's spin without waiting for its slice to end.
"""

from __future__ import annotations

import os
import signal
import threading

import pytest
from wing_model.nodes import runner


@pytest.fixture
def python_handlers():
    """No-op Python handlers for SIGUSR1 and SIGTERM: the C-level handler writes the wake-up fd."""
    calls: list[int] = []
    previous = {
        s: signal.signal(s, lambda signum, _frame: calls.append(signum))
        for s in (signal.SIGUSR1, signal.SIGTERM)
    }
    yield calls
    for s, handler in previous.items():
        signal.signal(s, handler)


def test_a_stop_signal_runs_the_wakers_on_the_wakeup_thread(python_handlers):
    woken = threading.Event()
    seen: list[str] = []

    def waker():
        seen.append(threading.current_thread().name)
        woken.set()

    undo = runner._wake_on_signals([waker])
    try:
        os.kill(os.getpid(), signal.SIGTERM)
        assert woken.wait(10), 'no waker ran'
    finally:
        undo()
    assert seen[0] == 'signal_wakeup', seen
    assert python_handlers == [signal.SIGTERM]  # the Python handler still ran


def test_undo_restores_the_wakeup_fd_and_wakes_nothing_more(python_handlers):
    woken = threading.Event()
    undo = runner._wake_on_signals([woken.set])
    undo()
    assert signal.set_wakeup_fd(-1) == -1  # the fd before: none
    watchers = [t for t in threading.enumerate() if t.name == 'signal_wakeup']
    for t in watchers:
        t.join(10)  # the pipe closed: the thread ends
    assert not any(t.is_alive() for t in watchers)
    os.kill(os.getpid(), signal.SIGTERM)
    assert not woken.is_set()


def test_another_python_handled_signal_wakes_nothing(python_handlers):
    woken = threading.Event()
    undo = runner._wake_on_signals([woken.set])
    try:
        os.kill(os.getpid(), signal.SIGUSR1)  # handled in Python, written to the pipe, not a stop
        assert not woken.wait(1.0), 'SIGUSR1 woke the spin'
        os.kill(os.getpid(), signal.SIGTERM)
        assert woken.wait(10), 'SIGTERM woke nothing'
    finally:
        undo()
    assert python_handlers == [signal.SIGUSR1, signal.SIGTERM]
