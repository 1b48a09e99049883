# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The content of every diagnostic status the graph publishes, built in one place (no ROS import).

Convention (docs/interfaces.md, diagnostic_updater style): ``name`` = ``<fully qualified node
name>: <aspect>`` (the aspect is a topic or a part of the node: ``power``, ``inputs``,
``generator``, ``actuator``, ``mission``, ``event``); ``hardware_id`` = ``wing_model/<node name>``;
``level`` one of :data:`OK`, :data:`WARN`, :data:`ERROR`, :data:`STALE`; ``values`` string
key/value pairs; the array's header stamp is the simulated time of the node's data (or unset). The
node layer turns a :class:`Status` into diagnostic_msgs
(``wing_model.nodes.common.diagnostic_msg``).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import NamedTuple

#: diagnostic_msgs/DiagnosticStatus levels.
OK, WARN, ERROR, STALE = 0, 1, 2, 3
LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR', STALE: 'STALE'}
HARDWARE_PREFIX = 'wing_model'


class Status(NamedTuple):
    """One diagnostic status and the stamp (ns, None = unset) of the array that carries it."""

    name: str
    level: int
    message: str
    hardware_id: str
    values: tuple[tuple[str, str], ...]
    stamp_ns: int | None = None


def hardware_id(node_name: str) -> str:
    """``wing_model/<node name>`` (the node's own name, without namespace)."""
    return f'{HARDWARE_PREFIX}/{node_name}'


def status(
    node_fqn: str,
    node_name: str,
    aspect: str,
    level: int,
    message: str,
    values: Iterable[tuple[object, object]] = (),
    stamp_ns: int | None = None,
) -> Status:
    """
    Return a :class:`Status` named ``<node_fqn>: <aspect>`` with the convention's ``hardware_id``.

    Parameters
    ----------
    node_fqn
        fully qualified node name (``/ns/power_monitor``).
    node_name
        the node's name (``power_monitor``).
    aspect
        what the status is about (a topic or a part of the node).
    level
        :data:`OK`, :data:`WARN`, :data:`ERROR` or :data:`STALE` (an int, or a 1-byte
        ``bytes``).
    message
        one line.
    values
        key/value pairs (converted with ``str``).
    stamp_ns
        header stamp of the array, simulated ns (None = unset).

    """
    return Status(
        f'{node_fqn}: {aspect}',
        level_of(level),
        str(message),
        hardware_id(node_name),
        tuple((str(k), str(v)) for k, v in values),
        None if stamp_ns is None else int(stamp_ns),
    )


def level_of(level) -> int:
    """Return a DiagnosticStatus level as an int (rclpy gives the byte field as ``bytes``)."""
    if isinstance(level, bytes | bytearray):
        return level[0]
    return int(level)


def aspect_of(name: str) -> str:
    """Return the aspect of a status name (``/ns/node: power`` -> ``power``)."""
    return name.split(': ')[-1]
