# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The mission planner's calls to the kinematics generator's parameter services.

Reading ``ramp_time`` at the start, setting the gait before a chunk that changes it, and the safe
hold after an abort: each a :class:`wing_model.nodes.service_call.RetriedCall` (a dropped answer
is asked for again; all three requests are idempotent), polled by the planner's tick.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.node import Node
from rclpy.parameter import Parameter
from wing_model.nodes.service_call import ANSWER_TIMEOUT_S, RetriedCall, RETRY_S


class GeneratorLink:
    """The planner ``node``'s clients of ``generator``'s get/set_parameters services."""

    def __init__(self, node: Node, generator: str):
        self._node = node
        self._set = node.create_client(SetParameters, f'{generator}/set_parameters')
        self._get = node.create_client(GetParameters, f'{generator}/get_parameters')
        self._calls: list[RetriedCall] = []

    def ready(self) -> bool:
        """Both services are discovered."""
        return self._set.service_is_ready() and self._get.service_is_ready()

    def poll(self) -> None:
        """Resend or give up unanswered requests (from the planner's timer)."""
        for call in list(self._calls):
            call.poll()
        self._calls = [call for call in self._calls if not call.finished]

    def read_ramp_time(
        self, on_value: Callable[[float], None], on_failure: Callable[[str], None]
    ) -> None:
        """Ask for the generator's ``ramp_time`` (s); ``on_failure(reason)`` if that fails."""
        what = "reading the generator's ramp_time failed"

        def done(future) -> None:
            try:
                value = float(future.result().values[0].double_value)
            except Exception as exc:  # noqa: BLE001 - transport failure or no such parameter
                on_failure(f'{what}: {exc!r}')
                return
            on_value(value)

        self._call(self._get, GetParameters.Request(names=['ramp_time']), done, on_failure, what)

    def set_gait(
        self,
        values: Mapping[str, float],
        on_set: Callable[[list[str]], None],
        on_failure: Callable[[str], None],
    ) -> None:
        """Set the gait parameters; ``on_set(refusals)`` (the generator's reasons, [] if none)."""
        what = "setting the generator's gait failed"

        def done(future) -> None:
            try:
                results = future.result().results
            except Exception as exc:  # noqa: BLE001 - the service call failed in transport
                on_failure(f'{what}: {exc}')
                return
            on_set([r.reason for r in results if not r.successful])

        self._call(self._set, _set_request(values), done, on_failure, what)

    def hold(self, values: Mapping[str, float]) -> None:
        """Set the safe hold gait, if the service is up; a failure is only logged."""
        if not self._set.service_is_ready():
            return

        def failed(reason: str) -> None:
            self._node.get_logger().error(reason)

        self._call(
            self._set, _set_request(values), lambda _future: None, failed, 'the safe hold failed'
        )

    def _call(self, client, request, done, on_failure, what: str) -> None:
        service = client.srv_name

        def retry(attempt: int) -> None:
            self._node.get_logger().warning(
                f'no answer from {service} within {RETRY_S:g} s (attempt {attempt}): asking again'
            )

        self._calls.append(
            RetriedCall(
                client,
                request,
                done,
                lambda: on_failure(f'{what}: no answer from {service} in {ANSWER_TIMEOUT_S:g} s'),
                on_retry=retry,
            )
        )


def _set_request(values: Mapping[str, float]) -> SetParameters.Request:
    request = SetParameters.Request()
    request.parameters = [
        Parameter(name, value=float(value)).to_parameter_msg() for name, value in values.items()
    ]
    return request
