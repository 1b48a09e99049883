# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The paper's statements (sections IV-VI) as report rows.

Each judged by a rule of :mod:`wing_model.design.claims` on what :mod:`wing_model.design.reproduce`
measured.

Conventions of the measurements (stated again in every row):

* "cell-wise" trends compare neighbouring cells of a chart grid along one axis. Thrust trends use
  the pairs where at least one cell has positive thrust (the region the paper's charts show); power
  trends the pairs where both do (the paper constrains its power contours to positive thrust).
* a retraction cut is 1 − ΣX(β)/ΣX(0) over the Fig 7 cells with positive thrust at both β and 0.
* Fig 8 statuses use the configured profile-power convention (``model.profile_power``); the row
  gives the figure under the other convention too.
"""

from __future__ import annotations

import math

import numpy as np
from wing_model.design.claims import (
    band_status,
    Claim,
    NOT_REPRODUCED,
    ordering_counts,
    PARTLY,
    REPRODUCED,
    tolerance_status,
    trend_status,
)

#: bullets under the markdown table (how rows are measured, what is not measured)
NOTES = (
    'Cell-wise trends compare neighbouring cells of a chart grid '
    'along one axis: thrust trends over the pairs '
    "with positive thrust at either end (the region the paper's "
    'charts show), power trends over the pairs with '
    'positive thrust at both ends (the paper constrains its power contours to positive thrust).',
    'A retraction cut is 1 − ΣX(β)/ΣX(0) over the Fig 7 cells '
    'with positive thrust at both β and 0, for X = '
    'thrust and X = power; tolerance ±5 percentage points on the '
    "paper's 72/76 % (0.3 m) and 70/76 % (0.5 m).",
    'Fig 8 rows give both profile-power conventions; the status '
    'uses the configured one (inputs: profile_power).',
    'GA rows run wing_model.design.optimize.optimize_design on '
    'the shipped missions (bounds as `wing-model '
    "optimize`, docs/missions.md); the bird's gait is gait_water "
    'of the defaults, as `optimize --fix-gait`.',
    "Not measured: the numbers of the paper's Table 2 (mission "
    'energies, the optimal span per mission) and the '
    'contour values of Figs 6-8 are not published in readable '
    'form (the figures carry no numbers), so those rows '
    'compare directions; the only figures the paper prints in '
    'the text are the retraction cuts, the ≈ 10 % span '
    "and the guillemot's 19.1 m/s.",
)
#: β = 45° cuts (thrust, power) in % at the semi-spans of the paper's sec. IV.B
RETRACTION_PAPER = {0.3: (72.0, 76.0), 0.5: (70.0, 76.0)}
RETRACTION_TOL_PP = 5.0  # percentage points
HULL_SLIGHT = (
    0.15  # "only slightly": P_min rises by at most 15 % from the smallest to the largest hull [-]
)
MASS_EXPONENT_BANDS = (
    (1.8, 2.2),
    (1.2, 2.8),
)  # "quadratic": d ln P / d ln m within ±0.2 (±0.8 partly)
OBSERVED_SPEED = (17.4, 20.1)  # filmed wild guillemots, ground speed [m/s]
CRUISE_RANGE = (13.3, 24.7)  # guillemot cruise range [m/s]
PAPER_SPEED = 19.1  # the paper's guillemot flight speed [m/s]
GA_EXCESS_BANDS = (
    (5.0, 15.0),
    (-5.0, 25.0),
)  # GA span vs bird [%]: paper ≈ +10 %, ±5 pp (±15 pp partly)
MISSION_SPREAD = 0.05  # "varies with the mission": (max − min) / mean of the optimal spans >= 5 %


def _row(cid: str, claim: str, paper: str, model: str, verdict: tuple[str, str]) -> Claim:
    status, reason = verdict
    return Claim(cid, claim, paper, model, status, reason)


def _pct(x: float) -> str:
    return f'{100.0 * x:.0f} %'


def _count_text(counts: tuple[int, int]) -> str:
    return f'{counts[0]}/{counts[1]}'


def _aquatic_grid_text(chart) -> str:
    n = chart.x.values.size
    rows = ', '.join(f'{v:g}' for v in chart.rows.display)
    cols = ', '.join(f'{v:g}' for v in chart.cols.display)
    return (
        f'{chart.name} grid ({chart.rows.name} {rows} '
        f'{chart.rows.unit} × {chart.cols.name} {cols} '
        f'{chart.cols.unit}; φ0, θ0 0–45° in {n}×{n})'
    )


# ----------------------------------------------------------------------------------------- Fig 6


def fig6_claims(aq: dict) -> list[Claim]:
    """
    Sec. IV.B, Fig 6: pitch optimum, speed, frequency, roll amplitude.

    Semi-span against chord.
    """
    fig6 = aq['fig6']
    thrust, power = fig6.thrust, fig6.power
    positive = thrust > 0.0
    grid = _aquatic_grid_text(fig6)
    rows = []

    # thrust-optimal pitch amplitude at the largest roll amplitude, per panel
    t_max_roll = thrust[..., -1]  # (f, U, theta)
    best = [
        fig6.y.values[np.argmax(t_max_roll[i, j])]
        for i in range(fig6.shape[0])
        for j in range(fig6.shape[1])
        if (t_max_roll[i, j] > 0).any()
    ]
    step = float(fig6.y.values[1] - fig6.y.values[0])
    spread = float(np.ptp(best)) if best else 0.0
    if spread > step * (1 + 1e-9):
        verdict = (
            REPRODUCED,
            f'spread {math.degrees(spread):.1f}° > one grid step ({math.degrees(step):.2f}°)',
        )
    elif spread > 0:
        verdict = (
            PARTLY,
            f'spread of one grid step ({math.degrees(step):.2f}°): could be the grid',
        )
    else:
        verdict = (NOT_REPRODUCED, 'the same θ0 is optimal in every panel')
    verdict = (
        verdict[0],
        verdict[1] + '; rule: > 1 step → reproduced, 1 step → partly, 0 → not_reproduced',
    )
    rows.append(
        _row(
            'fig6_optimal_pitch_varies',
            'IV.B: the optimum pitch angle for one geometry varies with the kinematic '
            'parameters (need for adjustable pitch)',
            'direction: optimum θ0 depends on f and U_f',
            f'{grid}: thrust-optimal θ0 at φ0 = 45° per panel spans {math.degrees(min(best)):.1f}–'
            f'{math.degrees(max(best)):.1f}° over {len(best)} panels'
            if best
            else f'{grid}: no positive thrust',
            verdict,
        )
    )

    counts = ordering_counts(thrust, 1, increasing=False, valid=positive, require='either')
    panel = ordering_counts(thrust.max(axis=(2, 3)), 1, increasing=False)
    rows.append(
        _row(
            'fig6_thrust_falls_with_speed',
            'IV.B: at a fixed flapping frequency greater thrust is generated at lower speeds',
            'direction: thrust falls as U_f rises (not shown graphically in the paper)',
            f'{grid}, cell-wise along U_f (same f, φ0, θ0; pairs with '
            'positive thrust at either end): thrust falls on '
            f'{_count_text(counts)} pairs; the best thrust of a panel '
            f'falls on {_count_text(panel)} U_f steps',
            trend_status(*counts),
        )
    )

    share = positive.mean(axis=(2, 3))  # (f, U)
    counts = ordering_counts(share, 0, increasing=True)
    rows.append(
        _row(
            'fig6_frequency_widens_pitch_range',
            'IV.B: increasing the flapping frequency decreases the sensitivity of '
            'the pitch amplitude required to generate high thrust',
            'direction: less sensitivity to θ0 at higher f',
            f'{grid}: share of the (φ0, θ0) panel with positive thrust '
            f'rises with f on {_count_text(counts)} f steps '
            f'(shares {_pct(share.min())}–{_pct(share.max())})',
            trend_status(*counts),
        )
    )

    counts = ordering_counts(thrust, 3, increasing=True, valid=positive, require='either')
    rows.append(
        _row(
            'fig6_thrust_rises_with_roll',
            'IV.B: in each case increasing φ0 up to 45° increases the thrust',
            'direction: thrust rises with φ0 in every panel',
            f'{grid}, cell-wise along φ0 (pairs with positive thrust at '
            'either end): thrust rises on '
            f'{_count_text(counts)} pairs',
            trend_status(*counts),
        )
    )

    for cid, axis, name in (('roll', 3, 'φ0'), ('frequency', 0, 'f'), ('speed', 1, 'U_f')):
        counts = ordering_counts(power, axis, increasing=True, valid=positive, require='both')
        rows.append(
            _row(
                f'fig6_power_rises_with_{cid}',
                f'IV.B: the power requirement (constrained to positive thrust) '
                f'increases with {name}',
                f'direction: power rises with {name}',
                f'{grid}, cell-wise along {name} (pairs with positive thrust '
                'at both ends): power rises on '
                f'{_count_text(counts)} pairs',
                trend_status(*counts),
            )
        )

    span, chord = aq['fig6_span'], aq['fig6_chord']
    cells = positive & (span.thrust > 0) & (chord.thrust > 0)
    holds, parts = 0, []
    for name in ('thrust', 'power'):
        base = getattr(fig6, name)[cells]
        d_span = np.log(getattr(span, name)[cells] / base)
        d_chord = np.log(getattr(chord, name)[cells] / base)
        holds += int((np.abs(d_span) > np.abs(d_chord)).sum())
        parts.append(
            f'{name} elasticity (median) semi-span {np.median(d_span) / np.log(1.1):.2f}, '
            f'chord {np.median(d_chord) / np.log(1.1):.2f}'
        )
    rows.append(
        _row(
            'geometry_span_over_chord',
            'IV.B: semi-span length has greater implications on thrust and power than '
            'chord length',
            'direction: |effect of semi-span| > |effect of chord|',
            f'{grid} with the semi-span, then the chord, 10 % larger; per '
            'cell with positive thrust in all three '
            'grids, |Δln thrust| and |Δln power| compared: semi-span '
            f'larger on {holds}/{2 * int(cells.sum())} '
            f'({"; ".join(parts)})',
            trend_status(holds, 2 * int(cells.sum())),
        )
    )
    return rows


# ----------------------------------------------------------------------------------------- Fig 7


def fig7_claims(aq: dict) -> list[Claim]:
    """Sec. IV.B, Fig 7: span trends, pitch sensitivity, retraction cuts at 0.3 and 0.5 m."""
    fig7 = aq['fig7']
    thrust, power = fig7.thrust, fig7.power
    positive = thrust > 0.0
    grid = _aquatic_grid_text(fig7) + ' at U_f 1.0 m/s, f 1.5 Hz, AR 8 (chord = semi-span / 4)'
    spans = fig7.cols.values
    betas_deg = fig7.rows.display
    last = int(np.argmax(betas_deg))
    if not math.isclose(betas_deg[last], 45.0):
        raise ValueError('the Fig 7 grid must include β = 45°')
    tc, pc = aq['thrust_cut'], aq['power_cut']  # rows β > 0
    rows = []

    counts = ordering_counts(power, 1, increasing=True, valid=positive, require='both')
    rows.append(
        _row(
            'fig7_power_rises_with_span',
            'IV.B/IV.C: aquatic power rises with semi-span ("conversely to the '
            'aquatic model" aerial power falls with span)',
            'direction: aquatic power rises with b/2',
            f'{grid}, cell-wise along b/2 (pairs with positive thrust at '
            'both ends): power rises on '
            f'{_count_text(counts)} pairs',
            trend_status(*counts),
        )
    )

    share = positive.mean(axis=(2, 3))  # (beta, span)
    for cid, sel, text in (
        ('fig7_pitch_sensitivity_falls_with_span', slice(0, 1), 'β = 0'),
        ('fig7_pitch_sensitivity_falls_with_span_retracted', slice(1, None), 'β > 0'),
    ):
        counts = ordering_counts(share[sel], 1, increasing=True)
        shares = '; '.join(
            f'β {b:g}°: ' + ', '.join(_pct(x) for x in share[i])
            for i, b in zip(range(share.shape[0])[sel], betas_deg[sel], strict=True)
        )
        rows.append(
            _row(
                cid,
                'IV.B: the sensitivity of thrust to the pitch amplitude '
                'decreases as the semi-span increases'
                + ('' if text == 'β = 0' else '; the trend remains under retraction up to 45°'),
                f'direction: wider positive-thrust θ0 range at larger b/2 ({text})',
                f'{grid}: share of the (φ0, θ0) panel with positive thrust '
                f'rises with b/2 on {_count_text(counts)} '
                f'steps ({shares})',
                trend_status(*counts),
            )
        )

    counts = ordering_counts(thrust, 0, increasing=False, valid=positive, require='either')
    rows.append(
        _row(
            'fig7_retraction_thrust_falls',
            'IV.B: as the retraction angle increases the thrust generating ability decreases',
            'direction: thrust falls with β',
            f'{grid}, cell-wise along β (pairs with positive thrust at '
            'either end): thrust falls on '
            f'{_count_text(counts)} pairs',
            trend_status(*counts),
        )
    )
    counts = ordering_counts(power, 0, increasing=False, valid=positive, require='both')
    rows.append(
        _row(
            'fig7_retraction_power_falls',
            'IV.B: retraction also reduces the power',
            'direction: power falls with β',
            f'{grid}, cell-wise along β (pairs with positive thrust at both ends): power falls on '
            f'{_count_text(counts)} pairs',
            trend_status(*counts),
        )
    )

    cuts = ', '.join(
        f'{s:g} m {_pct(t)}/{_pct(p)}'
        for s, t, p in zip(spans, tc[last - 1], pc[last - 1], strict=True)
    )
    ok = np.isfinite(tc[last - 1]) & np.isfinite(pc[last - 1])
    holds = int((pc[last - 1][ok] > tc[last - 1][ok]).sum())
    rows.append(
        _row(
            'fig7_power_cut_exceeds_thrust_cut',
            'IV.B: the reduction in thrust generation is less than the reduction in power',
            '72 %/76 % (0.3 m), 70 %/76 % (0.5 m): power cut > thrust cut',
            f'{grid}: β = 45° cut of thrust/power, sums over cells with '
            f'positive thrust at β = 0 and 45°: {cuts}; '
            f'power cut > thrust cut at {holds}/{int(ok.sum())} semi-spans',
            trend_status(holds, int(ok.sum())),
        )
    )

    gap = pc[last - 1] - tc[last - 1]
    counts = ordering_counts(gap, 0, increasing=True, valid=np.isfinite(gap))
    rows.append(
        _row(
            'fig7_cut_gap_grows_with_span',
            'IV.B: this trend (power cut minus thrust cut) increases with semi-span',
            'gap 4 pp at 0.3 m, 6 pp at 0.5 m',
            f'{grid}: β = 45° power cut − thrust cut = '
            + ', '.join(f'{s:g} m {100 * g:+.1f} pp' for s, g in zip(spans, gap, strict=True))
            + f'; grows on {_count_text(counts)} b/2 steps',
            trend_status(*counts),
        )
    )

    for s, (paper_t, paper_p) in RETRACTION_PAPER.items():
        j = int(np.argmin(np.abs(spans - s)))
        if not math.isclose(spans[j], s):
            raise ValueError(f'the Fig 7 grid must include semi-span {s} m')
        t, p = 100.0 * tc[last - 1, j], 100.0 * pc[last - 1, j]
        rows.append(
            _row(
                f'fig7_retraction_s{s:g}',
                f'IV.B: at a semi-span of {s:g} m, β = 45° decreases thrust by {paper_t:.0f} % '
                f'and power by {paper_p:.0f} %',
                f'thrust −{paper_t:.0f} %, power −{paper_p:.0f} %',
                f'{grid}: cells with positive thrust at β = 0 and 45° '
                f'({aq["common_cells"][last - 1, j]}), thrust and '
                'power summed over them, cut = 1 − Σ(β=45°)/Σ(β=0): thrust '
                f'−{t:.1f} %, power −{p:.1f} %',
                tolerance_status([t, p], [paper_t, paper_p], RETRACTION_TOL_PP),
            )
        )
    return rows


# ----------------------------------------------------------------------------------------- Fig 8


def _fig8_text(resolution: int) -> str:
    return (
        'Fig 8 grid (m 0.5, 1, 1.5 kg × Ø_h 0.05, 0.1, 0.15 m; span '
        '0.3–1.2 m, chord 0.05–0.2 m in '
        f"{resolution}×{resolution}; P_min at each cell's U_mp)"
    )


def _per_convention(aerial: dict, profile_power: str, measure) -> tuple[str, tuple[str, str]]:
    """
    ``measure(grid) -> ((holds, total) or verdict, text)`` under both conventions.

    Text of both, verdict of ``profile_power``.
    """
    texts, verdict = [], None
    for convention, grid in aerial.items():
        result, text = measure(grid)
        texts.append(f'{convention}: {text}')
        if convention == profile_power:
            verdict = trend_status(*result) if isinstance(result[0], int) else result
    return '; '.join(texts) + f' (status from {profile_power})', verdict


def fig8_claims(aerial: dict, profile_power: str) -> list[Claim]:
    """Sec. IV.C, Fig 8: span, chord, hull, mass; and the guillemot's minimum-power speed."""
    resolution = next(iter(aerial.values()))['total'].shape[-1]
    grid = _fig8_text(resolution)
    rows = []

    def along(axis, increasing):
        def measure(g):
            counts = ordering_counts(g['total'], axis, increasing=increasing)
            return counts, f'{_count_text(counts)} steps'

        return measure

    for cid, axis, increasing, claim, paper in (
        (
            'fig8_power_falls_with_span',
            3,
            False,
            'IV.C: P_sum decreases as the span is increased',
            'direction: falls with b (b² in the denominator of eq 23)',
        ),
        (
            'fig8_power_rises_with_chord',
            2,
            True,
            'IV.C: increasing the chord increases the power requirement '
            '(a long narrow wing is best)',
            'direction: rises with c',
        ),
    ):
        text, verdict = _per_convention(aerial, profile_power, along(axis, increasing))
        rows.append(
            _row(
                cid,
                claim,
                paper,
                f'{grid}, cell-wise along {"b" if axis == 3 else "c"}: '
                f'{"falls" if not increasing else "rises"} on ' + text,
                verdict,
            )
        )

    def hull(g):
        rise = g['total'][:, -1] / g['total'][:, 0] - 1.0
        ok = (rise > 0) & (rise <= HULL_SLIGHT)
        return (int(ok.sum()), int(ok.size)), (
            f'+{_pct(rise.min())} to +{_pct(rise.max())} (median '
            f'+{_pct(np.median(rise))}), slight on {int(ok.sum())}/{ok.size} cells'
        )

    text, (status, reason) = _per_convention(aerial, profile_power, hull)
    rows.append(
        _row(
            'fig8_hull_slight',
            'IV.C: the hull size affects the overall power only slightly (eq 25 not dominant)',
            'direction: small positive effect of Ø_h',
            f'{grid}: P_min rise from Ø_h 0.05 to 0.15 m per (m, b, c) '
            f'cell, "slight" = above 0 and at most +{_pct(HULL_SLIGHT)}: ' + text,
            (status, reason),
        )
    )

    def mass_vs_hull(g):
        t = g['total']
        mass_rise = (t[-1] / t[0]).min(axis=0)  # smallest mass effect over hulls, per (c, b)
        hull_rise = (t[:, -1] / t[:, 0]).max(axis=0)  # largest hull effect over masses
        ok = mass_rise > hull_rise
        return (int(ok.sum()), int(ok.size)), (
            f'mass ×{mass_rise.min():.2f}–×{mass_rise.max():.2f} against hull '
            f'×{hull_rise.min():.2f}–×{hull_rise.max():.2f}, larger on '
            f'{int(ok.sum())}/{ok.size} (b, c) cells'
        )

    text, verdict = _per_convention(aerial, profile_power, mass_vs_hull)
    rows.append(
        _row(
            'fig8_mass_outweighs_hull',
            'IV.C: of much greater importance is the mass: 0.5 → 1.5 kg gives a large '
            'increase in power',
            'direction: mass effect ≫ hull effect',
            f'{grid}: P_min ratio 1.5/0.5 kg (smallest '
            'over Ø_h) against Ø_h 0.15/0.05 m (largest over m) per (b, c): ' + text,
            verdict,
        )
    )

    def exponent(g):
        n = np.log(g['total'][-1] / g['total'][0]) / np.log(g['masses'][-1] / g['masses'][0])
        med = float(np.median(n))
        return band_status(
            med, *MASS_EXPONENT_BANDS
        ), f'exponent {n.min():.2f}–{n.max():.2f} (median {med:.2f})'

    text, verdict = _per_convention(aerial, profile_power, exponent)
    rows.append(
        _row(
            'fig8_mass_quadratic',
            'IV.C: an increase in mass results in a quadratic increase in power, other '
            'parameters the same',
            'P ∝ m² (eq 23 at fixed speed)',
            f'{grid}: d ln P_min / d ln m between 0.5 and '
            '1.5 kg per cell (speed re-optimised per mass, as Fig 8; at '
            'a fixed speed only the induced term is ∝ m²): ' + text,
            verdict,
        )
    )

    def induced(g):
        share = g['induced'] / g['total']
        ok = share > 0.5
        return (
            int(ok.sum()),
            int(ok.size),
        ), f'induced share {_pct(share.min())}–{_pct(share.max())}'

    text, verdict = _per_convention(aerial, profile_power, induced)
    rows.append(
        _row(
            'fig8_induced_dominant',
            'IV.C: eq 23 (induced power) dominates the overall aerial power',
            'direction: induced > half of P_sum',
            f'{grid}: induced share of P_min > 50 % per cell: ' + text,
            verdict,
        )
    )

    for convention, g in aerial.items():
        rows.append(
            _row(
                f'aerial_vmp_{convention}',
                f"V: the guillemot's flight speed against the model's minimum-power speed "
                f'({convention} profile power)',
                f'{PAPER_SPEED:g} m/s (paper); filmed wild birds '
                f'{OBSERVED_SPEED[0]:g}–{OBSERVED_SPEED[1]:g} m/s, cruise '
                f'range {CRUISE_RANGE[0]:g}–{CRUISE_RANGE[1]:g} m/s',
                f'guillemot defaults, profile power {convention}: U_mp '
                f'{g["speed_mp"]:.2f} m/s (U_mr '
                f'{g["speed_mr"]:.2f} m/s)',
                band_status(g['speed_mp'], OBSERVED_SPEED, CRUISE_RANGE, unit='m/s'),
            )
        )
    return rows
