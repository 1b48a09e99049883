# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Issue 15's acceptance test: the demo's browser file draws its plots in headless Chromium.

A browser file (``<stem>.overview.rrd``, :mod:`wing_model.viz.browser`) of a run of the
guillemot demo's size and shape (3732 s simulated, 360 Hz:
:func:`wing_model.viz.synthetic.log_mission_shaped`) is written the fast way (alone: the full-rate
rows are not written, the file is the same as beside a full recording,
test/unit/test_viz_browser.py), served with ``rerun --serve-web`` on 127.0.0.1 and opened in
headless Chromium (Debian's /usr/bin/chromium and playwright-core from test/web, as
test_viz_web.py; skips with the reason when either is missing, never downloads a browser). The
plots must be drawn: line and envelope pixels in the plot area of a screenshot
(test/web/pixels.py).
"""

from __future__ import annotations

from pathlib import Path
import shutil
import socket
import subprocess
import time

import pytest
from web.pixels import drawn, plot_pixels
from wing_model.viz.sinks import start_web_server, web_url
from wing_model.viz.synthetic import write_mission_shaped

WEB_DIR = Path(__file__).resolve().parents[1] / 'web'
ARTIFACTS = Path(__file__).resolve().parents[2] / 'test-artifacts'
CHROMIUM = Path('/usr/bin/chromium')
DEMO_S = 3732.0  # simulated seconds of the guillemot demo mission
BROWSER_WAIT_S = 180  # the test's share of pytest's 300 s; the goal (60 s) is benchmarked


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def _listeners(port: int) -> list[str]:
    out = subprocess.run(
        ['ss', '-ltnH', f'sport = :{port}'], capture_output=True, text=True
    ).stdout
    return [line.split()[3] for line in out.splitlines() if line.strip()]


@pytest.mark.skipif(
    not CHROMIUM.is_file(), reason='Debian chromium not installed (apt-get install chromium)'
)
@pytest.mark.skipif(
    not (WEB_DIR / 'node_modules' / 'playwright-core').is_dir() or shutil.which('node') is None,
    reason='playwright-core not installed: run `npm ci` in test/web (needs node)',
)
def test_demo_sized_browser_file_draws_its_plots(tmp_path):
    light = tmp_path / 'guillemot.overview.rrd'
    assert write_mission_shaped(None, light, duration=DEMO_S) == int(DEMO_S * 360)
    assert light.stat().st_size < 30e6  # a few MB: the full recording is ~400 MB
    web_port, grpc_port = _free_port(), _free_port()
    server = start_web_server(grpc_port, web_port, light)
    browser = None
    try:
        assert _listeners(web_port) == [f'127.0.0.1:{web_port}']
        assert _listeners(grpc_port) == [f'127.0.0.1:{grpc_port}']
        ARTIFACTS.mkdir(exist_ok=True)
        shot = ARTIFACTS / 'web_demo_view.png'
        browser = subprocess.Popen(
            [
                'node',
                'screenshot.mjs',
                web_url(web_port, grpc_port),
                str(shot),
                str(BROWSER_WAIT_S),
            ],
            cwd=WEB_DIR,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.monotonic() + BROWSER_WAIT_S
        found: dict[str, int] = {}
        for line in browser.stdout:  # one line per screenshot (or BUSY), every 2 s
            if line.startswith('SHOT '):
                found = plot_pixels(shot)
                if drawn(found):
                    break
            if time.monotonic() > deadline:
                break
        assert drawn(found), (
            f'plots of the demo-sized browser file not drawn (see {shot}): {found} '
            f'{"" if browser.poll() is None else browser.stderr.read()}'
        )
    finally:
        for proc in (browser, server):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                proc.wait(timeout=30)
