# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model view BAG [--out FILE.rrd] [--web]``: a recorded run as the Rerun view, offline.

The bag is checked first (every chunk read, bounded, CRC-checked): invalid input is one line, exit
2, and nothing is written. A bag with damage (corrupt chunks, a truncated tail) is converted from a
clean copy of its readable messages (``bag info --recover`` into a temporary directory), one
warning line per damaged part; corrupt chunks make the exit status 1. The ``.rrd`` and its light
browser file ``<stem>.overview.rrd`` (:mod:`wing_model.viz.browser`) are written under temporary
names beside ``--out`` and renamed only when the conversion finished; a failure removes them.
``--web`` serves the full ``.rrd`` (for a whole mission serve the browser file instead:
docs/visualisation.md).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
import signal
import sys
import tempfile

from wing_model.cli.output import check_parent_writable
from wing_model.errors import UserError

#: (low, high) of the numeric flags; the rerun_bridge parameters have the same ranges.
RANGES = {
    '--mesh-rate': (0.1, 1000.0, 'Hz'),
    '--force-scale': (0.0001, 10.0, 'm/N'),
    '--web-port': (1, 65535, ''),
    '--grpc-port': (1, 65535, ''),
}


def _number(text: str, flag: str) -> float:
    lo, hi, unit = RANGES[flag]
    allowed = (
        f'{"a port number" if not unit else "a number"} from {lo:g} to {hi:g} {unit}'.rstrip()
    )
    try:
        value = float(text) if unit else int(text)
    except (TypeError, ValueError):
        value = math.nan
    if not math.isfinite(value) or not lo <= value <= hi:
        raise UserError(f'{flag} {text!r}: expected {allowed}')
    return value


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        'view',
        help='convert a recorded bag into the Rerun view (.rrd), optionally serve it to a browser',
        description='Convert a recorded run (rosbag2 MCAP directory or .mcap '
        'file) into the same Rerun view '
        'the live rerun_bridge produces. Open the result with `rerun FILE.rrd`.',
    )
    p.add_argument('bag', type=Path, help='bag directory or .mcap file')
    p.add_argument(
        '--out',
        type=Path,
        default=None,
        help='output .rrd (default: <bag>.rrd beside the bag directory/file)',
    )
    p.add_argument(
        '--web',
        action='store_true',
        help='after converting, serve the web viewer on 127.0.0.1 until Ctrl-C',
    )
    p.add_argument(
        '--web-port', default='9090', help='web viewer HTTP port, 1-65535 (default 9090)'
    )
    p.add_argument(
        '--grpc-port',
        default='9876',
        help='gRPC port of the served recording, 1-65535 (default 9876)',
    )
    p.add_argument(
        '--mesh-rate',
        default='30',
        dest='mesh_rate_hz',
        help='3D wing animation rate in simulated time, 0.1-1000 Hz (default 30)',
    )
    p.add_argument(
        '--force-scale', default='0.02', help='force arrow length per newton, 0.0001-10 m/N'
    )
    p.set_defaults(func=run)


def default_output(bag: Path) -> Path:
    bag = bag.resolve()
    return bag.with_name((bag.stem if bag.suffix == '.mcap' else bag.name) + '.rrd')


def _check_output(out: Path) -> None:
    if out.suffix != '.rrd':
        raise UserError(f'rerun output {str(out)!r}: expected a file name ending in .rrd')
    if not out.parent.is_dir():
        raise UserError(f'rerun output {str(out)!r}: directory {str(out.parent)!r} does not exist')
    if out.is_dir():
        raise UserError(f'rerun output {str(out)!r}: is a directory')
    check_parent_writable(out, f'rerun output {str(out)!r}')


def _convert(source: Path, out: Path, args):
    """
    Convert into temporary ``.rrd`` files beside ``out`` (the recording and its browser file).

    Rename them to ``out`` and ``<stem>.overview.rrd`` only when finished.
    """
    from wing_model.viz.browser import browser_path
    from wing_model.viz.convert import convert_bag
    from wing_model.viz.sinks import open_recording

    partial = out.with_name(f'.{out.stem}.{os.getpid()}.partial.rrd')
    partial_browser = browser_path(partial)
    target = None
    try:
        target = open_recording('file', partial, browser_output=partial_browser)
        result = convert_bag(
            source,
            target.recording,
            mesh_rate_hz=args.mesh_rate_hz,
            force_scale=args.force_scale,
            browser=target.browser,
        )
        target.close()
        target = None
        os.replace(partial_browser, browser_path(out))
        os.replace(partial, out)
        return result
    finally:
        if target is not None:
            try:
                target.close()
            except Exception:  # noqa: BLE001 - already failing: the removal below matters
                pass
        partial.unlink(missing_ok=True)
        partial_browser.unlink(missing_ok=True)


def run(args) -> int:
    from wing_model.bag import bag_info, recover
    from wing_model.viz.browser import browser_path
    from wing_model.viz.sinks import start_web_server, web_url

    web_port, grpc_port = (
        int(_number(args.web_port, '--web-port')),
        int(_number(args.grpc_port, '--grpc-port')),
    )
    args.mesh_rate_hz = _number(args.mesh_rate_hz, '--mesh-rate')
    args.force_scale = _number(args.force_scale, '--force-scale')
    if not args.bag.exists():
        raise UserError(f'BAG {str(args.bag)!r}: no such file or directory')
    out = args.out if args.out is not None else default_output(args.bag)
    _check_output(out)
    info = bag_info(args.bag)  # UserError for invalid input: nothing written yet
    for line in info.problems:
        print(f'wing-model view: warning: {line}', file=sys.stderr)
    if any(scan.damage for scan in info.files):
        with tempfile.TemporaryDirectory(prefix='wing_model_view_') as tmp:
            clean = recover(args.bag, Path(tmp) / 'readable')
            result = _convert(clean.bag_dir, out, args)
    else:
        result = _convert(args.bag, out, args)
    print(
        f'wrote {out} ({result.messages} messages, {result.skipped} of other topics skipped) and '
        f'the browser file {browser_path(out)}; open it with: rerun {out}'
    )
    code = 1 if info.damaged_chunks else 0
    if not args.web:
        return code
    server = start_web_server(grpc_port, web_port, out)
    print(f'web viewer: {web_url(web_port, grpc_port)}  (Ctrl-C to stop)', flush=True)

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
    return code
