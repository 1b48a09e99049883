"""``wing-model view BAG [--out FILE.rrd] [--web]``: a recorded run as the Rerun view, offline."""

from __future__ import annotations

import argparse
import signal
from pathlib import Path

from wing_model.errors import UserError


def _port(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a port number 1-65535")
    return value


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value > 0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number > 0")
    return value


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "view", help="convert a recorded bag into the Rerun view (.rrd), optionally serve it to a browser",
        description="Convert a recorded run (rosbag2 MCAP directory or .mcap file) into the same Rerun view "
                    "the live rerun_bridge produces. Open the result with `rerun FILE.rrd`.")
    p.add_argument("bag", type=Path, help="bag directory or .mcap file")
    p.add_argument("--out", type=Path, default=None,
                   help="output .rrd (default: <bag>.rrd beside the bag directory/file)")
    p.add_argument("--web", action="store_true",
                   help="after converting, serve the web viewer on 127.0.0.1 until Ctrl-C")
    p.add_argument("--web-port", type=_port, default=9090, help="web viewer HTTP port (default 9090)")
    p.add_argument("--grpc-port", type=_port, default=9876, help="gRPC port of the served recording (default 9876)")
    p.add_argument("--mesh-rate", type=_positive, default=30.0, dest="mesh_rate_hz",
                   help="3D wing animation rate in simulated time, Hz (default 30)")
    p.add_argument("--force-scale", type=_positive, default=0.02, help="force arrow length per newton, m/N")
    p.set_defaults(func=run)


def default_output(bag: Path) -> Path:
    bag = bag.resolve()
    return bag.with_name((bag.stem if bag.suffix == ".mcap" else bag.name) + ".rrd")


def run(args) -> int:
    from wing_model.viz.convert import convert_bag
    from wing_model.viz.sinks import open_recording, start_web_server, web_url

    if not args.bag.exists():
        raise UserError(f"BAG {str(args.bag)!r}: no such file or directory")
    out = args.out if args.out is not None else default_output(args.bag)
    target = open_recording("file", out)
    try:
        result = convert_bag(args.bag, target.recording, mesh_rate_hz=args.mesh_rate_hz,
                             force_scale=args.force_scale)
    finally:
        target.close()
    print(f"wrote {out} ({result.messages} messages, {result.skipped} of other topics skipped); "
          f"open it with: rerun {out}")
    if not args.web:
        return 0
    server = start_web_server(args.grpc_port, args.web_port, out)
    print(f"web viewer: {web_url(args.web_port, args.grpc_port)}  (Ctrl-C to stop)", flush=True)

    def _stop(_sig, _frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, _stop)
    try:
        server.wait()
    except KeyboardInterrupt:
        pass
    finally:
        server.terminate()
        server.wait(timeout=10)
    return 0
