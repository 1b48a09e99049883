"""``wing-model`` commands in a child process, and the ROS domains of the suite's range."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from wing_model.graph import domain as dom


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


def free_test_domain() -> int:
    """A domain of the suite's range, free now (not reserved: the caller binds what it needs)."""
    lo, hi = dom.domain_range({dom.RANGE_VARIABLE: range_env()})
    taken = dom.free_domain(lo, hi, dom.RESERVE_CLAIM, lo + os.getpid() % (hi - lo + 1))
    assert taken is not None
    taken.close()
    return taken.domain


