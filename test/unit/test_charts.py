# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Nested performance charts (issue 4): computed arrays, masks, figure axes, `wing-model chart`."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest
from wing_model.cli.main import main
from wing_model.config import guillemot_defaults
from wing_model.design import charts

FAST = {
    'n_steps': 32,
    'n_elements': 8,
}  # coarse discretisation: the tests check structure, not accuracy


@pytest.fixture(scope='module')
def constants() -> dict:
    return charts.chart_constants(guillemot_defaults())


@pytest.fixture(scope='module')
def fig6(constants) -> charts.NestedChart:
    return charts.fig6_chart({**constants, **FAST}, resolution=4)


@pytest.fixture(scope='module')
def fig7(constants) -> charts.NestedChart:
    return charts.fig7_chart({**constants, **FAST}, resolution=4)


def png_size(path) -> tuple[int, int]:
    """(width, height) in pixels of a PNG, checked against its decoded image."""
    from matplotlib.image import imread

    data = path.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n'
    width, height = struct.unpack('>II', data[16:24])  # IHDR chunk
    image = imread(path)
    assert image.shape[:2] == (height, width) and image.std() > 0.05  # decodes, not a blank canvas
    return width, height


# ----------------------------------------------------------------------------------------- compute


def test_fig6_axes_and_shapes(fig6):
    assert fig6.shape == (4, 4, 4, 4)
    assert fig6.power.shape == fig6.thrust.shape == (4, 4, 4, 4)
    np.testing.assert_allclose(fig6.rows.values, [1.0, 1.5, 2.0, 2.5])  # f [Hz] down the rows
    np.testing.assert_allclose(fig6.cols.values, [0.5, 1.0, 1.5, 2.0])  # U_f [m/s] across
    np.testing.assert_allclose(fig6.x.display, [0.0, 15.0, 30.0, 45.0])  # roll amplitude [deg]
    np.testing.assert_allclose(fig6.y.values, np.radians([0.0, 15.0, 30.0, 45.0]))  # SI inside


def test_fig6_cell_matches_a_direct_physics_call(fig6, constants):
    """Index order (row, col, y, x) = (f, U_f, theta0, phi0): one cell recomputed on its own."""
    from wing_model.physics import cycle_performance

    i, j, k, m = 2, 1, 3, 2
    kwargs = {key: constants[key] for key in charts.AQUATIC_KEYS}
    kwargs.update(power_mode=constants['power_mode'], **FAST)
    one = cycle_performance(
        0.4,
        0.1,
        0.0,
        fig6.x.values[m],
        fig6.y.values[k],
        math.pi / 2,
        fig6.rows.values[i],
        fig6.cols.values[j],
        **kwargs,
    )
    assert float(np.asarray(one.thrust)) == pytest.approx(fig6.thrust[i, j, k, m], rel=1e-9)
    assert float(np.asarray(one.power)) == pytest.approx(fig6.power[i, j, k, m], rel=1e-9)


def test_one_batch_equals_per_panel_batches(constants):
    per_panel = charts.fig6_chart({**constants, **FAST}, resolution=3)
    one_batch = charts.fig6_chart({**constants, **FAST}, resolution=3, per_panel=False)
    np.testing.assert_allclose(one_batch.power, per_panel.power, rtol=1e-12)
    np.testing.assert_allclose(one_batch.thrust, per_panel.thrust, rtol=1e-12)


def test_masked_cells_are_exactly_those_without_positive_thrust(fig6, fig7):
    for chart in (fig6, fig7):
        assert np.array_equal(chart.masked_power.mask, chart.thrust <= 0.0)
        assert chart.mask.any() and not chart.mask.all()
        # No roll and no pitch: the plate slides edge-on (alpha = 0), C_L sin 0 = C_D (1 - cos 0) =
        # 0.
        assert np.all(chart.mask[..., 0, 0])


def test_mask_handles_zero_negative_and_nan():
    axis = charts.ChartAxis('a', '$a$', 'm', np.array([1.0, 2.0]))
    thrust = np.array([0.0, -1.0, np.nan, 1e-9]).reshape(1, 1, 2, 2)
    chart = charts.NestedChart('t', 't', axis, axis, axis, axis, np.ones((1, 1, 2, 2)), thrust)
    assert chart.mask.reshape(-1).tolist() == [True, True, True, False]


def test_fig7_geometry_is_aspect_ratio_8(fig7, constants):
    """
    The Fig 7 geometry: chord = 2 (b/2) / 8, U_f = 1 m/s, f = 1.5 Hz.

    The retraction comes from the rows; one cell is recomputed.
    """
    from wing_model.physics import cycle_performance

    np.testing.assert_allclose(fig7.cols.values, [0.2, 0.3, 0.4, 0.5])  # semi-span [m]
    np.testing.assert_allclose(fig7.rows.display, [0.0, 15.0, 30.0, 45.0])  # beta [deg]
    i, j, k, m = 3, 2, 1, 3
    kwargs = {key: constants[key] for key in charts.AQUATIC_KEYS}
    kwargs.update(power_mode=constants['power_mode'], **FAST)
    one = cycle_performance(
        0.4,
        0.1,
        math.radians(45.0),
        fig7.x.values[m],
        fig7.y.values[k],
        math.pi / 2,
        1.5,
        1.0,
        **kwargs,
    )
    assert float(np.asarray(one.power)) == pytest.approx(fig7.power[i, j, k, m], rel=1e-9)
    assert float(np.asarray(one.thrust)) == pytest.approx(fig7.thrust[i, j, k, m], rel=1e-9)


def test_fig8_cell_is_the_minimum_of_eq26(constants):
    chart = charts.fig8_chart(constants, resolution=5)
    assert chart.power.shape == (3, 3, 5, 5) and chart.thrust is None and not chart.mask.any()
    np.testing.assert_allclose(chart.x.values, [0.3, 0.525, 0.75, 0.975, 1.2])
    i, j, k, m = 1, 2, 4, 1  # mass 1.0 kg, hull 0.15 m, chord 0.2 m, span 0.525 m
    mass, hull, chord, span = 1.0, 0.15, 0.2, 0.525
    rho, g = 1.225, 9.81
    a = 2 * 1.2 * mass**2 * g**2 / (math.pi * rho * span**2)  # induced power = a / U
    b = (
        0.5 * rho * (span * chord * 0.026 + math.pi * hull**2 / 4 * 0.10)
    )  # profile + parasite = b U^3
    speeds = np.linspace(1.0, 30.0, 290001)
    assert chart.power[i, j, k, m] == pytest.approx(np.min(a / speeds + b * speeds**3), rel=1e-8)


def test_fig8_trends_are_monotonic(constants):
    """
    P_min = (4/3) A^(3/4) (3B)^(1/4) falls with span.

    It rises with chord, mass and hull diameter.
    """
    p = charts.fig8_chart(constants, resolution=6).power
    assert np.all(np.diff(p, axis=3) < 0)  # span
    assert np.all(np.diff(p, axis=2) > 0)  # chord
    assert np.all(np.diff(p, axis=0) > 0)  # mass
    assert np.all(np.diff(p, axis=1) > 0)  # hull diameter
    # Mass enters squared in the induced term: P_min scales exactly as m^(3/2).
    np.testing.assert_allclose(p[2] / p[0], 3.0**1.5, rtol=1e-12)


def test_progress_counts_every_panel(constants):
    done = []
    charts.fig6_chart({**constants, **FAST}, resolution=2, progress=done.append)
    assert done == [1] * 16


# ---------------------------------------------------------------------------------------- plotting


def test_plot_fig6_labels_units_and_values(fig6):
    figure = charts.plot_chart(fig6)
    panels, colorbar = figure.axes[:16], figure.axes[16:]
    assert len(panels) == 16 and len(colorbar) == 1
    assert colorbar[0].get_ylabel() == 'power (W)'
    assert panels[0].get_title() == '$f$ = 1 Hz, $U_f$ = 0.5 m/s'
    assert panels[15].get_title() == '$f$ = 2.5 Hz, $U_f$ = 2 m/s'
    assert [ax.get_xlabel() for ax in panels[12:]] == [r'roll amplitude $\varphi_0$ (deg)'] * 4
    assert [panels[4 * r].get_ylabel() for r in range(4)] == [
        r'pitch amplitude $\theta_0$ (deg)'
    ] * 4
    assert panels[5].get_xlabel() == '' and panels[5].get_ylabel() == ''
    assert 'thrust ≤ 0' in figure.get_suptitle()


def test_plot_fig7_and_fig8_titles(fig7, constants):
    titles = [ax.get_title() for ax in charts.plot_chart(fig7).axes[:16]]
    assert (
        titles[0] == r'$\beta$ = 0 deg, $b/2$ = 0.2 m'
        and titles[-1] == r'$\beta$ = 45 deg, $b/2$ = 0.5 m'
    )
    figure = charts.plot_chart(charts.fig8_chart(constants, resolution=4))
    assert figure.axes[0].get_title() == r'$m$ = 0.5 kg, $\O_h$ = 0.05 m'
    assert (
        figure.axes[6].get_xlabel() == 'span $b$ (m)'
        and figure.axes[0].get_ylabel() == 'chord $c$ (m)'
    )
    assert figure.axes[-1].get_ylabel() == 'power (W)'


# --------------------------------------------------------------------------------------------- CLI


@pytest.mark.parametrize(
    ('name', 'n_cols', 'n_rows'), [('fig6', 4, 4), ('fig7', 4, 4), ('fig8', 3, 3)]
)
def test_cli_writes_png_of_expected_size(tmp_path, capsys, name, n_cols, n_rows):
    out = tmp_path / 'charts'
    assert main(['chart', name, '--out', str(out), '--resolution', '4', '--dpi', '40']) == 0
    path = out / f'{name}.png'
    # Figure size is (2.7 n_cols + 1.6) x (2.4 n_rows + 1.1) inches.
    assert png_size(path) == (round((2.7 * n_cols + 1.6) * 40), round((2.4 * n_rows + 1.1) * 40))
    captured = capsys.readouterr()
    assert captured.out.strip() == str(path)
    assert f'chart {name}: {n_cols * n_rows}/{n_cols * n_rows} panels' in captured.err  # not a TTY


def test_cli_svg(tmp_path):
    assert (
        main(['chart', 'fig8', '--out', str(tmp_path), '--format', 'svg', '--resolution', '3'])
        == 0
    )
    text = (tmp_path / 'fig8.svg').read_text()
    assert '<svg' in text and not (tmp_path / 'fig8.png').exists()


@pytest.mark.parametrize(
    ('argv', 'needle'),
    [
        (['fig9'], "figure 'fig9': unknown; allowed: fig6, fig7, fig8, all"),
        (['fig8', '--format', 'jpg'], "--format 'jpg'"),
        (['fig8', '--dpi', 'abc'], "--dpi 'abc': must be an integer in 30..600"),
        (['fig8', '--resolution', '1'], "--resolution '1'"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(tmp_path, capsys, argv, needle):
    assert main(['chart', *argv, '--out', str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and needle in err and 'Traceback' not in err
    assert list(tmp_path.iterdir()) == []


def test_cli_unwritable_out_is_one_line_exit_2(tmp_path, capsys):
    blocker = tmp_path / 'file'
    blocker.write_text('not a directory')
    assert main(['chart', 'fig8', '--out', str(blocker / 'sub')]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and f'--out {blocker / "sub"}: cannot create directory' in err


def test_progress_on_a_terminal_is_a_tqdm_bar():
    import io

    from wing_model.cli.output import Progress

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    stream = Terminal()
    progress = Progress('chart fig8', 9, 'panels', stream=stream)
    progress.advance(4)
    progress.advance(5)
    progress.close()
    text = stream.getvalue()
    assert (
        'chart fig8' in text and '9/9' in text and 'panels' not in text
    )  # a bar, not plain lines
