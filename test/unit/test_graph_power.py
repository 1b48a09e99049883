# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Power monitor bookkeeping (ROS-free): energy integral, cycle mean, power modes, chunking."""

import math

import numpy as np
import pytest
from wing_model.power_stream import PowerAccumulator

FS = 360.0


def _feed(acc, n_chunks, n, f=9.0, rate=None):
    """
    Feed tau = 1 N m on all 6 joints and qdot = ``rate(t)`` (default cos 2 pi f t).

    The roll is sin 2 pi f t.
    """
    out = []
    for k in range(n_chunks):
        i = np.arange(k * n, (k + 1) * n)
        t = i / FS
        roll = np.sin(2 * math.pi * f * t)
        qdot = np.cos(2 * math.pi * f * t) if rate is None else rate(t)
        eff = np.ones((n, 6))
        vel = np.tile(qdot[:, None], (1, 6))
        pos = np.tile(roll[:, None], (1, 6))
        out.append(acc.add(np.round(t * 1e9).astype(np.int64), eff, vel, pos[:, 3]))
    return out


def test_constant_power_energy_and_cycle_mean():
    acc = PowerAccumulator('net')
    last = _feed(acc, 5, 40, rate=lambda t: np.full_like(t, 2.0))[-1]  # 2 W per joint
    t_end = (5 * 40 - 1) / FS
    assert last.energy[-1, 0] == pytest.approx(2.0 * t_end, rel=1e-6)
    assert last.energy[-1, 6] == pytest.approx(12.0 * t_end, rel=1e-6)
    assert last.cycle_mean[6] == pytest.approx(12.0, rel=1e-6)
    assert last.chunk_mean_total == pytest.approx(12.0, rel=1e-6)


def test_positive_mode_does_not_recover_negative_work():
    net, pos = PowerAccumulator('net'), PowerAccumulator('positive')
    a = _feed(net, 9, 40)[-1]  # tau = 1, power = cos: net energy over whole beats ~ 0
    b = _feed(pos, 9, 40)[-1]
    assert abs(a.cycle_mean[6]) < 1e-6
    # mean of max(cos, 0) over a beat: 1/pi per joint; exactly, the trapezoid on the 40-sample grid
    t = np.arange(41) / FS
    expected = np.trapezoid(np.maximum(np.cos(2 * math.pi * 9 * t), 0.0), t) * 9.0
    assert b.cycle_mean[6] == pytest.approx(6 * expected, rel=1e-6)  # ns-rounded stamps
    assert expected == pytest.approx(1 / math.pi, rel=5e-3)
    np.testing.assert_array_equal(a.power, b.power)  # instantaneous power is the signed tau*qdot


def test_chunking_does_not_change_energy():
    a = _feed(PowerAccumulator(), 6, 40)[-1]
    b = _feed(PowerAccumulator(), 24, 10)[-1]
    np.testing.assert_allclose(a.energy[-1], b.energy[-1], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a.cycle_mean, b.cycle_mean, rtol=1e-9, atol=1e-12)


def test_bad_mode():
    with pytest.raises(ValueError):
        PowerAccumulator('absolute')


def test_total_power_override_counts_the_vehicle_power_and_keeps_joint_columns():
    """
    Water chunk (joint sum 12 W), then an air chunk at a vehicle power of 20 W.

    The vehicle power is eq 26 in the node.
    """
    acc = PowerAccumulator('net')
    water = _feed(acc, 1, 40, rate=lambda t: np.full_like(t, 2.0))[-1]  # 2 W per joint
    i = np.arange(40, 80)
    air = acc.add(
        np.round(i / FS * 1e9).astype(np.int64),
        np.ones((40, 6)),
        np.full((40, 6), 2.0),
        np.sin(2 * math.pi * 9 * i / FS),
        total_power=20.0,
    )
    np.testing.assert_allclose(air.power[:, :6], 2.0)  # joint columns stay tau*qdot
    np.testing.assert_allclose(air.power[:, 6], 20.0)
    # the boundary interval (sample 39 -> 40) is the trapezoid of 12 W and 20 W, then 39 intervals
    # at 20 W
    expected = water.energy[-1, 6] + (0.5 * (12.0 + 20.0) + 39 * 20.0) / FS
    assert air.energy[-1, 6] == pytest.approx(expected, rel=1e-6)
    assert air.energy[-1, 0] == pytest.approx(2.0 * 79 / FS, rel=1e-6)
    assert air.chunk_mean_total == pytest.approx(20.0)
