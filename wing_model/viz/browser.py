# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The browser file: a light ``<stem>.overview.rrd`` beside the full recording, for whole-run viewing.

The web viewer ingests a whole file before it draws, and a whole mission at full rate (~15 M rows)
or even with a 30 Hz 3D scene never drew in headless Chromium. The browser file holds the same
recording id (the native viewer merges it with the full file) but only what a whole-run view
needs: the wingbeat-resolved ``overview/...`` series (every row), the events and mission panel, and
the 3D scene at ``BROWSER_MESH_RATE_HZ``; the full-rate ``plots/...`` rows stay in the full file
only. Its default blueprint (:func:`wing_model.viz.blueprint.build_browser_blueprint`) shows those.

:class:`BrowserTee` sits where :class:`wing_model.viz.logger.RunLogger` keeps its
:class:`ColumnBuffer`: every row goes to the full recording's buffer (when there is one) and the
rows of the browser file to a second buffer, which sends large chunks (``BROWSER_FLUSH_S`` of
simulated time) so the viewer has few to ingest. Which rows are kept depends only on their times,
never on batching, so the file is the same whether or not a full recording is written beside it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
from wing_model.viz.buffer import ColumnBuffer, PeriodDecimator
from wing_model.viz.overview import PREFIX, ROOT

SUFFIX = '.overview.rrd'
BROWSER_MESH_RATE_HZ = 1.0  # 3D scene rate of the browser file, Hz of simulated time
BROWSER_FLUSH_S = 3600.0  # simulated seconds per chunk of the browser file (few, large chunks)
BROWSER_MAX_ROWS = 1 << 16


def browser_path(full: str | Path) -> Path:
    """Return the browser file beside the recording ``full``: ``X.rrd`` -> ``X.overview.rrd``."""
    full = Path(full)
    return full.with_name(full.stem + SUFFIX)


class BrowserTee:
    """
    A :class:`ColumnBuffer` look-alike that feeds the full recording and the browser file.

    Parameters
    ----------
    full
        buffer of the full recording, or None (only the browser file is written).
    browser
        stream of the browser file.
    mesh_rate_hz
        rate of the 3D rows (every entity outside ``plots/`` and ``overview/``) in the browser
        file, Hz of simulated time (> 0).
    flush_s
        simulated seconds of rows per chunk of the browser file (> 0).

    """

    def __init__(
        self,
        full: ColumnBuffer | None,
        browser: rr.RecordingStream,
        mesh_rate_hz: float = BROWSER_MESH_RATE_HZ,
        flush_s: float = BROWSER_FLUSH_S,
    ):
        self.full = full
        self.browser = ColumnBuffer(browser, int(round(flush_s * 1e9)), BROWSER_MAX_ROWS)
        self._mesh = PeriodDecimator(round(1e9 / mesh_rate_hz))

    @property
    def calls(self) -> int:
        """Return the ``send_columns`` calls of the full recording (else of the browser file)."""
        return (self.full or self.browser).calls

    def append(
        self, path: str, archetype, t_ns: np.ndarray, per_row: int | None = None, **fields
    ) -> None:
        """
        Queue rows as :meth:`ColumnBuffer.append` does, and the browser file's share of them.

        Overview rows all go to the browser file, full-rate ``plots/...`` rows none, 3D rows
        the first of each period of ``mesh_rate_hz``.
        """
        if self.full is not None:
            self.full.append(path, archetype, t_ns, per_row, **fields)
        if path.startswith(PREFIX):
            return
        if not path.startswith(ROOT + '/'):
            keep = self._mesh.keep(path, t_ns)
            if not len(keep):
                return
            t_ns = np.asarray(t_ns)[keep]
            rows = keep if per_row is None else (keep[:, None] * per_row + np.arange(per_row))
            fields = {k: np.asarray(v)[rows.ravel()] for k, v in fields.items()}
        self.browser.append(path, archetype, t_ns, per_row, **fields)

    def flush(self) -> None:
        """Send the full recording's rows now (the browser file's wait for their chunk size)."""
        if self.full is not None:
            self.full.flush()

    def close(self) -> None:
        """Send every pending row of both."""
        self.flush()
        self.browser.flush()
