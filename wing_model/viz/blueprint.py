# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The layout sent with every recording, so a user opening it sees a sensible arrangement.

Every plot group is a pair: on the left the wingbeat-resolved ``overview/...`` series (mean, min,
max per bin, :mod:`wing_model.viz.overview`) over the whole run, on the right the full-rate
``plots/...`` series in a window of ±``DETAIL_WINDOW_S`` around the time cursor. No default view
queries every full-rate row of a whole mission (which kept the web viewer from ever drawing one).
"""

from __future__ import annotations

import rerun.blueprint as rrb
from wing_model.viz import entities as ent
from wing_model.viz.logger import TIMELINE
from wing_model.viz.overview import overview_path

DETAIL_WINDOW_S = 1.0  # full-rate plots show sim_time cursor ± this, s


def detail_range() -> rrb.VisibleTimeRange:
    """Return the full-rate views' visible range: a window around the ``sim_time`` cursor."""
    return rrb.VisibleTimeRange(
        TIMELINE,
        start=rrb.TimeRangeBoundary.cursor_relative(seconds=-DETAIL_WINDOW_S),
        end=rrb.TimeRangeBoundary.cursor_relative(seconds=DETAIL_WINDOW_S),
    )


def _pair(name: str, plots: list[tuple[str, str]]) -> rrb.Horizontal:
    """
    Overview tabs (whole run) and full-rate tabs.

    (window at the cursor) of ``(plots path, title)``.
    """
    whole = rrb.Tabs(
        *(rrb.TimeSeriesView(origin=overview_path(p), name=f'{t} (run)') for p, t in plots),
        name=f'{name} (whole run)',
    )
    detail = rrb.Tabs(
        *(
            rrb.TimeSeriesView(
                origin=p, name=f'{t} (±{DETAIL_WINDOW_S:g} s)', time_ranges=detail_range()
            )
            for p, t in plots
        ),
        name=f'{name} (full rate at cursor)',
    )
    return rrb.Horizontal(whole, detail, name=name)


def build_blueprint() -> rrb.Blueprint:
    """
    3D body view + mission status and events on the left.

    The design time series on the right.
    """
    plots = rrb.Vertical(
        _pair('joint angles', [(ent.ANGLE[d], f'{d} angle [rad]') for d in ent.DOFS]),
        _pair('motor torques', [(ent.TORQUE[d], f'{d} torque [N·m]') for d in ent.DOFS]),
        _pair(
            'power and energy',
            [(ent.POWER, 'power [W]'), (ent.ENERGY, 'energy used [J]'), (ent.BATTERY, 'battery')],
        ),
        _pair('forces', [(ent.THRUST, 'thrust [N]'), (ent.FLUID_FORCE, 'fluid force [N]')]),
        _pair('flight', [(ent.SPEED, 'forward speed [m/s]'), (ent.DEPTH, 'depth [m]')]),
    )
    left = rrb.Vertical(
        rrb.Spatial3DView(origin=ent.BODY, name='vehicle (body frame FRD)'),
        rrb.Horizontal(
            rrb.TextDocumentView(origin=ent.STATUS, name='mission'),
            rrb.TextLogView(origin=ent.EVENTS, name='events'),
            column_shares=[1, 2],
        ),
        row_shares=[3, 1],
    )
    return rrb.Blueprint(
        rrb.Horizontal(left, plots, column_shares=[1, 1]),
        rrb.TimePanel(timeline=TIMELINE),
        collapse_panels=False,
    )
