# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The one supervisor of the node graph.

Every node its own process (no ``ros2 launch`` on pip installs). No ROS import.

Each node runs as::

    python -m wing_model.nodes.<node> --ros-args -r __node:=<name> [-r __ns:=<ns>]
        --params-file F ... [--params-file <overrides>] -r from:=to ...

Output lines are prefixed ``[name]`` (the supervisor's own ``[launcher]``). SIGINT/SIGTERM/SIGHUP
to the supervisor are forwarded (SIGHUP unless ignored; SIGINT to every node, in reverse start
order, once it has left the interpreter's start-up; then SIGTERM, SIGKILL after the grace period).
If a node exits non-zero the supervisor reports ``<name> exited with code N (signal S)``, stops the
rest in reverse start order and returns 1 (the first failure decides). A
``stop_condition(supervisor) -> bool`` (polled) ends the run cleanly, e.g.
:func:`stop_when_exited`. Which nodes, in which order, with which files:
:mod:`wing_model.graph.topology`.

Children die with their parent, however it dies: each node starts in its own session (a Ctrl-C at
the terminal reaches only the supervisor, which stops the nodes in order) with ``PR_SET_PDEATHSIG``
= SIGTERM set between fork and exec (a node then shuts down as on a normal stop: the recorder
closes its bag). The kernel sends that signal when the *thread* that forked the child ends, not the
process, so every node is forked by one spawner thread of the supervisor that lives until
:meth:`Supervisor.stop` has seen every node exit (or, if nobody stops them, until the process
itself ends: a SIGKILL of ``wing-model launch`` or ``mission`` ends every node). The last
escalation, SIGKILL, goes to each node's process group (a node's own children, e.g. the Rerun web
server, too), and :meth:`Supervisor.run` stops whatever still runs on any way out, exceptions
included.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import ctypes
from dataclasses import dataclass, field
import os
from pathlib import Path
import queue
import signal
import subprocess
import sys
import tempfile
import threading
import time
from typing import TextIO

from wing_model.ros_env import ensure_ros_environment
import yaml


@dataclass
class ProcessSpec:
    """
    One node process: what the supervisor starts (the graph's: :mod:`wing_model.graph.topology`).

    name: node name (also the output prefix). module: ``wing_model.nodes.<x>`` or just ``<x>``.
    params_files: ROS 2 parameter files, applied in order (later files win). parameters: overrides
    applied after the files (through a generated file). remaps: topic remappings.
    """

    name: str
    module: str
    params_files: Sequence[Path | str] = ()
    parameters: dict = field(default_factory=dict)
    remaps: dict = field(default_factory=dict)

    def command(self, namespace: str = '', overrides_file: Path | str | None = None) -> list[str]:
        """
        Return the command line.

        ``parameters`` go through ``overrides_file`` (see :meth:`overrides_yaml`): a ``-p``
        override is global and would lose against a node-specific key in a parameter file.
        """
        module = self.module if '.' in self.module else f'wing_model.nodes.{self.module}'
        cmd = [sys.executable, '-m', module, '--ros-args', '-r', f'__node:={self.name}']
        if namespace:
            cmd += ['-r', f'__ns:={namespace if namespace.startswith("/") else "/" + namespace}']
        for f in self.params_files:
            cmd += ['--params-file', str(f)]
        if self.parameters:
            if overrides_file is None:
                raise ValueError(f'{self.name}: parameters need an overrides_file')
            cmd += ['--params-file', str(overrides_file)]
        for src, dst in self.remaps.items():
            cmd += ['-r', f'{src}:={dst}']
        return cmd

    def overrides_yaml(self) -> str:
        """
        Return a parameter file.

        (``/**/<name>`` key, wins over earlier files) holding ``parameters``.
        """
        return yaml.safe_dump({f'/**/{self.name}': {'ros__parameters': dict(self.parameters)}})


#: Longest wait (s) in :meth:`Supervisor.stop` for a node to leave the interpreter start-up before
#: SIGINT.
STARTUP_WAIT = 5.0


def catches_sigterm(pid: int) -> bool:
    """
    Whether the process has a SIGTERM handler installed (``SigCgt`` in /proc/<pid>/status).

    wing_model nodes install one first thing (:func:`wing_model.nodes.quiet_early_exit`), rclpy
    later; before that the interpreter is still starting and a SIGINT would end it with a
    traceback. True where /proc is not available (nothing to wait for).
    """
    try:
        text = Path(f'/proc/{pid}/status').read_text()
    except OSError:
        return True
    for line in text.splitlines():
        if line.startswith('SigCgt:'):
            return bool(int(line.split()[1], 16) & (1 << (signal.SIGTERM - 1)))
    return True


def stop_when_exited(name: str) -> Callable[[Supervisor], bool]:
    """
    Stop condition: the node ``name`` has exited with code 0.

    (e.g. a generator whose duration ended).
    """

    def condition(supervisor: Supervisor) -> bool:
        return supervisor.returncode(name) == 0

    return condition


#: prctl option: the signal the child gets when the thread that forked it ends (linux/prctl.h).
PR_SET_PDEATHSIG = 1
#: What a node gets when its supervisor dies: SIGTERM, the signal a node shuts down cleanly on.
PARENT_DEATH_SIGNAL = signal.SIGTERM


def _prctl():
    """
    Return libc's ``prctl``, None where there is none.

    It is resolved in the parent: the child only calls it.
    """
    if not sys.platform.startswith('linux'):
        return None
    try:
        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None


def die_with_parent(parent: int, prctl=None) -> Callable[[], None]:
    """
    Return a ``preexec_fn``: ``PR_SET_PDEATHSIG`` = :data:`PARENT_DEATH_SIGNAL`.

    Then exit at once if the parent ``parent`` already died between fork and prctl (the child has
    been re-parented).
    """
    prctl = _prctl() if prctl is None else prctl

    def setup() -> None:
        if prctl is not None:
            prctl(PR_SET_PDEATHSIG, int(PARENT_DEATH_SIGNAL), 0, 0, 0)
        if os.getppid() != parent:
            os._exit(1)

    return setup


class _Spawner:
    """
    One thread that forks every child of a supervisor.

    ``PR_SET_PDEATHSIG`` fires when the forking thread ends, so the thread must live as long as the
    children (module docstring). Daemon: it ends with the process at the latest.
    """

    def __init__(self):
        self._jobs: queue.Queue = queue.Queue()
        self.thread = threading.Thread(target=self._loop, name='supervisor-spawner', daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        while True:
            job = self._jobs.get()
            if job is None:
                return
            call, box, done = job
            try:
                box.append(call())
            except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
                box.append(exc)
            done.set()

    def run(self, call: Callable):
        box: list = []
        done = threading.Event()
        self._jobs.put((call, box, done))
        done.wait()
        if isinstance(box[0], BaseException):
            raise box[0]
        return box[0]

    def close(self) -> None:
        """End the thread (only once no child lives: they would get the parent-death signal)."""
        self._jobs.put(None)


def describe_exit(code: int) -> str:
    if code < 0:
        try:
            return f'code {code} (signal {signal.Signals(-code).name})'
        except ValueError:
            return f'code {code} (signal {-code})'
    return f'code {code}'


class Supervisor:
    """
    Starts every :class:`ProcessSpec` as a process and supervises them.

    (see module docstring).
    """

    def __init__(
        self,
        specs: Sequence[ProcessSpec],
        namespace: str = '',
        env: dict | None = None,
        output: TextIO | None = None,
        grace: float = 10.0,
        poll: float = 0.05,
    ):
        names = [s.name for s in specs]
        if len(set(names)) != len(names):
            raise ValueError(f'node names must be unique, got {names}')
        self.specs = list(specs)
        self.namespace = namespace
        self.env = ensure_ros_environment(dict(os.environ if env is None else env))
        self.env.setdefault('PYTHONUNBUFFERED', '1')
        self.output = output if output is not None else sys.stdout
        self.grace = grace
        self.poll = poll
        self.procs: dict[str, subprocess.Popen] = {}
        self._threads: list[threading.Thread] = []
        self._lock = threading.Lock()
        self._signal: int | None = None
        self._tmp: tempfile.TemporaryDirectory | None = None
        self._spawner: _Spawner | None = None
        #: first ``error: ...`` line (a node's one-line configuration error) per node name
        self.errors: dict[str, str] = {}

    # ------------------------------------------------------------------ output
    def say(self, text: str, prefix: str = 'launcher') -> None:
        with self._lock:
            self.output.write(f'[{prefix}] {text}\n')
            self.output.flush()

    def _pump(self, name: str, stream) -> None:
        for line in stream:
            if line.startswith('error: ') and name not in self.errors:
                self.errors[name] = line[len('error: '):].strip()
            self.say(line.rstrip('\n'), prefix=name)
        stream.close()

    def returncode(self, name: str) -> int | None:
        proc = self.procs.get(name)
        return None if proc is None else proc.poll()

    # ------------------------------------------------------------------ life cycle
    def start(self) -> None:
        self._tmp = tempfile.TemporaryDirectory(prefix='wing_model_launch_')
        if self._spawner is None:
            self._spawner = _Spawner()
        setup = die_with_parent(os.getpid())
        for spec in self.specs:
            overrides = None
            if spec.parameters:
                overrides = Path(self._tmp.name) / f'{spec.name}.yaml'
                overrides.write_text(spec.overrides_yaml())
            cmd = spec.command(self.namespace, overrides)
            proc = self._spawner.run(
                lambda cmd=cmd: subprocess.Popen(
                    cmd,
                    env=self.env,
                    stdout=subprocess.PIPE,
                    stderr=subprocess.STDOUT,
                    stdin=subprocess.DEVNULL,
                    text=True,
                    bufsize=1,
                    start_new_session=True,
                    preexec_fn=setup,
                )
            )
            self.procs[spec.name] = proc
            thread = threading.Thread(
                target=self._pump, args=(spec.name, proc.stdout), daemon=True
            )
            thread.start()
            self._threads.append(thread)
            self.say(f'started {spec.name} (pid {proc.pid})')

    def stop(self, skip: str | None = None) -> dict[str, int]:
        """
        SIGINT every running node in reverse start order.

        Escalate to SIGTERM, SIGKILL after grace.
        """
        running = [
            n for n in reversed(list(self.procs)) if self.procs[n].poll() is None and n != skip
        ]
        deadline = time.monotonic() + min(self.grace, STARTUP_WAIT)
        for (
            name
        ) in running:  # a SIGINT inside the interpreter's own start-up would print a traceback
            while (
                not catches_sigterm(self.procs[name].pid)
                and self.procs[name].poll() is None
                and time.monotonic() < deadline
            ):
                time.sleep(0.005)
        for escalation in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            # stuck: have each node print its stacks into the log first
            if escalation == signal.SIGKILL:
                for name in running:
                    if self.procs[name].poll() is None:
                        self.procs[name].send_signal(signal.SIGUSR1)
                time.sleep(0.5)
            for name in running:
                if self.procs[name].poll() is None:
                    self._send(self.procs[name], escalation)
            deadline = time.monotonic() + self.grace
            for name in running:
                try:
                    self.procs[name].wait(timeout=max(deadline - time.monotonic(), 0.01))
                except subprocess.TimeoutExpired:
                    pass
            running = [n for n in running if self.procs[n].poll() is None]
            if not running:
                break
            self.say(f'{", ".join(running)} still running after {signal.Signals(escalation).name}')
        for thread in self._threads:
            thread.join(timeout=2.0)
        codes = {name: proc.poll() for name, proc in self.procs.items()}
        if self._spawner is not None and all(code is not None for code in codes.values()):
            self._spawner.close()  # no child left to be signalled by its end
            self._spawner = None
        return codes

    @staticmethod
    def _send(proc: subprocess.Popen, sig: int) -> None:
        """
        ``sig`` to the node; SIGKILL to its whole process group.

        (its session: the node's own children). The group id is the node's pid, still reserved
        while the node is not reaped (poll() was None).
        """
        if sig == signal.SIGKILL:
            try:
                os.killpg(proc.pid, sig)
                return
            except OSError:
                pass
        proc.send_signal(sig)

    def _on_signal(self, signum, _frame) -> None:
        self._signal = signum

    def run(
        self,
        stop_condition: Callable[[Supervisor], bool] | None = None,
        on_started: Callable[[], None] | None = None,
    ) -> int:
        """
        Start, supervise, stop; returns 0 on a clean stop, 1 if a node failed.

        ``on_started`` runs once every process is started, before supervising (the caller's own
        set-up then overlaps the nodes' start-up); if it raises, the nodes are stopped.
        """
        # SIGHUP (the terminal went away) stops the run as SIGINT does, unless it is ignored
        # (nohup)
        stopping = [signal.SIGINT, signal.SIGTERM] + [signal.SIGHUP] * (
            signal.getsignal(signal.SIGHUP) != signal.SIG_IGN
        )
        previous = {s: signal.signal(s, self._on_signal) for s in stopping}
        try:
            self.start()
            if on_started is not None:
                on_started()
            return self._supervise(stop_condition)
        finally:
            if any(proc.poll() is None for proc in self.procs.values()):
                # an exception (or KeyboardInterrupt) on the way out: no node outlives the run
                self.stop()
            elif self._spawner is not None:
                self._spawner.close()
                self._spawner = None
            for s, handler in previous.items():
                signal.signal(s, handler)
            if self._tmp is not None:
                self._tmp.cleanup()
                self._tmp = None

    def _supervise(self, stop_condition) -> int:
        reported: set[str] = set()
        while True:
            if self._signal is not None:
                self.say(f'received {signal.Signals(self._signal).name}: stopping all nodes')
                return self._finish(self.stop())
            if stop_condition is not None and stop_condition(self):
                self.say('stop condition reached: stopping all nodes')
                return self._finish(self.stop())
            for name, proc in self.procs.items():
                code = proc.poll()
                if code is None or name in reported:
                    continue
                reported.add(name)
                if code != 0:
                    self.say(f'{name} exited with {describe_exit(code)}')
                    self.stop(skip=name)
                    return 1
                self.say(f'{name} exited with code 0')
            if len(reported) == len(self.procs):
                return 0
            time.sleep(self.poll)

    def _finish(self, codes: dict[str, int]) -> int:
        failed = {n: c for n, c in codes.items() if c not in (0, None)}
        for name, code in failed.items():
            self.say(f'{name} exited with {describe_exit(code)}')
        return 1 if failed else 0
