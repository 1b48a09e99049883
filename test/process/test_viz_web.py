# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The web view in a real browser: `wing-model view --web`, headless Chromium, screenshot.

The view is served on 127.0.0.1. Needs Debian's chromium (/usr/bin/chromium) and `npm install` in
test/web (playwright-core, which never downloads a browser); skips with the reason when either is
missing.
"""

from __future__ import annotations

from pathlib import Path
import shutil
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from support.viz import write_bag
from wing_model.viz import entities as ent
from wing_model.viz.synthetic import synthetic_run

WEB_DIR = Path(__file__).resolve().parents[1] / 'web'
ARTIFACTS = Path(__file__).resolve().parents[2] / 'test-artifacts'
CHROMIUM = Path('/usr/bin/chromium')


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def _listeners(port: int) -> list[str]:
    out = subprocess.run(
        ['ss', '-ltnH', f'sport = :{port}'], capture_output=True, text=True
    ).stdout
    return [line.split()[3] for line in out.splitlines() if line.strip()]


def _colour_pixels(png: Path, rgb, tol: int = 30) -> int:
    import matplotlib.image

    img = (matplotlib.image.imread(png)[..., :3] * 255).astype(int)
    return int(np.all(np.abs(img - np.array(rgb[:3])) <= tol, axis=-1).sum())


@pytest.mark.skipif(
    not CHROMIUM.is_file(), reason='Debian chromium not installed (apt-get install chromium)'
)
@pytest.mark.skipif(
    not (WEB_DIR / 'node_modules' / 'playwright-core').is_dir() or shutil.which('node') is None,
    reason='playwright-core not installed: run `npm ci` in test/web (needs node)',
)
def test_web_view_shows_the_recording(tmp_path):
    write_bag(tmp_path / 'run', list(synthetic_run(duration=4.0)))
    web_port, grpc_port = _free_port(), _free_port()
    view = subprocess.Popen(
        [
            sys.executable,
            '-m',
            'wing_model.cli.main',
            'view',
            str(tmp_path / 'run'),
            '--out',
            str(tmp_path / 'run.rrd'),
            '--web',
            '--web-port',
            str(web_port),
            '--grpc-port',
            str(grpc_port),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    browser = None
    try:
        url = None
        for line in view.stdout:
            if line.startswith('web viewer: '):
                url = line.split()[2]
                break
        assert url is not None, view.stderr.read()
        assert _listeners(web_port) == [f'127.0.0.1:{web_port}']
        assert _listeners(grpc_port) == [f'127.0.0.1:{grpc_port}']
        ARTIFACTS.mkdir(exist_ok=True)
        shot = ARTIFACTS / 'web_view.png'
        browser = subprocess.Popen(
            ['node', 'screenshot.mjs', url, str(shot), '150'],
            cwd=WEB_DIR,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.monotonic() + 180
        found = {}
        for line in browser.stdout:  # one line per screenshot, every 2 s
            if line.startswith('SHOT '):
                # the joint-angle plots draw starboard green and port red lines: not on the loading
                # screen
                found = {
                    side: _colour_pixels(shot, ent.WING_COLOR[side])
                    for side in ('starboard', 'port')
                }
                if min(found.values()) > 200 or time.monotonic() > deadline:
                    break
        assert found and min(found.values()) > 200, (
            f'recording not shown (see {shot}): {found} '
            f'{"" if browser.poll() is None else browser.stderr.read()}'
        )
    finally:
        for proc in (browser, view):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                proc.wait(timeout=30)
    assert not _listeners(web_port) and not _listeners(grpc_port)  # the view stopped its server
