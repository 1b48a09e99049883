# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model reproduce --hydro-model`` and the report's model-uncertainty rows.

Every claim is stated under each hydrodynamic model; the claims whose status differs are the
``model_uncertainty`` rows (JSON), the ``model uncertainty`` lines (text) and a markdown section.
The CLI runs here use a quick GA and a coarse grid (the full report is test_reproduce.py's).
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import re

import pytest
from wing_model.cli.main import main
from wing_model.design import reproduce as reproduce_module
from wing_model.design.claims import (
    Claim,
    CLAIM_KEYS,
    NOT_REPRODUCED,
    PARTLY,
    REPRODUCED,
    STATUSES,
)
from wing_model.design.reproduce import Report, step_names, uncertainty_rows
from wing_model.physics import HYDRO_MODELS


def _run(argv, out_dir=None):
    """Run ``wing-model reproduce`` quickly (quick GA, 7-point grid); return (code, out, err)."""
    stdout, stderr = io.StringIO(), io.StringIO()
    real = reproduce_module.reproduce
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(
            reproduce_module, 'reproduce', functools.partial(real, quick=True, resolution=7)
        )
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            code = main(['reproduce', *argv, *(['--out', str(out_dir)] if out_dir else [])])
    return code, stdout.getvalue(), stderr.getvalue()


@pytest.fixture(scope='module')
def unsteady_run(tmp_path_factory):
    out = tmp_path_factory.mktemp('reproduce_unsteady')
    code, text, err = _run(['--json', '--hydro-model', 'unsteady'], out)
    assert code == 0, err
    return json.loads(text), (out / 'reproduction.md').read_text(encoding='utf-8'), err


def _claim(cid: str, status: str, model: str = 'figure') -> Claim:
    return Claim(cid, f'claim {cid}', 'paper', model, status, 'rule')


# ------------------------------------------------------------------------------------- the rows


def test_rows_are_the_claims_whose_status_differs_in_claim_order():
    paper = [_claim('a', REPRODUCED), _claim('b', PARTLY, 'p'), _claim('c', NOT_REPRODUCED, 'x')]
    unsteady = [_claim('c', PARTLY, 'y'), _claim('a', REPRODUCED), _claim('b', PARTLY, 'q')]
    rows = uncertainty_rows({'unsteady': unsteady, 'paper': paper})
    assert [r.id for r in rows] == ['c']
    assert rows[0].status == {'paper': NOT_REPRODUCED, 'unsteady': PARTLY}
    assert list(rows[0].status) == list(HYDRO_MODELS)  # keyed in the physics layer's order
    assert rows[0].model == {'paper': 'x', 'unsteady': 'y'}
    assert rows[0].as_dict() == {
        'id': 'c',
        'claim': 'claim c',
        'status': {'paper': NOT_REPRODUCED, 'unsteady': PARTLY},
        'model': {'paper': 'x', 'unsteady': 'y'},
    }


def test_a_claim_made_under_one_model_only_is_not_a_row():
    rows = uncertainty_rows({'paper': [_claim('a', PARTLY)], 'unsteady': [_claim('b', PARTLY)]})
    assert rows == ()


def test_a_report_without_comparison_keeps_the_old_json_and_markdown():
    report = Report((_claim('a', REPRODUCED),), {'hydro_model': 'paper'})
    assert set(report.as_dict()) == {'claims', 'inputs'}
    assert 'Model uncertainty' not in report.markdown('wing-model reproduce')


def test_a_report_where_nothing_differs_says_so():
    report = Report((_claim('a', REPRODUCED),), {'hydro_model': 'paper'}, HYDRO_MODELS, ())
    doc = report.as_dict()['model_uncertainty']
    assert doc == {
        'key': 'hydro_model',
        'models': list(HYDRO_MODELS),
        'claims_compared': 1,
        'claims_differing': 0,
        'rows': [],
    }
    assert 'No claim changes status.' in report.markdown('wing-model reproduce')


def test_steps_repeat_for_the_other_model_without_the_aerial_grids():
    base = step_names(model_uncertainty=False)
    for main_model in HYDRO_MODELS:
        names = step_names(hydro_model=main_model)
        start = len(base)
        assert names[:start] == base
        (other,) = [h for h in HYDRO_MODELS if h != main_model]
        rest = [n for n in base if n != 'fig8 grids']
        assert names[start:] == [f'{n} (hydro {other})' for n in rest]
    assert len(step_names(hydro_model='paper')) == len(step_names(hydro_model='unsteady'))


# ---------------------------------------------------------------------------------------- the CLI


def test_json_echoes_the_flag_and_keeps_the_claim_rows(unsteady_run):
    report = unsteady_run[0]
    assert report['inputs']['hydro_model'] == 'unsteady'
    assert set(report) == {'claims', 'inputs', 'model_uncertainty'}
    for row in report['claims']:
        assert set(row) == set(CLAIM_KEYS)


def test_json_uncertainty_rows_compare_both_models(unsteady_run):
    report = unsteady_run[0]
    doc = report['model_uncertainty']
    assert doc['key'] == 'hydro_model' and doc['models'] == list(HYDRO_MODELS)
    assert doc['claims_compared'] == len(report['claims'])
    assert doc['claims_differing'] == len(doc['rows'])
    claims = {row['id']: row for row in report['claims']}
    for row in doc['rows']:
        assert set(row) == {'id', 'claim', 'status', 'model'}
        assert set(row['status']) == set(HYDRO_MODELS) == set(row['model'])
        assert all(s in STATUSES for s in row['status'].values())
        assert len(set(row['status'].values())) > 1  # only where the answer differs
        # the report's own rows are those of its model (here unsteady)
        assert row['status']['unsteady'] == claims[row['id']]['status']
        assert row['model']['unsteady'] == claims[row['id']]['model']
        assert row['claim'] == claims[row['id']]['claim']


def test_progress_covers_the_uncertainty_steps(unsteady_run):
    lines = unsteady_run[2].splitlines()
    names = step_names(hydro_model='unsteady')
    assert len(lines) == len(names)
    assert lines[-1].endswith(names[-1]) and '(hydro paper)' in lines[-1]


def test_markdown_has_the_command_the_input_and_the_section(unsteady_run):
    report, markdown = unsteady_run[0], unsteady_run[1]
    assert '`wing-model reproduce --hydro-model unsteady --out' in markdown
    assert '| hydro_model | unsteady |' in markdown
    section = markdown.split('## Model uncertainty: hydrodynamic model', 1)[1]
    assert section.index('## Notes') > 0  # before the notes
    table = [line for line in section.split('## Notes')[0].splitlines() if line.startswith('|')]
    rows = report['model_uncertainty']['rows']
    if rows:
        assert table[0] == (
            '| id | claim | status (paper) | status (unsteady) | model (paper) '
            '| model (unsteady) |'
        )
        assert [line.split(' | ')[0][2:] for line in table[2:]] == [r['id'] for r in rows]
    else:
        assert 'No claim changes status.' in section


def test_text_lists_the_uncertainty_rows():
    code, text, err = _run(['--hydro-model', 'paper'])
    assert code == 0, err
    lines = text.splitlines()
    summary = next(i for i, line in enumerate(lines) if re.match(r'\d+ claims: ', line))
    assert 'hydro model paper' in lines[summary]
    head = lines[summary + 1]
    assert head.startswith('model uncertainty (hydro model paper / unsteady): ')
    rows = summary + 2
    for line in lines[rows:]:
        assert line.startswith('  ') and 'paper: ' in line and 'unsteady: ' in line
