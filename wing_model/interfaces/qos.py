# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Every QoS profile of the graph as plain data, one definition each (no ROS import).

A :class:`Qos` holds the effective values rosbag2 records (lower-case policy names, durations in
ns, :data:`INFINITE_NS` = no limit). The node layer turns one into an rclpy ``QoSProfile``
(:func:`wing_model.nodes.common.qos_profile`); the bag code writes it as rosbag2 metadata
(:func:`wing_model.bag.qos.profile_dict`). :data:`PROFILES` names the graph's profiles; the topic
table (:mod:`wing_model.interfaces.topics`) refers to them by name.
"""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
from dataclasses import dataclass

#: "No limit" for deadline, lifespan and the liveliness lease (2**63 - 1 ns, as rosbag2 writes it).
INFINITE_NS = 2**63 - 1
RELIABLE, BEST_EFFORT = 'reliable', 'best_effort'
VOLATILE, TRANSIENT_LOCAL = 'volatile', 'transient_local'


@dataclass(frozen=True)
class Qos:
    """One QoS profile: policies as rosbag2 names them, durations in ns."""

    reliability: str = RELIABLE
    durability: str = VOLATILE
    history: str = 'keep_last'
    depth: int = 10
    deadline_ns: int = INFINITE_NS
    lifespan_ns: int = INFINITE_NS
    liveliness: str = 'automatic'
    liveliness_lease_duration_ns: int = INFINITE_NS
    avoid_ros_namespace_conventions: bool = False
    description: str = dataclasses.field(default='', compare=False)

    def with_depth(self, depth: int) -> Qos:
        """Return the same profile keeping the last ``depth`` messages (a reader's own history)."""
        return dataclasses.replace(self, history='keep_last', depth=int(depth))


#: Per-chunk data chain (setpoints, estimated_torques, joint_power, odom): nothing may be lost.
#: Transient-local so that a subscriber matched slightly late still gets the first chunks; the
#: depth bounds that replay and is far above any useful max_chunks_in_flight.
CHAIN = Qos(
    RELIABLE, TRANSIENT_LOCAL, depth=64, description='reliable, transient-local, keep last 64'
)
#: Decimated or summary streams (wrenches, battery, power summary): reliable, modest depth.
#: Transient-local so that a monitor, recorder or viewer that matches a little late (discovery
#: takes seconds on a loaded machine) still gets the last 50 messages; volatile subscribers match
#: too.
STATUS = Qos(
    RELIABLE, TRANSIENT_LOCAL, depth=50, description='reliable, transient-local, keep last 50'
)
#: /clock: only the latest value matters; reliable publishers also serve best-effort subscribers.
CLOCK = Qos(RELIABLE, VOLATILE, depth=1, description='reliable, volatile, keep last 1')
#: The latest value for late joiners: estop (a node started after the e-stop still obeys it),
#: mission_state and mission_report.
LATCHED = Qos(
    RELIABLE,
    TRANSIENT_LOCAL,
    depth=1,
    description='reliable, transient-local (latched), keep last 1',
)
#: mission_events: every transition of a run is kept for late joiners (a mission has few phases...
#: or a few hundred with repeated dives: the depth bounds the replay).
EVENTS = Qos(
    RELIABLE, TRANSIENT_LOCAL, depth=200, description='reliable, transient-local, keep last 200'
)
#: /diagnostics as diagnostic_updater publishes it.
DIAGNOSTICS = Qos(RELIABLE, VOLATILE, depth=10, description='reliable, volatile, keep last 10')
#: joint_states: one message per sample (360-400 Hz, bursts of a chunk). Reliable and deep enough
#: for max_chunks_in_flight chunks of samples so that a consumer pairing states with chunks loses
#: nothing; a reliable subscriber with the ros2_control default (depth 10) is compatible.
JOINT_STATES = Qos(
    RELIABLE, VOLATILE, depth=1000, description='reliable, volatile, keep last 1000'
)

PROFILES: dict[str, Qos] = {
    'chain': CHAIN,
    'status': STATUS,
    'clock': CLOCK,
    'latched': LATCHED,
    'events': EVENTS,
    'diagnostics': DIAGNOSTICS,
    'joint_states': JOINT_STATES,
}

#: Reader history of an observer that takes its queues in batches (the Rerun bridge): while it
#: decodes and sends a batch the DDS threads keep queueing, and the publishers' depth (64 chunks, a
#: fraction of a second at --speed max; 1 for the latched mission state) would drop samples between
#: two batches. 2000 chunks = 222 s simulated.
OBSERVER_DEPTH = 2000


def reader_for(offered: Sequence[Qos], depth: int) -> Qos:
    """
    Return a reader that matches every offered profile and keeps ``depth`` messages.

    Reliable (transient-local) only if every publisher offers it (the recorder's subscriptions).
    """
    reliable = bool(offered) and all(q.reliability == RELIABLE for q in offered)
    latched = bool(offered) and all(q.durability == TRANSIENT_LOCAL for q in offered)
    return Qos(
        RELIABLE if reliable else BEST_EFFORT,
        TRANSIENT_LOCAL if latched else VOLATILE,
        depth=int(depth),
    )


def from_attributes(profile) -> Qos:
    """
    Return the :class:`Qos` of an rclpy ``QoSProfile``.

    (read through its attributes: no rclpy import here).
    """
    return Qos(
        reliability=profile.reliability.name.lower(),
        durability=profile.durability.name.lower(),
        history=profile.history.name.lower(),
        depth=int(profile.depth),
        deadline_ns=int(profile.deadline.nanoseconds),
        lifespan_ns=int(profile.lifespan.nanoseconds),
        liveliness=profile.liveliness.name.lower(),
        liveliness_lease_duration_ns=int(profile.liveliness_lease_duration.nanoseconds),
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions),
    )
