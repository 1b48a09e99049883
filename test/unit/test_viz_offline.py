# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Offline conversion (wing-model view).

The .rrd verifies; entity layout, one row per sample, values, tip pose.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from support.viz import rrd_verify, write_bag
from wing_model.cli.main import main as cli_main
from wing_model.viz import entities as ent
from wing_model.viz.convert import default_geometry
from wing_model.viz.readback import entity_paths, read_component, read_scalars
from wing_model.viz.synthetic import synthetic_run

DURATION, RATE, CHUNK = 2.0, 200.0, 20  # synthetic_run defaults: 400 samples in 20 chunks
F, PHI0, TH0, BETA = 2.5, 0.6, 0.4, 0.2


@pytest.fixture(scope='module')
def converted(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('viz_offline')
    messages = list(synthetic_run())
    write_bag(tmp / 'run', messages)
    out = tmp / 'run.rrd'
    assert cli_main(['view', str(tmp / 'run'), '--out', str(out)]) == 0
    return out, messages


def test_rrd_verify_accepts_offline_file(converted):
    out, _ = converted
    result = rrd_verify(out)
    assert result.returncode == 0, result.stderr


def test_view_writes_the_browser_file_beside(converted):
    out, _ = converted
    light = out.with_name('run.overview.rrd')
    assert rrd_verify(light).returncode == 0
    paths = entity_paths(light)
    assert 'overview/joint_angle/roll/mean' in paths and ent.EVENTS_MISSION in paths
    assert not [p for p in paths if p.startswith('plots/')]
    assert not list(out.parent.glob('.*partial*'))  # the temporary files were renamed


def test_expected_entity_paths(converted):
    paths = entity_paths(converted[0])
    expected = {
        ent.HULL,
        ent.WING['starboard'],
        ent.WING['port'],
        ent.PLATE['starboard'],
        ent.PLATE['port'],
        ent.TIPS,
        ent.SURFACE,
        f'{ent.FORCES}/right',
        f'{ent.FORCES}/left',
        ent.STATUS,
        ent.EVENTS_MISSION,
        ent.EVENTS_MEDIUM,
        *ent.ANGLE.values(),
        *ent.TORQUE.values(),
        f'{ent.THRUST}/total',
        f'{ent.FLUID_FORCE}/right',
        f'{ent.POWER}/instantaneous',
        f'{ent.POWER}/cycle_mean',
        f'{ent.ENERGY}/used',
        f'{ent.BATTERY}/percentage',
        ent.SPEED,
        ent.DEPTH,
    }
    assert expected <= paths, sorted(expected - paths)


def test_one_row_per_sample_with_topic_values(converted):
    out, messages = converted
    setpoints = [m for topic, m in messages if topic == 'setpoints']
    t_expected = np.array(
        [
            m.header.stamp.sec * 10**9
            + m.header.stamp.nanosec
            + p.time_from_start.sec * 10**9
            + p.time_from_start.nanosec
            for m in setpoints
            for p in m.points
        ]
    )
    q = np.array(
        [p.positions for m in setpoints for p in m.points]
    )  # (400, 6): left r,p,b, right r,p,b
    assert len(t_expected) == int(DURATION * RATE)
    for k, dof in enumerate(ent.DOFS):
        t, v = read_scalars(out, ent.ANGLE[dof])
        np.testing.assert_array_equal(t, t_expected)
        np.testing.assert_allclose(v[:, 0], q[:, 3 + k], rtol=0, atol=1e-12)  # starboard = right
        np.testing.assert_allclose(v[:, 1], q[:, k], rtol=0, atol=1e-12)
    # roll angle by hand at t = 0.1 s: phi0 sin(2 pi f t) = phi0 sin(pi/2)
    t, v = read_scalars(out, ent.ANGLE['roll'])
    assert v[t == 100_000_000, 0] == pytest.approx(PHI0, abs=1e-12)
    # torque = 0.1 x angle; thrust = force x of fluid_wrench/total = 2k for chunk k
    t, tau = read_scalars(out, ent.TORQUE['pitch'])
    np.testing.assert_allclose(tau[:, 0], 0.1 * q[:, 4], atol=1e-12)
    t, thrust = read_scalars(out, f'{ent.THRUST}/total')
    assert len(t) == DURATION * RATE / CHUNK
    np.testing.assert_allclose(thrust[:, 0], 2.0 * np.arange(len(t)))
    t, depth = read_scalars(out, ent.DEPTH)
    np.testing.assert_allclose(depth[:, 0], t / 1e9 - 1.0, atol=1e-12)  # odom z = 1 - t


def test_wing_tip_matches_kinematics(converted):
    """
    At t = 0.1 s: ωt = π/2, so φ = φ0, θ = θ0 cos(π/2) = 0, retraction β.

    The leading-edge tip is at wing-axis point p = (a c, b, 0) (pitch axis a = 1/4 chord aft of the
    leading edge, docs/model.md §2). Body position = root + Rᵀ p with R = Rβ Rφ at θ = 0: Rβᵀ p =
    (cβ ac − sβ b, sβ ac + cβ b, 0) =: (u, v, 0), then Rφᵀ (u, v, 0) = (u, cφ v, sφ v).
    """
    g = default_geometry()
    t, tips = read_component(converted[0], ent.TIPS, 'Points3D:positions')
    tip = np.asarray(tips[list(t).index(100_000_000)]).reshape(2, 3)
    b, d, ac = g.semi_span, g.hull_diameter, 0.25 * g.chord
    u = math.cos(BETA) * ac - math.sin(BETA) * b
    v = math.sin(BETA) * ac + math.cos(BETA) * b
    starboard = np.array([u, d / 2 + math.cos(PHI0) * v, math.sin(PHI0) * v])
    np.testing.assert_allclose(tip[0], starboard, atol=1e-6)  # float32 in the rrd
    np.testing.assert_allclose(tip[1], starboard * [1, -1, 1], atol=1e-6)  # port: mirror image
    # 3D pose decimated to 30 Hz of sim time: one row per 1/30 s bin that holds a sample
    bins = np.unique((np.arange(int(DURATION * RATE)) * 5_000_000) // round(1e9 / 30))
    assert len(t) == len(bins)


def test_positive_pitch_puts_the_leading_edge_down(converted):
    """
    At t = 0 (φ = 0, θ = θ0 > 0, β) the plate's root leading edge is below the root.

    The plate's root leading edge (a c, 0, 0) maps through the logged wing transform (Rᵀ = Rθᵀ Rβᵀ)
    to (cθ cβ ac, sβ ac, sθ cβ ac): below the root (+Z down), and the root trailing edge
    ((a − 1) c, 0, 0) above it, z = sθ cβ (a − 1) c (docs/model.md §1: θ > 0 is nose down).
    """
    g = default_geometry()
    t, quats = read_component(converted[0], ent.WING['starboard'], 'Transform3D:quaternion')
    m = Rotation.from_quat(
        np.ravel(quats[list(t).index(0)])
    ).as_matrix()  # Rerun stores x, y, z, w like scipy
    ac, c = 0.25 * g.chord, g.chord
    le, te = m @ np.array([ac, 0.0, 0.0]), m @ np.array([ac - c, 0.0, 0.0])
    np.testing.assert_allclose(
        le,
        [
            math.cos(TH0) * math.cos(BETA) * ac,
            math.sin(BETA) * ac,
            math.sin(TH0) * math.cos(BETA) * ac,
        ],
        atol=1e-6,
    )
    assert le[2] > 0 > te[2]
    np.testing.assert_allclose(te[2], math.sin(TH0) * math.cos(BETA) * (ac - c), atol=1e-6)
    plate = g.plate_vertices('starboard')
    np.testing.assert_allclose(
        plate[:, 0], [ac, ac, ac - c, ac - c]
    )  # leading edge a c, trailing (a − 1) c


def test_force_arrows_start_on_the_wing(converted):
    t, origins = read_component(converted[0], f'{ent.FORCES}/right', 'Arrows3D:origins')
    _, vectors = read_component(converted[0], f'{ent.FORCES}/right', 'Arrows3D:vectors')
    assert len(t) == DURATION * RATE / CHUNK  # one wrench per chunk, chunk period 0.1 s > 1/30 s
    k = 3
    np.testing.assert_allclose(
        np.asarray(vectors[k]).ravel(), 0.02 * np.array([k, 0.5, -1.0]), atol=1e-6
    )
    assert (
        np.asarray(origins[k]).ravel()[1] > default_geometry().hull_diameter / 2
    )  # starboard side


def test_bad_bag_is_one_line_exit_2(tmp_path, capsys):
    assert cli_main(['view', str(tmp_path / 'missing')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'missing' in err[0] and 'no such file' in err[0]


def test_bad_out_suffix_is_one_line_exit_2(converted, tmp_path, capsys):
    bag = converted[0].with_name('run')
    assert cli_main(['view', str(bag), '--out', str(tmp_path / 'x.txt')]) == 2
    assert 'expected a file name ending in .rrd' in capsys.readouterr().err
