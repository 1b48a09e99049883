"""``wing-model bag record|info|play``: rosbag2-style MCAP bags without rosbag2."""

from __future__ import annotations

import argparse


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r}: must be > 0")
    return value


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser("bag", help="record, inspect and replay MCAP bags (rosbag2 layout)")
    sub = parser.add_subparsers(dest="bag_command", metavar="ACTION")
    sub.required = True

    rec = sub.add_parser("record", help="record topics into DIR until Ctrl-C or --duration")
    rec.add_argument("output", metavar="DIR", help="bag directory to create")
    rec.add_argument("--topics", nargs="+", default=[], metavar="TOPIC", help="exact topics (default: all)")
    rec.add_argument("--regex", default="", help="record topics matching this regex")
    rec.add_argument("--exclude", default="", help="skip topics matching this regex")
    rec.add_argument("--duration", type=_positive, default=None, metavar="S", help="stop after S wall seconds")
    rec.add_argument("--flush-interval", type=_positive, default=0.5, metavar="S", help="wall s between flushes")
    rec.add_argument("--use-sim-time", action="store_true", help="log_time from /clock")
    rec.set_defaults(func=_record)

    info = sub.add_parser("info", help="summary of a bag directory or .mcap file")
    info.add_argument("path", metavar="DIR|FILE")
    info.add_argument("--recover", metavar="OUT", default=None, help="write the readable messages to a new bag OUT")
    info.set_defaults(func=_info)

    play = sub.add_parser("play", help="republish a bag with its recorded timing and QoS")
    play.add_argument("path", metavar="DIR|FILE")
    play.add_argument("--rate", type=_positive, default=1.0, help="speed factor (default 1)")
    play.add_argument("--loop", action="store_true", help="repeat until Ctrl-C")
    play.add_argument("--topics", nargs="+", default=[], metavar="TOPIC", help="only these topics")
    play.add_argument("--exclude", default="", help="skip topics matching this regex")
    play.add_argument("--start-offset", type=float, default=0.0, metavar="S", help="skip the first S s of the bag")
    play.add_argument("--clock", type=float, default=0.0, metavar="HZ", help="publish /clock at HZ (0 = off)")
    play.add_argument("--remap", action="append", default=[], metavar="OLD:=NEW", help="rename a topic")
    play.add_argument(
        "--wait-for-subscribers", type=float, default=0.0, metavar="S",
        help="wait up to S s until every topic has a subscriber before starting",
    )
    play.set_defaults(func=_play)


def _record(args) -> int:
    from rclpy.parameter import Parameter

    from wing_model.nodes.recorder import run

    overrides = [
        Parameter("output", value=args.output),
        Parameter("regex", value=args.regex),
        Parameter("exclude", value=args.exclude),
        Parameter("flush_interval", value=float(args.flush_interval)),
        Parameter("use_sim_time", value=bool(args.use_sim_time)),
    ]
    if args.topics:
        overrides.append(Parameter("topics", value=list(args.topics)))
    return run(args=[], parameter_overrides=overrides, duration=args.duration)


def _info(args) -> int:
    from wing_model.bag import bag_info, format_info, recover

    info = bag_info(args.path)
    print(format_info(info))
    if args.recover:
        writer = recover(args.path, args.recover)
        print(f"recovered {writer.message_count} messages into {writer.bag_dir}")
    return 0


def _play(args) -> int:
    from wing_model.bag.play import play

    counts = play(
        args.path,
        rate=args.rate,
        loop=args.loop,
        topics=args.topics or None,
        exclude=args.exclude,
        start_offset=args.start_offset,
        clock_hz=args.clock,
        remap=args.remap,
        wait_for_subscribers=args.wait_for_subscribers,
    )
    for topic, n in sorted(counts.items()):
        print(f"{topic}: {n} messages published")
    return 0
