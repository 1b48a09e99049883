# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Claims of the paper as report rows, the rules that turn a measured figure into a status.

And the markdown table of ``wing-model reproduce --out``.

Every status is computed here from numbers measured by :mod:`wing_model.design.reproduce`; nothing
in this module knows what a claim's answer "should" be. The rules:

* :func:`trend_status` (directional statements): the statement is checked on every comparison of a
  grid (adjacent cells along one axis, one panel against another, ...). ``reproduced`` if it holds
  on all of them, ``partly`` if on more than half, ``not_reproduced`` otherwise (or with nothing to
  compare).
* :func:`tolerance_status` (numbers): ``reproduced`` if every measured value is within ``tol`` of
  the paper's, ``partly`` if some are, ``not_reproduced`` if none is.
* :func:`band_status` (a value against an observed band): ``reproduced`` inside the inner band,
  ``partly`` inside the outer band, ``not_reproduced`` outside.
* :func:`combine_status` (a statement made of parts): ``reproduced`` if every part is,
  ``not_reproduced`` if no part is even partly reproduced, ``partly`` otherwise.
* :func:`assumption_status` (reproduced only under an assumption): ``reproduced`` if the plain
  case is, ``partly`` if only the assumed case is (or the plain case is partly), else
  ``not_reproduced``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

import numpy as np

REPRODUCED = 'reproduced'
PARTLY = 'partly'
NOT_REPRODUCED = 'not_reproduced'
STATUSES = (REPRODUCED, PARTLY, NOT_REPRODUCED)
#: ``partly`` needs the statement to hold on more than this share of the comparisons
MOST = 0.5
#: contract keys of every row, in order
CLAIM_KEYS = ('id', 'claim', 'paper', 'model', 'status', 'reason')


@dataclass(frozen=True)
class Claim:
    """
    One statement of the paper and this model's figure for it (the ``reproduce --json`` row).

    Attributes
    ----------
        id: short stable slug, e.g. ``"fig7_retraction_s0.3"``.
        claim: the statement in words, with the section it comes from.
        paper: the paper's number or direction.
        model: this model's figure and how it was measured (grid, statistic).
        status: one of :data:`STATUSES`.
        reason: the rule applied and why it gives ``status``.

    """

    id: str  # noqa: A003
    claim: str
    paper: str
    model: str
    status: str
    reason: str

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(
                f'claim {self.id}: status {self.status!r} is not one of {", ".join(STATUSES)}'
            )

    def as_dict(self) -> dict:
        return asdict(self)


def trend_status(holds: int, total: int, *, most: float = MOST) -> tuple[str, str]:
    """
    Status of a directional statement checked on ``total`` comparisons, ``holds`` of them true.

    Parameters
    ----------
    holds
        number of comparisons on which the statement holds (0 <= holds <= total).
    total
        number of comparisons made.
    most
        share above which the statement counts as holding on "most" of the grid.

    Returns
    -------
        (status, reason): ``reproduced`` if holds == total > 0, ``partly`` if holds / total > most,
        else ``not_reproduced``; the reason gives the count and the rule.

    """
    holds, total = int(holds), int(total)
    if not 0 <= holds <= total:
        raise ValueError(f'holds={holds} must lie in 0..total={total}')
    if total == 0:
        return NOT_REPRODUCED, 'nothing to compare on this grid'
    share = holds / total
    text = f'holds on {holds}/{total} comparisons ({100.0 * share:.0f} %)'
    if holds == total:
        return REPRODUCED, text + '; rule: all → reproduced'
    if share > most:
        return PARTLY, text + f'; rule: all → reproduced, > {100 * most:.0f} % → partly'
    return NOT_REPRODUCED, text + f'; rule: > {100 * most:.0f} % needed for partly'


def tolerance_status(
    measured: Sequence[float], paper: Sequence[float], tol: float
) -> tuple[str, str]:
    """
    Status of numbers that should match the paper's within ``tol`` (same unit as the values).

    Parameters
    ----------
    measured
        this model's values.
    paper
        the paper's values, same length and unit.
    tol
        allowed absolute difference (e.g. 5 for ±5 percentage points).

    Returns
    -------
        (status, reason): ``reproduced`` if all are within tol, ``partly`` if some, else
        ``not_reproduced``.

    """
    m = np.asarray(measured, dtype=float)
    p = np.asarray(paper, dtype=float)
    if m.shape != p.shape or m.size == 0:
        raise ValueError('measured and paper must be non-empty and of one shape')
    diff = np.abs(m - p)
    ok = np.isfinite(diff) & (diff <= tol)
    text = (
        f'differences {", ".join(f"{d:.1f}" for d in diff)} against ±{tol:g}: '
        f'{int(ok.sum())}/{ok.size} within'
    )
    if ok.all():
        return REPRODUCED, text + '; rule: all within → reproduced'
    if ok.any():
        return PARTLY, text + '; rule: some within → partly'
    return NOT_REPRODUCED, text + '; rule: none within → not_reproduced'


def band_status(
    value: float, inner: tuple[float, float], outer: tuple[float, float], *, unit: str = ''
) -> tuple[str, str]:
    """
    Status of a value against an inner (reproduced) and an outer (partly) band.

    Ends inclusive.
    """
    u = f' {unit}' if unit else ''
    text = (
        f'{value:.3g}{u} against [{inner[0]:g}, {inner[1]:g}]{u} '
        f'(reproduced), [{outer[0]:g}, {outer[1]:g}]{u} (partly)'
    )
    if inner[0] <= value <= inner[1]:
        return REPRODUCED, text + ': inside the inner band'
    if outer[0] <= value <= outer[1]:
        return PARTLY, text + ': inside the outer band only'
    return NOT_REPRODUCED, text + ': outside both'


def combine_status(statuses: Iterable[str]) -> str:
    """
    ``reproduced`` if every part is, ``not_reproduced`` if none is even partly.

    Else ``partly``.
    """
    parts = list(statuses)
    if not parts or any(s not in STATUSES for s in parts):
        raise ValueError(f'statuses must be a non-empty list out of {STATUSES}, got {parts!r}')
    if all(s == REPRODUCED for s in parts):
        return REPRODUCED
    if all(s == NOT_REPRODUCED for s in parts):
        return NOT_REPRODUCED
    return PARTLY


def assumption_status(plain: str, assumed: str) -> str:
    """
    Status of a claim reproduced perhaps only under an assumption the paper does not state.

    Parameters
    ----------
    plain
        status of the plain case (the paper's stated setup).
    assumed
        status under the assumption.

    Returns
    -------
        ``reproduced`` if ``plain`` is; ``partly`` if ``assumed`` is reproduced or ``plain``
        partly; else ``not_reproduced``.

    """
    if plain == REPRODUCED:
        return REPRODUCED
    if assumed == REPRODUCED or plain == PARTLY:
        return PARTLY
    return NOT_REPRODUCED


def ordering_counts(
    values: np.ndarray,
    axis: int,
    *,
    increasing: bool,
    valid: np.ndarray | None = None,
    require: str = 'both',
) -> tuple[int, int]:
    """
    Count adjacent pairs along ``axis`` that rise (``increasing``) or fall.

    Parameters
    ----------
    values
        array of any shape.
    axis
        axis along which neighbours are compared.
    increasing
        True counts strict rises, False strict falls.
    valid
        boolean mask of cells that take part (e.g. positive thrust), same shape; None = all.
    require
        ``"both"`` compares pairs whose two cells are valid, ``"either"`` pairs with at
        least one.

    Returns
    -------
        (holds, total) over the compared pairs.

    """
    v = np.moveaxis(np.asarray(values, dtype=float), axis, -1)
    ok = (
        np.ones(v.shape, dtype=bool)
        if valid is None
        else np.moveaxis(np.asarray(valid, dtype=bool), axis, -1)
    )
    if require == 'both':
        pair = ok[..., 1:] & ok[..., :-1]
    elif require == 'either':
        pair = ok[..., 1:] | ok[..., :-1]
    else:
        raise ValueError(f"require={require!r}: use 'both' or 'either'")
    step = np.diff(v, axis=-1)
    good = step > 0.0 if increasing else step < 0.0
    return int((good & pair).sum()), int(pair.sum())


# ---------------------------------------------------------------------------------------- markdown


def markdown_cell(value) -> str:
    """Return ``value`` as the text of one markdown table cell (``|`` escaped, one line)."""
    text = f'{value:.6g}' if isinstance(value, float) else str(value)
    return text.replace('|', '\\|').replace('\n', ' ')


def to_markdown(
    claims: Sequence[Claim],
    inputs: dict,
    command: str,
    notes: Sequence[str] = (),
    *,
    sections: Sequence[str] = (),
) -> str:
    """
    Return the report as a markdown page.

    Generated-file header, constants used, one table row per claim, then ``sections`` (markdown
    blocks, each with its own ``##`` heading), then ``notes`` (one bullet each).
    """
    counts = {s: sum(c.status == s for c in claims) for s in STATUSES}
    lines = [
        "# Reproduction of the paper's claims",
        '',
        f'Generated by `{command}` (wing_model/design/reproduce.py); '
        'do not edit by hand, re-run the',
        'command. One row per quantitative or directional statement '
        'of the paper (sections IV–VI). Each',
        'status is computed from the measured figure by the rule named in its reason: directional',
        'statements are checked on every comparison of the stated '
        'grid (all → reproduced, more than half →',
        'partly), numbers against a stated tolerance.',
        '',
        f'Summary: {counts[REPRODUCED]} reproduced, {counts[PARTLY]} partly, '
        f'{counts[NOT_REPRODUCED]} not reproduced, of {len(claims)} claims.',
        '',
        '## Constants and options used',
        '',
        '| input | value |',
        '|---|---|',
    ]
    for key, value in inputs.items():
        lines.append(f'| {markdown_cell(key)} | {markdown_cell(value)} |')
    lines += [
        '',
        '## Claims',
        '',
        '| id | claim | paper | model | status | reason |',
        '|---|---|---|---|---|---|',
    ]
    for c in claims:
        lines.append('| ' + ' | '.join(markdown_cell(getattr(c, k)) for k in CLAIM_KEYS) + ' |')
    for section in sections:
        lines += ['', section]
    if notes:
        lines += ['', '## Notes', ''] + [f'* {note}' for note in notes]
    return '\n'.join(lines) + '\n'
