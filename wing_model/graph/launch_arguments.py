# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The run's flag values and how a run ends, for every way of starting the graph.

(``wing-model launch``, ``wing-model mission``, the ROS 2 launch file). ROS-free and launch-free,
so the launch file's logic is tested without the ``launch`` packages (which have no PyPI wheels).

Launch arguments arrive as text and ``launch_ros`` parses parameter values as YAML, so ``speed:=0``
or ``duration:=30`` would reach the generator as INTEGER parameters where it declares DOUBLE ones
(and it exits): :func:`generator_parameters` turns either spelling into floats first.
"""

from __future__ import annotations

import math

#: Speed factor range: slower and a chunk (0.5 s simulated in a mission) would take longer than the
#: planner's 10 s stale timeout; the top is the generator's own limit (its ``speed_factor``
#: descriptor). 0 = max.
SPEED_RANGE = (0.1, 1.0e6)
#: Duration range, simulated s: at least a few samples; the top is the generator's ``duration``
#: limit. 0 = forever.
DURATION_RANGE = (1.0e-3, 1.0e7)


def _number(text: str) -> float:
    try:
        return float(str(text).strip())
    except ValueError:
        return math.nan


def speed_factor(text: str, what: str = 'speed') -> float:
    """
    ``max`` or ``0`` -> 0.0 (as fast as possible), else a factor in :data:`SPEED_RANGE`.

    ValueError (one line naming ``what``) otherwise.
    """
    if str(text).strip().lower() == 'max':
        return 0.0
    value = _number(text)
    lo, hi = SPEED_RANGE
    if value != 0.0 and not lo <= value <= hi:
        raise ValueError(
            f'{what} {text!r} is invalid: use a factor from {lo:g} to '
            f"{hi:g} (e.g. 10), or 0 / 'max'"
        )
    return value


def duration(text: str, what: str = 'duration') -> float:
    """
    ``0`` -> 0.0 (forever), else simulated seconds in :data:`DURATION_RANGE`.

    ValueError (one line) otherwise.
    """
    value = _number(text)
    lo, hi = DURATION_RANGE
    if value != 0.0 and not lo <= value <= hi:
        raise ValueError(
            f'{what} {text!r} is invalid: use simulated seconds from '
            f'{lo:g} to {hi:g}, or 0 (forever)'
        )
    return value


def generator_parameters(duration_text: str, speed_text: str) -> dict[str, float]:
    """Return the launch file's ``duration:=`` and ``speed:=`` as the generator's doubles."""
    return {'duration': duration(duration_text), 'speed_factor': speed_factor(speed_text)}


def exit_decision(
    name: str, returncode: int | None, ends_run: bool, shutting_down: bool
) -> tuple[str, str]:
    """
    Return what a node's exit means for the run.

    ``("fail", why)`` for a non-zero exit while the run is not being stopped (the run must end with
    an error, not a clean shutdown), ``("shutdown", why)`` when the node that ends the run exited 0
    (the generator after its duration), else ``("continue", "")``.
    """
    if returncode not in (0, None) and not shutting_down:
        how = f'signal {-returncode}' if returncode < 0 else f'code {returncode}'
        return 'fail', f'{name} exited with {how}'
    if ends_run and returncode == 0 and not shutting_down:
        return 'shutdown', f'{name} finished'
    return 'continue', ''
