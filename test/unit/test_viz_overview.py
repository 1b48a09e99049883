# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Wingbeat-resolved overview series (issue 15): per-bin mean/min/max, independent of batching.

The default blueprint plots them for the whole run and the full-rate series only around the time
cursor.
"""

from __future__ import annotations

import numpy as np
import pytest
from wing_model.viz.overview import Overview, overview_path

NS = 1_000_000_000


class _Buffer:
    """Stands in for ColumnBuffer: collects the rows appended per path."""

    def __init__(self):
        self.rows: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}

    def append(self, path, archetype, t_ns, scalars):
        self.rows.setdefault(path, []).append((np.asarray(t_ns), np.asarray(scalars)))

    def series(self, path):
        t = np.concatenate([r[0] for r in self.rows[path]])
        v = np.concatenate([r[1] for r in self.rows[path]])
        return t, v


def _run(splits, t, v, period=NS // 2):
    buf = _Buffer()
    ov = Overview(buf, period)
    for part in np.split(np.arange(len(t)), splits):
        ov.add('plots/joint_angle/roll', t[part], v[part])
    ov.flush_all()
    return buf


def test_bins_hold_mean_min_max_at_the_bin_centre():
    t = np.arange(0, 3 * NS, NS // 10)  # 30 samples, 0.1 s apart; bins of 0.5 s -> 6 bins of 5
    v = np.stack([np.sin(t / NS), -np.sin(t / NS)], axis=1)
    buf = _run([], t, v)
    for stat, fn in (('mean', np.mean), ('min', np.min), ('max', np.max)):
        bt, bv = buf.series(overview_path('plots/joint_angle/roll', stat))
        np.testing.assert_array_equal(bt, np.arange(6) * NS // 2 + NS // 4)
        np.testing.assert_allclose(bv, fn(v.reshape(6, 5, 2), axis=1))


@pytest.mark.parametrize('splits', [[1], [3, 4, 17], list(range(1, 30))])
def test_bins_do_not_depend_on_batching(splits):
    t = np.arange(0, 3 * NS, NS // 10)
    v = np.cos(t / NS)
    whole, split = _run([], t, v), _run(splits, t, v)
    for stat in ('mean', 'min', 'max'):
        path = overview_path('plots/joint_angle/roll', stat)
        for a, b in zip(whole.series(path), split.series(path), strict=True):
            np.testing.assert_allclose(a, b)


def test_blueprint_windows_only_the_full_rate_views():
    import rerun.blueprint as rrb
    from wing_model.viz.blueprint import build_blueprint, DETAIL_WINDOW_S

    views = []

    def walk(node):
        if isinstance(node, rrb.TimeSeriesView):
            views.append(node)
        for child in getattr(node, 'contents', None) or []:
            if not isinstance(child, str):
                walk(child)

    walk(build_blueprint().root_container)
    overview = [v for v in views if str(v.origin).startswith('overview/')]
    detail = [v for v in views if str(v.origin).startswith('plots/')]
    assert len(overview) == len(detail) == len(views) / 2 == 13
    window = int(DETAIL_WINDOW_S * NS)
    for v in detail:  # a window around the cursor on sim_time
        ranges = repr(v.properties['VisibleTimeRanges'])
        assert f"'end': {window}, 'start': {-window}" in ranges and 'sim_time' in ranges, (
            v.origin,
            ranges,
        )
    for v in overview:  # the whole run (the view's default range)
        assert 'VisibleTimeRanges' not in v.properties, v.origin
