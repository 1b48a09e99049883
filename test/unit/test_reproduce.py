# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
`wing-model reproduce` (issue 13 item 2): every claim of the paper's secs.

IV-VI as a row with a status computed from the measured figure. The full report runs once per
module (about 6 s); the sweep run uses ``quick=True`` (smaller GA), which only changes the GA rows.
"""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest
from wing_model.cli.main import main
from wing_model.config import CHOICES, guillemot_defaults
from wing_model.design import charts, claims
from wing_model.design.claims import NOT_REPRODUCED, PARTLY, REPRODUCED, STATUSES
from wing_model.design.paper_claims import fig7_claims, RETRACTION_PAPER, RETRACTION_TOL_PP
from wing_model.design.reproduce import measure_aerial, measure_fig7, reproduce, step_names

#: one id per statement of secs. IV-VI (the contract: ids are stable)
SECTION_IDS = (
    # IV.B, Fig 6 and geometry
    'fig6_optimal_pitch_varies',
    'fig6_thrust_falls_with_speed',
    'fig6_frequency_widens_pitch_range',
    'fig6_thrust_rises_with_roll',
    'fig6_power_rises_with_roll',
    'fig6_power_rises_with_frequency',
    'fig6_power_rises_with_speed',
    'geometry_span_over_chord',
    # IV.B, Fig 7
    'fig7_power_rises_with_span',
    'fig7_pitch_sensitivity_falls_with_span',
    'fig7_pitch_sensitivity_falls_with_span_retracted',
    'fig7_retraction_thrust_falls',
    'fig7_retraction_power_falls',
    'fig7_power_cut_exceeds_thrust_cut',
    'fig7_cut_gap_grows_with_span',
    'fig7_retraction_s0.3',
    'fig7_retraction_s0.5',
    # IV.C, Fig 8
    'fig8_power_falls_with_span',
    'fig8_power_rises_with_chord',
    'fig8_hull_slight',
    'fig8_mass_outweighs_hull',
    'fig8_mass_quadratic',
    'fig8_induced_dominant',
    # V
    'aerial_vmp_paper',
    'aerial_vmp_pennycuick',
    'ga_span_guillemot',
    'ga_span_varies_with_mission',
    # VI, one per bullet
    'conclusion_kinematics',
    'conclusion_span_conflict',
    'conclusion_retraction',
    'conclusion_mass',
    'conclusion_validation',
)
RETRACTION_IDS = ('fig7_retraction_s0.3', 'fig7_retraction_s0.5')


@pytest.fixture(scope='module')
def cli_fold(tmp_path_factory):
    """
    Run ``wing-model reproduce --json --out DIR`` with the fold retraction model.

    Return (stdout, parsed JSON, markdown text, out dir).
    """
    out = tmp_path_factory.mktemp('reproduce')
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(['reproduce', '--json', '--out', str(out), '--retraction-model', 'fold'])
    assert code == 0, stderr.getvalue()
    text = stdout.getvalue()
    return (
        text,
        json.loads(text),
        (out / 'reproduction.md').read_text(encoding='utf-8'),
        stderr.getvalue(),
    )


@pytest.fixture(scope='module')
def sweep_report():
    calls = []
    report = reproduce(
        guillemot_defaults(), retraction_model='sweep', quick=True, progress=calls.append
    )
    return report, calls


def rows(report_json) -> dict:
    return {row['id']: row for row in report_json['claims']}


# ---------------------------------------------------------------------------------------- contract


def test_json_is_one_object_with_the_contract_keys_on_every_row(cli_fold):
    text, report, _, _ = cli_fold
    assert text.count('\n') == 1 and text.endswith('\n')  # exactly one JSON object, one line
    # model_uncertainty: claims whose status differs by hydro model (test_reproduce_hydro_model.py)
    assert set(report) == {'claims', 'inputs', 'model_uncertainty'}
    assert report['inputs']['retraction_model'] == 'fold'
    for row in report['claims']:
        assert set(row) == set(claims.CLAIM_KEYS), row
        assert all(isinstance(row[k], str) and row[k] for k in claims.CLAIM_KEYS), row
        assert row['status'] in STATUSES


def test_every_section_claim_is_present_once(cli_fold):
    ids = [row['id'] for row in cli_fold[1]['claims']]
    assert len(ids) == len(set(ids))
    assert set(SECTION_IDS) <= set(ids), set(SECTION_IDS) - set(ids)


def test_progress_lines_when_not_a_terminal(cli_fold):
    lines = cli_fold[3].splitlines()
    assert len(lines) == len(step_names())
    assert lines[0].startswith(f'reproduce: 1/{len(step_names())} ')


def test_every_step_reports_progress_once(sweep_report):
    assert sweep_report[1] == step_names()


# -------------------------------------------------------------------------------------- retraction


def test_retraction_rows_under_fold_are_reproduced_within_tolerance(cli_fold):
    """
    The retraction rows under fold are reproduced within tolerance, measured as the issue says.

    The measure: Fig 7 grid, cells with positive thrust at β = 0 and 45°, sums, cut.
    """
    by_id = rows(cli_fold[1])
    measured = measure_fig7(charts.chart_constants(guillemot_defaults()), retraction_model='fold')
    spans = measured['fig7'].cols.values
    for s, (paper_thrust, paper_power) in RETRACTION_PAPER.items():
        j = int(np.argmin(np.abs(spans - s)))
        thrust, power = 100 * measured['thrust_cut'][-1, j], 100 * measured['power_cut'][-1, j]
        assert abs(thrust - paper_thrust) <= RETRACTION_TOL_PP
        assert abs(power - paper_power) <= RETRACTION_TOL_PP
        row = by_id[f'fig7_retraction_s{s:g}']
        assert row['status'] == REPRODUCED
        assert (
            f'thrust −{thrust:.1f} %, power −{power:.1f} %' in row['model']
        )  # the row reports these numbers


def test_retraction_rows_under_sweep_are_not_reproduced(cli_fold, sweep_report):
    fold = rows(cli_fold[1])
    sweep = {c.id: c for c in sweep_report[0].claims}
    assert sweep_report[0].inputs['retraction_model'] == 'sweep'
    for cid in RETRACTION_IDS + ('fig7_power_cut_exceeds_thrust_cut',):
        assert sweep[cid].status == NOT_REPRODUCED
        assert sweep[cid].status != fold[cid]['status']
        assert sweep[cid].model != fold[cid]['model']


def test_retraction_status_follows_the_measured_cuts():
    """
    Feed the row builder the paper's own cuts, then cuts 6 pp off.

    The status follows the numbers.
    """
    measured = measure_fig7(charts.chart_constants(guillemot_defaults()), retraction_model='sweep')
    spans = measured['fig7'].cols.values
    thrust, power = measured['thrust_cut'].copy(), measured['power_cut'].copy()
    for s, (t, p) in RETRACTION_PAPER.items():
        j = int(np.argmin(np.abs(spans - s)))
        thrust[-1, j], power[-1, j] = t / 100, p / 100
    at_paper = {
        c.id: c for c in fig7_claims({**measured, 'thrust_cut': thrust, 'power_cut': power})
    }
    assert all(at_paper[cid].status == REPRODUCED for cid in RETRACTION_IDS)
    off = {
        c.id: c for c in fig7_claims({**measured, 'thrust_cut': thrust + 0.06, 'power_cut': power})
    }
    assert all(off[cid].status == PARTLY for cid in RETRACTION_IDS)  # thrust off by 6 pp, power on


# ------------------------------------------------------------------------------------ status rules


def test_trend_rule():
    assert claims.trend_status(12, 12)[0] == REPRODUCED
    assert claims.trend_status(7, 12)[0] == PARTLY
    assert claims.trend_status(6, 12)[0] == NOT_REPRODUCED  # half is not "most"
    assert claims.trend_status(0, 0)[0] == NOT_REPRODUCED  # nothing compared
    assert '3/4' in claims.trend_status(3, 4)[1]
    with pytest.raises(ValueError):
        claims.trend_status(5, 4)


def test_tolerance_rule():
    assert claims.tolerance_status([71.6, 74.4], [72, 76], 5)[0] == REPRODUCED
    assert (
        claims.tolerance_status([77.0, 76.0], [72, 76], 5)[0] == REPRODUCED
    )  # the edge is inside
    assert claims.tolerance_status([61.2, 46.0], [72, 76], 5)[0] == NOT_REPRODUCED
    assert claims.tolerance_status([72.0, 46.0], [72, 76], 5)[0] == PARTLY
    assert claims.tolerance_status([math.nan], [72], 5)[0] == NOT_REPRODUCED


def test_band_combine_and_assumption_rules():
    assert claims.band_status(19.1, (17.4, 20.1), (13.3, 24.7))[0] == REPRODUCED
    assert claims.band_status(17.4, (17.4, 20.1), (13.3, 24.7))[0] == REPRODUCED
    assert claims.band_status(13.3, (17.4, 20.1), (13.3, 24.7))[0] == PARTLY
    assert claims.band_status(13.2, (17.4, 20.1), (13.3, 24.7))[0] == NOT_REPRODUCED
    assert claims.combine_status([REPRODUCED, REPRODUCED]) == REPRODUCED
    assert claims.combine_status([REPRODUCED, NOT_REPRODUCED]) == PARTLY
    assert claims.combine_status([NOT_REPRODUCED, NOT_REPRODUCED]) == NOT_REPRODUCED
    assert claims.assumption_status(REPRODUCED, NOT_REPRODUCED) == REPRODUCED
    assert claims.assumption_status(NOT_REPRODUCED, REPRODUCED) == PARTLY
    assert claims.assumption_status(PARTLY, NOT_REPRODUCED) == PARTLY
    assert claims.assumption_status(NOT_REPRODUCED, PARTLY) == NOT_REPRODUCED
    with pytest.raises(ValueError):
        claims.Claim('x', 'c', 'p', 'm', 'maybe', 'r')


def test_ordering_counts_on_a_synthetic_grid():
    values = np.array([[1.0, 2.0, 3.0], [3.0, 2.0, 4.0]])
    assert claims.ordering_counts(values, 1, increasing=True) == (3, 4)
    assert claims.ordering_counts(values, 0, increasing=True) == (2, 3)  # 2 -> 2 is no rise
    assert claims.ordering_counts(values, 0, increasing=False) == (0, 3)  # ... and no fall
    valid = np.array([[True, True, False], [False, False, True]])
    assert claims.ordering_counts(values, 1, increasing=True, valid=valid) == (
        1,
        1,
    )  # pairs with both valid
    assert claims.ordering_counts(values, 1, increasing=True, valid=valid, require='either') == (
        3,
        3,
    )


# ------------------------------------------------------------------------------------ measurements


def test_fig8_measurement_is_the_chart_grid():
    defaults = guillemot_defaults()
    measured = measure_aerial(defaults, resolution=5)
    for convention in ('paper', 'pennycuick'):
        chart = charts.fig8_chart(
            {**charts.chart_constants(defaults), 'profile_power': convention}, resolution=5
        )
        np.testing.assert_allclose(measured[convention]['total'], chart.power, rtol=1e-12)


def test_ga_row_gives_free_and_fixed_gait(cli_fold):
    row = rows(cli_fold[1])['ga_span_guillemot']
    assert 'free gait' in row['model'] and "bird's gait fixed (`--fix-gait`)" in row['model']
    assert 'rule:' in row['reason']


# --------------------------------------------------------------------------------------------- CLI


def test_out_writes_a_markdown_table_with_one_row_per_claim(cli_fold):
    report, markdown = cli_fold[1], cli_fold[2]
    assert 'Generated by `wing-model reproduce --retraction-model fold --out' in markdown
    assert '| retraction_model | fold |' in markdown  # the constants used
    section = markdown.split('## Claims', 1)[1].strip().splitlines()
    table = section[
        : next((i for i, line in enumerate(section) if not line.startswith('|')), len(section))
    ]
    assert table[0] == '| id | claim | paper | model | status | reason |'
    body = table[2:]
    assert len(body) == len(report['claims'])
    for line, row in zip(body, report['claims'], strict=True):
        assert line.startswith(f'| {row["id"]} |') and f'| {row["status"]} |' in line


def test_unknown_retraction_model_is_one_line_exit_2(capsys):
    assert main(['reproduce', '--retraction-model', 'bent']) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and captured.out == ''
    assert '--retraction-model' in lines[0] and ', '.join(CHOICES['retraction_model']) in lines[0]
