# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
RawIntake: take every queued message of a node's raw subscriptions through one reused rcl wait set.

Observer nodes (recorder, rerun_bridge) receive thousands of messages per wall second at ``--speed
max``. rclpy's executor spends 0.2-0.7 ms per callback rebuilding a wait set over every
subscription, QoS event handler, timer, guard condition and parameter service (rclpy 9): for these
nodes that pass, not their own work, was most of their CPU. RawIntake waits on the subscriptions
alone, then takes each one's queue until empty in one pass (optionally after a short delay so that
a burst is taken at once).

The node's other subscriptions (the TimeSource's ``/clock``) are served in the same pass with their
callbacks, as the executor would; the executor stays in charge of timers and services (the caller
runs ``spin_once(timeout_sec=0)`` every so often).

:func:`take_queued` is the small form for a node that stays on its executor: its callback takes the
messages queued behind the one it was given and handles them in the same pass (the force
estimator's one physics call for several chunks).
"""

from __future__ import annotations

from collections.abc import Iterator
import time

from rclpy import _rclpy_pybind11 as _rclpy
from rclpy.node import Node
from rclpy.subscription import Subscription

Taken = tuple[str, tuple[bytes, dict]]  # (topic, (serialized message, message info))


def queued(sub: Subscription, limit: int) -> Iterator[tuple]:
    """
    Yield up to ``limit`` (message, message info) pairs already queued on ``sub``, oldest first.

    Never waits: it stops at the first empty take. The one take loop of this module: the callback
    helpers below and :meth:`RawIntake.take` drain through it.
    """
    handle, msg_type, raw = sub.handle, sub.msg_type, sub.raw
    for _ in range(limit):
        taken = handle.take_message(msg_type, raw)
        if taken is None:
            return
        yield taken


def take_queued(sub: Subscription, limit: int) -> list:
    """
    Take up to ``limit`` messages already queued on ``sub``, oldest first, without waiting.

    For a callback that handles what arrived behind its own message in the same pass (one physics
    call for several chunks). Both executors then find the queue empty for those messages and run
    no callback for them (the EventsExecutor's take returns None and is skipped).
    """
    return [message for message, _info in queued(sub, limit)]


def serve_callbacks(sub: Subscription, limit: int = 100) -> None:
    """Take the queued messages of ``sub`` and run its callback on each, as the executor would."""
    message_only = sub._callback_type is Subscription.CallbackType.MessageOnly
    for taken in queued(sub, limit):
        if message_only:
            sub.callback(taken[0])
        else:
            sub.callback(*taken)


class RawIntake:
    """
    The raw subscriptions of ``node`` registered with :meth:`add`, drained without the executor.

    Parameters
    ----------
    node
        the owning node (its other subscriptions are served by callback in each pass).
    depth
        most messages taken per subscription per pass (its history depth).
    batch_delay
        wall seconds to sleep after a wake-up before taking, so that the rest of a
        burst arrives first (fewer wake-ups, less CPU); 0 takes at once.

    """

    def __init__(self, node: Node, depth: int, batch_delay: float = 0.0):
        self.node = node
        self.depth = int(depth)
        self.batch_delay = float(batch_delay)
        self.subscriptions: dict[str, Subscription] = {}
        self._waitset = None
        self._handles: list = []
        self._by_pointer: dict = {}
        self._foreign: list[Subscription] = []

    def add(self, topic: str, subscription: Subscription) -> None:
        """Drain ``subscription`` (created with ``raw=True``) under the name ``topic``."""
        self.subscriptions[topic] = subscription
        self._waitset = None

    def take(self, names=None) -> list[Taken]:
        """
        Everything queued on the subscriptions ``names`` (default all), in order per topic.

        Then the node's other subscriptions are served.
        """
        batch: list[Taken] = []
        for name in self.subscriptions if names is None else names:
            batch += [(name, taken) for taken in queued(self.subscriptions[name], self.depth)]
        for sub in self._foreign:
            serve_callbacks(sub)
        return batch

    def _build_waitset(self) -> None:
        subs = list(self.node.subscriptions)
        mine = {id(sub): name for name, sub in self.subscriptions.items()}
        self._handles = [sub.handle for sub in subs]
        self._by_pointer = {sub.handle.pointer: mine.get(id(sub)) for sub in subs}
        self._foreign = [sub for sub in subs if id(sub) not in mine]
        self._waitset = _rclpy.WaitSet(len(subs), 0, 0, 0, 0, 0, self.node.context.handle)

    def wait_and_take(self, timeout_s: float) -> list[Taken]:
        """
        Block until a subscription has data (or ``timeout_s`` wall seconds).

        Then take what is queued (on every subscription after ``batch_delay``, else on the ready
        ones).
        """
        if self._waitset is None or len(self._handles) != sum(1 for _ in self.node.subscriptions):
            self._build_waitset()
        if not self._handles:
            time.sleep(timeout_s)
            return []
        ws = self._waitset
        ws.clear_entities()
        for handle in self._handles:
            ws.add_subscription(handle)
        ws.wait(int(max(0.0, timeout_s) * 1e9))
        ready = [self._by_pointer[p] for p in ws.get_ready_entities('subscription')]
        names = [name for name in ready if name is not None]
        if not names:
            for sub in self._foreign:
                serve_callbacks(sub)
            return []
        if self.batch_delay > 0.0:
            time.sleep(self.batch_delay)
            return self.take()
        return self.take(names)
