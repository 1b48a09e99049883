# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The layout sent with every recording, so a user opening it sees a sensible arrangement.

Every plot group is a pair: on the left the wingbeat-resolved ``overview/...`` series (mean, min,
max per bin, :mod:`wing_model.viz.overview`) over the whole run, on the right the full-rate
``plots/...`` series in a window of ±``DETAIL_WINDOW_S`` around the time cursor. No default view
queries every full-rate row of a whole mission (which kept the web viewer from ever drawing one).
The browser file has its own layout of whole-run views only (:func:`build_browser_blueprint`).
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


#: The plot groups of both layouts: (name, [(plots path, title)]).
GROUPS = (
    ('joint angles', [(ent.ANGLE[d], f'{d} angle [rad]') for d in ent.DOFS]),
    ('motor torques', [(ent.TORQUE[d], f'{d} torque [N·m]') for d in ent.DOFS]),
    (
        'power and energy',
        [(ent.POWER, 'power [W]'), (ent.ENERGY, 'energy used [J]'), (ent.BATTERY, 'battery')],
    ),
    ('forces', [(ent.THRUST, 'thrust [N]'), (ent.FLUID_FORCE, 'fluid force [N]')]),
    ('flight', [(ent.SPEED, 'forward speed [m/s]'), (ent.DEPTH, 'depth [m]')]),
)


def _scene_and_events() -> rrb.Vertical:
    """3D body view over the mission panel and the event log."""
    return rrb.Vertical(
        rrb.Spatial3DView(origin=ent.BODY, name='vehicle (body frame FRD)'),
        rrb.Horizontal(
            rrb.TextDocumentView(origin=ent.STATUS, name='mission'),
            rrb.TextLogView(origin=ent.EVENTS, name='events'),
            column_shares=[1, 2],
        ),
        row_shares=[3, 1],
    )


def build_blueprint() -> rrb.Blueprint:
    """
    3D body view + mission status and events on the left.

    The design time series on the right.
    """
    plots = rrb.Vertical(*(_pair(name, plots) for name, plots in GROUPS))
    return rrb.Blueprint(
        rrb.Horizontal(_scene_and_events(), plots, column_shares=[1, 1]),
        rrb.TimePanel(timeline=TIMELINE),
        collapse_panels=False,
    )


def build_browser_blueprint() -> rrb.Blueprint:
    """
    Layout of the browser file (:mod:`wing_model.viz.browser`): whole-run views only.

    One row of tabs per plot group, each view the ``overview/...`` series over the whole run
    (legends hidden: the rows are short; hovering names a line), on the right two thirds; the 3D
    view, mission panel and events on the left. The blueprint and selection panels start
    collapsed so the plots get the width.
    """
    # the x axis spans the recording (the default follows the cursor while data streams in)
    every = rrb.TimeRangeBoundary.infinite()
    whole_run = rrb.TimeAxis(view_range=rrb.TimeRange(start=every, end=every))
    plots = rrb.Vertical(
        *(
            rrb.Tabs(
                *(
                    rrb.TimeSeriesView(
                        origin=overview_path(p),
                        name=t,
                        axis_x=whole_run,
                        plot_legend=rrb.PlotLegend(visible=False),
                    )
                    for p, t in plots
                ),
                name=name,
            )
            for name, plots in GROUPS
        )
    )
    return rrb.Blueprint(
        rrb.Horizontal(_scene_and_events(), plots, column_shares=[1, 2]),
        rrb.TimePanel(timeline=TIMELINE),
        rrb.BlueprintPanel(state='collapsed'),
        rrb.SelectionPanel(state='collapsed'),
    )
