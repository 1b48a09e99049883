# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``recorder`` node: record topics of the graph into a rosbag2-layout MCAP bag.

Raw (serialized) subscriptions store every message exactly as received. Topics are discovered
periodically, so topics that appear later are recorded too; what a topic's publisher sent before
the recorder matched it is reported as a gap (:mod:`wing_model.bag.gaps`: in the log at once and at
the end, in ``metadata.yaml`` and so in ``bag info``). ``log_time`` is the receive time on the node
clock (``/clock`` when ``use_sim_time`` is true); ``publish_time`` is the DDS source timestamp when
the node runs on the system clock, and on simulated time the receive time minus the measured
transport latency (received - source timestamp, wall clock), because DDS only stamps wall time.

The node runs under :func:`wing_model.nodes.runner.run_node` with its own signal handling:
SIGINT/SIGTERM (or ``duration``) end the recording, then the recorder drains what is still in
flight (:meth:`Recorder.drain`) and closes the bag. A write failure (a full disk) stops the
recording at once: the bag is closed as far as the disk allows
    (:meth:`wing_model.bag.writer.BagWriter.close`), one ``error:`` line names the bag, the
free space and what the bag keeps, and the node exits 1 when it is stopped (``wing-model bag
record``: at once).

Run: ``python -m wing_model.nodes.recorder --ros-args -p output:=DIR [-p regex:=... -p
exclude:=...]``
"""

from __future__ import annotations

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import os  # noqa: I100 (after the ROS environment fix)
import re
import sys
import time

from rclpy.node import Node
from rclpy.parameter import Parameter
from wing_model.bag import mcap_compat
from wing_model.bag.gaps import cdr_stamp_ns, GapTracker
from wing_model.bag.msgdefs import starts_with_stamp
from wing_model.bag.qos import as_dict
from wing_model.bag.reader import message_class
from wing_model.bag.selection import topic_selected
from wing_model.bag.writer import BagWriteError, BagWriter
from wing_model.errors import ConfigError, UserError
from wing_model.interfaces.qos import from_attributes, reader_for
from wing_model.nodes import common, runner
from wing_model.nodes.common import qos_profile
from wing_model.nodes.intake import RawIntake
from wing_model.nodes.recorder_parameters import DEFAULTS, PARAMETERS

HOUSEKEEPING_S = 0.1  # wall seconds between parameter-service passes of the executor
#: After a stop, a topic is done draining once no publisher but the recorder's own is left, after
#: this many wall seconds without a message on it (longer than Fast DDS's default 3 s heartbeat
#: period: a sample lost on UDP, e.g. from another host, is repaired only at the writer's next
#: heartbeat) ...
DRAIN_QUIET_S = 3.5
#: ... or once its publishers went on sending for this long after the stop (a graph that runs
#: on) ...
DRAIN_RUNS_ON_S = 1.0
#: ... and the whole drain takes at most this long (a second SIGINT/SIGTERM ends it at once).
DRAIN_MAX_S = 5.0


def default_output(now: float | None = None) -> str:
    """Return the bag directory of a recorder started without ``output``, as rosbag2 names one."""
    return time.strftime('wing_model_%Y_%m_%d-%H_%M_%S', time.localtime(now))


class Recorder(Node):
    """
    Subscribe (raw) to the selected topics and write them to a bag; see module docstring.

    Parameters
    ----------
    parameter_overrides
        rclpy parameter overrides (``wing-model bag record``'s flags).
    duration
        record this many wall seconds, then stop as on SIGINT (None = until a signal).
    stop_on_write_error
        end :meth:`spin_with` at once after a write failure (``wing-model bag
        record``); otherwise the node stays up without subscriptions until it is stopped (a
        graph's recorder: the run goes on and ends with its report), then exits 1.

    """

    def __init__(
        self,
        parameter_overrides=None,
        duration: float | None = None,
        stop_on_write_error: bool = False,
    ):
        super().__init__('recorder', parameter_overrides=parameter_overrides or [])
        v = common.declare_all(self, PARAMETERS, DEFAULTS)
        self.add_on_set_parameters_callback(common.validating_callback(PARAMETERS))
        self.add_post_set_parameters_callback(self._apply)
        self._topics = {t for t in v['topics'] if t}
        self._regex = re.compile(v['regex']) if v['regex'] else None
        self._exclude = re.compile(v['exclude']) if v['exclude'] else None
        self._depth = v['max_cache']
        self._sim = self.get_parameter('use_sim_time').value
        self.duration = duration
        self.stop_on_write_error = stop_on_write_error
        try:
            self.writer = BagWriter(v['output'] or default_output(), compression=v['compression'])
        except UserError as exc:  # exists already, cannot be created, no room for the header
            raise ConfigError(f'recorder: {exc}') from None
        self.gaps = GapTracker(v['gap_factor'])
        self.exit_code = 0
        self.failed = False  # a write failed: the bag is closed, nothing more is recorded
        self._closed = False
        self._subs: dict[str, object] = {}
        self._skipped: set[str] = set()
        self._since_flush = 0
        self._last_taken: dict[
            str, float
        ] = {}  # topic -> wall (monotonic) s of its last taken message
        self._periods = {
            'flush_interval': v['flush_interval'],
            'discovery_period': v['discovery_period'],
        }
        self._clock_seen_ns = 0  # newest recorded /clock stamp (simulated time)
        self._cpu_at_first = (
            None  # process CPU seconds when the first batch was taken (start-up excluded)
        )
        self.intake = RawIntake(self, self._depth, v['batch_delay'])
        if not self.writer.fast:
            self.get_logger().warning(
                f"MCAP fast path off ({mcap_compat.PROBLEM}): the mcap library's own "
                'writer is used (slower, zstd level 3)'
            )
        self.discover()
        self.get_logger().info(f'recording into {self.writer.path}')

    def _apply(self, params: list[Parameter]) -> None:
        for p in params:
            if p.name in self._periods:
                self._periods[p.name] = float(p.value)
            elif p.name == 'batch_delay':
                self.intake.batch_delay = float(p.value)

    def wanted(self, topic: str) -> bool:
        """Apply the selection: exact list or regex (all when both are empty), minus exclusions."""
        return topic_selected(topic, self._topics, self._regex, self._exclude)

    def discover(self) -> None:
        """Subscribe to every newly visible topic that matches the selection."""
        if self.failed:
            return
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or topic in self._skipped or not self.wanted(topic):
                continue
            pubs = self.get_publishers_info_by_topic(topic)
            if not pubs:
                continue  # only subscribers so far: wait for a publisher to learn QoS
            type_name = types[0]
            try:
                msg_type = message_class(type_name)
            except UserError as exc:
                self.get_logger().warning(f'not recording {topic}: {exc}')
                self._skipped.add(topic)
                continue
            offered = [from_attributes(p.qos_profile) for p in pubs]
            qos = qos_profile(
                reader_for(offered, self._depth)
            )  # reliable / latched if every publisher is
            try:
                self.writer.add_topic(
                    topic, type_name, [as_dict(q) for q in offered], str(pubs[0].topic_type_hash)
                )
            except BagWriteError:
                self._on_write_error()
                return
            self.gaps.add_topic(topic, stamped=starts_with_stamp(type_name))
            self._subs[topic] = self.create_subscription(
                msg_type,
                topic,
                lambda data, info, t=topic: self._on_message(t, data, info),
                qos,
                raw=True,
            )
            self.intake.add(topic, self._subs[topic])
            self.get_logger().info(f'subscribed to {topic} [{type_name}]')

    def _on_message(self, topic: str, data: bytes, info: dict) -> None:
        """
        Executor callback (only reached through the housekeeping ``spin_once``).

        Store, then take all.
        """
        self._store(
            [(topic, (data, info))], max(self.get_clock().now().nanoseconds, self._clock_seen_ns)
        )
        self.take_all()

    def take_all(self) -> int:
        """Take every queued message and store it; return how many."""
        return self._store_batch(self.intake.take())

    def wait_and_take(self, timeout_s: float) -> int:
        """
        Wait up to ``timeout_s`` wall seconds for messages (:class:`RawIntake`), store them.

        How many.
        """
        return self._store_batch(self.intake.wait_and_take(timeout_s))

    def _store_batch(self, batch) -> int:
        """
        Store one taken batch with one ``log_time``.

        The messages are taken first; then the node's own subscriptions are served (the
        TimeSource's ``/clock``, which sets the node clock under ``use_sim_time``) and ``log_time``
        is read once for the batch, so it is not earlier than any message's arrival. On simulated
        time it is also not earlier than the newest recorded ``/clock`` (the TimeSource's reader is
        best effort, depth 1, and can miss one that the recorder's reliable reader got).
        """
        if not batch:
            return 0
        if self._cpu_at_first is None:
            self._cpu_at_first = time.process_time()
        log_ns = self.get_clock().now().nanoseconds
        if self._sim:
            for name, (data, _info) in batch:
                if name == '/clock':
                    self._clock_seen_ns = max(self._clock_seen_ns, cdr_stamp_ns(data) or 0)
            log_ns = max(log_ns, self._clock_seen_ns)
        self._store(batch, log_ns)
        return len(batch)

    def spin_with(self, executor, stop: list) -> None:
        """
        Record until ``stop``.

        (the list :func:`~wing_model.nodes.runner.run_node`'s signal handlers append to) is
        non-empty or ``duration`` has passed, then :meth:`drain`.

        Discovery and flushing run on wall-clock periods between waits; one
        ``executor.spin_once(0)`` per housekeeping tick (at most 0.1 s apart) serves the parameter
        services. After a write failure the loop only serves the services (or ends at once with
        ``stop_on_write_error``).
        """
        now = time.monotonic()
        deadline = None if self.duration is None else now + self.duration
        due = {
            'flush_interval': now + self._periods['flush_interval'],
            'discovery_period': now + self._periods['discovery_period'],
        }
        tick = now + HOUSEKEEPING_S
        while not stop and (deadline is None or now < deadline):
            if self.failed and self.stop_on_write_error:
                return
            self.wait_and_take(max(0.0, min(tick, *due.values()) - now))
            now = time.monotonic()
            if now >= due['discovery_period']:
                self.discover()
                due['discovery_period'] = now + self._periods['discovery_period']
            if now >= due['flush_interval']:
                self.flush()
                due['flush_interval'] = now + self._periods['flush_interval']
            if now >= tick:
                executor.spin_once(timeout_sec=0)
                self._log_notices()
                tick = now + HOUSEKEEPING_S
        self.drain(stop)

    def drain(self, stop: list) -> None:
        """
        Take what is still in flight after a stop, topic by topic, until each is done.

        No publisher but this node's own is left (a graph being stopped: its nodes exit), or
        nothing came on it for :data:`DRAIN_QUIET_S`, or its publishers went on sending for
        :data:`DRAIN_RUNS_ON_S` after the stop (a graph that runs on); at most :data:`DRAIN_MAX_S`
        in all, and a second signal ends it at once.
        """
        if self.failed:
            return
        start = time.monotonic()
        stop_wall_ns = time.time_ns()
        signals = len(stop)
        running_on: dict[
            str, float
        ] = {}  # topic -> when its first message sent after the stop was taken
        done: set[str] = set()
        check = start
        while True:
            batch = self.intake.wait_and_take(0.05)
            now = time.monotonic()
            for topic, (_data, info) in batch:
                if topic not in running_on and info.get('source_timestamp', 0) > stop_wall_ns:
                    running_on[topic] = now
            self._store_batch(batch)
            if self.failed or len(stop) > signals or now - start >= DRAIN_MAX_S:
                return
            if now >= check:
                for topic in self._subs:
                    if topic in done:
                        continue
                    quiet = now - max(start, self._last_taken.get(topic, 0.0)) >= DRAIN_QUIET_S
                    runs_on = now - running_on.get(topic, now) >= DRAIN_RUNS_ON_S
                    if quiet or runs_on or not self._foreign_publishers(topic):
                        done.add(topic)
                if done.issuperset(self._subs):
                    self.take_all()  # what arrived since the last pass
                    return
                check = now + HOUSEKEEPING_S

    def _foreign_publishers(self, topic: str) -> bool:
        """
        Whether ``topic`` still has a publisher other than this node's own.

        (its /rosout, /parameter_events).
        """
        me = (self.get_name(), self.get_namespace())
        return any(
            (p.node_name, p.node_namespace) != me for p in self.get_publishers_info_by_topic(topic)
        )

    def _store(self, batch, log_ns: int) -> None:
        """
        Write taken ``(topic, (data.

        Info))`` messages with one ``log_time`` and account their gaps.
        """
        if self.failed:
            return
        sim, on_message, last = self._sim, self.gaps.on_message, self._last_taken
        now = time.monotonic()
        entries = []
        for topic, (data, info) in batch:
            source, received = info.get('source_timestamp', 0), info.get('received_timestamp', 0)
            if sim:
                publish_ns = log_ns - max(0, received - source) if source and received else log_ns
            else:
                publish_ns = source or log_ns
            entries.append((topic, data, publish_ns))
            gid = info.get('publisher_gid') or {}
            on_message(topic, data, gid.get('data', b''), info.get('publication_sequence_number'))
            last[topic] = now
        try:
            self.writer.write_many(log_ns, entries)
        except BagWriteError:
            self._on_write_error()
            return
        self._since_flush += len(entries)

    def flush(self) -> None:
        if self._since_flush and not self.failed:
            try:
                self.writer.flush()
            except BagWriteError:
                self._on_write_error()
                return
            self._since_flush = 0

    def _log_notices(self) -> None:
        for line in self.gaps.pop_notices():
            self.get_logger().warning(line)

    def _on_write_error(self) -> None:
        """
        Tell whether a write failed (the disk is full).

        Stop recording, close the bag as far as the disk allows, say so in one ``error:`` line; no
        subscriptions from here on (the publishers are not held up).
        """
        if self.failed:
            return
        self.failed = True
        for sub in self._subs.values():
            self.destroy_subscription(sub)
        self._subs.clear()
        self.intake = RawIntake(self, self._depth, self.intake.batch_delay)
        self.close_bag()

    def close_bag(self) -> dict | None:
        """
        Close the bag (summary, index, metadata.yaml) and log per-topic counts and gaps.

        After a write failure also the one ``error:`` line (stderr, for the launchers) and exit
        code 1.
        """
        if self._closed:
            return None
        self._closed = True
        self._log_notices()
        report = self.gaps.report()
        error = info = None
        try:
            info = self.writer.close(self.gaps.custom_data())
        except BagWriteError as exc:
            error = str(exc)
        log = self.get_logger()
        for t in self.writer.topics.values():
            log.info(f'{t.name}: {t.count} messages; {report.get(t.name, "no gaps detected")}')
        cpu = time.process_time()
        log.info(
            f'closed {self.writer.path} ({self.writer.message_count} '
            f'messages, process cpu_s={cpu:.2f}, '
            'since the first message '
            f'{cpu - (self._cpu_at_first or cpu):.2f}, main thread '
            f'{time.thread_time():.2f})'
        )
        if error is not None:
            self.exit_code = 1
            print(f'error: recorder: {error}', file=sys.stderr, flush=True)
        return info

    def on_shutdown(self) -> None:
        """Close the bag (:func:`~wing_model.nodes.runner.run_node` calls it after spinning)."""
        self.close_bag()


def run(args=None, parameter_overrides=None, duration: float | None = None) -> int:
    """
    Run the recorder until SIGINT/SIGTERM (or ``duration`` wall seconds).

    return the exit code (0; 2 for a bad parameter or output, one ``error:`` line; 1 after a write
    failure: the recording stops at once).

    For ``wing-model bag record`` (in process): the signal handlers only set a flag, the recorder
    drains and closes its bag, and the previous handlers are restored.
    """
    return runner.run_node(
        lambda: Recorder(parameter_overrides, duration, stop_on_write_error=True),
        args,
        own_signals=True,
    )


def main(args=None) -> None:
    """
    Entry point of a graph's recorder.

    After a write failure it stays up until stopped, then exits 1.
    ``WING_MODEL_RECORDER_PROFILE=FILE`` writes a cProfile of the run to FILE (main-thread CPU
    time: the middleware's own threads are the process CPU minus that).
    """

    def node_run() -> int:
        return runner.run_node(Recorder, args, own_signals=True)

    profile_path = os.environ.get('WING_MODEL_RECORDER_PROFILE')
    if not profile_path:
        sys.exit(node_run())
    import cProfile

    profiler = cProfile.Profile(time.thread_time)  # CPU time: blocking waits cost nothing
    code = profiler.runcall(node_run)
    profiler.dump_stats(profile_path)
    sys.exit(code)


if __name__ == '__main__':
    main()
