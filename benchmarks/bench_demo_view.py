# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Time until the web viewer draws the plots of a whole-mission recording (tracker issue 15).

1. Writes the browser file (``<stem>.overview.rrd``, :mod:`wing_model.viz.browser`) of a run of
   the guillemot demo's size and shape (``--duration`` s of simulated time, default 3732 s, 360 Hz
   samples) through :class:`wing_model.viz.logger.RunLogger`
   (:func:`wing_model.viz.synthetic.write_mission_shaped`); with ``--full`` the full ``.rrd``
   (~15 M full-rate rows, minutes to write) beside it and ``--serve full`` serves that one
   instead. Or takes ``--rrd FILE`` (e.g. a `make demo` ``.overview.rrd``).
2. Serves it with ``rerun --serve-web`` bound to 127.0.0.1, opens it in headless Chromium (Debian's
   /usr/bin/chromium via test/web/screenshot.mjs, software rendering; never downloads a browser)
   and reports the seconds from starting the server until a screenshot shows the plots (line and
   envelope pixels in the plot area, test/web/pixels.py), printing every screenshot's count.

Usage::

    python benchmarks/bench_demo_view.py [--duration 3732] [--full] [--serve browser|full]
        [--rrd FILE] [--timeout 300] [--keep DIR] [--json]

Goal: first drawn plot within 60 s. The machine's load average is printed with the figures.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = Path(__file__).resolve().parents[1]
WEB_DIR = ROOT / 'test' / 'web'
CHROMIUM = Path('/usr/bin/chromium')
sys.path.insert(0, str(WEB_DIR))
from pixels import drawn, plot_pixels  # noqa: E402  (test/web/pixels.py, shared with the tests)


def write_recording(out: Path | None, browser: Path, duration: float = 3732.0) -> dict:
    """Write a demo-shaped browser file (and the full ``.rrd`` at ``out``); return figures."""
    from wing_model.viz.synthetic import write_mission_shaped

    t0 = time.monotonic()
    samples = write_mission_shaped(out, browser, duration)
    result = {
        'samples_per_series': samples,
        'write_s': time.monotonic() - t0,
        'browser_mb': browser.stat().st_size / 1e6,
    }
    if out is not None:
        result['full_rate_rows'] = 11 * samples
        result['full_mb'] = out.stat().st_size / 1e6
    return result


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def _settled(history: list[dict[str, int]], shots: int = 3) -> bool:
    """Tell whether the last ``shots`` pixel counts agree within 1 % (the whole run is drawn)."""
    if len(history) < shots:
        return False
    last = history[-shots:]
    return all(max(h[k] for h in last) <= 1.01 * min(h[k] for h in last) for k in last[0])


def time_to_plot(rrd: Path, shot: Path, timeout: float = 300.0, settle: bool = False) -> dict:
    """
    Serve ``rrd`` on 127.0.0.1 and screenshot it every 2 s.

    Return the seconds until the plots are drawn (or None); with ``settle`` also until the
    drawn pixels stop changing (the viewer has ingested the whole file), ``settled_s``.
    """
    from wing_model.viz.sinks import start_web_server, web_url

    web_port, grpc_port = free_port(), free_port()
    t0 = time.monotonic()
    server = start_web_server(grpc_port, web_port, rrd)
    browser = None
    found: dict[str, int] = {}
    drawn_s = settled_s = None
    history: list[dict[str, int]] = []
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
                print(f'  {time.monotonic() - t0:6.1f} s: {found}', flush=True)
                if drawn_s is None and drawn(found):
                    drawn_s = time.monotonic() - t0
                    shutil.copy(shot, shot.with_name(f'{shot.stem}.first.png'))
                history.append(found)
                if drawn_s is not None and (not settle or _settled(history)):
                    settled_s = time.monotonic() - t0 if settle else None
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
        'settled_s': settled_s,
        'pixels': found,
        'browser_stderr': stderr[-2000:],
        'ports': (web_port, grpc_port),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=3732.0)
    ap.add_argument('--full', action='store_true', help='also write the full .rrd (minutes)')
    ap.add_argument('--serve', choices=('browser', 'full'), default='browser')
    ap.add_argument('--rrd', type=Path, default=None)
    ap.add_argument('--timeout', type=float, default=300.0)
    ap.add_argument(
        '--keep', type=Path, default=None, help='directory for the .rrd and screenshot'
    )
    ap.add_argument(
        '--settle', action='store_true', help='also time until the drawn plots stop changing'
    )
    ap.add_argument('--json', action='store_true')
    args = ap.parse_args()
    if not CHROMIUM.is_file() or not (WEB_DIR / 'node_modules' / 'playwright-core').is_dir():
        raise SystemExit('needs /usr/bin/chromium and `npm ci` in test/web')
    if args.serve == 'full' and not args.full and args.rrd is None:
        raise SystemExit('--serve full needs --full')
    work = args.keep or Path(tempfile.mkdtemp(prefix='bench-demo-view-'))
    work.mkdir(parents=True, exist_ok=True)
    result: dict = {'load_before': os.getloadavg()}
    rrd = args.rrd
    if rrd is None:
        full = work / 'demo.rrd' if args.full else None
        rrd = work / 'demo.overview.rrd'
        result.update(write_recording(full, rrd, args.duration))
        if args.serve == 'full':
            rrd = full
        result['load_written'] = os.getloadavg()
    result['served'] = str(rrd)
    result['rrd_mb'] = rrd.stat().st_size / 1e6
    result.update(time_to_plot(rrd, work / 'demo_view.png', args.timeout, args.settle))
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
