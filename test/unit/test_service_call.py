# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""RetriedCall: a request whose answer was dropped is withdrawn and sent again, then given up."""

from __future__ import annotations

from rclpy.task import Future
from wing_model.nodes.service_call import RetriedCall


class FakeClient:
    """An rclpy Client's call_async/remove_pending_request, keeping every request's future."""

    def __init__(self):
        self.futures: list[Future] = []
        self.removed: list[Future] = []

    def call_async(self, request) -> Future:
        future = Future()
        future.request = request
        self.futures.append(future)
        return future

    def remove_pending_request(self, future: Future) -> None:
        self.removed.append(future)


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def make(client, clock, **kw):
    done, timeouts, retries = [], [], []
    call = RetriedCall(
        client,
        'req',
        done.append,
        lambda: timeouts.append(clock.now),
        retry_s=1.0,
        timeout_s=5.0,
        on_retry=retries.append,
        clock=clock,
        **kw,
    )
    return call, done, timeouts, retries


def test_an_answered_request_is_sent_once_and_reported_once():
    client, clock = FakeClient(), Clock()
    call, done, timeouts, retries = make(client, clock)
    assert len(client.futures) == 1 and client.futures[0].request == 'req'
    client.futures[0].set_result('answer')
    assert call.finished and done == [client.futures[0]] and done[0].result() == 'answer'
    clock.now += 10.0
    call.poll()
    assert len(client.futures) == 1 and timeouts == [] and retries == [] and client.removed == []


def test_an_unanswered_request_is_withdrawn_and_sent_again_after_retry_s():
    client, clock = FakeClient(), Clock()
    call, done, timeouts, retries = make(client, clock)
    clock.now += 0.99
    call.poll()
    assert len(client.futures) == 1  # not yet
    clock.now += 0.01
    call.poll()
    assert len(client.futures) == 2 and client.removed == [client.futures[0]]
    assert retries == [1] and call.attempts == 2 and not call.finished
    # the first request's late answer (the client would drop it) is not taken for the second's
    client.futures[0].set_result('late')
    assert done == [] and not call.finished
    client.futures[1].set_result('answer')
    assert done == [client.futures[1]] and call.finished and timeouts == []
    clock.now += 1.0
    call.poll()
    assert len(client.futures) == 2  # nothing after the answer


def test_the_call_gives_up_after_timeout_s_and_ignores_a_later_answer():
    client, clock = FakeClient(), Clock()
    call, done, timeouts, retries = make(client, clock)
    for _ in range(4):
        clock.now += 1.0
        call.poll()
    assert len(client.futures) == 5 and retries == [1, 2, 3, 4]
    clock.now += 1.0
    call.poll()
    assert timeouts == [105.0] and call.finished and len(client.futures) == 5
    assert client.removed == client.futures  # the last pending one withdrawn too
    client.futures[-1].set_result('too late')
    call.poll()
    assert done == [] and timeouts == [105.0]


def test_cancel_withdraws_the_request_and_silences_both_callbacks():
    client, clock = FakeClient(), Clock()
    call, done, timeouts, _retries = make(client, clock)
    call.cancel()
    assert client.removed == [client.futures[0]]
    client.futures[0].set_result('answer')
    clock.now += 100.0
    call.poll()
    assert done == [] and timeouts == [] and len(client.futures) == 1
