# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The recorder's parameters: the ParameterSpec table and its defaults.

:mod:`wing_model.nodes.recorder` declares them.
"""

from __future__ import annotations

import re

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from rclpy.parameter import Parameter  # noqa: I100 (after the ROS environment fix)
from wing_model.nodes import common
from wing_model.nodes.common import ParameterSpec as P


def _regex(value) -> str | None:
    try:
        re.compile(value)
    except re.error as exc:
        return f'not a valid regular expression ({exc})'
    return None


def _compression(value) -> str | None:
    return None if value in ('zstd', 'none') else "allowed are 'zstd' and 'none'"


PARAMETERS = [
    P(
        'output',
        Parameter.Type.STRING,
        common.plain_descriptor(
            'Bag directory to create (must not exist); empty = wing_model_<date>-<time> in the '
            'working directory, as ros2 bag record names one.',
            read_only=True,
        ),
    ),
    P(
        'topics',
        Parameter.Type.STRING_ARRAY,
        common.plain_descriptor(
            'Exact topic names to record; empty with empty regex = all topics.', read_only=True
        ),
    ),
    P(
        'regex',
        Parameter.Type.STRING,
        common.plain_descriptor('Record topics matching this regex (re.search).', read_only=True),
        _regex,
    ),
    P(
        'exclude',
        Parameter.Type.STRING,
        common.plain_descriptor('Never record topics matching this regex.', read_only=True),
        _regex,
    ),
    P(
        'flush_interval',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Wall seconds between chunk flushes: at most this much is lost on SIGKILL.', 0.01, 60.0
        ),
    ),
    P(
        'discovery_period',
        Parameter.Type.DOUBLE,
        common.float_descriptor('Wall seconds between topic discovery passes.', 0.02, 60.0),
    ),
    P(
        'batch_delay',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Wall seconds to let messages queue after a wake-up before '
            'taking them all (fewer wake-ups: less '
            'CPU; must stay well below max_cache messages per topic).',
            0.0,
            1.0,
        ),
    ),
    P(
        'compression',
        Parameter.Type.STRING,
        common.plain_descriptor(
            "MCAP chunk compression: 'zstd' (level 1) or 'none' (on a "
            'mission: about 8 % less recorder CPU, '
            '7x larger files).',
            read_only=True,
            choices=('zstd', 'none'),
        ),
        _compression,
    ),
    P(
        'max_cache',
        Parameter.Type.INTEGER,
        common.int_descriptor(
            'Subscription history depth (messages buffered per topic '
            'before the recorder takes them).',
            1,
            100000,
            read_only=True,
        ),
    ),
    P(
        'gap_factor',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'A header-stamp step larger than this many median periods counts as a gap.',
            1.5,
            1000.0,
            read_only=True,
        ),
    ),
]
DEFAULTS = {
    'output': '',
    'topics': [''],
    'regex': '',
    'exclude': '',
    'flush_interval': 0.5,
    'discovery_period': 0.2,
    'batch_delay': 0.1,
    'compression': 'zstd',
    'max_cache': 1000,
    'gap_factor': 5.0,
}
