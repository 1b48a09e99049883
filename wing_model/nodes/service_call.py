# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A service request sent again while it stays unanswered.

A ROS 2 service can drop its answer: rmw_fastrtps waits about 0.1 s for the client's response
reader to match the server's response writer and then drops the response ("failed to send
response (timeout): client will not receive response"), and a request written before the
client's request writer matched the server's reader is lost the same way. The client's future
then never completes. Discovery of a new reader takes longer than that on a loaded machine, so a
graph's first calls (the mission planner reading the generator's ``ramp_time``, setting its gait,
``wing-model mission`` calling ``~/start``) hung about one run in thirty here.

:class:`RetriedCall` sends the request, and :meth:`RetriedCall.poll` (from a timer of the node)
withdraws an unanswered one after ``retry_s`` and sends it again, until ``timeout_s`` has passed.
Only for idempotent requests: a dropped answer means the server did act on the first one.
"""

from __future__ import annotations

from collections.abc import Callable
import time

#: Wall seconds without an answer before the request is sent again (discovery of the client's
#: response reader, the usual cause, completes well within this).
RETRY_S = 1.0
#: Wall seconds without an answer before the call gives up.
ANSWER_TIMEOUT_S = 30.0


class RetriedCall:
    """
    One idempotent request to ``client`` (an rclpy Client), sent again while unanswered.

    ``on_done(future)`` runs once, with the future of the request that was answered (or failed in
    transport: ``future.result()`` raises); ``on_timeout()`` runs instead after ``timeout_s``
    wall seconds without an answer. ``on_retry(attempt)`` (optional) runs before each resend.
    ``clock`` gives wall seconds (tests pass their own).
    """

    def __init__(
        self,
        client,
        request,
        on_done: Callable[[object], None],
        on_timeout: Callable[[], None],
        *,
        retry_s: float = RETRY_S,
        timeout_s: float = ANSWER_TIMEOUT_S,
        on_retry: Callable[[int], None] | None = None,
        clock: Callable[[], float] = time.monotonic,
    ):
        self._client = client
        self._request = request
        self._on_done = on_done
        self._on_timeout = on_timeout
        self._on_retry = on_retry
        self._retry_s = float(retry_s)
        self._timeout_s = float(timeout_s)
        self._clock = clock
        self.attempts = 0
        self.finished = False
        self._started = clock()
        self._future = None
        self._sent = self._started
        self._send()

    def _send(self) -> None:
        self.attempts += 1
        self._sent = self._clock()
        future = self._client.call_async(self._request)
        self._future = future
        future.add_done_callback(self._answered)

    def _answered(self, future) -> None:
        if self.finished or future is not self._future:  # a withdrawn request's late answer
            return
        self.finished = True
        self._on_done(future)

    def _withdraw(self) -> None:
        if self._future is not None and not self._future.done():
            self._client.remove_pending_request(self._future)
        self._future = None

    def poll(self) -> None:
        """Send the request again, or give up, when its time has come; call it from a timer."""
        if self.finished:
            return
        now = self._clock()
        if now - self._started >= self._timeout_s:
            self.cancel()
            self._on_timeout()
        elif now - self._sent >= self._retry_s:
            self._withdraw()
            if self._on_retry is not None:
                self._on_retry(self.attempts)
            self._send()

    def cancel(self) -> None:
        """Withdraw the request; neither callback runs afterwards."""
        self.finished = True
        self._withdraw()
