# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Shared test set-up: loopback-only DDS and a private ROS_DOMAIN_ID per test process and test.

Set WING_MODEL_DOMAIN_RANGE="LO-HI" to confine the ids (e.g. when several suites run at once). Each
id is probed as ``wing-model launch`` / ``mission`` probe a free domain (wing_model.graph.domain):
no UDP socket of the domain's port block is bound on this host, and the suite reserves it by
binding its reservation port (``7403 + 250 d`` on 127.0.0.1) while it uses it, so parallel suites
on one machine never pick the same domain, and a command the suite runs on it (which checks the run
claim, ``7402 + 250 d``) is not refused.
"""

from __future__ import annotations

import itertools
import os

import pytest
from wing_model.graph.domain import Claim, domain_range, free_domain, RESERVE_CLAIM
from wing_model.ros_env import ensure_ros_environment

ensure_ros_environment()

_lo, _hi = domain_range(
    {'WING_MODEL_DOMAIN_RANGE': os.environ.get('WING_MODEL_DOMAIN_RANGE', '1-100')}
)
_ids = itertools.count(os.getpid())
#: the reservations of the latest ids handed out (a test uses one or two; older ones are given
#: back, and a domain whose processes still run stays unused by its bound ports alone)
_recent: list[Claim] = []
KEEP = 4


def next_domain_id() -> int:
    """
    Return a free domain id in [lo, hi], reserved for this pytest process.

    The id was not handed out just before: the search cycles through the range from a per-process
    start. Falls back to the next id in the cycle when every domain of the range is in use.
    """
    first = _lo + next(_ids) % (_hi - _lo + 1)
    taken = free_domain(_lo, _hi, RESERVE_CLAIM, first)
    if taken is None:
        return first
    # the cycle moves past the ids skipped
    for _ in range((taken.domain - first) % (_hi - _lo + 1)):
        next(_ids)
    _recent.append(taken)
    while len(_recent) > KEEP:
        _recent.pop(0).close()
    return taken.domain


os.environ['ROS_DOMAIN_ID'] = str(next_domain_id())
_process_claim = (
    _recent.pop() if _recent else None
)  # this process's own domain: reserved for its whole life


@pytest.fixture
def ros_env() -> dict:
    """Environment for child ROS processes of one test: its own domain id, loopback discovery."""
    env = dict(os.environ)
    env['ROS_DOMAIN_ID'] = str(next_domain_id())
    env['PYTHONUNBUFFERED'] = '1'
    return env


@pytest.fixture
def short_mission(tmp_path):
    """
    Return the process tests' short mission as a file in tmp_path.

    The mission is :data:`support.missions.SHORT_MISSION_YAML`.
    """
    from support.missions import write_mission

    return write_mission(tmp_path, name='iso.yaml')


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Add the faulthandler stacks of nodes that crashed in a failed test to its report."""
    outcome = yield
    report = outcome.get_result()
    if report.when != 'call' or not report.failed:
        return
    from support.crashes import fatal_blocks, logs_named_in

    paths = logs_named_in(str(report.longrepr))
    tmp_path = item.funcargs.get('tmp_path')
    if tmp_path is not None:
        paths += sorted(tmp_path.rglob('*.log'))
    if blocks := fatal_blocks(paths):
        report.sections.append(('node crashes (faulthandler)', '\n\n'.join(blocks)))
