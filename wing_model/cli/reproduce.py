# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model reproduce``.

The paper's claims (sections IV-VI) measured on this model, one row each.
"""

from __future__ import annotations

import argparse
import json

from wing_model.cli.model_options import add_model_flags, apply_model_flags, BOTH_MEDIA
from wing_model.cli.output import output_dir, Progress
from wing_model.config import require_int_range
from wing_model.errors import UserError

HELP = 'every claim of the paper (secs. IV-VI) against this model, with a computed status'
REPORT_FILE = 'reproduction.md'


def add_parser(subparsers) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        'reproduce',
        help=HELP,
        description=HELP
        + ': the Fig 6/7/8 trends, the retraction cuts at 0.3 and 0.5 m, aerial power against '
        'span, chord, mass and hull, the GA span against the '
        "guillemot's and each conclusion. Each row says how "
        'it was measured and which rule gives its status (reproduced, partly, not_reproduced). '
        'Every claim is also stated under each other hydro model (--hydro-model); the claims '
        'whose status changes are listed as model uncertainty. See docs/reproduction.md.',
    )
    parser.add_argument(
        '--json',
        action='store_true',
        help='print one JSON object {"claims": [{"id", "claim", "paper", "model", "status", '
        '"reason"}, ...], "inputs": {...}, "model_uncertainty": {"key", "models", '
        '"claims_compared", "claims_differing", "rows": [{"id", "claim", "status", "model"}, '
        '...]}} (model_uncertainty: the claims whose status differs between hydro models)',
    )
    parser.add_argument(
        '--out', metavar='DIR', help=f'write the report as a markdown table to DIR/{REPORT_FILE}'
    )
    parser.add_argument(
        '--seed', metavar='N', default='0', help='GA random seed, integers >= 0 (default 0)'
    )
    parser.add_argument(
        '--params', metavar='FILE', help='defaults file (default config/guillemot.yaml)'
    )
    add_model_flags(parser, *BOTH_MEDIA)
    parser.set_defaults(func=run)
    return parser


def command_line(args) -> str:
    """
    Return the command that regenerates the report, for the markdown header.

    (flags given by the user only).
    """
    parts = ['wing-model', 'reproduce']
    for flag, value in (
        ('--params', args.params),
        ('--retraction-model', args.retraction_model),
        ('--hydro-model', args.hydro_model),
        ('--profile-power', args.profile_power),
        ('--seed', None if args.seed == '0' else args.seed),
        ('--out', args.out),
    ):
        if value is not None:
            parts += [flag, str(value)]
    return ' '.join(parts)


def run(args) -> int:
    from wing_model.config import guillemot_defaults, load_defaults

    seed = require_int_range('--seed', args.seed, 0, 2**32 - 1)
    defaults = load_defaults(args.params) if args.params else guillemot_defaults()
    defaults = apply_model_flags(
        args, defaults, *BOTH_MEDIA
    )  # one-line error for an unknown model word
    out = output_dir(args.out) if args.out is not None else None

    from wing_model.design.reproduce import reproduce, step_names

    steps = step_names(hydro_model=defaults.model.hydro_model)
    bar = Progress('reproduce', len(steps), leave=False)
    try:  # the report calls progress(name) after each step
        report = reproduce(defaults, seed=seed, progress=lambda name: bar.advance(1, name))
    finally:
        bar.close()
    if out is not None:
        path = out / REPORT_FILE
        try:
            path.write_text(report.markdown(command_line(args)), encoding='utf-8')
        except OSError as exc:
            raise UserError(
                f'--out {args.out}: cannot write {REPORT_FILE} ({exc.strerror or exc})'
            ) from None
    if args.json:
        print(json.dumps(report.as_dict()))
        return 0
    width = max(len(c.id) for c in report.claims)
    for c in report.claims:
        print(f'{c.id:<{width}}  {c.status}')
    counts = {
        s: sum(c.status == s for c in report.claims)
        for s in ('reproduced', 'partly', 'not_reproduced')
    }
    print(
        f'{len(report.claims)} claims: {counts["reproduced"]} '
        f'reproduced, {counts["partly"]} partly, '
        f'{counts["not_reproduced"]} not reproduced (retraction model '
        f'{defaults.model.retraction_model}, '
        f'hydro model {defaults.model.hydro_model}, '
        f'profile power {defaults.model.profile_power})'
    )
    print_uncertainty(report)
    if out is not None:
        print(out / REPORT_FILE)
    return 0


def print_uncertainty(report) -> None:
    """Print the model-uncertainty rows of ``report``: the claims whose status differs."""
    if not report.compared:
        return
    models = ' / '.join(report.compared)
    rows = report.uncertainty
    if not rows:
        print(f'model uncertainty (hydro model {models}): no claim changes status')
        return
    print(
        f'model uncertainty (hydro model {models}): {len(rows)} of {len(report.claims)} claims '
        'change status'
    )
    width = max(len(row.id) for row in rows)
    for row in rows:
        statuses = ', '.join(f'{h}: {row.status[h]}' for h in report.compared)
        print(f'  {row.id:<{width}}  {statuses}')
