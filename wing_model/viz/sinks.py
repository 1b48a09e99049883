# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Where a recording goes.

An ``.rrd`` file (default, headless), a spawned or connected viewer, or the web viewer served on
127.0.0.1 only.

``rr.serve_web_viewer`` binds all interfaces and takes no address, so the web mode runs the
``rerun`` CLI (shipped with rerun-sdk) with ``--serve-web --bind 127.0.0.1`` as a child process: it
hosts the gRPC proxy and the web viewer, and the recording streams to it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import os
from pathlib import Path
import shutil
import subprocess
import sys
import time

import rerun as rr
from wing_model.errors import UserError
from wing_model.viz.blueprint import build_blueprint, build_browser_blueprint

APPLICATION_ID = 'wing_model'
MODES = ('file', 'spawn', 'connect', 'web')
LOOPBACK = '127.0.0.1'


def rerun_executable() -> str:
    """
    Return the ``rerun`` binary bundled with rerun-sdk.

    (``rerun_cli``; not its Python wrapper script, which would not pass signals on), else ``rerun``
    next to this interpreter or on PATH; UserError if none.
    """
    try:
        import rerun_cli

        bundled = Path(rerun_cli.__file__).with_name('rerun')
        if bundled.is_file():
            return str(bundled)
    except ImportError:
        pass
    candidate = Path(sys.executable).with_name('rerun')
    if candidate.is_file():
        return str(candidate)
    found = shutil.which('rerun')
    if found is None:
        raise UserError(
            'rerun CLI: not found next to the Python interpreter or on '
            'PATH (pip install rerun-sdk)'
        )
    return found


def web_url(web_port: int, grpc_port: int) -> str:
    """Browser address of the web viewer showing the proxy's recordings."""
    return (
        f'http://{LOOPBACK}:{web_port}/?url=rerun%2Bhttp%3A%2F%2F{LOOPBACK}%3A{grpc_port}%2Fproxy'
    )


def start_web_server(grpc_port: int, web_port: int, rrd: Path | None = None) -> subprocess.Popen:
    """
    ``rerun --serve-web`` bound to 127.0.0.1 (gRPC proxy + web viewer), optionally serving ``rrd``.

    Returns once both ports accept connections (UserError after 30 s or if the CLI exits).
    """
    cmd = [
        rerun_executable(),
        '--serve-web',
        '--bind',
        LOOPBACK,
        '--port',
        str(grpc_port),
        '--web-viewer-port',
        str(web_port),
    ]
    if rrd is not None:
        cmd.append(str(rrd))
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    import socket

    deadline = time.monotonic() + 30.0
    pending = {grpc_port, web_port}
    while pending:
        if proc.poll() is not None:
            raise UserError(
                f'rerun --serve-web (ports {grpc_port}, {web_port}) exited: '
                f'{(proc.stderr.read() or "").strip().splitlines()[-1:]}'
            )
        if time.monotonic() > deadline:
            proc.terminate()
            raise UserError(f'rerun --serve-web: ports {sorted(pending)} not listening after 30 s')
        for port in list(pending):
            with socket.socket() as s:
                s.settimeout(0.2)
                if s.connect_ex((LOOPBACK, port)) == 0:
                    pending.discard(port)
        time.sleep(0.05)
    return proc


@dataclass
class RecordingTarget:
    """An open recording stream plus what has to be closed with it."""

    recording: rr.RecordingStream
    mode: str
    output: Path | None
    url: str | None = None
    server: subprocess.Popen | None = field(default=None, repr=False)
    browser: rr.RecordingStream | None = None  # the light browser file's stream
    browser_output: Path | None = None

    def close(self, keep_server: bool = False) -> None:
        """Flush and finish the files; stop the web server unless ``keep_server``."""
        for rec in (self.recording, self.browser):
            if rec is not None:
                rec.flush()
                rec.disconnect()
        if self.server is not None and not keep_server:
            self.server.terminate()
            self.server.wait(timeout=10)


def open_recording(
    mode: str = 'file',
    output: str | Path | None = None,
    *,
    connect_url: str | None = None,
    grpc_port: int = 9876,
    web_port: int = 9090,
    recording_id: str | None = None,
    browser_output: str | Path | None = None,
) -> RecordingTarget:
    """
    Return a recording stream with the blueprint, sending to ``mode``.

    It also writes ``output`` when given.

    Parameters
    ----------
    mode
        'file' (needs ``output``), 'spawn' (native viewer), 'connect' (``connect_url`` or the
        default local viewer), 'web' (web viewer on 127.0.0.1:``web_port``, gRPC on
        ``grpc_port``).
    output
        ``.rrd`` path written in every mode when given.
    recording_id
        fixed id (so live and offline files of one run can be merged or compared).
    connect_url
        gRPC URL of a running viewer ('connect'; None = the default local viewer).
    web_port, grpc_port
        ports of the web viewer and its gRPC server ('web'; both bound to 127.0.0.1).
    browser_output
        the light browser file (:mod:`wing_model.viz.browser`) written beside, when given: the
        same recording id, its own blueprint (:attr:`RecordingTarget.browser` is its stream).

    """
    if mode not in MODES:
        raise UserError(f'rerun mode {mode!r}: expected one of {", ".join(MODES)}')
    if mode == 'file' and output is None:
        raise UserError("rerun mode 'file' needs an output .rrd path")
    out = _checked(output)
    light = _checked(browser_output)
    if light is not None and light == out:
        raise UserError(f'rerun browser file {str(light)!r}: the same path as the recording')
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
    blueprint = build_blueprint()
    sinks: list = [rr.FileSink(out)] if out is not None else []
    server = None
    url = None
    if mode == 'spawn':
        rec.spawn(connect=False)
        sinks.append(rr.GrpcSink())
    elif mode == 'connect':
        sinks.append(rr.GrpcSink(connect_url))
    elif mode == 'web':
        server = start_web_server(grpc_port, web_port)
        sinks.append(rr.GrpcSink(f'rerun+http://{LOOPBACK}:{grpc_port}/proxy'))
        url = web_url(web_port, grpc_port)
    try:
        rec.set_sinks(*sinks, default_blueprint=blueprint)
    # e.g. the file cannot be created after all (rerun's message is one line)
    except RuntimeError as exc:
        raise UserError(f'rerun output {str(out)!r}: {str(exc).splitlines()[0]}') from None
    # the same recording id: the native viewer merges the browser file with the full one
    browser = None if light is None else open_browser_file(light, rec.get_recording_id())
    return RecordingTarget(rec, mode, out, url, server, browser, light)


def open_browser_file(path: str | Path, recording_id: str | None = None) -> rr.RecordingStream:
    """
    Return a stream writing the light browser file ``path`` with its blueprint.

    Parameters
    ----------
    path
        ``.rrd`` to write (:mod:`wing_model.viz.browser`).
    recording_id
        the full recording's id, so the two files merge (None: random).

    """
    out = _checked(path)
    browser = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
    try:
        browser.set_sinks(rr.FileSink(out), default_blueprint=build_browser_blueprint())
    except RuntimeError as exc:
        raise UserError(f'rerun output {str(out)!r}: {str(exc).splitlines()[0]}') from None
    return browser


def _checked(output: str | Path | None) -> Path | None:
    """Return ``output`` as a Path after checking it names a writable ``.rrd`` (None: None)."""
    if output is None:
        return None
    out = Path(output)
    if out.suffix != '.rrd':
        raise UserError(f'rerun output {str(out)!r}: expected a file name ending in .rrd')
    if not out.parent.is_dir():
        raise UserError(f'rerun output {str(out)!r}: directory {str(out.parent)!r} does not exist')
    # rerun's FileSink would fail at set_sinks (RuntimeError)
    if not os.access(out.parent, os.W_OK):
        raise UserError(
            f'rerun output {str(out)!r}: directory {str(out.parent)!r} is not writable'
        )
    return out
