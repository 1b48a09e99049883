"""Helpers of the process tests that run ``wing-model launch`` / ``mission`` (test_faults_isolation,
test_faults_orphans, test_faults_cli_values)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from wing_model.graph import domain as dom

MISSION_YAML = """\
mission:
  name: iso_test
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 2.0}
    - {name: swim, medium: water, speed: 1.5, duration: 2.0, depth: 1.0}
"""
CHUNKS = 8  # 4 s simulated in chunks of 180 samples at 360 Hz


def range_env() -> str:
    return os.environ.get(dom.RANGE_VARIABLE, "1-100")


def cli(args: list[str], env: dict, cwd: Path, timeout: float = 180) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "wing_model.cli.main", *args], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def gone(pid: int) -> bool:
    """The process has ended (a zombie waiting for a reaper counts as ended)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return True
    return "\nState:\tZ" in status or "\nState:\tX" in status


def wait(condition, timeout: float, what: str, proc=None) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if proc is not None:
            assert proc.poll() is None, f"exited early ({proc.returncode}) waiting for {what}"
        assert time.monotonic() < deadline, f"no {what} within {timeout} s"
        time.sleep(0.05)  # polling a condition


def free_test_domain() -> int:
    """A domain of the suite's range, free now (not reserved: the caller binds what it needs)."""
    lo, hi = dom.domain_range({dom.RANGE_VARIABLE: range_env()})
    taken = dom.free_domain(lo, hi, dom.RESERVE_CLAIM, lo + os.getpid() % (hi - lo + 1))
    assert taken is not None
    taken.close()
    return taken.domain


