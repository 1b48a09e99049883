# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model bag record|info|play``: rosbag2-style MCAP bags without rosbag2.

Every numeric flag is checked here (finite, within the range in its help), so a value that is
accepted cannot make a command run forever; a bad one is one line naming the flag and the range
(exit 2).
Exit status: 0, 2 for a user mistake (bad flag, not a bag), 1 when chunks of the bag were corrupt
(reported one line each, the rest still used).
"""

from __future__ import annotations

import math
import sys

from wing_model.errors import UserError

#: (low, high, unit) of each numeric flag; ``off`` flags also accept 0.
RANGES = {
    '--duration': (0.001, 604800.0, 's'),  # up to a week of wall time
    '--flush-interval': (0.01, 60.0, 's'),  # the recorder's flush_interval parameter range
    '--rate': (0.01, 1000.0, 'x'),
    '--start-offset': (0.0, 1e9, 's'),
    '--clock': (0.1, 1000.0, 'Hz'),
    '--wait-for-subscribers': (0.0, 3600.0, 's'),
}
OFF = {'--clock'}  # 0 = off


def number(
    text: str | float | None, flag: str, ranges: dict = RANGES, off: set = OFF
) -> float | None:
    """``text`` as a finite float inside the flag's range; UserError (one line) otherwise."""
    if text is None:
        return None
    lo, hi, unit = ranges[flag]
    allowed = (
        f'{"0 (off) or " if flag in off else ""}a number from {lo:g} to {hi:g} {unit}'.rstrip()
    )
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise UserError(f'{flag} {text!r}: not a number; expected {allowed}') from None
    if flag in off and value == 0:
        return 0.0
    if not math.isfinite(value) or not lo <= value <= hi:
        raise UserError(f'{flag} {text!r}: out of range; expected {allowed}')
    return value


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        'bag', help='record, inspect and replay MCAP bags (rosbag2 layout)'
    )
    sub = parser.add_subparsers(dest='bag_command', metavar='ACTION')
    sub.required = True

    rec = sub.add_parser(
        'record',
        help='record topics into DIR until Ctrl-C or --duration',
        description='Record topics into DIR until Ctrl-C or --duration (then what is still in '
        'flight is drained and the bag closed). Exit 0; 2 for a bad '
        'flag or parameter or an output '
        'that exists; 1 when a write failed (a full disk): recording stops at once, the bag is '
        'closed as far as there is room and one error line says what it keeps.',
    )
    rec.add_argument('output', metavar='DIR', help='bag directory to create')
    rec.add_argument(
        '--topics', nargs='+', default=[], metavar='TOPIC', help='exact topics (default: all)'
    )
    rec.add_argument('--regex', default='', help='record topics matching this regex')
    rec.add_argument('--exclude', default='', help='skip topics matching this regex')
    rec.add_argument(
        '--duration', default=None, metavar='S', help='stop after S wall seconds (0.001-604800)'
    )
    rec.add_argument(
        '--flush-interval', default='0.5', metavar='S', help='wall s between flushes (0.01-60)'
    )
    rec.add_argument('--use-sim-time', action='store_true', help='log_time from /clock')
    rec.set_defaults(func=_record)

    info = sub.add_parser(
        'info', help='summary of a bag directory or .mcap file (every chunk checked)'
    )
    info.add_argument('path', metavar='DIR|FILE')
    info.add_argument(
        '--quick',
        action='store_true',
        help="trust a closed file's summary: do not read and CRC-check every chunk",
    )
    info.add_argument(
        '--recover',
        metavar='OUT',
        default=None,
        help='write the readable messages to a new bag OUT (says what it dropped and why)',
    )
    info.set_defaults(func=_info)

    play = sub.add_parser('play', help='republish a bag with its recorded timing and QoS')
    play.add_argument('path', metavar='DIR|FILE')
    play.add_argument('--rate', default='1', help='speed factor 0.01-1000 (default 1)')
    play.add_argument('--loop', action='store_true', help='repeat until Ctrl-C')
    play.add_argument('--topics', nargs='+', default=[], metavar='TOPIC', help='only these topics')
    play.add_argument('--exclude', default='', help='skip topics matching this regex')
    play.add_argument(
        '--start-offset',
        default='0',
        metavar='S',
        help="skip the first S s of the bag (0 up to the bag's duration)",
    )
    play.add_argument(
        '--clock', default='0', metavar='HZ', help='publish /clock at HZ, 0.1-1000 (0 = off)'
    )
    play.add_argument(
        '--remap', action='append', default=[], metavar='OLD:=NEW', help='rename a topic'
    )
    play.add_argument(
        '--wait-for-subscribers',
        default='0',
        metavar='S',
        help='wait up to S s (0-3600) until every topic has a subscriber before starting',
    )
    play.set_defaults(func=_play)


def _record(args) -> int:
    duration = number(args.duration, '--duration')
    flush = number(args.flush_interval, '--flush-interval')
    from rclpy.parameter import Parameter
    from wing_model.nodes.recorder import run

    overrides = [
        Parameter('output', value=args.output),
        Parameter('regex', value=args.regex),
        Parameter('exclude', value=args.exclude),
        Parameter('flush_interval', value=float(flush)),
        Parameter('use_sim_time', value=bool(args.use_sim_time)),
    ]
    if args.topics:
        overrides.append(Parameter('topics', value=list(args.topics)))
    return run(args=[], parameter_overrides=overrides, duration=duration)


def _info(args) -> int:
    from wing_model.bag import bag_info, format_info, recover

    info = bag_info(args.path, verify=not args.quick)
    print(format_info(info))
    code = 1 if info.damaged_chunks else 0
    if args.recover:
        result = recover(args.path, args.recover)
        print('\n'.join(result.report()))
        code = 1 if result.dropped_chunks else 0
    return code


def _play(args) -> int:
    rate = number(args.rate, '--rate')
    offset = number(args.start_offset, '--start-offset')
    clock = number(args.clock, '--clock')
    wait = number(args.wait_for_subscribers, '--wait-for-subscribers')
    from wing_model.bag.play import play

    result = play(
        args.path,
        rate=rate,
        loop=args.loop,
        topics=args.topics or None,
        exclude=args.exclude,
        start_offset=offset,
        clock_hz=clock,
        remap=args.remap,
        wait_for_subscribers=wait,
        warn=lambda line: print(f'wing-model bag play: warning: {line}', file=sys.stderr),
    )
    for topic, n in sorted(result.counts.items()):
        print(f'{topic}: {n} messages published')
    return 1 if result.damaged_chunks else 0
