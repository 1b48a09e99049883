# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Stamp gate: a chunk stamp is used only on the generator's sample grid and in the in-flight window.

Every chunk topic of the lock-step chain (``setpoints``, ``estimated_torques``, ``joint_power``)
carries the stamp of one generator chunk: chunk *k* is stamped ``t_k = seconds_to_ns(k * T)`` with
the chunk period ``T = samples_per_message / sample_rate`` (s). Stamps are integer nanoseconds of
simulated time (:mod:`wing_model.interfaces.stamps`). A :class:`StampGate` accepts a stamp only if

* it is ON THE GRID: within ``tolerance`` sample periods (``1 / sample_rate`` s, default 0.1 of
  one) of some ``t_k`` with ``k >= 0``;
* it is AFTER the last accepted stamp (never at or behind it: a replay or a repeat), and
* it is IN THE WINDOW: at most ``window + margin`` chunk periods ahead of the last accepted stamp
  (``window`` = the generator's ``max_chunks_in_flight``: more than that many chunks cannot be in
  flight, so a stamp further ahead is not from this graph; the margin covers a live change of the
  window).

The FIRST stamp (no reference yet) is accepted if it is on the grid and

* it is 0 (chunk 0: how every graph starts), or
* a current simulated time ``now_ns`` is known (a node on ``use_sim_time`` that has received
  ``/clock``, which the generator publishes before chunk 0 and then at most ``clock_rate`` times
  per wall second, each time the stamp of the chunk that follows): ``now - history`` <= stamp <=
  ``now + (window + margin) T``, ``history`` = ``qos.CHAIN.depth`` chunks (what transient-local can
  replay to a late joiner), or
* no time is known: stamp <= ``first_bound_ns`` (the generator's planned ``duration`` when set,
  else :data:`DEFAULT_FIRST_BOUND` s).

A rejected stamp is counted (``rejected``) and NEVER becomes the reference, so one forged stamp
(e.g. a valid chunk stamped 1e6 s) is refused alone and the real chunks after it are still
accepted.

Usage (the gate alone, or through :class:`wing_model.interfaces.validation.InputValidator`, which
counts the rejections per topic and kind for /diagnostics)::

    from wing_model.interfaces import stamp_gate, validation

    # the generator's chunking, or None
    gate = stamp_gate.from_argv(sys.argv, node.get_namespace())
    # or: gate = stamp_gate.StampGate.from_chunking(sample_rate, samples_per_message,
    # max_chunks_in_flight)
    validator = validation.InputValidator()
    if gate is not None:
        validator.set_gate("setpoints", gate)
    ...
    now = node.get_clock().now().nanoseconds    # 0 until /clock arrived: 'unknown'
    if not validator.accept("setpoints", problem, first_ns, last_ns, now_ns=now):
        ...                                     # refused, counted; validator.last_problem says why

    gate.problem(stamp_ns, now_ns=None) -> str | None   # why it would be refused (None = fine)
    gate.accept(stamp_ns)                   # make it the reference (only after problem() is None)
    gate.check(stamp_ns, now_ns=None) -> str | None     # problem(), then accept() or count it
    gate.grid_problem(stamp_ns) -> str | None           # the grid rule alone
    gate.ahead_problem(stamp_ns, reference_ns) -> str | None  # 'more than window+margin ahead'
    gate.index(stamp_ns) -> int                         # nearest chunk index k
    gate.last_ns, gate.accepted, gate.rejected

Nothing here imports ROS.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import math

from wing_model.errors import ConfigError
from wing_model.interfaces import qos
from wing_model.interfaces.parameter_files import (
    fully_qualified_name,
    parameters_for,
    params_files_in,
)
from wing_model.interfaces.stamps import NS_PER_S, seconds_to_ns

#: Chunk periods beyond ``max_chunks_in_flight`` that a stamp may still be ahead of the last
#: accepted one.
DEFAULT_MARGIN = 2
#: Allowed distance of a stamp from its grid point, in sample periods.
DEFAULT_TOLERANCE = 0.1
#: Bound of a first stamp when neither the simulated time nor the planned duration is known, s.
DEFAULT_FIRST_BOUND = 86400.0
#: The generator's node name (relative to the namespace) whose parameter-file entry gives the
#: chunking.
GENERATOR_NODE = 'kinematics_generator'
CHUNKING = ('sample_rate', 'samples_per_message', 'max_chunks_in_flight')


class StampGate:
    """
    Grid and in-flight-window check of the chunk stamps of one input stream.

    (see the module docstring).

    Parameters
    ----------
    sample_rate
        generator sample rate, Hz (> 0).
    samples_per_message
        samples per chunk (>= 1); the chunk period is ``samples_per_message /
        sample_rate`` s.
    window
        the generator's ``max_chunks_in_flight`` (>= 1).
    margin
        extra chunk periods allowed beyond ``window`` (>= 0).
    tolerance
        allowed distance from the grid, in sample periods (0 < tolerance < 0.5).
    first_bound
        latest acceptable first stamp when no simulated time is known, s (> 0).

    """

    def __init__(
        self,
        sample_rate: float,
        samples_per_message: int,
        window: int,
        *,
        margin: int = DEFAULT_MARGIN,
        tolerance: float = DEFAULT_TOLERANCE,
        first_bound: float = DEFAULT_FIRST_BOUND,
    ):
        if not (math.isfinite(sample_rate) and sample_rate > 0):
            raise ValueError(f'sample_rate must be > 0 Hz, got {sample_rate!r}')
        if int(samples_per_message) < 1 or int(window) < 1 or int(margin) < 0:
            raise ValueError(
                f'need samples_per_message >= 1, window >= 1, margin >= 0; got '
                f'{samples_per_message!r}, {window!r}, {margin!r}'
            )
        if not 0.0 < tolerance < 0.5:
            raise ValueError(f'tolerance must be in (0, 0.5) sample periods, got {tolerance!r}')
        if not first_bound > 0:
            raise ValueError(f'first_bound must be > 0 s, got {first_bound!r}')
        self.sample_rate = float(sample_rate)
        self.samples_per_message = int(samples_per_message)
        self.window = int(window)
        self.margin = int(margin)
        #: chunk period, s
        self.period = self.samples_per_message / self.sample_rate
        #: allowed distance from the grid, ns
        self.tolerance_ns = tolerance * NS_PER_S / self.sample_rate
        #: how far a stamp may be ahead of the last accepted one, ns
        self.horizon_ns = seconds_to_ns((self.window + self.margin) * self.period)
        self.first_bound_ns = seconds_to_ns(first_bound)
        self.history_ns = seconds_to_ns(qos.CHAIN.depth * self.period)
        self.last_ns: int | None = None
        self.accepted = 0
        self.rejected = 0

    @classmethod
    def from_chunking(
        cls,
        sample_rate: float,
        samples_per_message: int,
        max_chunks_in_flight: int,
        *,
        duration: float = 0.0,
        **options,
    ) -> StampGate:
        """
        Return the gate of a stream of the generator with these parameters.

        ``duration`` (s, 0 = forever) > 0 bounds the first stamp (plus one chunk).
        """
        if duration and duration > 0 and 'first_bound' not in options:
            options['first_bound'] = duration + samples_per_message / sample_rate
        return cls(sample_rate, samples_per_message, max_chunks_in_flight, **options)

    @classmethod
    def from_parameters(cls, params: Mapping, **options) -> StampGate | None:
        """
        From the generator's parameters.

        (``sample_rate``, ``samples_per_message``, ``max_chunks_in_flight``, optional
        ``duration``); None if one of the three is missing or not a number.
        """
        try:
            values = [
                float(params['sample_rate']),
                int(params['samples_per_message']),
                int(params['max_chunks_in_flight']),
            ]
            duration = float(params.get('duration', 0.0) or 0.0)
        except (KeyError, TypeError, ValueError):
            return None
        return cls.from_chunking(*values, duration=duration, **options)

    # ------------------------------------------------------------------ rules
    def index(self, stamp_ns: int) -> int:
        """Return the chunk index k whose grid stamp is nearest ``stamp_ns``."""
        return round(int(stamp_ns) * self.sample_rate / (self.samples_per_message * NS_PER_S))

    def stamp_of(self, index: int) -> int:
        """Grid stamp of chunk ``index``, ns (as the generator makes it)."""
        return seconds_to_ns(index * self.samples_per_message / self.sample_rate)

    def grid_problem(self, stamp_ns: int) -> str | None:
        """Why ``stamp_ns`` is not a chunk stamp of the grid (None = it is)."""
        k = self.index(stamp_ns)
        if k < 0:
            return f'stamp {int(stamp_ns)} ns is negative'
        off = int(stamp_ns) - self.stamp_of(k)
        if abs(off) > self.tolerance_ns:
            return (
                f'stamp {int(stamp_ns)} ns is off the chunk grid by {off} ns (chunk period '
                f'{self.period:g} s, tolerance {self.tolerance_ns:.0f} ns)'
            )
        return None

    def reference_ns(self, now_ns: int | None) -> int:
        """
        Return what a per-sample stream beside the chunks (odom, joint states) is measured against.

        The later of the node's simulated time ``now_ns`` (None = unknown) and the last accepted
        chunk, ns (0 = neither).
        """
        return max(now_ns or 0, self.last_ns or 0)

    def ahead_problem(self, stamp_ns: int, reference_ns: int) -> str | None:
        """
        Why ``stamp_ns`` is too far ahead of ``reference_ns``.

        (more than window + margin chunks).
        """
        if int(stamp_ns) - int(reference_ns) > self.horizon_ns + self.tolerance_ns:
            return (
                f'stamp {int(stamp_ns)} ns is more than '
                f'{self.window + self.margin} chunk periods ahead of '
                f'{int(reference_ns)} ns (in-flight window {self.window})'
            )
        return None

    def problem(self, stamp_ns: int, now_ns: int | None = None) -> str | None:
        """
        Why the chunk stamped ``stamp_ns`` must be refused (None = acceptable).

        ``now_ns`` = the node's current simulated time (None or <= 0 = unknown), used for a first
        stamp only.
        """
        stamp_ns = int(stamp_ns)
        problem = self.grid_problem(stamp_ns)
        if problem:
            return problem
        if self.last_ns is not None:
            if stamp_ns <= self.last_ns:
                return f'stamp {stamp_ns} ns going backwards (not after {self.last_ns} ns)'
            return self.ahead_problem(stamp_ns, self.last_ns)
        if stamp_ns == 0:
            return None
        if now_ns is not None and now_ns > 0:
            if stamp_ns < now_ns - self.history_ns:
                return (
                    f'first stamp {stamp_ns} ns is more than {qos.CHAIN.depth} '
                    f'chunks behind the clock {now_ns} ns'
                )
            return self.ahead_problem(stamp_ns, now_ns)
        if stamp_ns > self.first_bound_ns:
            return (
                f'first stamp {stamp_ns} ns is beyond '
                f'{self.first_bound_ns / NS_PER_S:g} s with no clock '
                f'to check it against'
            )
        return None

    def accept(self, stamp_ns: int) -> None:
        """Make ``stamp_ns`` the reference (the caller has found ``problem(stamp_ns)`` None)."""
        self.last_ns = int(stamp_ns)
        self.accepted += 1

    def check(self, stamp_ns: int, now_ns: int | None = None) -> str | None:
        """
        :meth:`problem`; if None, :meth:`accept` the stamp, else count the rejection.

        Returns the problem.
        """
        problem = self.problem(stamp_ns, now_ns)
        if problem is None:
            self.accept(stamp_ns)
        else:
            self.rejected += 1
        return problem

    def reset(self) -> None:
        """Forget the reference (the next stamp is judged as a first one)."""
        self.last_ns = None


def generator_parameters(
    argv: Sequence[str], namespace: str = '/', generator_node: str = GENERATOR_NODE
) -> dict:
    """
    Return what the ``--params-file`` files of ``argv`` give the generator.

    That is, the node ``generator_node`` in ``namespace``, matched as rcl does (later files win);
    {} if none applies.
    """
    files = params_files_in(argv)
    if not files:
        return {}
    return parameters_for(files, fully_qualified_name(generator_node, namespace))


def from_argv(
    argv: Sequence[str], namespace: str = '/', generator_node: str = GENERATOR_NODE, **options
) -> StampGate | None:
    """
    Return the gate of a node started with ``argv``.

    (its ``--params-file`` files, as every graph node gets config/graph.yaml): the generator's
    chunking from its entry; None if the files do not give it.
    """
    try:
        return StampGate.from_parameters(
            generator_parameters(argv, namespace, generator_node), **options
        )
    except ValueError as exc:
        # the generator rejects the same values in its own parameter callback; a consumer that
        # reads them first must say so in one line too, not crash
        raise ConfigError(
            f'{generator_node}: --params-file gives the generator unusable chunking: {exc}'
        ) from None
