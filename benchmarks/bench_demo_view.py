# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Time until the web viewer draws the plots of a whole-mission recording (tracker issue 15).

1. Writes a recording of the guillemot demo's size and shape (``--duration`` s of simulated time,
   default 3732 s, 360 Hz samples: ~15 M full-rate rows) through
   :class:`wing_model.viz.logger.RunLogger` (:func:`wing_model.viz.synthetic.log_mission_shaped`),
   or takes ``--rrd FILE`` (e.g. a `make demo` one).
2. Serves it with ``rerun --serve-web`` bound to 127.0.0.1, opens it in headless Chromium (Debian's
   /usr/bin/chromium via test/web/screenshot.mjs, software rendering; never downloads a browser)
   and reports the seconds from starting the server until a screenshot shows the joint-angle plots
   (starboard green and port red line pixels, > ``MIN_PIXELS`` each).

Usage::

    python benchmarks/bench_demo_view.py [--duration 3732] [--rrd FILE] [--timeout 300]
        [--keep DIR] [--json]

Goal: first drawn plot within 60 s. The machine's load average is printed with the figures.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import socket
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
WEB_DIR = ROOT / 'test' / 'web'
CHROMIUM = Path('/usr/bin/chromium')
MIN_PIXELS = 200


def write_recording(out: Path, duration: float = 3732.0) -> dict:
    """Write a demo-shaped ``.rrd`` at ``out``; return rows, seconds and MB."""
    from wing_model.viz.convert import default_geometry
    from wing_model.viz.logger import RunLogger
    from wing_model.viz.sinks import open_recording
    from wing_model.viz.synthetic import log_mission_shaped

    t0 = time.monotonic()
    target = open_recording('file', out)
    logger = RunLogger(target.recording, default_geometry())
    samples = log_mission_shaped(logger, duration=duration)
    target.close()
    return {
        'samples_per_series': samples,
        'full_rate_rows': 11 * samples,
        'write_s': time.monotonic() - t0,
        'rrd_mb': out.stat().st_size / 1e6,
    }


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def colour_pixels(png: Path, rgb, tol: int = 30) -> int:
    import matplotlib.image

    img = (matplotlib.image.imread(png)[..., :3] * 255).astype(int)
    return int(np.all(np.abs(img - np.array(rgb[:3])) <= tol, axis=-1).sum())


def plot_pixels(png: Path) -> dict[str, int]:
    from wing_model.viz import entities as ent

    return {side: colour_pixels(png, ent.WING_COLOR[side]) for side in ('starboard', 'port')}


def time_to_plot(rrd: Path, shot: Path, timeout: float = 300.0) -> dict:
    """
    Serve ``rrd`` on 127.0.0.1 and screenshot it every 2 s.

    Return the seconds until the plots are drawn (or None).
    """
    from wing_model.viz.sinks import start_web_server, web_url

    web_port, grpc_port = free_port(), free_port()
    t0 = time.monotonic()
    server = start_web_server(grpc_port, web_port, rrd)
    browser = None
    found: dict[str, int] = {}
    drawn_s = None
    try:
        browser = subprocess.Popen(
            ['node', 'screenshot.mjs', web_url(web_port, grpc_port), str(shot), str(int(timeout))],
            cwd=WEB_DIR,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        watchdog = threading.Timer(timeout, browser.kill)  # the page may never answer a screenshot
        watchdog.start()
        for line in browser.stdout:  # one line per screenshot
            if line.startswith('SHOT '):
                found = plot_pixels(shot)
                if min(found.values()) > MIN_PIXELS:
                    drawn_s = time.monotonic() - t0
                    break
            if time.monotonic() - t0 > timeout:
                break
        watchdog.cancel()
        stderr = '' if browser.poll() is None else browser.stderr.read()
    finally:
        for proc in (browser, server):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                proc.wait(timeout=30)
    return {
        'first_plot_s': drawn_s,
        'pixels': found,
        'browser_stderr': stderr[-2000:],
        'ports': (web_port, grpc_port),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=3732.0)
    ap.add_argument('--rrd', type=Path, default=None)
    ap.add_argument('--timeout', type=float, default=300.0)
    ap.add_argument(
        '--keep', type=Path, default=None, help='directory for the .rrd and screenshot'
    )
    ap.add_argument('--json', action='store_true')
    args = ap.parse_args()
    if not CHROMIUM.is_file() or not (WEB_DIR / 'node_modules' / 'playwright-core').is_dir():
        raise SystemExit('needs /usr/bin/chromium and `npm ci` in test/web')
    work = args.keep or Path(tempfile.mkdtemp(prefix='bench-demo-view-'))
    work.mkdir(parents=True, exist_ok=True)
    result: dict = {'load_before': os.getloadavg()}
    rrd = args.rrd
    if rrd is None:
        rrd = work / 'demo.rrd'
        result.update(write_recording(rrd, args.duration))
    result['rrd_mb'] = rrd.stat().st_size / 1e6
    result.update(time_to_plot(rrd, work / 'demo_view.png', args.timeout))
    result['load_after'] = os.getloadavg()
    result['screenshot'] = str(work / 'demo_view.png')
    for key, value in result.items():
        if key != 'browser_stderr':
            print(f'{key}: {value}')
    if args.json:
        print(json.dumps(result))
    sys.exit(0 if result['first_plot_s'] is not None else 1)


if __name__ == '__main__':
    main()
