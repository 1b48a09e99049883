# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``wing-model`` commands in a child process, and the ROS domains of the suite's range."""

from __future__ import annotations

import os
from pathlib import Path
import subprocess
import sys

from wing_model.graph import domain as dom


def range_env() -> str:
    return os.environ.get(dom.RANGE_VARIABLE, '1-100')


def cli(
    args: list[str], env: dict, cwd: Path, timeout: float = 180
) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'wing_model.cli.main', *args],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def gone(pid: int) -> bool:
    """Return whether the process has ended (a zombie waiting for a reaper counts as ended)."""
    try:
        status = Path(f'/proc/{pid}/status').read_text()
    except OSError:
        return True
    return '\nState:\tZ' in status or '\nState:\tX' in status


def free_test_domain() -> int:
    """
    Return a domain of the suite's range that is free now.

    It is not reserved: the caller binds what it needs.
    """
    lo, hi = dom.domain_range({dom.RANGE_VARIABLE: range_env()})
    taken = dom.free_domain(lo, hi, dom.RESERVE_CLAIM, lo + os.getpid() % (hi - lo + 1))
    assert taken is not None
    taken.close()
    return taken.domain


def console_script(name: str) -> Path:
    """
    Return the installed console script ``name``.

    Beside the interpreter (pip, a venv), on PATH, or in ``<prefix>/lib/wing_model/`` of an ament
    prefix (colcon installs ament_python scripts there).
    """
    import shutil

    candidates = [Path(sys.executable).parent / name]
    if (found := shutil.which(name)) is not None:
        candidates.append(Path(found))
    candidates += [
        Path(p) / 'lib' / 'wing_model' / name
        for p in os.environ.get('AMENT_PREFIX_PATH', '').split(':')
        if p
    ]
    for path in candidates:
        if path.is_file() and os.access(path, os.X_OK):
            return path
    raise AssertionError(f'console script {name!r} not found in {[str(c) for c in candidates]}')
