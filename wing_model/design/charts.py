# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The paper's nested performance charts (Figs 6-8): computation (arrays) separate from plotting.

A nested chart is a grid of panels. The outer, discrete axes pick a panel (``rows`` down, ``cols``
across); inside each panel the inner, continuous axes (``x`` across, ``y`` up) carry power
contours. Every compute function returns a :class:`NestedChart` whose arrays have shape
``(n_rows, n_cols, n_y, n_x)``; :func:`plot_chart` turns it into a matplotlib ``Figure`` without
touching pyplot's global state.

* Fig 6: aquatic cycle power over roll x pitch amplitude, nested in frequency (rows) x forward
  speed (cols), for a 0.4 m semi-span, 0.1 m chord wing, no retraction.
* Fig 7: aquatic cycle power over roll x pitch amplitude, nested in retraction (rows) x semi-span
  (cols), at U_f = 1.0 m/s and f = 1.5 Hz, aspect ratio 8 (see :data:`FIG7_ASPECT_RATIO`).
* Fig 8: minimum aerial power (at the minimum-power speed, eq 26) over span x chord, nested in
  mass (rows) x hull diameter (cols).

Figs 6 and 7 mask every cell whose cycle-mean thrust is not positive, as in the paper.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from matplotlib.ticker import FormatStrFormatter, LogLocator, MaxNLocator, NullFormatter
import numpy as np
from wing_model.physics import cycle_performance
from wing_model.physics.aerial import aerial_power, min_power_speed

DEG = np.pi / 180.0

FIG6_SPEEDS = (0.5, 1.0, 1.5, 2.0)  # forward speed U_f [m/s]
FIG6_FREQUENCIES = (1.0, 1.5, 2.0, 2.5)  # flapping frequency f [Hz]
FIG6_SEMI_SPAN = 0.4  # [m]
FIG6_CHORD = 0.1  # [m]
FIG7_SEMI_SPANS = (0.2, 0.3, 0.4, 0.5)  # [m]
FIG7_RETRACTIONS_DEG = (0.0, 15.0, 30.0, 45.0)
FIG7_SPEED = 1.0  # [m/s]
FIG7_FREQUENCY = 1.5  # [Hz]
#: Aspect ratio of the two-wing planform, AR = b^2 / S with b = 2 * semi_span and S = 2 * semi_span
#: * chord, i.e. AR = b / c, so chord = 2 * semi_span / AR.
FIG7_ASPECT_RATIO = 8.0
FIG8_MASSES = (0.5, 1.0, 1.5)  # [kg]
FIG8_HULL_DIAMETERS = (0.05, 0.10, 0.15)  # [m]
FIG8_SPAN_RANGE = (0.3, 1.2)  # tip-to-tip span b [m]
FIG8_CHORD_RANGE = (0.05, 0.2)  # mean chord c [m]
MAX_AMPLITUDE_DEG = 45.0  # roll and pitch amplitudes run 0..45 deg
PHASE = np.pi / 2.0  # pitch leads roll by 90 deg (paper eq 3)

AQUATIC_KEYS = ('fluid_density', 'cl_max', 'cd_max', 'wing_thickness', 'wing_density')
AERIAL_KEYS = ('k_induced', 'cd_profile', 'cd_body', 'rho_air', 'g')
AQUATIC_OPTIONS = (
    'n_steps',
    'n_elements',
    'power_mode',
    'retraction_model',
    'hydro_model',
)  # used when present in the constants

Progress = Callable[[int], object]  # called with the number of panels just finished (tqdm.update)


@dataclass(frozen=True)
class ChartAxis:
    r"""
    One axis of a nested chart.

    Attributes
    ----------
    name
        what the axis is, e.g. ``"roll amplitude"``.
    symbol
        matplotlib mathtext symbol, e.g. ``r"$\varphi_0$"``.
    unit
        display unit, e.g. ``"deg"``.
    values
        axis values in SI units (rad, m, m/s, Hz, kg), shape (n,).
    display_scale
        factor from SI to the display unit (``180/pi`` for degrees).

    """

    name: str
    symbol: str
    unit: str
    values: np.ndarray
    display_scale: float = 1.0

    @property
    def display(self) -> np.ndarray:
        """Axis values in the display unit, shape (n,)."""
        return np.asarray(self.values, dtype=float) * self.display_scale

    @property
    def label(self) -> str:
        r"""Return the axis label with unit, e.g. ``"roll amplitude $\\varphi_0$ (deg)"``."""
        return f'{self.name} {self.symbol} ({self.unit})'

    def value_text(self, index: int) -> str:
        """Return ``"<symbol> = <value> <unit>"`` for one value, e.g. ``"$U_f$ = 1.5 m/s"``."""
        return f'{self.symbol} = {self.display[index]:g} {self.unit}'


@dataclass(frozen=True)
class NestedChart:
    """
    Result of a chart computation.

    Attributes
    ----------
        name: ``"fig6"``, ``"fig7"`` or ``"fig8"``.
        title: figure title.
        rows, cols: outer (discrete) axes; ``x``, ``y``: inner (continuous) axes.
        power: power [W], shape (n_rows, n_cols, n_y, n_x).
        thrust: cycle-mean thrust [N] of the same shape, or None when the chart has no thrust mask.

    """

    name: str
    title: str
    rows: ChartAxis
    cols: ChartAxis
    x: ChartAxis
    y: ChartAxis
    power: np.ndarray
    thrust: np.ndarray | None = None

    @property
    def shape(self) -> tuple[int, int, int, int]:
        return (
            self.rows.values.size,
            self.cols.values.size,
            self.y.values.size,
            self.x.values.size,
        )

    @property
    def mask(self) -> np.ndarray:
        """Return True where no contour is drawn: thrust <= 0 or not finite, power not finite."""
        bad = ~np.isfinite(self.power)
        if self.thrust is not None:
            bad |= ~(self.thrust > 0.0)
        return bad

    @property
    def masked_power(self) -> np.ma.MaskedArray:
        """``power`` [W] masked by :attr:`mask`."""
        return np.ma.masked_array(self.power, mask=self.mask)


def chart_constants(defaults) -> dict:
    """
    Model constants of the charts from a :class:`wing_model.config.Defaults` (SI).

    Returns
    -------
        dict with :data:`AQUATIC_KEYS`, :data:`AERIAL_KEYS` and :data:`AQUATIC_OPTIONS`.

    """
    v, m, e = defaults.vehicle, defaults.model, defaults.environment
    return {
        'fluid_density': e.rho_water,
        'cl_max': m.cl_max,
        'cd_max': m.cd_max,
        'wing_thickness': v.wing_thickness,
        'wing_density': v.wing_density,
        'k_induced': m.k_induced,
        'cd_profile': m.cd_profile,
        'cd_body': m.cd_body,
        'rho_air': e.rho_air,
        'g': e.g,
        'n_steps': m.n_steps,
        'n_elements': m.n_elements,
        'power_mode': m.power_mode,
        'retraction_model': m.retraction_model,
        'hydro_model': m.hydro_model,
        'profile_power': m.profile_power,
    }


def _aquatic_note(constants: Mapping[str, float], physics_options: Mapping) -> str:
    """One line naming the constants of an aquatic chart."""
    merged = {**constants, **physics_options}
    return (
        f'$C_{{Lmax}}$ = {merged["cl_max"]:g}, $C_{{Dmax}}$ = {merged["cd_max"]:g}, '
        f'$\\rho$ = {merged["fluid_density"]:g} kg/m³, '
        f'power mode {merged.get("power_mode", "net")}, retraction '
        f'{merged.get("retraction_model", "fold")}, '
        f'hydro model {merged.get("hydro_model", "paper")}, '
        'pitch leads roll by 90 deg, both wings'
    )


def _axis(name: str, symbol: str, unit: str, values, display_scale: float = 1.0) -> ChartAxis:
    return ChartAxis(
        name, symbol, unit, np.asarray(values, dtype=float).reshape(-1), display_scale
    )


def _amplitude_axes(resolution: int) -> tuple[ChartAxis, ChartAxis]:
    amplitudes = np.linspace(0.0, MAX_AMPLITUDE_DEG * DEG, resolution)
    x = _axis('roll amplitude', r'$\varphi_0$', 'deg', amplitudes, 1.0 / DEG)
    y = _axis('pitch amplitude', r'$\theta_0$', 'deg', amplitudes, 1.0 / DEG)
    return x, y


def _check_resolution(resolution: int) -> None:
    if int(resolution) != resolution or resolution < 2:
        raise ValueError(f'resolution must be an integer >= 2, got {resolution!r}')


def _aquatic_cells(
    params: Mapping[str, np.ndarray],
    shape: tuple[int, int, int, int],
    constants: Mapping[str, float],
    *,
    progress: Progress | None,
    per_panel: bool,
    **physics_options,
) -> tuple[np.ndarray, np.ndarray]:
    """
    Cycle-mean thrust and power of every cell of a 4-D chart grid (both wings).

    Parameters
    ----------
    params
        the positional design arguments of ``cycle_performance`` (SI/rad), each
        broadcastable to ``shape``.
    shape
        (n_rows, n_cols, n_y, n_x).
    constants
        values for :data:`AQUATIC_KEYS`.
    progress
        called with the number of panels finished after each batch.
    per_panel
        True evaluates one batch per panel (memory bounded, progress per panel);
        False evaluates the whole chart as one batch.
    physics_options
        passed on (n_steps, n_elements, power_mode, ...).

    Returns
    -------
        (thrust [N], power [W]), each of ``shape``.

    """
    names = (
        'semi_span',
        'chord',
        'retraction',
        'roll_amplitude',
        'pitch_amplitude',
        'phase',
        'frequency',
        'forward_speed',
    )
    n_panels = shape[0] * shape[1]
    flat = [
        np.broadcast_to(np.asarray(params[n], dtype=float), shape).reshape(n_panels, -1)
        for n in names
    ]
    kwargs = {k: constants[k] for k in AQUATIC_KEYS}
    kwargs.update({k: constants[k] for k in AQUATIC_OPTIONS if k in constants})
    kwargs.update(physics_options)
    batches = [slice(i, i + 1) for i in range(n_panels)] if per_panel else [slice(0, n_panels)]
    thrust = np.empty((n_panels, flat[0].shape[1]))
    power = np.empty_like(thrust)
    for batch in batches:
        result = cycle_performance(*(a[batch].reshape(-1) for a in flat), **kwargs)
        thrust[batch] = np.asarray(result.thrust).reshape(thrust[batch].shape)
        power[batch] = np.asarray(result.power).reshape(power[batch].shape)
        if progress is not None:
            progress(batch.stop - batch.start)
    return thrust.reshape(shape), power.reshape(shape)


def fig6_chart(
    constants: Mapping[str, float],
    *,
    resolution: int = 25,
    speeds=FIG6_SPEEDS,
    frequencies=FIG6_FREQUENCIES,
    semi_span: float = FIG6_SEMI_SPAN,
    chord: float = FIG6_CHORD,
    progress: Progress | None = None,
    per_panel: bool = True,
    **physics_options,
) -> NestedChart:
    """
    Fig 6: aquatic power over roll x pitch amplitude, nested in frequency x forward speed.

    Parameters
    ----------
    constants
        model constants, at least :data:`AQUATIC_KEYS` (SI).
    resolution
        number of roll and of pitch amplitudes, evenly spaced over 0..45 deg.
    speeds
        forward speeds U_f [m/s], shape (n_cols,).
    frequencies
        flapping frequencies f [Hz], shape (n_rows,).
    semi_span
        wing semi-span [m].
    chord
        wing chord [m].
    progress
        called with the number of panels finished.
    per_panel
        one physics batch per panel (True) or one for the whole chart (False).
    physics_options
        extra keyword arguments of ``cycle_performance`` (n_steps, n_elements,
        ...).

    Returns
    -------
        NestedChart with rows = f, cols = U_f, x = roll amplitude, y = pitch amplitude.

    """
    _check_resolution(resolution)
    rows = _axis('frequency', '$f$', 'Hz', frequencies)
    cols = _axis('forward speed', '$U_f$', 'm/s', speeds)
    x, y = _amplitude_axes(resolution)
    params = {
        'semi_span': semi_span,
        'chord': chord,
        'retraction': 0.0,
        'phase': PHASE,
        'frequency': rows.values[:, None, None, None],
        'forward_speed': cols.values[None, :, None, None],
        'roll_amplitude': x.values[None, None, None, :],
        'pitch_amplitude': y.values[None, None, :, None],
    }
    shape = (rows.values.size, cols.values.size, y.values.size, x.values.size)
    thrust, power = _aquatic_cells(
        params, shape, constants, progress=progress, per_panel=per_panel, **physics_options
    )
    title = (
        f'Fig 6: aquatic flapping power, semi-span {semi_span:g} m, chord {chord:g} m, '
        r'$\beta$ = 0 deg' + '\n' + _aquatic_note(constants, physics_options)
    )
    return NestedChart('fig6', title, rows, cols, x, y, power, thrust)


def fig7_chart(
    constants: Mapping[str, float],
    *,
    resolution: int = 25,
    semi_spans=FIG7_SEMI_SPANS,
    retractions_deg=FIG7_RETRACTIONS_DEG,
    forward_speed: float = FIG7_SPEED,
    frequency: float = FIG7_FREQUENCY,
    aspect_ratio: float = FIG7_ASPECT_RATIO,
    progress: Progress | None = None,
    per_panel: bool = True,
    **physics_options,
) -> NestedChart:
    """
    Fig 7: aquatic power over roll x pitch amplitude, nested in retraction x semi-span.

    Parameters
    ----------
    constants
        model constants, at least :data:`AQUATIC_KEYS` (SI).
    resolution
        number of roll and of pitch amplitudes over 0..45 deg.
    semi_spans
        semi-spans b/2 [m], shape (n_cols,); chord = 2 * semi_span / aspect_ratio [m].
    retractions_deg
        retraction angles beta [deg], shape (n_rows,).
    forward_speed
        U_f [m/s].
    frequency
        f [Hz].
    aspect_ratio
        b / c of the two-wing planform [-].
    progress, per_panel, physics_options
        as :func:`fig6_chart`.

    Returns
    -------
        NestedChart with rows = beta, cols = b/2, x = roll amplitude, y = pitch amplitude.

    """
    _check_resolution(resolution)
    rows = _axis(
        'retraction', r'$\beta$', 'deg', np.asarray(retractions_deg, dtype=float) * DEG, 1.0 / DEG
    )
    cols = _axis('semi-span', '$b/2$', 'm', semi_spans)
    x, y = _amplitude_axes(resolution)
    semi = cols.values[None, :, None, None]
    params = {
        'semi_span': semi,
        'chord': 2.0 * semi / aspect_ratio,
        'retraction': rows.values[:, None, None, None],
        'phase': PHASE,
        'frequency': frequency,
        'forward_speed': forward_speed,
        'roll_amplitude': x.values[None, None, None, :],
        'pitch_amplitude': y.values[None, None, :, None],
    }
    shape = (rows.values.size, cols.values.size, y.values.size, x.values.size)
    thrust, power = _aquatic_cells(
        params, shape, constants, progress=progress, per_panel=per_panel, **physics_options
    )
    title = (
        f'Fig 7: aquatic flapping power, $U_f$ = {forward_speed:g} m/s, $f$ = {frequency:g} Hz, '
        f'aspect ratio {aspect_ratio:g} (chord = semi-span / {aspect_ratio / 2:g})\n'
        + _aquatic_note(constants, physics_options)
    )
    return NestedChart('fig7', title, rows, cols, x, y, power, thrust)


def fig8_chart(
    constants: Mapping[str, float],
    *,
    resolution: int = 25,
    masses=FIG8_MASSES,
    hull_diameters=FIG8_HULL_DIAMETERS,
    span_range=FIG8_SPAN_RANGE,
    chord_range=FIG8_CHORD_RANGE,
    progress: Progress | None = None,
) -> NestedChart:
    """
    Fig 8: minimum aerial power (eq 26 at the minimum-power speed) over span x chord.

    Parameters
    ----------
    constants
        model constants, at least :data:`AERIAL_KEYS` (SI).
    resolution
        number of spans and of chords, evenly spaced over the ranges.
    masses
        vehicle masses m [kg], shape (n_rows,).
    hull_diameters
        hull diameters [m], shape (n_cols,); frontal area pi d^2 / 4.
    span_range
        (lowest, highest) tip-to-tip span b [m].
    chord_range
        (lowest, highest) chord c [m].
    progress
        called once with the number of panels when done (closed form, one batch).

    Returns
    -------
        NestedChart with rows = m, cols = hull diameter, x = b, y = c, thrust None.

    """
    _check_resolution(resolution)
    rows = _axis('mass', '$m$', 'kg', masses)
    cols = _axis('hull diameter', r'$\O_h$', 'm', hull_diameters)
    x = _axis('span', '$b$', 'm', np.linspace(*span_range, resolution))
    y = _axis('chord', '$c$', 'm', np.linspace(*chord_range, resolution))
    geometry = (
        rows.values[:, None, None, None],
        x.values[None, None, None, :],
        y.values[None, None, :, None],
        cols.values[None, :, None, None],
    )
    kwargs = {k: constants[k] for k in AERIAL_KEYS}
    kwargs['profile_power'] = constants.get('profile_power', 'paper')  # docs/model.md §12
    speed = min_power_speed(*geometry, **kwargs)
    power = aerial_power(speed, *geometry, **kwargs).total
    if progress is not None:
        progress(rows.values.size * cols.values.size)
    title = (
        'Fig 8: minimum aerial power (eq 26 at the minimum-power speed)\n'
        f'k = {kwargs["k_induced"]:g}, $C_{{D,pro}}$ = {kwargs["cd_profile"]:g}, '
        f'$C_{{D,body}}$ = {kwargs["cd_body"]:g} on $\\pi \\O_h^2/4$, '
        f'$\\rho_{{air}}$ = {kwargs["rho_air"]:g} kg/m³, wing area $S = b c$'
    )
    return NestedChart('fig8', title, rows, cols, x, y, np.array(power))


_R10 = (
    1.0,
    1.25,
    1.6,
    2.0,
    2.5,
    3.2,
    4.0,
    5.0,
    6.3,
    8.0,
)  # Renard series: even steps on a log scale


def _levels(data: np.ma.MaskedArray, n_levels: int):
    """
    Shared contour levels for every panel of a figure.

    Log-spaced (Renard R10 fill levels, 1-1.5-2-3-5-7 or 1-2-5 labelled lines) when the unmasked
    power spans more than 30x, else linear. Returns (fill_levels, line_levels, norm or None).
    """
    values = data.compressed()
    if values.size == 0:
        levels = np.linspace(0.0, 1.0, n_levels)
        return levels, levels, None
    lo, hi = float(values.min()), float(values.max())
    if lo > 0.0 and hi / lo > 30.0:
        fill = LogLocator(subs=_R10).tick_values(lo, hi)
        fill = fill[(fill > lo / 1.3) & (fill < hi * 1.3)]
        subs = (
            (1.0, 1.5, 2.0, 3.0, 5.0, 7.0) if hi / lo < 300.0 else (1.0, 2.0, 5.0)
        )  # ~8 lines a decade max
        lines = LogLocator(subs=subs).tick_values(lo, hi)
        lines = lines[(lines > lo) & (lines < hi)]
        return fill, lines, LogNorm(fill[0], fill[-1])
    if hi <= lo:
        hi = lo + 1.0
    fill = MaxNLocator(nbins=n_levels).tick_values(lo, hi)
    return fill, fill[::2], None


def plot_chart(chart: NestedChart, *, n_levels: int = 12, cmap: str = 'viridis') -> Figure:
    """
    Draw a nested chart: one panel per (row, col), a shared colour scale and colorbar.

    Parameters
    ----------
    chart
        result of a ``fig*_chart`` function.
    n_levels
        approximate number of filled contour levels (linear scale).
    cmap
        matplotlib colormap name.

    Returns
    -------
        A ``matplotlib.figure.Figure`` (not registered with pyplot) with ``n_rows * n_cols`` panel
        axes followed by the colorbar axes.

    """
    n_rows, n_cols = chart.rows.values.size, chart.cols.values.size
    fig = Figure(figsize=(2.7 * n_cols + 1.6, 2.4 * n_rows + 1.1), layout='constrained')
    axes = fig.subplots(n_rows, n_cols, sharex=True, sharey=True, squeeze=False)
    data = chart.masked_power
    levels, line_levels, norm = _levels(data, n_levels)
    mappable = None
    for i in range(n_rows):
        for j in range(n_cols):
            ax = axes[i, j]
            ax.set_facecolor('0.88')  # shows through where thrust <= 0
            panel = data[i, j]
            if panel.count() > 0:
                mappable = ax.contourf(
                    chart.x.display,
                    chart.y.display,
                    panel,
                    levels=levels,
                    norm=norm,
                    cmap=cmap,
                    extend='both',
                )
                lines = ax.contour(
                    chart.x.display,
                    chart.y.display,
                    panel,
                    levels=line_levels,
                    norm=norm,
                    colors='k',
                    linewidths=0.4,
                )
                ax.clabel(lines, fmt='%g', fontsize=6, inline=True)
            ax.set_title(f'{chart.rows.value_text(i)}, {chart.cols.value_text(j)}', fontsize=9)
            ax.tick_params(labelsize=7)
            if i == n_rows - 1:
                ax.set_xlabel(chart.x.label, fontsize=8)
            if j == 0:
                ax.set_ylabel(chart.y.label, fontsize=8)
    if mappable is not None:
        cbar = fig.colorbar(mappable, ax=axes, shrink=0.9, aspect=40)
        cbar.set_label('power (W)')
        cbar.set_ticks(line_levels if norm is not None else levels[::2])
        cbar.ax.yaxis.set_major_formatter(FormatStrFormatter('%g'))
        cbar.ax.yaxis.set_minor_formatter(NullFormatter())
    suptitle = chart.title
    if chart.thrust is not None:
        suptitle += '\ngrey: mean thrust ≤ 0 (no contour)'
    fig.suptitle(suptitle, fontsize=10)
    return fig
