# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""The static part of the view, logged once per stream: hull, wing plates, series styles."""

from __future__ import annotations

import rerun as rr
from wing_model.viz import entities as ent
from wing_model.viz.geometry import PLATE_TRIANGLES, SIDES, WingGeometry
from wing_model.viz.overview import overview_path, STATS


def log_static_scene(rec: rr.RecordingStream, g: WingGeometry, full_rate: bool = True) -> None:
    """
    Log the static geometry and the names and colours of every series into ``rec``.

    Parameters
    ----------
    rec
        target stream (the full recording or the browser file).
    g
        vehicle geometry for the 3D view.
    full_rate
        also the styles of the full-rate ``plots/...`` series (not in the browser file).

    """
    rec.log(ent.BODY, rr.ViewCoordinates.FRD, static=True)
    rec.log(
        ent.HULL,
        rr.Ellipsoids3D(
            half_sizes=[[g.hull_length / 2, g.hull_diameter / 2, g.hull_diameter / 2]],
            colors=[ent.AIR_COLOR],
            fill_mode='solid',
        ),
        static=True,
    )
    for side in SIDES:
        rec.log(ent.WING[side], rr.Transform3D(translation=g.root(side)), static=True)
        rec.log(
            ent.PLATE[side],
            rr.Mesh3D(
                vertex_positions=g.plate_vertices(side),
                triangle_indices=PLATE_TRIANGLES,
                albedo_factor=ent.WING_COLOR[side],
            ),
            static=True,
        )
    for path, names in ent.SERIES_NAMES.items():
        if full_rate:
            rec.log(path, rr.SeriesLines(names=names, colors=ent.SIDE_COLORS), static=True)
        for stat in STATS:
            rec.log(
                overview_path(path, stat),
                rr.SeriesLines(
                    names=[f'{n} {stat}' for n in names],
                    colors=ent.SIDE_COLORS if stat == 'mean' else ent.SIDE_ENVELOPE_COLORS,
                ),
                static=True,
            )
    rec.log(
        ent.SURFACE,
        rr.Boxes3D(half_sizes=[[2.0, 2.0, 0.0005]], colors=[ent.WATER_COLOR], fill_mode='solid'),
        static=True,
    )
