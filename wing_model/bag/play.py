# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Republish a bag with its recorded timing and QoS.

(imports rclpy; not imported by ``wing_model.bag``).

A plain loop (no executor): for each message, sleep until ``wall_start + (log_time - t0) / rate``
and publish the stored CDR bytes unchanged. ``clock_hz > 0`` also publishes ``/clock`` (bag time)
at that rate so ``use_sim_time`` nodes follow the bag; ticks the loop could not keep up with are
skipped, not caught up. Damaged chunks are skipped (one ``warn`` line each, from the check before
playing).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
import math
from pathlib import Path
import re
import signal
import time

from wing_model.bag.reader import bag_info, iter_messages, message_class
from wing_model.errors import UserError
from wing_model.ros_env import ensure_ros_environment


def parse_remaps(remaps: list[str]) -> dict[str, str]:
    """``['old:=new', ...]`` -> ``{old: new}``; UserError for a malformed entry."""
    out = {}
    for item in remaps or []:
        old, sep, new = item.partition(':=')
        if not sep or not old or not new:
            raise UserError(
                f'--remap {item!r}: expected OLD:=NEW, e.g. /setpoints:=/replay/setpoints'
            )
        out[old] = new
    return out


def _qos(profiles: list[dict]):
    """Return the profile a player's publisher offers for a topic recorded with ``profiles``."""
    from wing_model.bag.qos import playback_profile
    from wing_model.nodes.common import qos_profile

    return qos_profile(playback_profile(profiles))


def _clock_qos():
    """
    /clock of the player.

    The graph's clock profile with rclpy's default depth 10 (as before).
    """
    from wing_model.interfaces.qos import CLOCK
    from wing_model.nodes.common import qos_profile

    return qos_profile(CLOCK.with_depth(10))


@dataclass
class PlayResult:
    counts: dict[str, int] = field(default_factory=dict)  #: messages published per (output) topic
    problems: list[str] = field(default_factory=list)  #: damage found in the bag, one line each
    damaged_chunks: int = 0  #: chunks skipped as unreadable


def _check(flag: str, value: float, ok: bool, allowed: str) -> None:
    if not (math.isfinite(value) and ok):
        raise UserError(f'{flag} {value}: expected {allowed}')


def play(
    bag: str | Path,
    *,
    rate: float = 1.0,
    loop: bool = False,
    topics: list[str] | None = None,
    exclude: str = '',
    start_offset: float = 0.0,
    clock_hz: float = 0.0,
    remap: list[str] | None = None,
    wait_for_subscribers: float = 0.0,
    warn: Callable[[str], None] | None = None,
) -> PlayResult:
    """
    Play ``bag`` and return the messages published per (output) topic.

    Stops cleanly on SIGINT/SIGTERM. All numbers must be finite (``wing-model bag play`` also
    bounds them, docs/bags.md).

    Parameters
    ----------
    bag
        bag directory (rosbag2 layout) or .mcap file.
    topics, exclude
        topics to play (None = all) and a regex of topics never to play.
    remap
        input topic -> output topic.
    rate
        playback speed factor (> 0).
    start_offset
        seconds of bag time to skip (0 up to the bag's duration).
    loop
        play again from the start until stopped.
    clock_hz
        /clock publish rate in Hz (0 = off).
    wait_for_subscribers
        wall seconds to wait for every output topic to have a subscriber before starting
        (0 = do not wait).
    warn
        gets one line per damaged part of the bag (default: printed).

    """
    _check('--rate', rate, rate > 0, 'a speed factor > 0')
    _check('--start-offset', start_offset, start_offset >= 0, 'seconds >= 0')
    _check('--clock', clock_hz, clock_hz >= 0, 'a rate >= 0 Hz (0 = off)')
    _check(
        '--wait-for-subscribers', wait_for_subscribers, wait_for_subscribers >= 0, 'seconds >= 0'
    )
    try:
        excl = re.compile(exclude) if exclude else None
    except re.error as exc:
        raise UserError(f'--exclude {exclude!r}: not a valid regular expression ({exc})') from None
    remaps = parse_remaps(remap or [])
    info = bag_info(bag)
    result = PlayResult(problems=info.problems, damaged_chunks=info.damaged_chunks)
    for line in info.problems:
        (warn or print)(line)
    if info.start_ns is not None and start_offset * 1e9 > info.end_ns - info.start_ns:
        raise UserError(
            f'--start-offset {start_offset:g}: the bag is only '
            f'{(info.end_ns - info.start_ns) / 1e9:.3f} s '
            'long; expected 0 up to that'
        )
    chosen = {
        name: t
        for name, t in info.topics.items()
        if (not topics or name in topics) and not (excl and excl.search(name))
    }
    if topics and (unknown := sorted(set(topics) - set(info.topics))):
        raise UserError(f'--topics: {unknown} not in bag (it has {sorted(info.topics)})')
    classes = {
        name: message_class(t.type_name) for name, t in chosen.items()
    }  # UserError if missing
    if info.start_ns is None or not chosen:
        return result

    ensure_ros_environment()
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from rosgraph_msgs.msg import Clock

    stop: list[int] = []
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    previous = {
        s: signal.signal(s, lambda signum, _f: stop.append(signum))
        for s in (signal.SIGINT, signal.SIGTERM)
    }
    counts = result.counts = {remaps.get(n, n): 0 for n in chosen}
    try:
        node = rclpy.create_node('bag_player')
        pubs = {
            n: node.create_publisher(
                classes[n], remaps.get(n, n), _qos(chosen[n].offered_qos_profiles)
            )
            for n in chosen
        }
        clock_pub = node.create_publisher(Clock, '/clock', _clock_qos()) if clock_hz > 0 else None
        deadline = time.monotonic() + wait_for_subscribers
        while wait_for_subscribers > 0 and not stop and time.monotonic() < deadline:
            if all(p.get_subscription_count() > 0 for p in pubs.values()):
                break
            time.sleep(0.01)
        t0 = info.start_ns + int(start_offset * 1e9)
        while not stop:
            wall0 = time.monotonic()
            next_clock = wall0
            published = sum(counts.values())
            for topic, _type, log_ns, _pub_ns, data in iter_messages(bag, list(chosen)):
                if log_ns < t0:
                    continue
                due = wall0 + (log_ns - t0) / 1e9 / rate
                while not stop:
                    now = time.monotonic()
                    if clock_pub is not None and next_clock <= min(now, due):
                        bag_ns = t0 + int((next_clock - wall0) * rate * 1e9)
                        clock_pub.publish(
                            Clock(clock=rclpy.time.Time(nanoseconds=bag_ns).to_msg())
                        )
                        next_clock += 1.0 / clock_hz
                        # fallen behind (slow publish): skip ticks, do not catch up
                        if next_clock <= now:
                            next_clock = now + 1.0 / clock_hz
                        continue
                    if now >= due:
                        break
                    wake = due if clock_pub is None else min(due, next_clock)
                    time.sleep(min(max(0.0, wake - now), 0.05))
                if stop:
                    break
                if clock_pub is not None:
                    clock_pub.publish(Clock(clock=rclpy.time.Time(nanoseconds=log_ns).to_msg()))
                pubs[topic].publish(data)
                counts[remaps.get(topic, topic)] += 1
            # a pass that plays nothing would spin
            if not loop or sum(counts.values()) == published:
                break
        from rclpy.duration import Duration

        for p in pubs.values():
            p.wait_for_all_acked(Duration(seconds=10))
        node.destroy_node()
    finally:
        if rclpy.ok():
            rclpy.shutdown()
        for s, handler in previous.items():
            signal.signal(s, handler)
    return result
