# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Trade-off between aerial and aquatic mission energy (pymoo NSGA-II), which the paper does not have.

Two objectives, both in J: energy of the air phases and energy of the water phases; constraint: the
aquatic thrust balances the body drag at every swimming speed. The whole population is evaluated in
one vectorised physics call per generation.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
from wing_model.design.optimize import (
    design_from_vector,
    DesignBounds,
    MissionEvaluator,
    ProgressFn,
)
from wing_model.mission.model import Mission


@dataclass(frozen=True)
class ParetoPoint:
    """One non-dominated design: energies in J, design in SI/rad (reported in degrees)."""

    aerial_energy_J: float
    aquatic_energy_J: float
    design: dict

    @property
    def total_energy_J(self) -> float:
        return self.aerial_energy_J + self.aquatic_energy_J

    def as_dict(self) -> dict:
        return {
            'aerial_energy_J': self.aerial_energy_J,
            'aquatic_energy_J': self.aquatic_energy_J,
            'total_energy_J': self.total_energy_J,
            'design': self.design,
        }


def pareto_front(
    mission: Mission,
    constants,
    *,
    bounds: DesignBounds | None = None,
    seed: int = 0,
    pop_size: int = 60,
    generations: int = 80,
    n_steps: int | None = None,
    progress: ProgressFn | None = None,
) -> list[ParetoPoint]:
    """
    Non-dominated (aerial energy, aquatic energy) designs, sorted by aerial energy.

    Parameters
    ----------
    mission, constants
        as :func:`wing_model.design.optimize.optimize_design`.
    bounds
        search bounds (SI/rad).
    seed
        random seed.
    pop_size
        NSGA-II population size.
    generations
        number of generations.
    n_steps
        samples per wingbeat cycle.
    progress
        ``progress(generation, best_total_energy_J)`` after each generation.

    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.callback import Callback
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    limits = np.array((bounds or DesignBounds()).as_list())
    evaluator = MissionEvaluator(mission, constants, n_steps=n_steps)
    n_con = len({p.speed for p in mission.phases if p.is_swimming})

    class _Problem(Problem):
        def __init__(self):
            super().__init__(
                n_var=limits.shape[0],
                n_obj=2,
                n_ieq_constr=n_con,
                xl=limits[:, 0],
                xu=limits[:, 1],
            )

        def _evaluate(self, x, out, *args, **kwargs):
            xt = np.ascontiguousarray(x.T)
            out['F'] = evaluator.objectives(xt).T
            if n_con:
                out['G'] = -evaluator.thrust_margin(xt).T  # pymoo: G <= 0 is feasible

    class _Progress(Callback):
        def notify(self, algorithm):
            if progress is not None:
                f = algorithm.pop.get('F')
                feasible = algorithm.pop.get('feasible').ravel()
                best = float(np.min(f[feasible].sum(axis=1))) if feasible.any() else math.inf
                progress(int(algorithm.n_gen), best)

    result = minimize(
        _Problem(),
        NSGA2(pop_size=pop_size),
        ('n_gen', generations),
        seed=seed,
        callback=_Progress(),
        verbose=False,
    )
    if result.X is None:
        return []
    xs = np.atleast_2d(result.X)
    fs = np.atleast_2d(result.F)
    order = np.argsort(fs[:, 0])
    hull = float(constants.vehicle.hull_diameter)
    return [
        ParetoPoint(float(fs[i, 0]), float(fs[i, 1]), design_from_vector(xs[i]).as_report(hull))
        for i in order
    ]
