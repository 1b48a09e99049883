# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Wingbeat-resolved overview of every time series: per-bin mean, min and max under ``overview/...``.

A whole mission at full rate is ~15 M rows (one per 360 Hz sample and series); a plot of the whole
run pulls every one of them and the web viewer never finishes drawing. Every scalar series logged
under ``plots/<name>`` is therefore also reduced to fixed bins of ``period_ns`` of simulated time
(default
0.4 s: one underwater wingbeat at 2.5 Hz, a few aerial ones at 9 Hz) and logged as three series,
``overview/<name>/{mean,min,max}``, at the bin centre. The default blueprint plots these for the
whole run and the full-rate ``plots/...`` series only in a window around the time cursor.

Bins depend only on the samples' times, never on how messages arrive in batches: the samples of the
newest (possibly incomplete) bin of each series are held back until a later bin starts or
:meth:`Overview.flush_all` (at close).
"""

from __future__ import annotations

import numpy as np
import rerun as rr
from wing_model.viz.buffer import ColumnBuffer

STATS = ('mean', 'min', 'max')
PREFIX = 'plots/'
ROOT = 'overview'


def overview_path(path: str, stat: str | None = None) -> str:
    """
    ``plots/joint_angle/roll`` -> ``overview/joint_angle/roll``.

    (+ ``/mean`` etc. with ``stat``).
    """
    name = path[len(PREFIX):] if path.startswith(PREFIX) else path
    base = f'{ROOT}/{name}'
    return base if stat is None else f'{base}/{stat}'


class Overview:
    """Per-series bin reduction feeding ``buffer`` (the logger's :class:`ColumnBuffer`)."""

    def __init__(self, buffer: ColumnBuffer, period_ns: int):
        self.buffer = buffer
        self.period_ns = int(period_ns)
        self._held: dict[
            str, tuple[np.ndarray, np.ndarray]
        ] = {}  # path -> newest bin's (t, values)

    def add(self, path: str, t_ns: np.ndarray, values: np.ndarray) -> None:
        """Add ``values`` (n,) or (n, k) at ``t_ns`` (n,) of the full-rate series ``path``."""
        t = np.asarray(t_ns, dtype=np.int64)
        v = np.asarray(values, dtype=float)
        if not len(t):
            return
        v = v.reshape(len(t), -1)
        held = self._held.get(path)
        if held is not None:
            if held[1].shape[1] != v.shape[1]:  # width changed: close the held bin first
                self._emit(path, *held)
            else:
                t, v = np.concatenate([held[0], t]), np.concatenate([held[1], v])
        order = np.argsort(t, kind='stable')
        t, v = t[order], v[order]
        last = np.searchsorted(t, (t[-1] // self.period_ns) * self.period_ns, side='left')
        self._held[path] = (t[last:], v[last:])
        if last:
            self._emit(path, t[:last], v[:last])

    def flush_all(self) -> None:
        """Emit every held (incomplete) bin."""
        held, self._held = self._held, {}
        for path, (t, v) in held.items():
            self._emit(path, t, v)

    def _emit(self, path: str, t: np.ndarray, v: np.ndarray) -> None:
        bins = t // self.period_ns
        starts = np.flatnonzero(np.diff(bins, prepend=bins[0] - 1))
        counts = np.diff(np.append(starts, len(t)))
        centre = bins[starts] * self.period_ns + self.period_ns // 2
        stats = {
            'mean': np.add.reduceat(v, starts, axis=0) / counts[:, None],
            'min': np.minimum.reduceat(v, starts, axis=0),
            'max': np.maximum.reduceat(v, starts, axis=0),
        }
        for stat in STATS:
            values = stats[stat][:, 0] if v.shape[1] == 1 else stats[stat]
            self.buffer.append(overview_path(path, stat), rr.Scalars, centre, scalars=values)
