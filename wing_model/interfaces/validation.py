# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Input validation for every subscriber, in one place.

Reject, count, report on /diagnostics, never propagate.

Checks (each returns the reason a message is refused, or None):

* :func:`trajectory_problem` - a JointTrajectory chunk decoded by
  :func:`wing_model.interfaces.trajectory_codec.decode`: points present, joint names (exact list or
  count, distinct), every required field with one value per joint in every point, optional fields
  empty or full, all values finite, ``time_from_start`` strictly increasing from >= 0.
* :func:`joint_state_problem` - a sensor_msgs/JointState (message or decoded arrays): names, array
  lengths, finite values.
* :func:`odometry_problem` - a decoded nav_msgs/Odometry: finite pose, twist and covariances.
* :func:`joint_names_problem` - the graph's six joint names (a parameter value).
* :func:`decode_problem` - run a decoder on raw bytes; a decoding error becomes a reason (kind
  'other').
* :class:`InputValidator` - per-topic stamp order (a message whose first sample is not after the
  previous accepted message's last sample is "going backwards") plus rejection counters per topic
  and reason kind, and the key/value pairs and message for a diagnostic status. A topic given a
  :class:`wing_model.interfaces.stamp_gate.StampGate` (``set_gate``) also needs its stamps on the
  chunk grid and inside the in-flight window (``accept(..., now_ns=...)``); a refused stamp never
  becomes the reference.

Imports no rclpy (messages are duck-typed), so it is usable from tests and tools as well as nodes.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np
from wing_model.interfaces.stamp_gate import StampGate

TRAJECTORY_FIELDS = ('positions', 'velocities', 'accelerations', 'effort')
JOINT_STATE_FIELDS = ('position', 'velocity', 'effort')
#: The graph's joints (docs/interfaces.md): left roll, pitch, retraction, then right roll, pitch,
#: retraction.
N_JOINTS = 6


def joint_names_problem(value) -> str | None:
    """
    Why a ``joint_names`` parameter value is not the graph's six distinct non-empty names.

    (None = fine).
    """
    names = list(value)
    if len(names) != N_JOINTS or len(set(names)) != N_JOINTS or not all(names):
        return (
            'needs 6 distinct non-empty names: left roll, pitch, '
            'retraction, then right roll, pitch, retraction'
        )
    return None


def _names_problem(
    names: Sequence[str], expected: Sequence[str] | None, n_joints: int | None
) -> str | None:
    names = list(names)
    if expected is not None and names != list(expected):
        return f'joint names {names} differ from the expected {list(expected)}'
    if n_joints is not None and len(names) != n_joints:
        return f'{len(names)} joint names, expected {n_joints}'
    if len(set(names)) != len(names):
        return f'duplicate joint names {names}'
    return None


def _non_finite(name: str, values: np.ndarray) -> str | None:
    if np.isfinite(values).all():  # the method: np.all's Python wrapper costs more per chunk
        return None
    bad = np.argwhere(~np.isfinite(values))[0]
    if values.ndim == 1:
        return f'{name}: non-finite value {float(values[bad[0]])!r}'
    return (
        f'{name}: non-finite value {float(values[tuple(bad)])!r} at point {bad[0]}, joint {bad[1]}'
    )


def trajectory_problem(
    traj,
    *,
    expected_names: Sequence[str] | None = None,
    n_joints: int | None = None,
    required: Sequence[str] = ('positions',),
) -> str | None:
    """
    Why a decoded trajectory_msgs/JointTrajectory chunk must be refused (None = valid).

    Parameters
    ----------
    traj
        a :class:`wing_model.interfaces.trajectory_codec.Trajectory` (``joint_names``,
        ``offsets`` (T,) ns, fields (T, J) or None, ``lengths`` per field).
    expected_names
        the exact joint-name list required (None = any distinct names).
    n_joints
        required number of joints when ``expected_names`` is None (None = any).
    required
        fields that must hold one value per joint in every point; the other fields of
        ``TRAJECTORY_FIELDS`` must be empty in every point or hold one value per joint in every
        point.

    """
    problem = _names_problem(traj.joint_names, expected_names, n_joints)
    if problem:
        return problem
    if len(traj.offsets) == 0:
        return 'no points'
    j = len(traj.joint_names)
    for name in TRAJECTORY_FIELDS:
        values = getattr(traj, name)
        if values is None:
            lengths = traj.lengths[name]
            if name in required or lengths != (0,):
                return f'{name}: lengths {list(lengths)} per point, expected {j} in every point'
            continue
        problem = _non_finite(name, values)
        if problem:
            return problem
    offsets = np.asarray(traj.offsets)
    if offsets[0] < 0 or (offsets[1:] <= offsets[:-1]).any():
        return 'time_from_start not strictly increasing from >= 0'
    return None


def joint_state_problem(
    msg,
    *,
    expected_names: Sequence[str] | None = None,
    n_joints: int | None = None,
    required: Sequence[str] = ('position',),
) -> str | None:
    """
    Why a sensor_msgs/JointState must be refused (None = valid).

    ``required`` like above for ``position``, ``velocity``, ``effort`` (the others may be empty, as
    the message definition allows).
    """
    problem = _names_problem(msg.name, expected_names, n_joints)
    if problem:
        return problem
    j = len(msg.name)
    for name in JOINT_STATE_FIELDS:
        values = np.asarray(getattr(msg, name), dtype=float)
        if len(values) != j and (name in required or len(values) != 0):
            return f'{name}: {len(values)} values for {j} joints'
        problem = _non_finite(name, values)
        if problem:
            return problem
    return None


def odometry_problem(odom) -> str | None:
    """
    Why an odometry message must be refused (None = valid): every pose / twist value finite.

    ``odom``: a :class:`~wing_model.interfaces.stamped_codec.OdometryArrays` (its 85 values).
    """
    values = odom.values
    finite = np.isfinite(values)
    if not finite.all():
        return f'pose/twist: non-finite value {float(values[~finite][0])!r}'
    return None


def decode_problem(decoder, raw) -> tuple[object | None, str | None]:
    """
    ``(decoder(raw), None)``, or ``(None, reason)`` when the bytes do not decode.

    (truncated, garbage).
    """
    try:
        return decoder(raw), None
    # struct.error, ValueError, IndexError, UnicodeDecodeError...
    except Exception as exc:  # noqa: BLE001
        return None, f'undecodable message ({type(exc).__name__}: {exc})'


def _kind(reason: str) -> str:
    """Counter key of a reason: 'non_finite', 'names', 'lengths', 'stamp', 'empty' or 'other'."""
    text = reason.lower()
    for kind, words in (
        ('non_finite', ('non-finite',)),
        ('stamp', ('backwards', 'stamp', 'time_from_start')),
        ('names', ('name',)),
        ('lengths', ('length', 'values for')),
        ('empty', ('no points',)),
    ):
        if any(w in text for w in words):
            return kind
    return 'other'


class InputValidator:
    """
    Stamp order and rejection bookkeeping of one node's inputs (topics keyed by name).

    ``accept(topic, problem, first_ns, last_ns)`` returns True if the message may be used:
    ``problem`` is the result of a content check (None = fine); the stamps are then checked against
    the previous accepted message on that topic. A refused message increments ``rejected[topic]``
    and ``by_kind[(topic, kind)]`` and becomes ``last_problem``. A topic with a stamp gate
    (:meth:`set_gate`) is also checked by it (``now_ns``: the node's simulated time, for a first
    stamp), and the gate's reference moves only with an accepted message.
    """

    def __init__(self):
        self.accepted: Counter[str] = Counter()
        self.rejected: Counter[str] = Counter()
        self.by_kind: Counter[tuple[str, str]] = Counter()
        self.last_problem: str | None = None
        self._last_ns: dict[str, int] = {}
        self.gates: dict[str, StampGate] = {}

    def set_gate(self, topic: str, gate: StampGate | None) -> None:
        """Check ``topic``'s first stamps with ``gate`` as well (None = order only)."""
        if gate is None:
            self.gates.pop(topic, None)
        else:
            self.gates[topic] = gate

    @property
    def total_rejected(self) -> int:
        return sum(self.rejected.values())

    def stamp_problem(self, topic: str, first_ns: int, now_ns: int | None = None) -> str | None:
        """
        Why a message of ``topic`` starting at ``first_ns`` is out of order or, with a gate.

        Off the grid or outside the window (None = fine).
        """
        last = self._last_ns.get(topic)
        if last is not None and first_ns <= last:
            return f'stamp {first_ns} ns going backwards (not after {last} ns)'
        gate = self.gates.get(topic)
        return gate.problem(first_ns, now_ns) if gate is not None else None

    def accept(
        self,
        topic: str,
        problem: str | None,
        first_ns: int | None = None,
        last_ns: int | None = None,
        *,
        now_ns: int | None = None,
    ) -> bool:
        gate = self.gates.get(topic)
        if problem is None and first_ns is not None:
            problem = self.stamp_problem(topic, first_ns, now_ns)
            if problem is not None and gate is not None:
                gate.rejected += 1
        if problem is not None:
            self.rejected[topic] += 1
            self.by_kind[(topic, _kind(problem))] += 1
            self.last_problem = f'{topic}: {problem}'
            return False
        self.accepted[topic] += 1
        if first_ns is not None:
            self._last_ns[topic] = int(last_ns if last_ns is not None else first_ns)
            if gate is not None:
                gate.accept(first_ns)
        return True

    def reset_stamps(self, topic: str | None = None) -> None:
        """
        Forget the stamp order (all topics or one).

        E.g. after a deliberate restart of the stream.
        """
        if topic is None:
            self._last_ns.clear()
        else:
            self._last_ns.pop(topic, None)
        for name, gate in self.gates.items():
            if topic is None or name == topic:
                gate.reset()

    def diagnostic_values(self) -> list[tuple[str, str]]:
        """
        (key, value) pairs for DiagnosticStatus.values.

        ``rejected/<topic>``, ``rejected/<topic>/<kind>``.
        """
        values = [('rejected_inputs', str(self.total_rejected))]
        for topic in sorted(set(self.rejected) | set(self.accepted)):
            values.append((f'accepted/{topic}', str(self.accepted[topic])))
            values.append((f'rejected/{topic}', str(self.rejected[topic])))
        values += [(f'rejected/{t}/{k}', str(n)) for (t, k), n in sorted(self.by_kind.items())]
        if self.last_problem:
            values.append(('last_rejection', self.last_problem))
        return values

    def summary(self) -> str:
        """One line for a DiagnosticStatus.message ('' if nothing was rejected)."""
        if not self.total_rejected:
            return ''
        return f'{self.total_rejected} invalid input(s) rejected, last: {self.last_problem}'
