# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Rows of many messages gathered per entity and sent to Rerun in few large ``send_columns`` calls.

Every ``send_columns`` call makes at least one Rerun chunk and costs a few hundred microseconds
whatever its size, so one call per message (or per entity per message) dominated both the
converter's speed and the ``.rrd`` size. Rows are appended here as numpy arrays and sent when the
buffered rows span ``flush_ns`` of simulated time, when one entity holds ``max_rows`` rows, or on
:meth:`flush`.
Batching changes only the chunking: the rows and their times are exactly the ones appended.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

TIMELINE = 'sim_time'


def time_column(t_ns) -> rr.TimeColumn:
    """``sim_time`` index column (duration) of int ns times, shape (n,)."""
    return rr.TimeColumn(
        TIMELINE, duration=np.asarray(t_ns, dtype=np.int64).astype('timedelta64[ns]')
    )


class _Rows:
    __slots__ = ('archetype', 'per_row', 'times', 'fields', 'n')

    def __init__(self, archetype, per_row: int | None):
        self.archetype, self.per_row = archetype, per_row
        self.times: list[np.ndarray] = []
        self.fields: dict[str, list[np.ndarray]] = {}
        self.n = 0


class ColumnBuffer:
    """
    Pending rows per entity path.

    Parameters
    ----------
    recording
        target ``rr.RecordingStream``.
    flush_ns
        send everything once the buffered rows span this much simulated time, ns (> 0).
    max_rows
        send an entity's rows once it holds this many (> 0).

    """

    def __init__(self, recording: rr.RecordingStream, flush_ns: int, max_rows: int = 8192):
        self.rec = recording
        self.flush_ns = int(flush_ns)
        self.max_rows = int(max_rows)
        self._rows: dict[str, _Rows] = {}
        self._t_min: int | None = None
        self._t_max: int | None = None
        self.calls = 0  # send_columns calls so far (benchmarks)

    def append(
        self, path: str, archetype, t_ns: np.ndarray, per_row: int | None = None, **fields
    ) -> None:
        """
        Queue rows at times ``t_ns`` (n,) int ns on ``path``.

        ``fields``: keyword arguments of ``archetype.columns``, each with n rows (n × per_row
        instances when ``per_row`` is given, e.g. two wing-tip points per row).
        """
        t_ns = np.asarray(t_ns, dtype=np.int64)
        if len(t_ns) == 0:
            return
        rows = self._rows.get(path)
        if rows is None:
            rows = self._rows[path] = _Rows(archetype, per_row)
        rows.times.append(t_ns)
        for name, value in fields.items():
            rows.fields.setdefault(name, []).append(np.asarray(value))
        rows.n += len(t_ns)
        lo, hi = int(t_ns.min()), int(t_ns.max())
        self._t_min = lo if self._t_min is None else min(self._t_min, lo)
        self._t_max = hi if self._t_max is None else max(self._t_max, hi)
        if rows.n >= self.max_rows:
            self._send(path)
        if self._t_max - self._t_min >= self.flush_ns:
            self.flush()

    def _send(self, path: str) -> None:
        rows = self._rows.pop(path)
        t = np.concatenate(rows.times)
        columns = rows.archetype.columns(**{k: np.concatenate(v) for k, v in rows.fields.items()})
        if rows.per_row is not None:
            columns = columns.partition([rows.per_row] * len(t))
        self.rec.send_columns(path, indexes=[time_column(t)], columns=columns)
        self.calls += 1

    def flush(self) -> None:
        """Send every pending row."""
        for path in list(self._rows):
            self._send(path)
        self._t_min = self._t_max = None


class PeriodDecimator:
    """
    Keep the first row of each new period of simulated time, per key, however rows are batched.

    Parameters
    ----------
    period_ns
        period, ns of simulated time (>= 1).

    """

    def __init__(self, period_ns: int):
        self.period_ns = max(1, int(period_ns))
        self._last_bin: dict[str, int] = {}

    def keep(self, key: str, t_ns: np.ndarray) -> np.ndarray:
        """Return the indices of the rows of ``t_ns`` (ns, sorted) that start a new period."""
        bins = np.asarray(t_ns, dtype=np.int64) // self.period_ns
        keep = np.ones(len(bins), dtype=bool)
        keep[1:] = bins[1:] != bins[:-1]
        keep &= bins > self._last_bin.get(key, -1)
        if keep.any():
            self._last_bin[key] = int(bins[keep][-1])
        return np.flatnonzero(keep)
