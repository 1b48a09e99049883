# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Helpers shared by the node modules.

QoS profiles, topics, parameter descriptors, stamps, diagnostics, default parameter files (a
node's process, ``main()``, is :mod:`wing_model.nodes.runner`).

Import this module only from node modules (it imports rclpy); ``import wing_model.nodes`` has
already fixed the environment by then. The contract itself (topics, QoS, codecs, validation,
diagnostics content) is ROS-free in :mod:`wing_model.interfaces`; this module converts it to rclpy
objects.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import importlib

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from wing_model.errors import ConfigError
from wing_model.interfaces import diagnostics, node_files, qos, topics

# the nodes' time helpers, re-exported
from wing_model.interfaces.stamps import NS_PER_S, seconds_to_ns, split_ns, stamp_ns  # noqa: F401

# -------------------------------------------------------------------------------------------------
# QoS and topics (the data: wing_model.interfaces.qos and wing_model.interfaces.topics)


def qos_profile(profile: qos.Qos) -> QoSProfile:
    """
    Convert a :class:`wing_model.interfaces.qos.Qos` to an rclpy ``QoSProfile`` (the one place).

    Infinite durations and automatic liveliness are left to the RMW default (which they are).
    """
    kwargs = {
        'history': HistoryPolicy[profile.history.upper()],
        'depth': profile.depth,
        'reliability': ReliabilityPolicy[profile.reliability.upper()],
        'durability': DurabilityPolicy[profile.durability.upper()],
    }
    for key, ns in (
        ('deadline', profile.deadline_ns),
        ('lifespan', profile.lifespan_ns),
        ('liveliness_lease_duration', profile.liveliness_lease_duration_ns),
    ):
        if ns != qos.INFINITE_NS:
            kwargs[key] = Duration(nanoseconds=ns)
    if profile.liveliness != 'automatic':
        kwargs['liveliness'] = LivelinessPolicy[profile.liveliness.upper()]
    if profile.avoid_ros_namespace_conventions:
        kwargs['avoid_ros_namespace_conventions'] = True
    return QoSProfile(**kwargs)


#: The graph's profiles as rclpy objects, for code that publishes or subscribes by hand (tests,
#: tools).
CHAIN_DEPTH = qos.CHAIN.depth
CHAIN_QOS = qos_profile(qos.CHAIN)
STATUS_QOS = qos_profile(qos.STATUS)
CLOCK_QOS = qos_profile(qos.CLOCK)
LATCHED_QOS = ESTOP_QOS = qos_profile(qos.LATCHED)
EVENTS_QOS = qos_profile(qos.EVENTS)
DIAGNOSTICS_QOS = qos_profile(qos.DIAGNOSTICS)
JOINT_STATES_QOS = qos_profile(qos.JOINT_STATES)


def message_type(type_name: str):
    """Return the message class of ``pkg/msg/Type``."""
    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def _profile(topic: topics.Topic, depth: int | None) -> QoSProfile:
    return qos_profile(topic.profile if depth is None else topic.profile.with_depth(depth))


def publisher(node: Node, name: str, *, depth: int | None = None):
    """
    ``node``'s publisher of the table's topic ``name``.

    (its type and QoS; ``depth`` overrides the history).
    """
    t = topics.topic(name)
    return node.create_publisher(message_type(t.type), t.name, _profile(t, depth))


def subscription(
    node: Node, name: str, callback: Callable, *, raw: bool = False, depth: int | None = None
):
    """
    ``node``'s subscription to the table's topic ``name``.

    (its type and QoS; ``raw``: the callback gets the serialized bytes; ``depth``: the reader's own
    history, e.g. an observer taking its queue in batches).
    """
    t = topics.topic(name)
    return node.create_subscription(
        message_type(t.type), t.name, callback, _profile(t, depth), raw=raw
    )


# -------------------------------------------------------------------------------------------------
# parameters


def float_descriptor(
    description: str, lo: float, hi: float, *, read_only: bool = False
) -> ParameterDescriptor:
    return ParameterDescriptor(
        description=description,
        read_only=read_only,
        floating_point_range=[
            FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)
        ],
    )


def int_descriptor(
    description: str, lo: int, hi: int, *, read_only: bool = False
) -> ParameterDescriptor:
    return ParameterDescriptor(
        description=description,
        read_only=read_only,
        integer_range=[IntegerRange(from_value=int(lo), to_value=int(hi), step=1)],
    )


def plain_descriptor(
    description: str, *, read_only: bool = False, choices: Sequence[str] = ()
) -> ParameterDescriptor:
    constraints = f'one of {", ".join(repr(c) for c in choices)}' if choices else ''
    return ParameterDescriptor(
        description=description, read_only=read_only, additional_constraints=constraints
    )


class ParameterSpec:
    """
    One declared parameter: name, rclpy type, descriptor and an optional extra validator.

    ``check(value) -> str | None`` returns the reason a value is refused (None = fine).
    Ranges in the descriptor are also enforced by rclpy itself.
    """

    def __init__(
        self,
        name: str,
        ptype: Parameter.Type,
        descriptor: ParameterDescriptor,
        check: Callable[[object], str | None] | None = None,
    ):
        self.name, self.ptype, self.descriptor, self.check = name, ptype, descriptor, check


def float_spec(
    name: str,
    description: str,
    lo: float,
    hi: float,
    check: Callable[[object], str | None] | None = None,
    *,
    read_only: bool = True,
) -> ParameterSpec:
    """Return a DOUBLE parameter in [lo, hi] (read-only unless asked), refused by ``check`` too."""
    descriptor = float_descriptor(description, lo, hi, read_only=read_only)
    return ParameterSpec(name, Parameter.Type.DOUBLE, descriptor, check)


def declare_all(
    node: Node, specs: Sequence[ParameterSpec], defaults: dict | None = None
) -> dict[str, object]:
    """
    Declare every parameter, without a code default.

    (they come from config/*.yaml) unless ``defaults`` maps each name to one.

    Raises ConfigError naming the first parameter that no parameter file set or whose value is bad.
    """
    values = {}
    for spec in specs:
        default = spec.ptype if defaults is None else defaults[spec.name]
        try:
            param = node.declare_parameter(spec.name, default, spec.descriptor)
        except Exception as exc:  # noqa: BLE001 - rclpy raises several types for a bad override
            raise ConfigError(f"{node.get_name()}: parameter '{spec.name}': {exc}") from None
        if param.type_ == Parameter.Type.NOT_SET or param.value is None:
            files = ' '.join(f'--params-file {f}' for f in default_paths(node.get_name()))
            raise ConfigError(
                f"{node.get_name()}: parameter '{spec.name}' is not set: pass {files} "
                '(or -p name:=value)'
            )
        reason = spec.check(param.value) if spec.check else None
        if reason:
            raise ConfigError(
                f"{node.get_name()}: parameter '{spec.name}' = {param.value!r}: {reason}"
            )
        values[spec.name] = param.value
    return values


def validating_callback(
    specs: Sequence[ParameterSpec], extra: Callable[[list], str | None] | None = None
):
    """Return a set-parameters callback refusing what ParameterSpec.check rejects, with why."""
    by_name = {s.name: s for s in specs}

    def callback(params: list[Parameter]) -> SetParametersResult:
        for p in params:
            spec = by_name.get(p.name)
            if spec is None or spec.check is None:
                continue
            reason = spec.check(p.value)
            if reason:
                return SetParametersResult(
                    successful=False, reason=f'{p.name} = {p.value!r}: {reason}'
                )
        if extra is not None:
            reason = extra(params)
            if reason:
                return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    return callback


def positive(value) -> str | None:
    return None if value > 0 else 'must be > 0'


def non_negative(value) -> str | None:
    return None if value >= 0 else 'must be >= 0'


# -------------------------------------------------------------------------------------------------
# time (NS_PER_S, seconds_to_ns, stamp_ns: wing_model.interfaces.stamps, imported above for the
# nodes)


def time_msg(ns: int) -> Time:
    """builtin_interfaces/Time of ``ns`` nanoseconds."""
    sec, nanosec = split_ns(ns)
    return Time(sec=sec, nanosec=nanosec)


# -------------------------------------------------------------------------------------------------
# diagnostics


def diagnostic_msg(status: diagnostics.Status) -> DiagnosticArray:
    """
    Convert a diagnostics Status to a one-status diagnostic_msgs/DiagnosticArray.

    Return the one conversion of a :class:`wing_model.interfaces.diagnostics.Status` to a
    one-status diagnostic_msgs/DiagnosticArray (header stamp = ``status.stamp_ns``, unset when
    None).
    """
    msg = DiagnosticArray(
        status=[
            DiagnosticStatus(
                level=bytes([status.level]),
                name=status.name,
                message=status.message,
                hardware_id=status.hardware_id,
                values=[KeyValue(key=k, value=v) for k, v in status.values],
            )
        ]
    )
    if status.stamp_ns is not None:
        msg.header.stamp = time_msg(status.stamp_ns)
    return msg


def diagnostic_array(
    node: Node,
    aspect: str,
    level: int,
    message: str,
    values: Sequence[tuple[object, object]] = (),
    stamp: int | None = None,
) -> DiagnosticArray:
    """
    ``node``'s status about ``aspect``.

    (:func:`wing_model.interfaces.diagnostics.status`: name ``<fully qualified node name>:
    <aspect>``, hardware_id ``wing_model/<node name>``) as a DiagnosticArray.

    level: ``diagnostics.OK`` / ``WARN`` / ``ERROR`` / ``STALE``. values: (key, value) pairs
    (``str``-ed). stamp: header stamp in ns (simulated time of the node's data; None = unset).
    """
    return diagnostic_msg(
        diagnostics.status(
            node.get_fully_qualified_name(), node.get_name(), aspect, level, message, values, stamp
        )
    )


def default_paths(node: str) -> list[str]:
    """
    Return the default parameter files of ``node`` as paths of this installation.

    The files of :func:`wing_model.interfaces.node_files.default_files` in the share directory
    (:func:`wing_model.paths.config_file`: the source tree, a pip or a colcon install); a node name
    that is not the graph's (renamed) gets the shared model configuration.
    """
    from wing_model.paths import config_file

    try:
        names = node_files.default_files(node)
    except KeyError:
        names = node_files.SHARED
    return [str(config_file(name)) for name in names]


def sim_now_ns(node: Node, sim_time: bool) -> int | None:
    """
    Return the node's simulated time from /clock, ns.

    None when it is not on sim time or has no /clock yet.
    """
    now = node.get_clock().now().nanoseconds if sim_time else 0
    return now if now > 0 else None
