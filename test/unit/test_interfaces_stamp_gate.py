# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The stamp gate (wing_model.interfaces.stamp_gate).

Grid, order, in-flight window, first stamp, tolerance, and its use through InputValidator.
"""

from __future__ import annotations

import pytest
from wing_model.errors import ConfigError
from wing_model.interfaces import stamp_gate, validation
from wing_model.interfaces.stamp_gate import StampGate
from wing_model.interfaces.stamps import seconds_to_ns

FS, N, W = 360.0, 40, 8  # config/graph.yaml: chunk period 1/9 s


def t(k: float) -> int:
    return seconds_to_ns(k * N / FS)


@pytest.fixture
def gate() -> StampGate:
    return StampGate.from_chunking(FS, N, W)


def test_consecutive_on_grid_chunks_are_accepted(gate):
    for k in range(50):
        assert gate.check(t(k)) is None, k
    assert (gate.accepted, gate.rejected, gate.last_ns) == (50, 0, t(49))
    assert gate.index(t(49)) == 49 and gate.stamp_of(49) == t(49)


def test_off_grid_is_refused(gate):
    gate.check(0)
    assert 'off the chunk grid' in gate.check(t(1) + seconds_to_ns(0.5 / FS))  # half a sample off
    assert 'off the chunk grid' in gate.check(t(1.5))
    assert 'negative' in StampGate(FS, N, W).check(-t(1))
    assert gate.check(t(1)) is None


def test_float_tolerance(gate):
    gate.check(0)
    # a stamp computed another way (float seconds, a few ns of rounding) is still on the grid
    assert gate.problem(int(1 * N / FS * 1e9)) is None
    assert gate.problem(t(1) + 3) is None and gate.problem(t(1) - 3) is None
    tol = gate.tolerance_ns  # 0.1 sample period = 277.8 us at 360 Hz
    assert gate.problem(t(1) + int(tol) - 1) is None
    assert gate.problem(t(1) + int(tol) + 2) is not None
    # far out in time the grid is still found exactly (integer ns, float64 index)
    far = StampGate.from_chunking(FS, N, W)
    far.accept(t(9_000_000))
    assert (
        far.problem(t(9_000_001)) is None and far.problem(t(9_000_001) + int(tol) + 2) is not None
    )


def test_behind_and_repeat_are_refused(gate):
    for k in range(5):
        gate.check(t(k))
    assert 'backwards' in gate.check(t(4))
    assert 'backwards' in gate.check(t(2))
    assert gate.last_ns == t(4) and gate.rejected == 2


def test_too_far_ahead_is_refused_and_the_window_is_allowed(gate):
    gate.check(t(3))  # (no clock: first stamp below the bound)
    assert 'chunk periods ahead' in gate.problem(t(3 + W + gate.margin + 1))
    assert gate.problem(t(3 + W + gate.margin)) is None  # skipped chunks inside the window (drops)


def test_a_rejected_stamp_never_becomes_the_reference(gate):
    for k in range(3):
        gate.check(t(k))
    forged = seconds_to_ns(1e6)
    forged = gate.stamp_of(gate.index(forged))  # on the grid, only far ahead
    assert 'ahead' in gate.check(forged)
    assert gate.last_ns == t(2)
    for k in range(3, 10):  # the real chunks after it keep flowing
        assert gate.check(t(k)) is None
    assert (gate.accepted, gate.rejected) == (10, 1)


def test_first_stamp_rules():
    g = StampGate.from_chunking(FS, N, W, duration=10.0)
    assert g.problem(0) is None
    assert g.problem(t(80)) is None  # no clock: below the planned duration (+ one chunk)
    assert 'beyond' in g.problem(t(95))
    assert g.problem(t(95), now_ns=t(93)) is None  # a clock: within the window ahead of it
    assert 'ahead' in g.problem(t(95 + W + g.margin + 1), now_ns=t(95))
    assert 'behind the clock' in g.problem(t(10), now_ns=t(100))
    assert (
        g.problem(t(40), now_ns=t(100)) is None
    )  # replayed transient-local history of a late joiner
    unplanned = StampGate.from_chunking(FS, N, W)  # duration 0 = forever: the default bound
    assert unplanned.problem(seconds_to_ns(3600.0)) is None
    assert 'beyond' in unplanned.problem(unplanned.stamp_of(unplanned.index(seconds_to_ns(1e6))))


def test_bad_chunking_is_refused():
    with pytest.raises(ValueError, match='sample_rate'):
        StampGate(0.0, N, W)
    with pytest.raises(ValueError, match='window'):
        StampGate(FS, N, 0)
    with pytest.raises(ValueError, match='tolerance'):
        StampGate(FS, N, W, tolerance=0.5)


def test_from_parameters_and_argv(tmp_path):
    assert StampGate.from_parameters({'sample_rate': FS}) is None
    g = StampGate.from_parameters(
        {'sample_rate': FS, 'samples_per_message': N, 'max_chunks_in_flight': 2, 'duration': 1.0}
    )
    assert (g.window, g.period) == (2, N / FS)
    extra = tmp_path / 'p.yaml'
    extra.write_text(
        '/**/kinematics_generator:\n  ros__parameters:\n    max_chunks_in_flight: 3\n'
        '    samples_per_message: 180\n    sample_rate: 360.0\n'
    )
    argv = ['node', '--ros-args', '--params-file', str(extra)]
    g = stamp_gate.from_argv(argv, '/ns')
    assert (g.window, g.samples_per_message) == (3, 180)
    assert stamp_gate.from_argv(['node']) is None


def test_from_argv_reports_unusable_generator_chunking_as_a_config_error(tmp_path):
    # a consumer node reads the generator's entry before the generator can refuse it: its own
    # error must be one line (ConfigError), not a ValueError traceback
    bad = tmp_path / 'bad.yaml'
    bad.write_text(
        '/**/kinematics_generator:\n  ros__parameters:\n    max_chunks_in_flight: 3\n'
        '    samples_per_message: 40\n    sample_rate: -5.0\n'
    )
    argv = ['node', '--ros-args', '--params-file', str(bad)]
    with pytest.raises(ConfigError, match=r'kinematics_generator.*sample_rate must be > 0'):
        stamp_gate.from_argv(argv)


def test_validator_counts_gate_rejections_per_topic_and_kind(gate):
    v = validation.InputValidator()
    v.set_gate('setpoints', gate)
    for k in range(3):
        assert v.accept('setpoints', None, t(k), t(k + 1) - 1)
    assert not v.accept('setpoints', None, gate.stamp_of(9_000_000), gate.stamp_of(9_000_000) + 1)
    assert not v.accept('setpoints', None, t(3) + seconds_to_ns(0.5 / FS), t(4))  # off the grid
    assert v.accept('setpoints', None, t(3), t(4) - 1)  # the reference stayed at chunk 2
    assert v.rejected['setpoints'] == 2 and v.by_kind[('setpoints', 'stamp')] == 2
    assert gate.rejected == 2 and gate.last_ns == t(3)
    assert 'ahead' in dict(v.diagnostic_values())['last_rejection'] or 'grid' in v.last_problem
    v.reset_stamps('setpoints')
    assert gate.last_ns is None
    assert v.accept(
        'setpoints', None, t(50), t(51) - 1, now_ns=t(50)
    )  # first again: against the clock


def test_validator_without_a_gate_keeps_order_only():
    v = validation.InputValidator()
    assert v.accept('odom', None, 12345)
    assert not v.accept('odom', None, 12345)
    assert v.accept('odom', None, seconds_to_ns(1e6))
