# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Genetic design search of the paper (sec. V).

minimise mission energy over wing geometry and the aquatic gait, subject to the aquatic thrust
balancing the body drag at every swimming speed.

Design vector x = [semi_span (m), chord (m), retraction (rad), roll_amplitude (rad),
pitch_amplitude (rad), frequency (Hz)]. scipy's differential evolution evaluates the whole
population with one vectorised physics call per generation (``vectorized=True``, deferred
updating); the thrust constraint is a :class:`scipy.optimize.NonlinearConstraint` (Lampinen's
feasibility rules), sharing the physics evaluation with the objective through a per-design cache.
"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
from dataclasses import dataclass, field
import math

import numpy as np
from scipy.optimize import differential_evolution, NonlinearConstraint
from wing_model.config import POWER_MODES
from wing_model.errors import UserError
from wing_model.mission.energy import (
    BatchEnergy,
    Design,
    evaluate_batch,
    mission_energy,
    MissionEnergy,
)
from wing_model.mission.model import Mission

VARIABLES = ('semi_span', 'chord', 'retraction', 'roll_amplitude', 'pitch_amplitude', 'frequency')


@dataclass(frozen=True)
class DesignBounds:
    """
    Search bounds (lo, hi) per design variable, SI / rad. Defaults: docs/missions.md, "Optimiser".

    The paper constrains amplitudes and retraction to <= 45 deg; geometry brackets the guillemot
    (semi-span 0.291 m, chord 0.078 m) by about a factor two each way; the frequency range covers
    the bird's 2.36-2.5 Hz underwater wingbeat.
    """

    semi_span: tuple[float, float] = (0.15, 0.60)
    chord: tuple[float, float] = (0.04, 0.15)
    retraction: tuple[float, float] = (0.0, math.radians(45.0))
    roll_amplitude: tuple[float, float] = (math.radians(5.0), math.radians(45.0))
    pitch_amplitude: tuple[float, float] = (0.0, math.radians(45.0))
    frequency: tuple[float, float] = (0.5, 4.0)

    def as_list(self) -> list[tuple[float, float]]:
        out = [tuple(float(v) for v in getattr(self, name)) for name in VARIABLES]
        for name, (lo, hi) in zip(VARIABLES, out, strict=True):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
                raise UserError(
                    f'design bounds: {name}: ({lo}, {hi}) is not an interval; allowed lo <= hi'
                )
        return out


@dataclass(frozen=True)
class OptimizationResult:
    """Best design found, its mission energy and the solver's bookkeeping."""

    mission: str
    design: Design
    energy: MissionEnergy
    thrust_N: dict
    drag_N: dict
    feasible: bool
    generations: int
    evaluations: int
    converged: bool
    message: str
    hull_diameter: float
    extra: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """
        ``optimize --json`` contract.

        Design, total_energy_J, phases (+ constraint and solver info).
        """
        return {
            'mission': self.mission,
            'design': self.design.as_report(self.hull_diameter),
            'total_energy_J': self.energy.total_energy_J,
            'phases': [p.as_dict() for p in self.energy.phases],
            'constraints': {
                'feasible': self.feasible,
                'swim_thrust_N': self.thrust_N,
                'swim_body_drag_N': self.drag_N,
            },
            'optimizer': {
                'method': 'scipy differential_evolution',
                'generations': self.generations,
                'evaluations': self.evaluations,
                'converged': self.converged,
                'message': self.message,
                **self.extra,
            },
        }


def with_power_mode(constants, power_mode: str | None):
    """
    ``constants`` with ``model.power_mode`` replaced (``None`` keeps the configured mode).

    Parameters
    ----------
    constants
        :class:`wing_model.config.Defaults`.
    power_mode
        "net" (mean signed joint power: negative power is recovered) or "positive"
        (mean of the positive part per joint: actuators that cannot regenerate); ``None``:
        unchanged.

    """
    if power_mode is None:
        return constants
    if power_mode not in POWER_MODES:
        raise UserError(f'power_mode: {power_mode!r} is invalid; allowed {", ".join(POWER_MODES)}')
    return dataclasses.replace(
        constants, model=dataclasses.replace(constants.model, power_mode=power_mode)
    )


def design_from_vector(x) -> Design:
    """Design from x of shape (6,) or (6, S) (rows in :data:`VARIABLES` order)."""
    x = np.asarray(x, dtype=float)
    return Design(*(x[i] for i in range(len(VARIABLES))))


class MissionEvaluator:
    """
    Energy and thrust margins of designs.

    Cached per design vector so that scipy's separate constraint and objective calls on one
    population cost one physics evaluation.
    """

    def __init__(
        self, mission: Mission, constants, *, n_steps: int | None = None, max_cache: int = 200_000
    ):
        self.mission = mission
        self.constants = constants
        self.n_steps = n_steps
        self.max_cache = max_cache
        self.physics_calls = 0
        self.designs_evaluated = 0
        self._cache: dict[bytes, tuple[float, float, float, np.ndarray]] = {}

    def batch(self, x: np.ndarray) -> BatchEnergy:
        """Uncached evaluation of x, shape (6, S)."""
        self.physics_calls += 1
        self.designs_evaluated += x.shape[1]
        return evaluate_batch(
            self.mission, design_from_vector(x), constants=self.constants, n_steps=self.n_steps
        )

    def _lookup(self, x: np.ndarray) -> list[tuple[float, float, float, np.ndarray]]:
        x = np.atleast_2d(np.asarray(x, dtype=float).T).T  # (6, S)
        x = np.ascontiguousarray(x)
        keys = [x[:, j].tobytes() for j in range(x.shape[1])]
        missing = [j for j, k in enumerate(keys) if k not in self._cache]
        if missing:
            if len(self._cache) > self.max_cache:
                self._cache.clear()
            b = self.batch(x[:, missing])
            rel = (b.thrust - b.drag) / np.maximum(b.drag, 1e-12)  # (C, S_missing)
            for col, j in enumerate(missing):
                self._cache[keys[j]] = (
                    float(b.total[col]),
                    float(b.aerial[col]),
                    float(b.aquatic[col]),
                    rel[:, col].copy(),
                )
        return [self._cache[k] for k in keys]

    def energy(self, x) -> np.ndarray:
        """Return the total mission energy in J, shape (S,) for x of shape (6, S)."""
        return np.array([r[0] for r in self._lookup(x)])

    def objectives(self, x) -> np.ndarray:
        """(aerial energy, aquatic energy) in J, shape (2, S)."""
        rows = self._lookup(x)
        return np.array([[r[1] for r in rows], [r[2] for r in rows]])

    def thrust_margin(self, x) -> np.ndarray:
        """
        Relative thrust margin (T - D) / D per swimming speed, shape (C, S).

        >= 0 is feasible.
        """
        rows = self._lookup(x)
        return np.array([r[3] for r in rows]).T


ProgressFn = Callable[[int, float], None]


def optimize_design(
    mission: Mission,
    constants,
    *,
    bounds: DesignBounds | None = None,
    seed: int | None = 0,
    popsize: int = 15,
    maxiter: int = 300,
    tol: float = 1e-3,
    n_steps: int | None = None,
    progress: ProgressFn | None = None,
) -> OptimizationResult:
    """
    Minimise total mission energy with scipy's differential evolution.

    Parameters
    ----------
    mission
        loaded mission; its swimming phases (water, speed > 0) take the designed gait.
    constants
        :class:`wing_model.config.Defaults` (see ``mission_constants``).
    bounds
        search bounds (SI/rad); default :class:`DesignBounds`.
    seed
        random seed (same seed, same result).
    popsize
        population size multiplier (population = popsize x free variables).
    maxiter
        maximum number of generations.
    tol
        relative convergence tolerance on the population's energies.
    n_steps
        samples per wingbeat cycle (>= 64).
    progress
        called as ``progress(generation, best_energy_J)`` after each generation.

    Returns
    -------
        OptimizationResult; the thrust constraint is only enforced when the mission swims.

    """
    bounds = bounds or DesignBounds()
    limits = bounds.as_list()
    evaluator = MissionEvaluator(mission, constants, n_steps=n_steps)
    swims = any(p.is_swimming for p in mission.phases)
    constraints = ()
    if swims:
        constraints = (NonlinearConstraint(evaluator.thrust_margin, 0.0, np.inf),)
    generation = 0

    def callback(intermediate_result):
        nonlocal generation
        generation += 1
        if progress is not None:
            progress(generation, float(intermediate_result.fun))

    result = differential_evolution(
        evaluator.energy,
        limits,
        constraints=constraints,
        seed=seed,
        popsize=popsize,
        maxiter=maxiter,
        tol=tol,
        polish=False,
        vectorized=True,
        updating='deferred',
        init='sobol',
        callback=callback,
    )
    design = design_from_vector(result.x)
    energy = mission_energy(mission, design, constants=constants, n_steps=n_steps)
    check = evaluate_batch(
        mission, design_from_vector(result.x[:, None]), constants=constants, n_steps=n_steps
    )
    thrust = {f'{u:g}': float(check.thrust[k, 0]) for k, u in enumerate(check.swim_speeds)}
    drag = {f'{u:g}': float(check.drag[k, 0]) for k, u in enumerate(check.swim_speeds)}
    feasible = bool(np.all(check.thrust[:, 0] >= check.drag[:, 0] * (1.0 - 1e-9)))
    return OptimizationResult(
        mission=mission.name,
        design=design,
        energy=energy,
        thrust_N=thrust,
        drag_N=drag,
        feasible=feasible,
        generations=int(result.nit),
        evaluations=int(evaluator.designs_evaluated),
        converged=bool(result.success),
        message=str(result.message),
        hull_diameter=float(constants.vehicle.hull_diameter),
        extra={
            'seed': seed,
            'popsize': popsize,
            'power_mode': constants.model.power_mode,
            'bounds_si_rad': {
                name: list(lim) for name, lim in zip(VARIABLES, limits, strict=True)
            },
        },
    )
