# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A node's process: default parameter files, the executor, signals and a bounded exit.

:func:`run_node` is every node module's ``main()``: rclpy.init, build the node, spin the executor
``$WING_MODEL_EXECUTOR`` names until SIGINT/SIGTERM or the node's ``done``, then a teardown bounded
by :mod:`wing_model.nodes.shutdown`. Import it only from node modules (it imports rclpy).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import signal
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from wing_model.errors import ConfigError
from wing_model.nodes.common import default_paths
from wing_model.nodes.shutdown import ShutdownGuard


def with_default_files(argv: Sequence[str], node: str) -> list[str]:
    """
    Return ``argv`` with the default parameter files of ``node`` when it names none.

    This is how ``ros2 run wing_model <node>`` starts with no arguments: the files of
    :func:`default_paths` go into a ``--ros-args`` section of their own at the end; ``-p
    name:=value`` overrides still win over them (rcl applies overrides after files). A command
    line with any ``--params-file`` is returned unchanged: the caller chose its files.
    """
    from wing_model.interfaces.parameter_files import params_files_in

    argv = list(argv)
    files = default_paths(node)
    if params_files_in(argv) or not files:
        return argv
    return [*argv, '--ros-args', *(arg for f in files for arg in ('--params-file', f))]


def check_params_files(argv: Sequence[str]) -> None:
    """
    Raise a one-line ConfigError for a bad ``--params-file F`` in ``argv``.

    That is one that is missing, is not valid YAML or is not a ROS 2 parameter file
    (``<node>: {ros__parameters: {...}}``); rcl's own error is a C backtrace. Only the structure
    is checked: which nodes the keys match is rcl's business.
    """
    from wing_model.interfaces.parameter_files import (
        ParameterFileError,
        params_files_in,
        read_parameter_file,
    )

    for path in params_files_in(list(argv)):
        try:
            read_parameter_file(path)
        except ParameterFileError as exc:
            raise ConfigError(f'--params-file {path!r}: {exc}') from None


def _start_profiler():
    """
    Return a CPU-time cProfile of the node's run when ``WING_MODEL_PROFILE_DIR`` is set.

    (a developer aid).
    """
    import os

    if not os.environ.get('WING_MODEL_PROFILE_DIR'):
        return None
    import cProfile
    import time

    profiler = cProfile.Profile(time.process_time)  # blocking waits cost nothing
    profiler.enable()
    return profiler


def _dump_profile(profiler, name: str) -> None:
    """Write ``profiler`` to ``$WING_MODEL_PROFILE_DIR/<node name>.prof``."""
    if profiler is None:
        return
    import os
    from pathlib import Path

    profiler.disable()
    out = Path(os.environ['WING_MODEL_PROFILE_DIR'])
    out.mkdir(parents=True, exist_ok=True)
    profiler.dump_stats(str(out / f'{name}.prof'))


#: The environment variable choosing the executor of nodes that do not drive it themselves, and its
#: values.
EXECUTOR_ENV = 'WING_MODEL_EXECUTOR'
EXECUTORS = ('events', 'single')
#: events: 35 % less graph CPU with one-wingbeat chunks (docs/benchmarks_executor.md). Under it
#: run_node takes SIGINT/SIGTERM itself (:func:`_spin_events`), so no signal shuts the context down
#: under a running callback (which the EventsExecutor would log as FATAL).
DEFAULT_EXECUTOR = 'events'
#: The signals that stop a node (run_node's own handlers take them under ``events``).
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
#: Wall seconds the EventsExecutor spins between looks at the stop signals, the ``done`` future
#: and the context (a signal ends the slice it lands in at once: :func:`_wake_on_signals`).
EVENTS_SLICE_S = 0.5


def executor_kind() -> str:
    """
    ``$WING_MODEL_EXECUTOR``.

    (``events``: rclpy.experimental.EventsExecutor, C++; ``single``: SingleThreadedExecutor); unset
    or empty = DEFAULT_EXECUTOR. ConfigError (one line) for another value.
    """
    import os

    kind = os.environ.get(EXECUTOR_ENV, '').strip() or DEFAULT_EXECUTOR
    if kind not in EXECUTORS:
        raise ConfigError(f'{EXECUTOR_ENV}={kind!r}: must be one of {", ".join(EXECUTORS)}')
    return kind


def make_executor(kind: str):
    """
    Return a new executor of ``kind`` (:data:`EXECUTORS`).

    ``events`` falls back to the SingleThreadedExecutor where rclpy has no EventsExecutor.
    """
    if kind == 'events':
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:  # an rclpy without it (Humble, early Jazzy releases)
            import os

            if os.environ.get(EXECUTOR_ENV, '').strip():  # asked for: say it is not there
                print(
                    f'warning: {EXECUTOR_ENV}=events: this rclpy has no '
                    'rclpy.experimental.EventsExecutor; spinning the SingleThreadedExecutor',
                    file=sys.stderr,
                    flush=True,
                )
            return SingleThreadedExecutor()
        return EventsExecutor()
    return SingleThreadedExecutor()


def _spin_events(executor, done, stop: list[int], wakers: list[Callable[[], None]]) -> None:
    """
    Spin the EventsExecutor until a signal, ``done`` (None: never) or a context shutdown.

    rclpy's signal handlers would shut the context down under a running callback (which the
    EventsExecutor logs as FATAL), so run_node's own handlers append to ``stop`` and call
    ``wakers``: this loop adds one that completes the Future the executor spins on, which stops it
    after the callback the signal landed in. From a thread, because the signal may have interrupted
    the main thread inside that Future's own (non-reentrant) lock. Spun in EVENTS_SLICE_S slices:
    without a timeout the EventsExecutor never ran a callback here (rclpy 9.1).
    """
    import threading

    from rclpy.task import Future

    wake = Future()
    if done is not None:
        done.add_done_callback(lambda _done: wake.set_result(True))
    wakers.append(
        lambda: threading.Thread(target=wake.set_result, args=(True,), daemon=True).start()
    )
    while not stop and rclpy.ok() and not wake.done():
        executor.spin_until_future_complete(wake, timeout_sec=EVENTS_SLICE_S)


def _wake_on_signals(
    wakers: list[Callable[[], None]], signals: tuple[int, ...] = STOP_SIGNALS
) -> Callable[[], None]:
    """
    Call ``wakers`` from a thread as soon as one of ``signals`` arrives; return the undo function.

    Python runs a signal handler only when the main thread next runs Python code, and under the
    EventsExecutor the main thread waits in C++ until an event or the end of its EVENTS_SLICE_S
    slice: a node with no timer due took ~0.5 s to notice SIGINT. ``signal.set_wakeup_fd`` has
    the C-level handler write the signal number to a pipe at once; a thread blocked on that pipe
    runs the wakers, the spin returns, and the Python handler (``stop``, the deadline) runs next.
    """
    import os
    import threading

    read_fd, write_fd = os.pipe()
    os.set_blocking(write_fd, False)
    previous_fd = signal.set_wakeup_fd(write_fd, warn_on_full_buffer=False)

    def watch() -> None:
        try:
            # the pipe carries one byte per signal, its number; b'' once write_fd is closed
            while numbers := os.read(read_fd, 64):
                if any(n in signals for n in numbers):  # not another Python-handled signal
                    for wake in list(wakers):
                        wake()
        finally:
            os.close(read_fd)

    threading.Thread(target=watch, name='signal_wakeup', daemon=True).start()

    def undo() -> None:
        signal.set_wakeup_fd(previous_fd)
        os.close(write_fd)

    return undo


def _release_executor(executor, node: Node) -> None:
    """
    Take ``node`` off ``executor`` and shut the executor down, before ``node.destroy_node()``.

    The EventsExecutor holds every subscription and waitable of its nodes (the QoS event handlers
    rclpy gives each publisher and subscription) "in use" until it lets them go. Left to its
    destructor, that happens after destroy_node and rclpy.shutdown, when run_node's frame is
    freed: each event handler is then destroyed after its publisher and context, which crashed a
    node with SIGSEGV (or hung it) in ``EventHandler.__exit__`` outside every shutdown deadline.
    Shut down here, the executor releases them while they are valid and inside the teardown
    deadline; destroy_node then frees each handler before its publisher, as under the
    SingleThreadedExecutor. rclpy's examples shut the executor down before destroying its nodes.
    """
    if executor is None:
        return
    executor.remove_node(node)
    executor.shutdown()


def run_node(
    node_factory: Callable[[], Node],
    args: list[str] | None = None,
    *,
    own_signals: bool = False,
    defaults: str | None = None,
) -> int:
    """
    rclpy.init, build the node, spin one executor until SIGINT/SIGTERM; return 0.

    The executor is ``$WING_MODEL_EXECUTOR`` (:func:`executor_kind`: ``events`` or ``single``); a
    bad value prints one line and returns 2. Nodes with a ``spin_with`` loop always get a
    SingleThreadedExecutor.

    Signals: under ``events`` run_node takes SIGINT and SIGTERM itself: they end the spin after the
    callback they land in (an idle node at once, :func:`_wake_on_signals`) and start the
    shutdown deadline, and the context stays valid until the node is torn down, so no callback runs
    against a shut-down context. Under
    ``single`` rclpy's default handlers shut the context down and end spin() through
    ExternalShutdownException, a clean exit (code 0); SIGINT raises no KeyboardInterrupt
    (:func:`wing_model.nodes.signals_for_rclpy`), so it never interrupts a callback half-way, and a
    signal that shuts the context down while the node is being built makes the construction fail:
    a clean exit too. A ConfigError while building the node prints one line and returns 2. Signals
    that arrive before rclpy.init are handled by :func:`wing_model.nodes.quiet_early_exit` (exit 0,
    no traceback).

    A node may drive the executor itself with a ``spin_with(executor)`` method (the Rerun bridge
    takes its queues in bulk), or end by itself by completing a ``done`` Future; ``on_shutdown()``
    runs before ``destroy_node``. Exits are bounded (:mod:`wing_model.nodes.shutdown`): a node
    stuck before its outputs are closed dumps its stacks and exits 1 after ``SHUTDOWN_DEADLINE_S``;
    one stuck in the ROS/DDS teardown afterwards warns, dumps its stacks and exits with its own
    code after ``TEARDOWN_DEADLINE_S``.

    ``defaults`` (a node module's ``__spec__.name``, ``wing_model.nodes.<node>``, also under
    ``-m``): a command line without ``--params-file`` gets the node's default files
    (:func:`with_default_files`); with ``args`` None this also updates ``sys.argv``, which the
    stamp gate reads.

    ``own_signals`` (the recorder, which must still take what is in flight after a stop): SIGINT
    and SIGTERM only append their number to a list that the node's ``spin_with(executor, stop)``
    watches; rclpy gets no signal handlers, so the context stays up until the node returns, and the
    shutdown deadline starts only then (``on_shutdown``). The handlers before the call are restored
    at the end (``wing-model bag record`` runs the recorder in its own process). The node's
    ``exit_code`` attribute, if any, is the return value.
    """
    import wing_model.nodes

    stop: list[int] = []
    previous = {}
    hidden_loop = False  # a node's own loop found after the signal handlers were chosen
    wakers: list[Callable[[], None]] = []  # what a stop signal must wake (_spin_events)
    node = guard = profiler = executor = None
    unwake = None  # undoes _wake_on_signals
    exit_code = 0
    if defaults:
        argv = with_default_files(sys.argv if args is None else args, defaults.rsplit('.', 1)[-1])
        if args is None:
            sys.argv[:] = argv
        args = argv

    def on_stop_signal(signum, _frame) -> None:
        stop.append(signum)
        if guard is not None and not own_signals:  # the recorder's deadline starts at its return
            guard.arm()
        if hidden_loop:  # that loop ends on a context shutdown, as under rclpy's own handlers
            rclpy.try_shutdown()
        for wake in wakers:
            wake()

    try:
        try:
            check_params_files(sys.argv if args is None else args)
            kind = executor_kind()
            # Nodes with their own loop (spin_with: the recorder, the Rerun bridge, through
            # RawIntake's rcl wait set) keep the SingleThreadedExecutor whatever the switch says.
            if own_signals or getattr(node_factory, 'spin_with', None) is not None:
                kind = 'single'
            if own_signals or kind == 'events':
                previous = {s: signal.signal(s, on_stop_signal) for s in STOP_SIGNALS}
            else:
                wing_model.nodes.signals_for_rclpy()  # rclpy.init chains its handlers to these
            if kind == 'events' and not own_signals:
                unwake = _wake_on_signals(wakers)
            if previous:
                from rclpy.signals import SignalHandlerOptions

                rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
            else:
                rclpy.init(args=args)
        except ConfigError as exc:
            print(f'error: {exc}', file=sys.stderr, flush=True)
            return 2
        # rclpy's RCLError: bad --ros-args (e.g. a parameter file rcl cannot parse)
        except RuntimeError as exc:
            print(f'error: {str(exc).splitlines()[0]}', file=sys.stderr, flush=True)
            return 2
        # The executor first: a signal that lands inside its constructor leaves a half-built object
        # whose __del__ prints a traceback, so keep that window right after rclpy.init, before the
        # node logs that it is up (tests and users signal a node once it says so).
        executor = make_executor(kind)
        if isinstance(executor, SingleThreadedExecutor):  # 'events' may fall back
            kind = 'single'
        guard = ShutdownGuard(rclpy.get_default_context(), watch=not previous)
        if stop and not own_signals:  # a signal before the guard existed
            guard.arm()
        try:
            node = node_factory()
        except ConfigError:
            raise
        except Exception:
            if rclpy.ok():
                raise
            return 0  # interrupted while building (the context is already shut down)
        executor.add_node(node)
        profiler = _start_profiler()
        done = getattr(node, 'done', None)  # an rclpy Future a node completes to end by itself
        spin_with = getattr(node, 'spin_with', None)  # a node's own loop that drives the executor
        if spin_with is not None and kind != 'single':  # a factory that hid its node's own loop
            _release_executor(executor, node)
            executor = make_executor(kind := 'single')
            executor.add_node(node)
            hidden_loop = True
            if stop:
                rclpy.try_shutdown()
        node.executor_kind = kind
        node.get_logger().info(f'executor: {kind}')
        if spin_with is not None and own_signals:
            spin_with(executor, stop)
        elif spin_with is not None:
            spin_with(executor)
        elif previous:  # the events kind (or its single fallback) under run_node's own signals
            _spin_events(executor, done, stop, wakers)
        elif done is not None:
            executor.spin_until_future_complete(done)
        else:
            executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # rclpy can fail a take with a pybind "Unable to convert call argument" error when a signal
        # shuts the
        # context down in the middle of it: a clean shutdown, not a crash. Anything else is
        # re-raised.
        if rclpy.ok() and not wing_model.nodes.INTERRUPTS and not stop:
            raise
    except ConfigError as exc:
        print(f'error: {exc}', file=sys.stderr, flush=True)
        exit_code = 2
        return 2
    finally:
        if guard is not None:
            guard.arm()
        if node is not None:
            finish = getattr(node, 'on_shutdown', None)
            if finish is not None:
                finish()
            _dump_profile(profiler, node.get_name())
            guard.begin_teardown(node.get_name(), exit_code or getattr(node, 'exit_code', 0) or 0)
            _release_executor(executor, node)
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
        if guard is not None:
            guard.end_teardown()
        if unwake is not None:
            unwake()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return getattr(node, 'exit_code', 0) or 0
