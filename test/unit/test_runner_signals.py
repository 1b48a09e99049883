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
def quiet_sigusr1():
    # a Python handler, so the C-level handler writes the wake-up fd
    previous = signal.signal(signal.SIGUSR1, lambda *_: None)
    yield signal.SIGUSR1
    signal.signal(signal.SIGUSR1, previous)


def test_a_signal_runs_the_wakers_on_the_wakeup_thread(quiet_sigusr1):
    woken = threading.Event()
    seen: list[str] = []

    def waker():
        seen.append(threading.current_thread().name)
        woken.set()

    undo = runner._wake_on_signals([waker])
    try:
        os.kill(os.getpid(), quiet_sigusr1)
        assert woken.wait(10), 'no waker ran'
    finally:
        undo()
    assert seen[0] == 'signal_wakeup', seen


def test_undo_restores_the_wakeup_fd_and_wakes_nothing_more(quiet_sigusr1):
    woken = threading.Event()
    undo = runner._wake_on_signals([woken.set])
    undo()
    assert signal.set_wakeup_fd(-1) == -1  # the fd before: none
    watchers = [t for t in threading.enumerate() if t.name == 'signal_wakeup']
    for t in watchers:
        t.join(10)  # the pipe closed: the thread ends
    assert not any(t.is_alive() for t in watchers)
    os.kill(os.getpid(), quiet_sigusr1)
    assert not woken.is_set()
