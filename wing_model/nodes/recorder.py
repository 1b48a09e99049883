"""``recorder`` node: record topics of the graph into a rosbag2-layout MCAP bag.

Raw (serialized) subscriptions store every message exactly as received. Topics are discovered
periodically, so topics that appear later are recorded too. ``log_time`` is the receive time on the
node clock (``/clock`` when ``use_sim_time`` is true); ``publish_time`` is the DDS source timestamp
when the node runs on the system clock, and on simulated time the receive time minus the measured
transport latency (received - source timestamp, wall clock), because DDS only stamps wall time.

Run: ``python -m wing_model.nodes.recorder --ros-args -p output:=DIR [-p regex:=... -p exclude:=...]``
"""

from __future__ import annotations

import os
import re
import signal
import sys
import time

from wing_model.ros_env import ensure_ros_environment

ensure_ros_environment()

import rclpy  # noqa: E402
from rcl_interfaces.msg import (  # noqa: E402
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterType,
    SetParametersResult,
)
from rclpy.exceptions import ParameterException  # noqa: E402
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.signals import SignalHandlerOptions  # noqa: E402

from wing_model.bag.gaps import GapTracker, cdr_stamp_ns  # noqa: E402
from wing_model.bag.msgdefs import starts_with_stamp  # noqa: E402
from wing_model.bag.qos import as_dict  # noqa: E402
from wing_model.bag.reader import message_class  # noqa: E402
from wing_model.bag.selection import topic_selected  # noqa: E402
from wing_model.bag.writer import BagWriter  # noqa: E402
from wing_model.errors import UserError  # noqa: E402
from wing_model.interfaces.qos import from_attributes, reader_for  # noqa: E402
from wing_model.nodes.common import qos_profile  # noqa: E402
from wing_model.nodes.intake import RawIntake  # noqa: E402
from wing_model.nodes.shutdown import ShutdownGuard  # noqa: E402

HOUSEKEEPING_S = 0.1  # wall seconds between parameter-service passes of the executor


def _compile(name: str, pattern: str) -> re.Pattern | None:
    if not pattern:
        return None
    try:
        return re.compile(pattern)
    except re.error as exc:
        raise UserError(f"parameter {name}={pattern!r}: not a valid regular expression ({exc})") from None


class Recorder(Node):
    """Subscribe (raw) to the selected topics and write them to a bag; see module docstring."""

    def __init__(self, **kwargs):
        super().__init__("recorder", **kwargs)
        d = self.declare_parameter
        d("output", "", ParameterDescriptor(description="Bag directory to create (must not exist).", read_only=True))
        d(
            "topics",
            [""],
            ParameterDescriptor(
                type=ParameterType.PARAMETER_STRING_ARRAY,
                description="Exact topic names to record; empty with empty regex = all topics.",
                read_only=True,
            ),
        )
        d("regex", "", ParameterDescriptor(description="Record topics matching this regex (re.search).", read_only=True))
        d("exclude", "", ParameterDescriptor(description="Never record topics matching this regex.", read_only=True))
        d(
            "flush_interval",
            0.5,
            ParameterDescriptor(
                description="Wall seconds between chunk flushes: at most this much is lost on SIGKILL.",
                floating_point_range=[FloatingPointRange(from_value=0.01, to_value=60.0)],
            ),
        )
        d(
            "discovery_period",
            0.2,
            ParameterDescriptor(
                description="Wall seconds between topic discovery passes.",
                floating_point_range=[FloatingPointRange(from_value=0.02, to_value=60.0)],
            ),
        )
        d(
            "batch_delay",
            0.1,
            ParameterDescriptor(
                description="Wall seconds to let messages queue after a wake-up before taking them all "
                "(fewer wake-ups: less CPU; must stay well below max_cache messages per topic).",
                floating_point_range=[FloatingPointRange(from_value=0.0, to_value=1.0)],
            ),
        )
        d(
            "compression",
            "zstd",
            ParameterDescriptor(
                description="MCAP chunk compression: 'zstd' (level 1) or 'none' (on a mission: about 8 % less "
                "recorder CPU, 7x larger files).",
                read_only=True,
            ),
        )
        d(
            "max_cache",
            1000,
            ParameterDescriptor(
                description="Subscription history depth (messages buffered per topic before the recorder takes them).",
                integer_range=[IntegerRange(from_value=1, to_value=100000, step=1)],
                read_only=True,
            ),
        )
        d(
            "gap_factor",
            5.0,
            ParameterDescriptor(
                description="A header-stamp step larger than this many median periods counts as a gap.",
                floating_point_range=[FloatingPointRange(from_value=1.5, to_value=1000.0)],
                read_only=True,
            ),
        )
        gp = self.get_parameter
        output = gp("output").value
        if not output:
            raise UserError("parameter output='': give the bag directory to create, e.g. -p output:=runs/bag1")
        self._topics = {t for t in gp("topics").value if t}
        self._regex = _compile("regex", gp("regex").value)
        self._exclude = _compile("exclude", gp("exclude").value)
        self._depth = gp("max_cache").value
        self._sim = gp("use_sim_time").value
        compression = gp("compression").value
        if compression not in ("zstd", "none"):
            raise UserError(f"parameter compression={compression!r}: allowed are 'zstd' and 'none'")
        self.writer = BagWriter(output, compression=compression)
        self.gaps = GapTracker(gp("gap_factor").value)
        self._subs: dict[str, object] = {}
        self._skipped: set[str] = set()
        self._since_flush = 0
        self._periods = {"flush_interval": gp("flush_interval").value, "discovery_period": gp("discovery_period").value}
        self._clock_seen_ns = 0  # newest recorded /clock stamp (simulated time)
        self._cpu_at_first = None  # process CPU seconds when the first batch was taken (start-up excluded)
        self.intake = RawIntake(self, self._depth, gp("batch_delay").value)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.discover()
        self.get_logger().info(f"recording into {self.writer.path}")

    def _on_set_parameters(self, params) -> SetParametersResult:
        for p in params:
            if p.name in ("flush_interval", "discovery_period") and not (0.0 < float(p.value) <= 60.0):
                return SetParametersResult(successful=False, reason=f"{p.name}={p.value}: allowed is (0, 60] s")
        for p in params:
            if p.name == "batch_delay" and not (0.0 <= float(p.value) <= 1.0):
                return SetParametersResult(successful=False, reason=f"batch_delay={p.value}: allowed is [0, 1] s")
        for p in params:
            if p.name in self._periods:
                self._periods[p.name] = float(p.value)
            elif p.name == "batch_delay":
                self.intake.batch_delay = float(p.value)
        return SetParametersResult(successful=True)

    def wanted(self, topic: str) -> bool:
        """Selection rule: exact list or regex (all topics when both empty), minus exclusions."""
        return topic_selected(topic, self._topics, self._regex, self._exclude)

    def discover(self) -> None:
        """Subscribe to every newly visible topic that matches the selection."""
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
                self.get_logger().warning(f"not recording {topic}: {exc}")
                self._skipped.add(topic)
                continue
            offered = [from_attributes(p.qos_profile) for p in pubs]
            qos = qos_profile(reader_for(offered, self._depth))  # reliable / latched if every publisher is
            self.writer.add_topic(topic, type_name, [as_dict(q) for q in offered], str(pubs[0].topic_type_hash))
            self.gaps.add_topic(topic, stamped=starts_with_stamp(type_name))
            self._subs[topic] = self.create_subscription(
                msg_type, topic, lambda data, info, t=topic: self._on_message(t, data, info), qos, raw=True
            )
            self.intake.add(topic, self._subs[topic])
            self.get_logger().info(f"subscribed to {topic} [{type_name}]")

    def _on_message(self, topic: str, data: bytes, info: dict) -> None:
        """Executor callback (only reached through the housekeeping ``spin_once``): store, then take all."""
        self._store([(topic, (data, info))], max(self.get_clock().now().nanoseconds, self._clock_seen_ns))
        self.take_all()

    def take_all(self) -> int:
        """Take every queued message and store it; return how many."""
        return self._store_batch(self.intake.take())

    def wait_and_take(self, timeout_s: float) -> int:
        """Wait up to ``timeout_s`` wall seconds for messages (:class:`RawIntake`), store them; how many."""
        return self._store_batch(self.intake.wait_and_take(timeout_s))

    def _store_batch(self, batch) -> int:
        """Store one taken batch with one ``log_time``.

        The messages are taken first; then the node's own subscriptions are served (the TimeSource's
        ``/clock``, which sets the node clock under ``use_sim_time``) and ``log_time`` is read once for
        the batch, so it is not earlier than any message's arrival. On simulated time it is also not
        earlier than the newest recorded ``/clock`` (the TimeSource's reader is best effort, depth 1,
        and can miss one that the recorder's reliable reader got).
        """
        if not batch:
            return 0
        if self._cpu_at_first is None:
            self._cpu_at_first = time.process_time()
        log_ns = self.get_clock().now().nanoseconds
        if self._sim:
            for name, (data, _info) in batch:
                if name == "/clock":
                    self._clock_seen_ns = max(self._clock_seen_ns, cdr_stamp_ns(data) or 0)
            log_ns = max(log_ns, self._clock_seen_ns)
        self._store(batch, log_ns)
        return len(batch)

    def spin(self, executor, stop, deadline: float | None = None) -> None:
        """Record until ``stop`` (a list that signal handlers append to) is non-empty or ``deadline``.

        Discovery and flushing run on wall-clock periods between waits; one ``executor.spin_once(0)``
        per housekeeping tick (at most 0.1 s apart) serves the parameter services.
        """
        now = time.monotonic()
        due = {"flush_interval": now + self._periods["flush_interval"],
               "discovery_period": now + self._periods["discovery_period"]}
        tick = now + HOUSEKEEPING_S
        while not stop and (deadline is None or now < deadline):
            self.wait_and_take(max(0.0, min(tick, *due.values()) - now))
            now = time.monotonic()
            if now >= due["discovery_period"]:
                self.discover()
                due["discovery_period"] = now + self._periods["discovery_period"]
            if now >= due["flush_interval"]:
                self.flush()
                due["flush_interval"] = now + self._periods["flush_interval"]
            if now >= tick:
                executor.spin_once(timeout_sec=0)
                tick = now + HOUSEKEEPING_S
        # drain: take what is still arriving until 5 quiet waits of 10 ms in a row
        idle = 0
        while idle < 5:
            idle = 0 if self.wait_and_take(0.01) else idle + 1

    def _store(self, batch, log_ns: int) -> None:
        """Write taken ``(topic, (data, info))`` messages with one ``log_time`` and account their gaps."""
        sim, on_message = self._sim, self.gaps.on_message
        entries = []
        for topic, (data, info) in batch:
            source, received = info.get("source_timestamp", 0), info.get("received_timestamp", 0)
            if sim:
                publish_ns = log_ns - max(0, received - source) if source and received else log_ns
            else:
                publish_ns = source or log_ns
            entries.append((topic, data, publish_ns))
            gid = info.get("publisher_gid") or {}
            on_message(topic, data, gid.get("data", b""), info.get("publication_sequence_number"))
        self.writer.write_many(log_ns, entries)
        self._since_flush += len(entries)

    def flush(self) -> None:
        if self._since_flush:
            self.writer.flush()
            self._since_flush = 0

    def finish(self) -> dict:
        """Close the bag (summary, index, metadata.yaml) and log per-topic counts and gaps."""
        report = self.gaps.report()
        info = self.writer.close(self.gaps.custom_data())
        log = self.get_logger()
        for t in self.writer.topics.values():
            log.info(f"{t.name}: {t.count} messages; {report.get(t.name, 'no gaps detected')}")
        cpu = time.process_time()
        log.info(f"closed {self.writer.path} ({info['message_count']} messages, process cpu_s={cpu:.2f}, "
                 f"since the first message {cpu - (self._cpu_at_first or cpu):.2f}, main thread {time.thread_time():.2f})")
        return info


def run(args=None, parameter_overrides=None, duration: float | None = None) -> int:
    """Run the recorder until SIGINT/SIGTERM (or ``duration`` wall seconds); return the exit code.

    The signal handlers only set a flag: the loop then takes what is still queued in the
    subscriptions, closes the bag properly and returns 0.
    """
    stop: list[int] = []

    def on_signal(signum, _frame):
        stop.append(signum)

    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    guard = ShutdownGuard(rclpy.get_default_context(), watch=False)  # bounds the DDS teardown after close
    node = None
    try:
        node = Recorder(parameter_overrides=parameter_overrides or [])
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        node.spin(executor, stop, None if duration is None else time.monotonic() + duration)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    # ParameterException: a -p or parameter-file value outside a descriptor's range or type
    except (UserError, ParameterException) as exc:
        print(f"recorder: error: {exc}", file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.finish()
            guard.begin_teardown("recorder", 0)
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
        guard.end_teardown()
        for s, handler in previous.items():
            signal.signal(s, handler)
    return 0


def main(args=None) -> None:
    """Entry point; ``WING_MODEL_RECORDER_PROFILE=FILE`` writes a cProfile of the run to FILE (main-thread
    CPU time: the middleware's own threads are the process CPU minus that)."""
    profile_path = os.environ.get("WING_MODEL_RECORDER_PROFILE")
    if not profile_path:
        sys.exit(run(args))
    import cProfile

    profiler = cProfile.Profile(time.thread_time)  # CPU time: blocking waits cost nothing
    code = profiler.runcall(run, args)
    profiler.dump_stats(profile_path)
    sys.exit(code)


if __name__ == "__main__":
    main()
