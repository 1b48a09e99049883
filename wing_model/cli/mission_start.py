"""Starting a mission only once its observers (recorder, Rerun bridge) see every chain topic.

The recorder subscribes to a topic only after it has seen its publisher, which can take seconds on a
loaded machine; starting the planner before that would leave the first chunks out of the bag (the
chain's transient-local history holds only the last 64).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

#: Topics every observer must have subscribed before the first chunk, so a bag or view is complete.
OBSERVED_TOPICS = ("/setpoints", "/estimated_torques", "/joint_power", "/odom", "/battery", "/mission_state")
START_TIMEOUT = 60.0  # s wall clock for the observers to subscribe


def observers(args) -> list[str]:
    """Node names that must see the whole run: the recorder and the Rerun bridge when asked for."""
    return [name for name, on in (("recorder", args.record is not None), ("rerun_bridge", args.rerun is not None))
            if on]


def setpoint_observers(args, recorder_files: list[Path]) -> list[str]:
    """The observers that subscribe to /setpoints (the recorder only if its selection records it)."""
    return [name for name in observers(args) if name != "recorder" or "/setpoints" in recorded_topics(recorder_files)]


def recorded_topics(files: list[Path]) -> set[str]:
    """The OBSERVED_TOPICS the recorder (``/recorder``) will record under the selection its parameter files
    give it (matched and merged as rcl does)."""
    import re

    from wing_model.bag.selection import topic_selected
    from wing_model.interfaces.parameter_files import parameters_for

    values = parameters_for(files, "/recorder")
    try:
        regex, exclude = (re.compile(values[k]) if values.get(k) else None for k in ("regex", "exclude"))
    except re.error:
        return set()  # the recorder itself refuses the pattern with a one-line error
    topics = {str(t) for t in values.get("topics") or [] if t}
    return {t for t in OBSERVED_TOPICS if topic_selected(t, topics, regex, exclude)}


class Starter:
    """Starts the planner (``~/start``) once every observer subscribed to the topics it must see."""

    def __init__(self, node, observers: dict[str, set[str]], planner: str = "mission_planner"):
        """``observers``: node name -> the topics it must have subscribed."""
        from std_srvs.srv import Trigger

        self.node, self.observers = node, observers
        self.client = node.create_client(Trigger, f"{planner}/start")
        self.request = Trigger.Request()
        self.deadline = time.monotonic() + START_TIMEOUT
        self.future = None
        self.started = not observers
        self.warned = False

    def _observers_ready(self) -> bool:
        for name, topics in self.observers.items():
            for topic in topics:
                if name not in {info.node_name for info in self.node.get_subscriptions_info_by_topic(topic)}:
                    return False
        return True

    def poll(self) -> None:
        if self.started:
            return
        if self.future is not None:
            if not self.future.done():
                return
            result = self.future.result()
            self.future = None
            if result is not None and result.success:
                self.started = True
                return
        ready = self._observers_ready()
        if not ready and time.monotonic() < self.deadline:
            return
        if not ready and not self.warned:
            self.warned = True
            print(f"wing-model mission: warning: {', '.join(self.observers)} not subscribed to every topic after "
                  f"{START_TIMEOUT:g} s; starting anyway (the bag/view may miss the first chunks)",
                  file=sys.stderr, flush=True)
        if self.client.service_is_ready():
            self.future = self.client.call_async(self.request)
