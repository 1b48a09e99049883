# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
MissionClient: follow and command a running mission graph.

In the spirit of nav2's ``BasicNavigator``.

=====================================  =========================================================
nav2 ``BasicNavigator``                :class:`MissionClient`
=====================================  =========================================================
``waitUntilNav2Active()``              :meth:`~MissionClient.wait_until_ready`
``goToPose(pose)``                     :meth:`~MissionClient.start` (the planner runs its own
mission),
                                       :meth:`~MissionClient.start_when_ready` (non-blocking)
``getFeedback()``                      :meth:`~MissionClient.progress` (latest ``mission_state``)
``isTaskComplete()``                   :meth:`~MissionClient.is_complete` (a report arrived)
``cancelTask()``                       :meth:`~MissionClient.abort`
``getResult()``                        :meth:`~MissionClient.result` (the ``mission_report`` JSON)
``lifecycleShutdown()``/``destroyNode``  :meth:`~MissionClient.shutdown`
=====================================  =========================================================

The client is a small rclpy node in its own context, spun by its own thread, so the caller's thread
stays free (``wing-model mission`` supervises the node processes there). It subscribes to the
planner's latched ``mission_state`` and ``mission_report`` and calls its ``~/start`` / ``~/abort``
(std_srvs/Trigger); the interfaces are docs/mission_planner.md's. rclpy is imported when a client
is made, so importing this module (and :mod:`wing_model.mission`) needs no ROS.

With a ``run_id`` (``wing-model mission`` makes one per run and gives it to its planner, which
echoes it in every ``mission_state`` and ``mission_report``) the client acts only on its own run: a
state or report without that id (another graph on the same domain, or a previous run's latched
report) is counted in :attr:`MissionClient.foreign` and otherwise ignored, and an answer of
``~/start`` counts as the start of the run only if it names the id (or the run's own state has left
IDLE).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
import json
import math
import threading
import time

#: Wall-clock seconds :meth:`MissionClient.start_when_ready` waits for the observers before
#: starting anyway.
START_TIMEOUT = 60.0
POLL = 0.05  # s between checks of a condition


@dataclass(frozen=True)
class Answer:
    """The planner's answer to ``~/start`` or ``~/abort``."""

    success: bool
    message: str


class MissionClient:
    """
    Client of the ``mission_planner`` of a running graph (module docstring).

    namespace: the graph's namespace. domain_id: ROS domain (default: ``ROS_DOMAIN_ID``). planner:
    the planner's node name. subscribers: ``{node: topics}`` that must each have a subscription of
    that node (the recorder and the Rerun bridge, before the first chunk) for the graph to be
    ready; services: further services (``<node>/<service>``, relative) that must be up. run_id: act
    only on the states and reports of the run with this id (module docstring; None: on any).
    """

    def __init__(
        self,
        namespace: str = '',
        *,
        domain_id: int | None = None,
        planner: str = 'mission_planner',
        subscribers: Mapping[str, Iterable[str]] | None = None,
        services: Iterable[str] = (),
        node_name: str = 'mission_client',
        run_id: str | None = None,
    ):
        import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

        # isort: split

        from diagnostic_msgs.msg import DiagnosticArray
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions
        from std_msgs.msg import String
        from std_srvs.srv import Trigger
        from wing_model.nodes.mission_planner import (
            LATCHED_QOS,
        )  # the planner's own profile (latched)

        self._trigger = Trigger
        self.run_id = run_id
        #: states and reports ignored because they carry another run's id, or none (``run_id`` set)
        self.foreign = 0
        self.subscribers = {name: set(topics) for name, topics in (subscribers or {}).items()}
        self._state: dict[str, str] = {}
        #: every report received (the planner publishes one, at COMPLETE or ABORTED)
        self.reports: list[dict] = []
        #: the reason given to the last :meth:`abort` (the planner's own reason names ``~/abort``)
        self.abort_reason: str | None = None
        self._auto: dict | None = None
        self._closed = False
        self.context = Context()
        # no signal handlers: the caller (the supervisor) owns SIGINT/SIGTERM
        rclpy.init(
            args=[],
            context=self.context,
            domain_id=domain_id,
            signal_handler_options=SignalHandlerOptions.NO,
        )
        self.node = rclpy.create_node(node_name, namespace=namespace or None, context=self.context)
        self.node.create_subscription(
            DiagnosticArray, 'mission_state', self._on_state, LATCHED_QOS
        )
        self.node.create_subscription(String, 'mission_report', self._on_report, LATCHED_QOS)
        self._start = self.node.create_client(Trigger, f'{planner}/start')
        self._abort = self.node.create_client(Trigger, f'{planner}/abort')
        self._service_names = list(services)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name='mission_client', daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ executor thread
    def _spin(self) -> None:
        from rclpy.executors import ExternalShutdownException

        try:
            self._executor.spin()
        except ExternalShutdownException:
            pass

    def _own(self, run_id) -> bool:
        if self.run_id is None or run_id == self.run_id:
            return True
        self.foreign += 1
        return False

    def _on_state(self, msg) -> None:
        if msg.status:
            state = {kv.key: kv.value for kv in msg.status[0].values}
            if self._own(state.get('run_id')):
                self._state = state

    def _on_report(self, msg) -> None:
        try:
            report = json.loads(msg.data)
        except ValueError:
            report = None
        if isinstance(report, dict) and self._own(report.get('run_id')):
            self.reports.append(report)
        elif not isinstance(report, dict):
            self.foreign += 1

    # ------------------------------------------------------------------ readiness
    def subscribed(self) -> bool:
        """Every node of ``subscribers`` has subscribed to each of its topics."""
        for name, topics in self.subscribers.items():
            for t in topics:
                if name not in {
                    info.node_name for info in self.node.get_subscriptions_info_by_topic(t)
                }:
                    return False
        return True

    def _services_up(self) -> bool:
        if not (self._start.service_is_ready() and self._abort.service_is_ready()):
            return False
        if not self._service_names:
            return True
        ns = self.node.get_namespace().rstrip('/')
        offered = {name for name, _types in self.node.get_service_names_and_types()}
        return all(
            (n if n.startswith('/') else f'{ns}/{n}') in offered for n in self._service_names
        )

    def wait_until_ready(self, timeout: float = START_TIMEOUT) -> bool:
        """
        Until the planner has published its state.

        Its ``~/start`` and ``~/abort`` and the ``services`` are up and the ``subscribers``
        subscribed; False after ``timeout`` s.
        """
        return self.wait_for(
            lambda: bool(self._state) and self._services_up() and self.subscribed(), timeout
        )

    # ------------------------------------------------------------------ commands
    def _call(self, client, what: str, timeout: float) -> Answer:
        deadline = time.monotonic() + timeout
        # a request before discovery is lost
        if not self.wait_for(client.service_is_ready, timeout):
            raise TimeoutError(f'{what}: service not available after {timeout:g} s')
        future = client.call_async(self._trigger.Request())
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(max(deadline - time.monotonic(), 0.01)):
            client.remove_pending_request(future)
            raise TimeoutError(f'{what}: no answer within {timeout:g} s')
        response = future.result()
        return Answer(bool(response.success), str(response.message))

    def start(self, timeout: float = 20.0) -> Answer:
        """
        Call ``~/start`` once.

        The planner refuses unless IDLE and the generator's parameter service is up
        (``Answer.success`` False, ``message`` says why). TimeoutError without an answer.
        """
        return self._call(self._start, 'mission_planner/start', timeout)

    def start_when_ready(
        self, timeout: float = START_TIMEOUT, on_timeout: Callable[[list[str]], None] | None = None
    ) -> None:
        """
        Start without blocking.

        The client's own thread calls ``~/start`` once the ``subscribers`` have subscribed, or
        after ``timeout`` s anyway (``on_timeout(names)`` first), until the planner accepts or has
        left IDLE. :attr:`started` tells.
        """
        self._auto = {
            'deadline': time.monotonic() + timeout,
            'call': None,
            'answer': None,
            'warned': False,
            'started': False,
            'on_timeout': on_timeout,
        }
        self._auto['timer'] = self.node.create_timer(POLL, self._auto_start)

    @property
    def started(self) -> bool:
        """:meth:`start_when_ready` got the planner's acceptance."""
        return bool(self._auto and self._auto['started'])

    def _auto_start(self) -> None:
        from wing_model.nodes.service_call import RetriedCall

        auto = self._auto
        if auto is None or auto['started']:
            return
        if auto['call'] is not None:
            auto['call'].poll()  # an answer the planner dropped is asked for again
            if not auto['call'].finished:
                return
            result, auto['call'] = auto['answer'].result(), None
            if (
                result is not None
                and result.success
                and (self.run_id is None or self.run_id in result.message)
            ):
                auto['started'] = True
                auto['timer'].cancel()
                return
        if self._state.get('state', 'IDLE') != 'IDLE':  # started or finished otherwise
            auto['timer'].cancel()
            return
        ready = self.subscribed()
        if not ready and time.monotonic() < auto['deadline']:
            return
        if not ready and not auto['warned']:
            auto['warned'] = True
            if auto['on_timeout'] is not None:
                auto['on_timeout'](list(self.subscribers))
        if self._start.service_is_ready():
            # asked until the planner answers or leaves IDLE (then the timer stops): no timeout
            auto['call'] = RetriedCall(
                self._start,
                self._trigger.Request(),
                lambda future: auto.__setitem__('answer', future),
                lambda: None,
                timeout_s=math.inf,
            )

    def abort(self, reason: str = '', timeout: float = 20.0) -> Answer:
        """
        Call ``~/abort``: the planner stops issuing chunks.

        Commands the safe hold gait and reports ABORTED with the reason ``abort requested on
        ~/abort`` (std_srvs/Trigger carries no text: ``reason`` is logged here and kept in
        :attr:`abort_reason`). Refused once the mission is finished.
        """
        self.abort_reason = reason
        if reason:
            self.node.get_logger().info(f'abort requested: {reason}')
        return self._call(self._abort, 'mission_planner/abort', timeout)

    # ------------------------------------------------------------------ state
    def progress(self) -> dict[str, str]:
        """
        Return the latest ``mission_state`` key/values (``state``, ``phase``, ``progress``, ...).

        ...); empty before the first.
        """
        return dict(self._state)

    def is_complete(self) -> bool:
        """Tell whether the mission has ended (COMPLETE or ABORTED): its report arrived."""
        return bool(self.reports)

    def result(self) -> dict | None:
        """
        Return the report (``mission_report`` JSON: ``state``, ``aborted``, ``phases``, ...).

        None before the end.
        """
        return self.reports[-1] if self.reports else None

    def wait_for(self, condition: Callable[[], bool], timeout: float, poll: float = 0.01) -> bool:
        """
        Poll ``condition`` (the client's thread keeps spinning) until true.

        False after ``timeout`` s.
        """
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                return True
            time.sleep(poll)
        return bool(condition())

    def wait_until_complete(self, timeout: float) -> dict | None:
        """Return the report once the mission ended, None after ``timeout`` s."""
        self.wait_for(self.is_complete, timeout, POLL)
        return self.result()

    # ------------------------------------------------------------------ life cycle
    def shutdown(self) -> None:
        """Stop the thread, destroy the node, shut the context down (idempotent)."""
        if self._closed:
            return
        self._closed = True
        self._executor.shutdown(timeout_sec=1.0)
        # the spin thread must be out of rcl before the node and context go: destroying them under
        # a running wait aborts the process ("terminate called without an active exception")
        self._thread.join(timeout=10.0)
        self.node.destroy_node()
        if self.context.ok():
            self.context.shutdown()

    def __enter__(self) -> MissionClient:
        return self

    def __exit__(self, *_exc) -> None:
        self.shutdown()
