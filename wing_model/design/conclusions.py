# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Sec. V (GA validation against the guillemot, missions) and sec.

VI (each bullet of the conclusions) as report rows, and :func:`build_claims`, the whole list in the
paper's order.

The conclusion rows combine figures measured for the earlier rows; each names the rows and rule
used.
"""

from __future__ import annotations

import numpy as np
from wing_model.design.claims import (
    assumption_status,
    band_status,
    Claim,
    combine_status,
    NOT_REPRODUCED,
    ordering_counts,
    PARTLY,
    REPRODUCED,
    trend_status,
)
from wing_model.design.paper_claims import (
    fig6_claims,
    fig7_claims,
    fig8_claims,
    GA_EXCESS_BANDS,
    MISSION_SPREAD,
)

MASS_TERMS = ('mass', 'span', 'chord', 'hull_diameter')


def _row(cid, claim, paper, model, status, reason) -> Claim:
    return Claim(cid, claim, paper, model, status, reason)


def _ga_text(settings: dict) -> str:
    return (
        f'differential evolution, seed {settings["seed"]}, popsize {settings["popsize"]}, '
        f'maxiter {settings["maxiter"]}'
    )


def _count(counts: tuple[int, int]) -> str:
    return f'{counts[0]}/{counts[1]}'


def _excess(run: dict, bird_span: float) -> float:
    """GA span against the bird's, in %."""
    return 100.0 * (run['span_m'] / bird_span - 1.0)


def ga_claims(missions: dict) -> list[Claim]:
    """
    Sec. V: GA span ≈ bird + 10 % (free and fixed gait).

    Optimal span varies with the mission.
    """
    bird = missions['bird_span']
    ga = missions['ga']
    how = _ga_text(missions['ga_settings'])
    first = next(iter(ga))
    free, fixed, spread = ga[first]['free'], ga[first]['fixed'], ga[first].get('fixed_spread')
    e_free, e_fixed = _excess(free, bird), _excess(fixed, bird)
    s_free, r_free = band_status(e_free, *GA_EXCESS_BANDS, unit='%')
    s_fixed, r_fixed = band_status(e_fixed, *GA_EXCESS_BANDS, unit='%')
    status = assumption_status(s_free, s_fixed)
    only = (
        " (reproduced only with the bird's stroke, an assumption the paper does not state)"
        if status == PARTLY and s_fixed == REPRODUCED
        else ''
    )
    rows = [
        _row(
            'ga_span_guillemot',
            'V: for the guillemot mission the GA suggests an optimal '
            'wing span approximately equal '
            "to the guillemot's (≈ 10 % larger)",
            'span ≈ bird + 10 %',
            f'`optimize {first}` ({how}), span b = 2 semi-span + hull vs '
            f"the bird's {bird:.3f} m: free gait "
            f'{free["span_m"]:.3f} m ({e_free:+.0f} %, chord '
            f'{free["chord_m"]:.3f} m, β {free["retraction_deg"]:.0f}°); '
            f"bird's gait fixed (`--fix-gait`) {fixed['span_m']:.3f} m "
            f'({e_fixed:+.0f} %, chord {fixed["chord_m"]:.3f} m, '
            f'β {fixed["retraction_deg"]:.0f}°)'
            + (
                "; for information, bird's gait with the wing spread (β "
                f'pinned to 0) {spread["span_m"]:.3f} m '
                f'({_excess(spread, bird):+.0f} %)'
                if spread
                else ''
            ),
            status,
            f'free gait: {r_free}; fixed gait: {r_fixed}; rule: free '
            'reproduced → reproduced, only fixed '
            f'reproduced (or free partly) → partly{only}',
        )
    ]

    parts, texts = [], []
    for label in ('free', 'fixed'):
        spans = np.array([ga[m][label]['span_m'] for m in ga])
        spread = float(np.ptp(spans) / spans.mean())
        bound = [m for m in ga if ga[m][label]['at_bound']]
        parts.append(REPRODUCED if spread >= MISSION_SPREAD else NOT_REPRODUCED)
        texts.append(
            f'{label} gait '
            + ', '.join(f'{m} {ga[m][label]["span_m"]:.3f} m' for m in ga)
            + f' (spread {100 * spread:.0f} % of the mean'
            + (f'; at the semi-span bound: {", ".join(bound)})' if bound else ')')
        )
    rows.append(
        _row(
            'ga_span_varies_with_mission',
            "V: the optimal wing span varies with the mission's aerial and aquatic "
            'ranges and velocities',
            'direction: different optimal spans per mission (Table 2 not available)',
            f'GA ({how}) on the shipped missions: ' + '; '.join(texts),
            combine_status(parts),
            f'varies if (max − min) / mean ≥ {100 * MISSION_SPREAD:.0f} % '
            '(seeds differ by ≈ 0.2 %, docs/results.md): '
            f'free {parts[0]}, fixed {parts[1]}; rule: both → reproduced, '
            'one → partly, none → not_reproduced',
        )
    )
    return rows


def conclusion_claims(
    by_id: dict, aq: dict, aerial: dict, missions: dict, profile_power: str
) -> list[Claim]:
    """Sec. VI: one row per bullet of the conclusions list."""
    rows = []
    first = next(iter(missions['ga']))
    free, fixed = missions['ga'][first]['free'], missions['ga'][first]['fixed']
    penalty = fixed['total_J'] / free['total_J'] - 1.0
    pitch = by_id['fig6_optimal_pitch_varies'].status
    parts = [pitch, REPRODUCED if penalty > 0 else NOT_REPRODUCED]
    rows.append(
        _row(
            'conclusion_kinematics',
            'VI: under-constrained vehicle kinematics are vital in roll and pitch motion',
            'direction: adjustable roll/pitch pays',
            f'(a) row fig6_optimal_pitch_varies: {pitch}; (b) `optimize '
            f"{first}`: bird's gait fixed {fixed['total_J']:.0f} J (water "
            f'{fixed["aquatic_J"]:.0f} J) against a free '
            f'gait {free["total_J"]:.0f} J (water {free["aquatic_J"]:.0f} '
            f'J): {100 * penalty:+.0f} %',
            combine_status(parts),
            f'(a) {parts[0]}, (b) fixed gait costs more: {parts[1]}; rule: both → reproduced, '
            'one → partly',
        )
    )

    sweep = missions['sweep']
    spans = sweep['span']
    if spans.size:
        b_aq, b_air = spans[np.argmin(sweep['aquatic_J'])], spans[np.argmin(sweep['aerial_J'])]
        conflict = REPRODUCED if b_air > b_aq else NOT_REPRODUCED
        sweep_text = (
            f'span {spans[0]:.2f}–{spans[-1]:.2f} m ({spans.size} spans with thrust ≥ body drag, '
            f'{sweep["infeasible"]} short of it left out): least water energy at {b_aq:.2f} m '
            f'({sweep["aquatic_J"].min():.0f} J), least air energy at {b_air:.2f} m '
            f'({sweep["aerial_J"].min():.0f} J); water energy rises on '
            f'{_count(ordering_counts(sweep["aquatic_J"], 0, increasing=True))} '
            'span steps, air energy '
            f'falls on {_count(ordering_counts(sweep["aerial_J"], 0, increasing=False))}'
        )
    else:
        conflict, sweep_text = NOT_REPRODUCED, 'no span of the sweep gives thrust ≥ body drag'
    parts = [
        by_id['fig7_power_rises_with_span'].status,
        by_id['fig8_power_falls_with_span'].status,
        conflict,
    ]
    rows.append(
        _row(
            'conclusion_span_conflict',
            'VI: major conflicts exist in wing span selection due to converse implications '
            'on aerial and aquatic power',
            'direction: aquatic power rises, aerial power falls with span',
            f'(a) fig7_power_rises_with_span: {parts[0]}; (b) '
            f'fig8_power_falls_with_span: {parts[1]}; (c) guillemot '
            "mission with the bird's chord and stroke (β 0), "
            f'{sweep_text}. GA span with the gait free '
            f"{free['span_m']:.3f} m, with the bird's stroke {fixed['span_m']:.3f} m",
            combine_status(parts),
            '(c) is a conflict if the span of least air energy exceeds '
            f'that of least water energy: {parts[2]}; '
            'rule: (a), (b), (c) all reproduced → reproduced, none → not_reproduced, else partly',
        )
    )

    tc, pc = aq['thrust_cut'], aq['power_cut']
    ratio = (1.0 - tc) / (1.0 - pc)  # thrust per watt at β relative to β = 0
    ok = np.isfinite(ratio)
    betas = aq['fig7'].rows.display[1:]
    rows.append(
        _row(
            'conclusion_retraction',
            'VI: retraction angle β has a beneficial effect on overall performance considering '
            'thrust generation versus power',
            'direction: thrust per watt rises with β',
            'Fig 7 grid: (ΣT/ΣP at β) / (ΣT/ΣP at 0) over the cells positive at both, per β '
            f'{", ".join(f"{b:g}" for b in betas)}° × b/2: '
            + '; '.join(
                f'β {b:g}° ' + ', '.join(f'{r:.2f}' for r in ratio[i]) for i, b in enumerate(betas)
            )
            + f'; > 1 on {int((ratio[ok] > 1).sum())}/{int(ok.sum())}. (GA, '
            "guillemot mission, bird's stroke: "
            f'β {fixed["retraction_deg"]:.0f}° chosen; free gait: β '
            f'{free["retraction_deg"]:.0f}°)',
            *trend_status(int((ratio[ok] > 1).sum()), int(ok.sum())),
        )
    )

    texts, status = [], None
    for convention, g in aerial.items():
        e = g['elasticity']
        rank = sorted(MASS_TERMS, key=lambda k: -abs(e[k])).index('mass') + 1
        texts.append(
            f'{convention}: '
            + ', '.join(f'{k} {e[k]:+.2f}' for k in MASS_TERMS)
            + f' (mass rank {rank})'
        )
        if convention == profile_power:
            status = REPRODUCED if rank == 1 else PARTLY if rank == 2 else NOT_REPRODUCED
    rows.append(
        _row(
            'conclusion_mass',
            'VI: minimising overall vehicle mass is of great importance in reducing aerial power',
            'direction: mass is the strongest lever on aerial power',
            'guillemot defaults, elasticities '
            f'd ln P_min / d ln x (1 % steps, speed re-optimised): {"; ".join(texts)}',
            status,
            f'status from {profile_power}; rule: mass the largest '
            '|elasticity| → reproduced, second → partly, '
            'else not_reproduced',
        )
    )

    ga = by_id['ga_span_guillemot']
    rows.append(
        _row(
            'conclusion_validation',
            'VI: the simulated guillemot mission provides initial validation of the model',
            "GA span ≈ the guillemot's (+10 %)",
            'row ga_span_guillemot: ' + ga.model,
            ga.status,
            'same measurement and rule as ga_span_guillemot: ' + ga.reason,
        )
    )
    return rows


def build_claims(aq: dict, aerial: dict, missions: dict, *, profile_power: str) -> list[Claim]:
    """Every claim of sections IV-VI in the paper's order (ids unique)."""
    claims = (
        fig6_claims(aq)
        + fig7_claims(aq)
        + fig8_claims(aerial, profile_power)
        + ga_claims(missions)
    )
    by_id = {c.id: c for c in claims}
    claims += conclusion_claims(by_id, aq, aerial, missions, profile_power)
    ids = [c.id for c in claims]
    if len(set(ids)) != len(ids):
        raise ValueError(f'duplicate claim ids: {sorted(i for i in ids if ids.count(i) > 1)}')
    return claims
