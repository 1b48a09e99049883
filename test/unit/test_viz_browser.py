# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The light browser file beside a recording (issue 15): overview series, events, 1 Hz 3D scene.

It shares the full recording's id, holds no full-rate row, and is the same whether it is written
beside the full file, alone (the fast way the browser test makes a demo-sized one) or from other
batches.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest
from wing_model.viz import entities as ent
from wing_model.viz.browser import browser_path
from wing_model.viz.convert import default_geometry
from wing_model.viz.logger import RunLogger
from wing_model.viz.overview import overview_path
from wing_model.viz.readback import (
    data_signature,
    entity_paths,
    read_component,
    read_scalars,
    recording_ids,
    view_origins,
)
from wing_model.viz.sinks import open_browser_file, open_recording, rerun_executable
from wing_model.viz.synthetic import log_mission_shaped, write_mission_shaped

NS = 1_000_000_000
DURATION = 12.0  # s: the dive at 6 s gives medium events


def _write(tmp_path, name: str, full: bool = True, batch_s: float = 2.0):
    out = tmp_path / f'{name}.rrd'
    light = browser_path(out)
    if full:
        target = open_recording('file', out, browser_output=light)
        rec, browser = target.recording, target.browser
    else:
        rec, browser = None, open_browser_file(light)
    logger = RunLogger(rec, default_geometry(), browser=browser)
    log_mission_shaped(logger, duration=DURATION, batch_s=batch_s, dive_at=6.0)
    for stream in (rec, browser):
        if stream is not None:
            stream.flush()
            stream.disconnect()
    return out, light


@pytest.fixture(scope='module')
def files(tmp_path_factory):
    return _write(tmp_path_factory.mktemp('browser'), 'run')


def test_browser_path_sits_beside_the_recording():
    assert browser_path('runs/guillemot-1.rrd').as_posix() == 'runs/guillemot-1.overview.rrd'


def test_browser_file_verifies_and_shares_the_recording_id(files):
    full, light = files
    for path in (full, light):
        subprocess.run([rerun_executable(), 'rrd', 'verify', str(path)], check=True)
    assert recording_ids(light) == recording_ids(full)
    assert light.stat().st_size < full.stat().st_size / 3


def test_browser_file_holds_no_full_rate_row(files):
    full, light = files
    paths = entity_paths(light)
    assert not [p for p in paths if p.startswith('plots/')]
    assert overview_path(ent.ANGLE['roll'], 'mean') in paths
    assert {p for p in entity_paths(full) if not p.startswith('plots/')} == paths


def test_overview_rows_and_events_equal_the_full_files(files):
    full, light = files
    for path in (ent.ANGLE['roll'], ent.DEPTH, f'{ent.POWER}/instantaneous'):
        for stat in ('mean', 'min', 'max'):
            t, v = read_scalars(light, overview_path(path, stat))
            t_full, v_full = read_scalars(full, overview_path(path, stat))
            assert len(t) == int(DURATION / 0.4)
            np.testing.assert_array_equal(t, t_full)
            np.testing.assert_array_equal(v, v_full)
    sig, sig_full = data_signature(light), data_signature(full)
    scene = ('/body/wing_', '/body/wing_tips', '/body/water_surface', '/body/forces/')
    for key, rows in sig.items():
        if key[0].startswith(scene):  # the 3D scene: a subset of the full file's rows
            assert set(rows) <= set(sig_full[key]), key
        else:  # everything else (overview, events, mission panel, hull colour, statics): equal
            assert rows == sig_full[key], key
    assert len(sig[('/events/medium', 'TextLog:text')]) == 2  # air, then water at 6 s


def test_3d_scene_is_the_first_sample_of_each_second(files):
    full, light = files
    for path in (ent.WING['starboard'], ent.TIPS, ent.SURFACE, f'{ent.FORCES}/right'):
        t_full, _ = read_component(full, path, _component(path))
        t, v = read_component(light, path, _component(path))
        first = t_full[np.flatnonzero(np.diff(t_full // NS, prepend=-1))]
        np.testing.assert_array_equal(t, first)
        assert len(t) == int(DURATION)
    _, tips = read_component(light, ent.TIPS, 'Points3D:positions')
    assert all(np.asarray(row).reshape(-1, 3).shape == (2, 3) for row in tips)


def _component(path: str) -> str:
    if path == ent.TIPS:
        return 'Points3D:positions'
    if path.startswith(ent.FORCES):
        return 'Arrows3D:vectors'
    return 'Transform3D:quaternion' if path.startswith('body/wing') else 'Transform3D:translation'


def test_browser_file_alone_and_in_other_batches_is_the_same(tmp_path, files):
    _, light = files
    _, alone = _write(tmp_path, 'alone', full=False, batch_s=0.5)
    assert data_signature(alone) == data_signature(light)


def test_blueprint_shows_the_overview_only(files):
    full, light = files
    origins = view_origins(light)
    assert ent.BODY in origins and ent.EVENTS in origins
    assert not [o for o in origins if o.startswith('plots/')]
    assert overview_path(ent.ANGLE['roll']) in origins
    assert ent.ANGLE['roll'] in view_origins(full)  # the full file keeps its full-rate views


def test_write_mission_shaped_browser_only(tmp_path):
    light = tmp_path / 'demo.overview.rrd'
    samples = write_mission_shaped(None, light, duration=4.0)
    assert samples == 4 * 360
    assert overview_path(ent.DEPTH, 'max') in entity_paths(light)
