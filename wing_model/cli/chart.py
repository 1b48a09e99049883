# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""``wing-model chart``: the paper's nested performance charts (Figs 6-8) as PNG or SVG files."""

from __future__ import annotations

import argparse

from wing_model.cli.model_options import add_model_flags, apply_model_flags, BOTH_MEDIA
from wing_model.cli.output import output_dir, Progress
from wing_model.errors import UserError

HELP = 'nested performance charts of the paper (fig6, fig7, fig8) as PNG/SVG'
FIGURES = ('fig6', 'fig7', 'fig8')
FORMATS = ('png', 'svg')
DPI_RANGE = (30, 600)
RESOLUTION_RANGE = (3, 101)


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        'chart',
        help=HELP,
        description=HELP
        + '. Fig 6: aquatic power over roll x pitch amplitude nested in forward speed x '
        'frequency; Fig 7: the same nested in semi-span x '
        'retraction; Fig 8: minimum aerial power over '
        'span x chord nested in mass x hull diameter. Model '
        'constants come from config/guillemot.yaml '
        'or --params.',
    )
    # Values are read as text and checked in run() so that every mistake is one line, exit 2.
    parser.add_argument('figures', nargs='+', metavar='FIGURE', help='fig6, fig7, fig8 or all')
    parser.add_argument(
        '--out', metavar='DIR', default='.', help='output directory (created; default .)'
    )
    parser.add_argument('--format', default='png', metavar='FMT', help='png (default) or svg')
    parser.add_argument(
        '--dpi',
        default='120',
        metavar='N',
        help=f'resolution of PNG output, {DPI_RANGE[0]}..{DPI_RANGE[1]} (default 120)',
    )
    parser.add_argument(
        '--resolution',
        default='25',
        metavar='N',
        help='grid points per inner axis (amplitudes 0..45 deg; span, chord), '
        f'{RESOLUTION_RANGE[0]}..{RESOLUTION_RANGE[1]} (default 25)',
    )
    parser.add_argument(
        '--params', metavar='FILE', help='defaults file (default config/guillemot.yaml)'
    )
    add_model_flags(parser, *BOTH_MEDIA)
    parser.set_defaults(func=run)
    return parser


def _int_flag(flag: str, text: str, lo: int, hi: int) -> int:
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or not lo <= value <= hi:
        raise UserError(f'{flag} {text!r}: must be an integer in {lo}..{hi}')
    return value


def _figures(names: list[str]) -> list[str]:
    chosen: list[str] = []
    for name in names:
        if name == 'all':
            chosen.extend(FIGURES)
        elif name in FIGURES:
            chosen.append(name)
        else:
            raise UserError(f'figure {name!r}: unknown; allowed: {", ".join(FIGURES)}, all')
    return list(dict.fromkeys(chosen))


def n_panels(name: str) -> int:
    """Return the panels (outer grid cells) of figure ``name`` at the default outer axes."""
    from wing_model.design import charts

    return {
        'fig6': len(charts.FIG6_SPEEDS) * len(charts.FIG6_FREQUENCIES),
        'fig7': len(charts.FIG7_SEMI_SPANS) * len(charts.FIG7_RETRACTIONS_DEG),
        'fig8': len(charts.FIG8_MASSES) * len(charts.FIG8_HULL_DIAMETERS),
    }[name]


def compute(name: str, constants: dict, *, resolution: int, progress=None):
    """Return the NestedChart of figure ``name`` (one of :data:`FIGURES`)."""
    from wing_model.design import charts

    function = {'fig6': charts.fig6_chart, 'fig7': charts.fig7_chart, 'fig8': charts.fig8_chart}[
        name
    ]
    return function(constants, resolution=resolution, progress=progress)


def run(args) -> int:
    from wing_model.config import guillemot_defaults, load_defaults

    figures = _figures(args.figures)
    fmt = args.format.lower()
    if fmt not in FORMATS:
        raise UserError(f'--format {args.format!r}: allowed: {", ".join(FORMATS)}')
    dpi = _int_flag('--dpi', args.dpi, *DPI_RANGE)
    resolution = _int_flag('--resolution', args.resolution, *RESOLUTION_RANGE)
    defaults = guillemot_defaults() if args.params is None else load_defaults(args.params)
    defaults = apply_model_flags(args, defaults, *BOTH_MEDIA)
    out = output_dir(args.out)

    from wing_model.design.charts import chart_constants, plot_chart

    constants = chart_constants(defaults)
    for name in figures:
        bar = Progress(f'chart {name}', n_panels(name), 'panels')
        progress = bar.advance  # called with the panels just finished
        try:
            chart = compute(name, constants, resolution=resolution, progress=progress)
        finally:
            bar.close()
        figure = plot_chart(chart)
        path = out / f'{name}.{fmt}'
        try:
            figure.savefig(path, dpi=dpi, format=fmt)
        except OSError as exc:
            raise UserError(
                f'--out {args.out}: cannot write {path.name} ({exc.strerror or exc})'
            ) from None
        print(path)
    return 0
