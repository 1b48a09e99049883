"""The layout sent with every recording, so a user opening it sees a sensible arrangement."""

from __future__ import annotations

import rerun.blueprint as rrb

from wing_model.viz import entities as ent
from wing_model.viz.logger import TIMELINE


def _plot(origin: str, name: str) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(origin=origin, name=name)


def build_blueprint() -> rrb.Blueprint:
    """3D body view + mission status and events on the left, the design time series on the right."""
    plots = rrb.Vertical(
        rrb.Tabs(*(_plot(ent.ANGLE[d], f"{d} angle [rad]") for d in ent.DOFS), name="joint angles"),
        rrb.Tabs(*(_plot(ent.TORQUE[d], f"{d} torque [N·m]") for d in ent.DOFS), name="motor torques"),
        rrb.Tabs(_plot(ent.POWER, "power [W]"), _plot(ent.ENERGY, "energy used [J]"),
                 _plot(ent.BATTERY, "battery"), name="power and energy"),
        rrb.Tabs(_plot(ent.THRUST, "thrust [N]"), _plot(ent.FLUID_FORCE, "fluid force [N]"), name="forces"),
        rrb.Tabs(_plot(ent.SPEED, "forward speed [m/s]"), _plot(ent.DEPTH, "depth [m]"), name="flight"),
    )
    left = rrb.Vertical(
        rrb.Spatial3DView(origin=ent.BODY, name="vehicle (body frame FRD)"),
        rrb.Horizontal(rrb.TextDocumentView(origin=ent.STATUS, name="mission"),
                       rrb.TextLogView(origin=ent.EVENTS, name="events"), column_shares=[1, 2]),
        row_shares=[3, 1],
    )
    return rrb.Blueprint(
        rrb.Horizontal(left, plots, column_shares=[3, 2]),
        rrb.TimePanel(timeline=TIMELINE),
        collapse_panels=False,
    )
