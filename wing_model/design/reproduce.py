# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model reproduce``.

Every quantitative or directional statement of the paper (sections IV-VI) measured on this model,
one row per claim with a computed status.

This module measures; :mod:`wing_model.design.paper_claims` (Figs 6-8) and
:mod:`wing_model.design.conclusions` (secs. V-VI) state each claim and apply its rule from
:mod:`wing_model.design.claims`. Measurements reuse the project's code only:

* aquatic: the Fig 6 and Fig 7 grids of :mod:`wing_model.design.charts`, each one vectorised
  ``cycle_performance`` batch (``per_panel=False``), plus two Fig 6 grids with the semi-span or the
  chord 10 % larger (semi-span against chord);
* aerial: the Fig 8 grid (mass x hull x chord x span) and the guillemot's own geometry through
  :mod:`wing_model.physics.aerial`, under both profile-power conventions ``paper`` and
  ``pennycuick``;
* missions: the genetic design search :func:`wing_model.design.optimize.optimize_design` on the
  four shipped missions, with the gait free and with the bird's gait fixed (as ``optimize
  --fix-gait``), and :func:`wing_model.mission.energy.evaluate_batch` for a span sweep of the
  bird's stroke.

Model uncertainty: the aquatic and mission measurements are repeated under every other
hydrodynamic model of :data:`wing_model.physics.HYDRO_MODELS` (``paper``, ``unsteady``; the aerial
ones do not depend on it), every claim is stated again from them, and the claims whose status
changes become :class:`UncertaintyRow` rows of the report.

Everything is SI inside; degrees appear only in the report text.
"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
from dataclasses import dataclass
import math

import numpy as np
from wing_model.design import charts
from wing_model.design.claims import Claim, markdown_cell, to_markdown
from wing_model.physics import DEFAULT_HYDRO_MODEL, HYDRO_MODELS

MISSIONS = ('guillemot', 'ship_inspection', 'oil_platform', 'littoral_sar')
PROFILE_CONVENTIONS = ('paper', 'pennycuick')
GEOMETRY_STEP = (
    0.10  # relative change of semi-span or chord in the span-against-chord comparison [-]
)
ELASTICITY_STEP = 0.01  # relative step of the aerial sensitivities at the guillemot design [-]
BIRD_SWEEP_SEMI_SPANS = np.linspace(
    0.15, 0.60, 10
)  # semi-spans of the bird's-stroke span sweep [m]
#: differential evolution settings: the optimiser's defaults (full) and a smaller run (quick,
#: tests)
GA_FULL = {'popsize': 15, 'maxiter': 300}
GA_QUICK = {'popsize': 5, 'maxiter': 12}

Progress = Callable[[str], object]  # called with the name of each finished step


def _hydro_suffix(hydro_model: str, main: str) -> str:
    """Return the step-name suffix of a model-uncertainty run (empty for the main model)."""
    return '' if hydro_model == main else f' (hydro {hydro_model})'


def uncertainty_models(hydro_model: str) -> tuple[str, ...]:
    """Return the hydrodynamic models a report compares with ``hydro_model``, in their order."""
    return tuple(h for h in HYDRO_MODELS if h != hydro_model)


def step_names(
    missions=MISSIONS, *, hydro_model: str = DEFAULT_HYDRO_MODEL, model_uncertainty: bool = True
) -> list[str]:
    """
    Names of the measurement steps in order (one progress call each).

    Parameters
    ----------
    missions
        shipped mission names; the first is the guillemot's.
    hydro_model
        the report's hydrodynamic model; the model-uncertainty steps of the others follow its
        own, suffixed ``(hydro <model>)`` (the Fig 8 grids are measured once).
    model_uncertainty
        include those steps.

    """
    names = ['fig6 grids', 'fig7 grid', 'fig8 grids', "bird's-stroke span sweep"]
    for k, mission in enumerate(missions):
        names += [f'GA {mission} (free gait)', f"GA {mission} (bird's gait)"]
        if k == 0:
            names.append(f"GA {mission} (bird's gait, β 0)")
    base = list(names)
    for other in uncertainty_models(hydro_model) if model_uncertainty else ():
        suffix = _hydro_suffix(other, hydro_model)
        names += [f'{name}{suffix}' for name in base if name != 'fig8 grids']
    return names


@dataclass(frozen=True)
class UncertaintyRow:
    """
    One claim whose status depends on the hydrodynamic model (a ``model_uncertainty`` row).

    Attributes
    ----------
        id: the claim's id (as in ``claims``).
        claim: the statement in words.
        status: hydrodynamic model -> the claim's status under it.
        model: hydrodynamic model -> the measured figure under it.

    """

    id: str  # noqa: A003
    claim: str
    status: dict
    model: dict

    def as_dict(self) -> dict:
        return {
            'id': self.id,
            'claim': self.claim,
            'status': dict(self.status),
            'model': dict(self.model),
        }


def uncertainty_rows(by_model: dict) -> tuple[UncertaintyRow, ...]:
    """
    Return the claims whose status differs between hydrodynamic models.

    Parameters
    ----------
    by_model
        hydrodynamic model -> its list of Claims (same ids, in the report's order).

    Returns
    -------
        one UncertaintyRow per claim id whose statuses are not all equal, in the claims' order;
        ``status`` and ``model`` keyed in :data:`wing_model.physics.HYDRO_MODELS` order.

    """
    models = [h for h in HYDRO_MODELS if h in by_model]
    claims = {h: {c.id: c for c in by_model[h]} for h in models}
    rows = []
    for first in by_model[models[0]]:
        found = {h: claims[h].get(first.id) for h in models}
        if any(c is None for c in found.values()):
            continue  # a claim made under one model only cannot be compared
        if len({c.status for c in found.values()}) > 1:
            rows.append(
                UncertaintyRow(
                    first.id,
                    first.claim,
                    {h: c.status for h, c in found.items()},
                    {h: c.model for h, c in found.items()},
                )
            )
    return tuple(rows)


@dataclass(frozen=True)
class Report:
    """
    The claims and the inputs they were measured with.

    ``compared``: the hydrodynamic models every claim was also stated under (empty: no
    model-uncertainty comparison); ``uncertainty``: the claims whose status differs among them.
    """

    claims: tuple[Claim, ...]
    inputs: dict
    compared: tuple[str, ...] = ()
    uncertainty: tuple[UncertaintyRow, ...] = ()

    def uncertainty_dict(self) -> dict:
        """Return the ``model_uncertainty`` object of ``reproduce --json``."""
        return {
            'key': 'hydro_model',
            'models': list(self.compared),
            'claims_compared': len(self.claims),
            'claims_differing': len(self.uncertainty),
            'rows': [row.as_dict() for row in self.uncertainty],
        }

    def as_dict(self) -> dict:
        """
        Return the ``reproduce --json`` object.

        ``{"claims": [...], "inputs": {...}}``, plus ``"model_uncertainty"``
        (:meth:`uncertainty_dict`) when the claims were compared across hydrodynamic models.
        """
        out = {'claims': [c.as_dict() for c in self.claims], 'inputs': dict(self.inputs)}
        if self.compared:
            out['model_uncertainty'] = self.uncertainty_dict()
        return out

    def uncertainty_markdown(self) -> str:
        """Return the ``## Model uncertainty`` section of the markdown report ('' without one)."""
        if not self.compared:
            return ''
        models = list(self.compared)
        lines = [
            '## Model uncertainty: hydrodynamic model',
            '',
            f'Every claim stated again with the aquatic and mission measurements under each '
            f'hydrodynamic model ({", ".join(models)}; `--hydro-model`, config key '
            f'`model.hydro_model`); the table lists the claims whose status differs '
            f'({len(self.uncertainty)} of {len(self.claims)}). The rows above use '
            f'{self.inputs.get("hydro_model", models[0])}.',
            '',
        ]
        if not self.uncertainty:
            return '\n'.join([*lines, 'No claim changes status.'])
        header = ['id', 'claim'] + [f'status ({h})' for h in models]
        header += [f'model ({h})' for h in models]
        lines += ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
        for row in self.uncertainty:
            cells = [row.id, row.claim] + [row.status[h] for h in models]
            cells += [row.model[h] for h in models]
            lines.append('| ' + ' | '.join(markdown_cell(c) for c in cells) + ' |')
        return '\n'.join(lines)

    def markdown(self, command: str) -> str:
        """Return the report in markdown for ``reproduce --out``, ``command`` in its header."""
        from wing_model.design.paper_claims import NOTES

        section = self.uncertainty_markdown()
        return to_markdown(
            self.claims, self.inputs, command, NOTES, sections=(section,) if section else ()
        )


def _tick(progress: Progress | None, name: str) -> None:
    if progress is not None:
        progress(name)


# --------------------------------------------------------------------------------------- aquatic


def measure_aquatic(
    constants: dict,
    *,
    retraction_model: str,
    hydro_model: str | None = None,
    resolution: int = 25,
) -> dict:
    """
    Fig 6 chart and its +10 % semi-span and +10 % chord variants, one physics batch each.

    Parameters
    ----------
    constants
        :func:`wing_model.design.charts.chart_constants` of the defaults.
    retraction_model
        ``"fold"`` or ``"sweep"``, passed to ``cycle_performance``.
    hydro_model
        ``"paper"`` or ``"unsteady"``, passed to ``cycle_performance``; None keeps the constants'
        ``hydro_model``.
    resolution
        roll and pitch amplitudes per inner axis (0..45 deg).

    Returns
    -------
        dict with NestedCharts ``fig6``, ``fig6_span``, ``fig6_chord``.

    """
    opts = {'resolution': resolution, 'per_panel': False, 'retraction_model': retraction_model}
    if hydro_model is not None:
        opts['hydro_model'] = hydro_model
    return {
        'fig6': charts.fig6_chart(constants, **opts),
        'fig6_span': charts.fig6_chart(
            constants, semi_span=charts.FIG6_SEMI_SPAN * (1 + GEOMETRY_STEP), **opts
        ),
        'fig6_chord': charts.fig6_chart(
            constants, chord=charts.FIG6_CHORD * (1 + GEOMETRY_STEP), **opts
        ),
    }


def measure_fig7(
    constants: dict,
    *,
    retraction_model: str,
    hydro_model: str | None = None,
    resolution: int = 25,
) -> dict:
    """
    Fig 7 chart and the retraction cuts of every β > 0 row against β = 0, per semi-span.

    The cut of row β at semi-span s is 1 − ΣX(β)/ΣX(0) over the cells (φ0, θ0) with positive thrust
    at both β and 0, for X = thrust and X = power. ``hydro_model``: as :func:`measure_aquatic`.

    Returns
    -------
        dict: ``fig7`` (NestedChart), ``thrust_cut``, ``power_cut`` (fractions, shape (n_beta − 1,
        n_span), rows β > 0), ``common_cells`` (same shape).

    """
    opts = {} if hydro_model is None else {'hydro_model': hydro_model}
    fig7 = charts.fig7_chart(
        constants,
        resolution=resolution,
        per_panel=False,
        retraction_model=retraction_model,
        **opts,
    )
    thrust, power = fig7.thrust, fig7.power
    positive = thrust > 0.0
    n_beta, n_span = fig7.shape[:2]
    thrust_cut = np.full((n_beta - 1, n_span), np.nan)
    power_cut = np.full_like(thrust_cut, np.nan)
    common = np.zeros((n_beta - 1, n_span), dtype=int)
    for i in range(1, n_beta):
        for j in range(n_span):
            cells = positive[0, j] & positive[i, j]
            common[i - 1, j] = int(cells.sum())
            if cells.any():
                thrust_cut[i - 1, j] = 1.0 - thrust[i, j][cells].sum() / thrust[0, j][cells].sum()
                power_cut[i - 1, j] = 1.0 - power[i, j][cells].sum() / power[0, j][cells].sum()
    return {'fig7': fig7, 'thrust_cut': thrust_cut, 'power_cut': power_cut, 'common_cells': common}


# ---------------------------------------------------------------------------------------- aerial


def _aerial_kwargs(defaults) -> dict:
    m, e = defaults.model, defaults.environment
    return {
        'k_induced': m.k_induced,
        'cd_profile': m.cd_profile,
        'cd_body': m.cd_body,
        'rho_air': e.rho_air,
        'g': e.g,
    }


def _min_power(geometry, kwargs: dict, profile_power: str):
    """(U_mp [m/s], AerialPower at U_mp [W]) for geometry (mass, span, chord, hull diameter)."""
    from wing_model.physics.aerial import aerial_power, min_power_speed

    speed = min_power_speed(*geometry, **kwargs, profile_power=profile_power)
    return speed, aerial_power(speed, *geometry, **kwargs, profile_power=profile_power)


def measure_aerial(defaults, *, resolution: int = 25) -> dict:
    """
    Fig 8 grid and the guillemot's aerial figures under each profile-power convention.

    Returns
    -------
        dict keyed by convention (:data:`PROFILE_CONVENTIONS`), each with ``total``, ``induced``
        (W, shape (mass, hull, chord, span) as Fig 8), ``masses``, ``hulls`` (axes), ``speed_mp``,
        ``speed_mr`` (m/s, the guillemot), ``elasticity`` (d ln P_min / d ln x at the guillemot for
        x in mass, span, chord, hull_diameter).

    """
    from wing_model.physics.aerial import max_range_speed

    kwargs = _aerial_kwargs(defaults)
    masses = np.asarray(charts.FIG8_MASSES, dtype=float)
    hulls = np.asarray(charts.FIG8_HULL_DIAMETERS, dtype=float)
    grid = (
        masses[:, None, None, None],
        np.linspace(*charts.FIG8_SPAN_RANGE, resolution)[None, None, None, :],
        np.linspace(*charts.FIG8_CHORD_RANGE, resolution)[None, None, :, None],
        hulls[None, :, None, None],
    )
    v = defaults.vehicle
    bird = np.array([v.mass, v.span, v.chord, v.hull_diameter])
    out = {}
    for convention in PROFILE_CONVENTIONS:
        _, power = _min_power(grid, kwargs, convention)
        speed_mp, base = _min_power(tuple(bird), kwargs, convention)
        elasticity = {}
        for k, name in enumerate(('mass', 'span', 'chord', 'hull_diameter')):
            x = bird.copy()
            x[k] *= 1.0 + ELASTICITY_STEP
            elasticity[name] = float(
                np.log(_min_power(tuple(x), kwargs, convention)[1].total / base.total)
                / np.log1p(ELASTICITY_STEP)
            )
        out[convention] = {
            'total': np.asarray(power.total),
            'induced': np.asarray(power.induced),
            'masses': masses,
            'hulls': hulls,
            'speed_mp': float(speed_mp),
            'speed_mr': float(max_range_speed(*bird, **kwargs, profile_power=convention)),
            'elasticity': elasticity,
        }
    return out


# -------------------------------------------------------------------------------------- missions


def _with_model(constants, **choices):
    """Return ``constants`` with the given one-word model choices (None values left out)."""
    changes = {key: value for key, value in choices.items() if value is not None}
    return dataclasses.replace(constants, model=dataclasses.replace(constants.model, **changes))


def measure_missions(
    defaults,
    *,
    retraction_model: str,
    hydro_model: str | None = None,
    seed: int = 0,
    quick: bool = False,
    missions=MISSIONS,
    progress: Progress | None = None,
) -> dict:
    """
    GA optimum per mission (free gait and the bird's gait fixed) and the bird's-stroke span sweep.

    Parameters
    ----------
    defaults
        :class:`wing_model.config.Defaults`.
    retraction_model
        written to ``model.retraction_model`` of the mission constants.
    hydro_model
        written to ``model.hydro_model`` of the mission constants (None: the defaults' and
        missions' own).
    seed
        differential-evolution seed.
    quick
        :data:`GA_QUICK` instead of :data:`GA_FULL` (fewer designs, for tests).
    missions
        shipped mission names; the first is the guillemot's.
    progress
        called after the sweep and after each GA run.

    Returns
    -------
        dict: ``bird_span`` (m), ``ga`` {mission: {"free"|"fixed"(|"fixed_spread" for the first
        mission: the bird's gait with β pinned to 0): {span_m, semi_span_m, chord_m,
        retraction_deg, total_J, aerial_J, aquatic_J, at_bound, generations}}}, ``sweep``
        {semi_span, span, aerial_J, aquatic_J, infeasible} (guillemot mission, bird's chord and
        gait, only the spans whose thrust covers the body drag; ``infeasible`` counts the others),
        ``ga_settings``.

    """
    from wing_model.design.optimize import DesignBounds, optimize_design
    from wing_model.mission import load_mission
    from wing_model.mission.energy import Design, evaluate_batch, mission_constants

    settings = GA_QUICK if quick else GA_FULL
    loaded = {}
    for name in missions:
        mission = load_mission(name, defaults=defaults)
        loaded[name] = (
            mission,
            _with_model(
                mission_constants(mission, defaults),
                retraction_model=retraction_model,
                hydro_model=hydro_model,
            ),
        )

    mission, constants = loaded[missions[0]]
    gait, vehicle = constants.gait_water, constants.vehicle
    s = BIRD_SWEEP_SEMI_SPANS
    sweep = evaluate_batch(
        mission,
        Design(
            s,
            vehicle.chord,
            gait.retraction,
            gait.roll_amplitude,
            gait.pitch_amplitude,
            gait.frequency,
        ),
        constants=constants,
    )
    feasible = np.all(
        sweep.thrust >= sweep.drag, axis=0
    )  # thrust >= body drag at every swimming speed
    out = {
        'bird_span': float(vehicle.span),
        'ga_settings': {**settings, 'seed': seed},
        'sweep': {
            'semi_span': s[feasible],
            'span': 2.0 * s[feasible] + vehicle.hull_diameter,
            'aerial_J': sweep.aerial[feasible],
            'aquatic_J': sweep.aquatic[feasible],
            'infeasible': int((~feasible).sum()),
        },
        'ga': {},
    }
    _tick(progress, "bird's-stroke span sweep")

    base = DesignBounds()
    for k, (name, (mission, constants)) in enumerate(loaded.items()):
        g = constants.gait_water
        fixed = dataclasses.replace(
            base,
            roll_amplitude=(g.roll_amplitude,) * 2,
            pitch_amplitude=(g.pitch_amplitude,) * 2,
            frequency=(g.frequency,) * 2,
        )
        cases = [('free', base, 'free gait'), ('fixed', fixed, "bird's gait")]
        if k == 0:  # the bird's stroke with the wing spread: what retraction adds under fold
            cases.append(
                (
                    'fixed_spread',
                    dataclasses.replace(fixed, retraction=(0.0, 0.0)),
                    "bird's gait, β 0",
                )
            )
        runs = {}
        for label, bounds, step in cases:
            result = optimize_design(mission, constants, bounds=bounds, seed=seed, **settings)
            design = result.design.as_report(constants.vehicle.hull_diameter)
            air = sum(p.energy_J for p in result.energy.phases if p.medium == 'air')
            runs[label] = {
                'span_m': design['span_m'],
                'semi_span_m': design['semi_span_m'],
                'chord_m': design['chord_m'],
                'retraction_deg': design['retraction_deg'],
                'total_J': result.energy.total_energy_J,
                'aerial_J': air,
                'aquatic_J': result.energy.total_energy_J - air,
                'generations': result.generations,
                'feasible': result.feasible,
                'at_bound': bool(
                    math.isclose(design['semi_span_m'], bounds.semi_span[1], rel_tol=1e-3)
                    or math.isclose(design['semi_span_m'], bounds.semi_span[0], rel_tol=1e-3)
                ),
            }
            _tick(progress, f'GA {name} ({step})')
        out['ga'][name] = runs
    return out


# ---------------------------------------------------------------------------------------- report


def _shown_path(path) -> str:
    """
    ``path`` relative to the working directory when inside it.

    (reports stay machine-independent).
    """
    from pathlib import Path

    resolved = Path(path).resolve()
    try:
        return str(resolved.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(resolved)


def report_inputs(defaults, *, seed: int, quick: bool, resolution: int) -> dict:
    """
    Return the constants and options of a run, SI.

    (the ``inputs`` key of the JSON, the markdown header).
    """
    v, m, e = defaults.vehicle, defaults.model, defaults.environment
    settings = GA_QUICK if quick else GA_FULL
    return {
        'params_file': _shown_path(defaults.source),
        'retraction_model': m.retraction_model,
        'hydro_model': m.hydro_model,  # the claims' rows; model_uncertainty compares the others
        'profile_power': m.profile_power,  # Fig 8 statuses and the GA's air phases
        'power_mode': m.power_mode,
        'cl_max': m.cl_max,
        'cd_max': m.cd_max,
        'n_steps': m.n_steps,
        'n_elements': m.n_elements,
        'rho_water_kg_m3': e.rho_water,
        'rho_air_kg_m3': e.rho_air,
        'g_m_s2': e.g,
        'wing_thickness_m': v.wing_thickness,
        'wing_density_kg_m3': v.wing_density,
        'k_induced': m.k_induced,
        'cd_profile': m.cd_profile,
        'cd_body': m.cd_body,
        'mass_kg': v.mass,
        'semi_span_m': v.semi_span,
        'chord_m': v.chord,
        'hull_diameter_m': v.hull_diameter,
        'span_m': v.span,
        'resolution': resolution,
        'ga': (
            'scipy differential evolution (optimize_design), seed '
            f'{seed}, popsize {settings["popsize"]}, '
            f'maxiter {settings["maxiter"]}'
            + (' (quick: reduced)' if quick else " (the optimiser's defaults)")
        ),
        'missions': ', '.join(MISSIONS),
    }


def _claims_under(
    defaults,
    *,
    retraction_model: str,
    hydro_model: str,
    suffix: str,
    aerial: dict | None,
    seed: int,
    quick: bool,
    resolution: int,
    progress: Progress | None,
) -> tuple[list[Claim], dict]:
    """
    Measure and state every claim under one hydrodynamic model.

    ``aerial``: the Fig 8 measurement of an earlier run (it does not depend on the hydrodynamic
    model), or None to measure it here. ``suffix`` is appended to every progress step name.
    Returns (claims, the aerial measurement).
    """
    from wing_model.design.conclusions import build_claims

    def tick(name: str) -> None:
        _tick(progress, name + suffix)

    defaults = _with_model(defaults, hydro_model=hydro_model)
    constants = charts.chart_constants(defaults)
    options = {'retraction_model': retraction_model, 'hydro_model': hydro_model}
    aquatic = measure_aquatic(constants, **options, resolution=resolution)
    tick('fig6 grids')
    aquatic.update(measure_fig7(constants, **options, resolution=resolution))
    tick('fig7 grid')
    if aerial is None:
        aerial = measure_aerial(defaults, resolution=resolution)
        tick('fig8 grids')
    missions = measure_missions(
        defaults, **options, seed=seed, quick=quick, progress=None if progress is None else tick
    )
    claims = build_claims(aquatic, aerial, missions, profile_power=defaults.model.profile_power)
    return claims, aerial


def reproduce(
    defaults,
    *,
    retraction_model: str | None = None,
    hydro_model: str | None = None,
    seed: int = 0,
    quick: bool = False,
    resolution: int = 25,
    progress: Progress | None = None,
    model_uncertainty: bool = True,
) -> Report:
    """
    Measure every claim of the paper on this model.

    Parameters
    ----------
    defaults
        :class:`wing_model.config.Defaults` (e.g. ``guillemot_defaults()``).
    retraction_model
        ``"fold"`` or ``"sweep"``; None takes
        ``defaults.model.retraction_model``.
    hydro_model
        ``"paper"`` or ``"unsteady"``, the model of the report's rows; None takes
        ``defaults.model.hydro_model``.
    seed
        GA seed.
    quick
        smaller GA runs (:data:`GA_QUICK`); the aquatic and aerial grids are unchanged.
    resolution
        points per inner chart axis.
    progress
        called with each step name of :func:`step_names` when it finishes.
    model_uncertainty
        also state every claim under the other hydrodynamic models
        (:func:`uncertainty_models`) and keep those whose status differs (``Report.uncertainty``).

    Returns
    -------
        Report with one Claim per statement and the inputs used.

    """
    model = retraction_model or defaults.model.retraction_model
    hydro = hydro_model or defaults.model.hydro_model
    defaults = _with_model(defaults, retraction_model=model, hydro_model=hydro)
    common = {
        'retraction_model': model,
        'seed': seed,
        'quick': quick,
        'resolution': resolution,
        'progress': progress,
    }
    claims, aerial = _claims_under(defaults, hydro_model=hydro, suffix='', aerial=None, **common)
    inputs = report_inputs(defaults, seed=seed, quick=quick, resolution=resolution)
    if not model_uncertainty:
        return Report(tuple(claims), inputs)
    by_model = {hydro: claims}
    for other in uncertainty_models(hydro):
        by_model[other], _ = _claims_under(
            defaults,
            hydro_model=other,
            suffix=_hydro_suffix(other, hydro),
            aerial=aerial,
            **common,
        )
    compared = tuple(h for h in HYDRO_MODELS if h in by_model)
    return Report(tuple(claims), inputs, compared, uncertainty_rows(by_model))
