# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
QoS profiles in rosbag2's metadata form (ROS-free).

The text form of :mod:`wing_model.interfaces.qos`.

A profile is a plain dict with rosbag2 v9 keys and lower-case policy names::

    {history: keep_last, depth: 10, reliability: reliable, durability: volatile,
     deadline: {sec, nsec}, lifespan: {sec, nsec}, liveliness: automatic,
     liveliness_lease_duration: {sec, nsec}, avoid_ros_namespace_conventions: false}

``metadata.yaml`` (version 9) stores a list of them; the MCAP channel metadata key
``offered_qos_profiles`` stores the same list as YAML text. Infinite durations are
``{sec: 9223372036, nsec: 854775807}`` (2**63 - 1 ns) as rosbag2 writes them.
"""

from __future__ import annotations

# INFINITE_NS: part of this module's interface.
from wing_model.interfaces.qos import (  # noqa: F401
    BEST_EFFORT,
    from_attributes,
    INFINITE_NS,
    Qos,
    RELIABLE,
    TRANSIENT_LOCAL,
    VOLATILE,
)
from wing_model.interfaces.stamps import NS_PER_S, split_ns
import yaml

# libyaml's emitter (same text, ~10x faster than the pure-Python one; pure Python where libyaml is
# missing)
SAFE_DUMPER = getattr(yaml, 'CSafeDumper', yaml.SafeDumper)

_POLICY_KEYS = ('history', 'reliability', 'durability', 'liveliness')
_DURATION_KEYS = ('deadline', 'lifespan', 'liveliness_lease_duration')
_LEGACY = {  # rosbag2 <= v8 stored enum integers
    'history': ['system_default', 'keep_last', 'keep_all', 'unknown'],
    'reliability': ['system_default', 'reliable', 'best_effort', 'unknown', 'best_available'],
    'durability': ['system_default', 'transient_local', 'volatile', 'unknown', 'best_available'],
    'liveliness': [
        'system_default',
        'automatic',
        '',
        'manual_by_topic',
        'unknown',
        'best_available',
    ],
}


def duration_dict(nanoseconds: int) -> dict:
    """``{sec, nsec}`` of a duration given in ns (int)."""
    sec, nsec = split_ns(nanoseconds)
    return {'sec': sec, 'nsec': nsec}


def duration_ns(value: dict) -> int:
    """Inverse of :func:`duration_dict` (ns, int)."""
    return int(value.get('sec', 0)) * NS_PER_S + int(value.get('nsec', 0))


def as_dict(q: Qos) -> dict:
    """
    Return the rosbag2 v9 form of a :class:`wing_model.interfaces.qos.Qos`.

    (the one place a profile becomes text).
    """
    return {
        'history': q.history.lower(),
        'depth': int(q.depth),
        'reliability': q.reliability.lower(),
        'durability': q.durability.lower(),
        'deadline': duration_dict(q.deadline_ns),
        'lifespan': duration_dict(q.lifespan_ns),
        'liveliness': q.liveliness.lower(),
        'liveliness_lease_duration': duration_dict(q.liveliness_lease_duration_ns),
        'avoid_ros_namespace_conventions': bool(q.avoid_ros_namespace_conventions),
    }


def from_dict(profile: dict) -> Qos:
    """Inverse of :func:`as_dict` (for a profile already normalised by :func:`parse_profiles`)."""
    return Qos(
        reliability=profile['reliability'],
        durability=profile['durability'],
        history=profile['history'],
        depth=int(profile['depth']),
        deadline_ns=duration_ns(profile['deadline']),
        lifespan_ns=duration_ns(profile['lifespan']),
        liveliness=profile['liveliness'],
        liveliness_lease_duration_ns=duration_ns(profile['liveliness_lease_duration']),
        avoid_ros_namespace_conventions=bool(profile['avoid_ros_namespace_conventions']),
    )


def profile_dict(
    history: str = 'keep_last',
    depth: int = 10,
    reliability: str = 'reliable',
    durability: str = 'volatile',
    deadline_ns: int = INFINITE_NS,
    lifespan_ns: int = INFINITE_NS,
    liveliness: str = 'automatic',
    liveliness_lease_duration_ns: int = INFINITE_NS,
    avoid_ros_namespace_conventions: bool = False,
) -> dict:
    """One QoS profile in rosbag2 v9 form; durations in ns."""
    return as_dict(
        Qos(
            reliability=reliability,
            durability=durability,
            history=history,
            depth=depth,
            deadline_ns=deadline_ns,
            lifespan_ns=lifespan_ns,
            liveliness=liveliness,
            liveliness_lease_duration_ns=liveliness_lease_duration_ns,
            avoid_ros_namespace_conventions=avoid_ros_namespace_conventions,
        )
    )


def qos_to_dict(qos) -> dict:
    """
    rosbag2 v9 profile dict of an rclpy ``QoSProfile``.

    (attributes only: no rclpy import here).
    """
    return as_dict(from_attributes(qos))


#: Depth at least kept by a player's publishers (a late subscriber of a transient-local topic gets
#: them).
PLAYBACK_DEPTH = 1000


def playback_profile(profiles: list[dict]) -> Qos:
    """
    Return what ``bag play`` offers for a topic recorded with ``profiles``.

    The first publisher's reliability and durability (reliable, volatile when none was recorded),
    keep last max(its depth, 1000).
    """
    p = profiles[0] if profiles else {'reliability': RELIABLE, 'durability': VOLATILE, 'depth': 10}
    return Qos(
        reliability=BEST_EFFORT if p['reliability'] == BEST_EFFORT else RELIABLE,
        durability=TRANSIENT_LOCAL if p['durability'] == TRANSIENT_LOCAL else VOLATILE,
        depth=max(int(p.get('depth', 10)), PLAYBACK_DEPTH),
    )


def dump_profiles(profiles: list[dict]) -> str:
    """YAML text of a profile list (the MCAP channel ``offered_qos_profiles`` value)."""
    if not profiles:
        return ''
    return yaml.dump(
        list(profiles), Dumper=SAFE_DUMPER, default_flow_style=False, sort_keys=False
    ).strip()


def parse_profiles(value: str | list | None) -> list[dict]:
    """Profiles from YAML text or a list, accepting rosbag2 v9 names and older enum integers."""
    items = yaml.safe_load(value) if isinstance(value, str) else value
    out = []
    for item in items or []:
        prof = dict(item)
        for key in _POLICY_KEYS:
            val = prof.get(key, 'system_default')
            if isinstance(val, int):
                names = _LEGACY[key]
                val = names[val] if 0 <= val < len(names) else 'unknown'
            prof[key] = str(val).lower()
        for key in _DURATION_KEYS:
            prof[key] = duration_dict(
                duration_ns(prof.get(key) or {'sec': 9223372036, 'nsec': 854775807})
            )
        prof['depth'] = int(prof.get('depth', 0))
        prof['avoid_ros_namespace_conventions'] = bool(
            prof.get('avoid_ros_namespace_conventions', False)
        )
        out.append(prof)
    return out


def summarize(profiles: list[dict]) -> str:
    """Short text like ``reliable/volatile/keep_last(10)`` for ``bag info``."""
    if not profiles:
        return '-'
    texts = []
    for p in profiles:
        hist = p['history'] if p['history'] != 'keep_last' else f'keep_last({p["depth"]})'
        texts.append(f'{p["reliability"]}/{p["durability"]}/{hist}')
    return ', '.join(sorted(set(texts)))
