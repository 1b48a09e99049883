"""Shared test set-up: loopback-only DDS and a private ROS_DOMAIN_ID per test process and test.

Set WING_MODEL_DOMAIN_RANGE="LO-HI" to confine the ids (e.g. when several suites run at once).
"""

from __future__ import annotations

import itertools
import os

import pytest

from wing_model.ros_env import ensure_ros_environment

ensure_ros_environment()

_lo, _hi = (int(x) for x in os.environ.get("WING_MODEL_DOMAIN_RANGE", "1-100").split("-"))
_ids = itertools.count(os.getpid())


def next_domain_id() -> int:
    """A domain id in [lo, hi] not used before by this pytest process (cycles after hi-lo+1 tests)."""
    return _lo + next(_ids) % (_hi - _lo + 1)


os.environ["ROS_DOMAIN_ID"] = str(next_domain_id())


@pytest.fixture
def ros_env() -> dict:
    """Environment for child ROS processes of one test: its own domain id, loopback discovery."""
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(next_domain_id())
    env["PYTHONUNBUFFERED"] = "1"
    return env
