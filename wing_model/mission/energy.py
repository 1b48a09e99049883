# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Offline mission energy through the physics layer alone (no ROS).

Air phases: aerial power (paper eq 26) at the phase speed; water phases: mean actuator power of the
blade-element wing model (both wings) at the phase gait and speed. Phase energy = mean power x
duration. Everything is vectorised over a batch of designs so that the optimiser evaluates a whole
population with one ``cycle_performance`` call (identical water conditions, such as the repeated
dives of a foraging bout, are evaluated once).

Geometry convention (docs/missions.md): full aerial span b = 2 semi_span + hull_diameter and wing
area S = b chord (Pennycuick's wing area includes the body strip between the wing roots), exactly
as ``wing-model aerial --span b --chord c``: one code path,
:func:`wing_model.physics.aerial.aerial_power`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
import math

import numpy as np
from wing_model.mission.model import Mission, Phase
from wing_model.physics.aerial import aerial_power, AerialPower, frontal_area, wingspan

MIN_STEPS = 64  # time samples per wingbeat cycle for mission energy (n_steps >= 64)


@dataclass(frozen=True)
class Design:
    """
    Wing design and aquatic gait, SI/rad. Fields broadcast to one batch shape ``(B,)`` (or scalar).

    semi_span [m], chord [m], retraction [rad], roll_amplitude [rad], pitch_amplitude [rad],
    frequency [Hz]. The gait replaces the gait of the mission's swimming phases.
    """

    semi_span: np.ndarray | float
    chord: np.ndarray | float
    retraction: np.ndarray | float
    roll_amplitude: np.ndarray | float
    pitch_amplitude: np.ndarray | float
    frequency: np.ndarray | float

    def span(self, hull_diameter: float):
        """Tip-to-tip span b = 2 semi_span + hull_diameter [m]."""
        return 2.0 * np.asarray(self.semi_span, dtype=float) + hull_diameter

    def as_report(self, hull_diameter: float) -> dict:
        """Contract keys of ``optimize --json`` (degrees at the edge). Scalar designs only."""
        return {
            'span_m': float(self.span(hull_diameter)),
            'semi_span_m': float(self.semi_span),
            'chord_m': float(self.chord),
            'retraction_deg': math.degrees(float(self.retraction)),
            'roll_amplitude_deg': math.degrees(float(self.roll_amplitude)),
            'pitch_amplitude_deg': math.degrees(float(self.pitch_amplitude)),
            'frequency_hz': float(self.frequency),
        }


@dataclass(frozen=True)
class PhaseEnergy:
    """Energy of one phase (contract keys of ``mission-energy --json``)."""

    name: str
    medium: str
    duration_s: float
    distance_m: float
    mean_power_W: float
    energy_J: float

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class MissionEnergy:
    """
    Total and per-phase energy of one design.

    ``thrust_margin_N`` = thrust - body drag per swim speed.
    """

    mission: str
    total_energy_J: float
    phases: tuple[PhaseEnergy, ...]
    thrust_margin_N: dict

    def as_dict(self) -> dict:
        return {
            'mission': self.mission,
            'total_energy_J': self.total_energy_J,
            'phases': [p.as_dict() for p in self.phases],
        }


@dataclass(frozen=True)
class BatchEnergy:
    """
    Energies of a batch of B designs.

    Arrays: ``phase_power``/``phase_energy`` (P, B) in W / J, ``total``, ``aerial``, ``aquatic``
    (B,) in J; ``thrust``/``drag`` (C, B) in N, one row per distinct swimming speed in
    ``swim_speeds`` (m/s).
    """

    phase_power: np.ndarray
    phase_energy: np.ndarray
    total: np.ndarray
    aerial: np.ndarray
    aquatic: np.ndarray
    swim_speeds: tuple[float, ...]
    thrust: np.ndarray
    drag: np.ndarray


def mission_constants(mission: Mission, defaults=None):
    """
    Return the constants for ``mission``: package defaults with the mission's overrides.

    Parameters
    ----------
    mission
        a loaded mission (its ``vehicle`` mapping overrides vehicle/model keys).
    defaults
        a :class:`wing_model.config.Defaults`; ``None`` reads ``config/guillemot.yaml``.

    """
    if defaults is None:
        from wing_model.config import guillemot_defaults

        defaults = guillemot_defaults()
    over = dict(mission.vehicle)
    vehicle_fields = {f.name for f in dataclasses.fields(defaults.vehicle)}
    vehicle = dataclasses.replace(
        defaults.vehicle, **{k: v for k, v in over.items() if k in vehicle_fields}
    )
    model = dataclasses.replace(
        defaults.model, **{k: v for k, v in over.items() if k not in vehicle_fields}
    )
    return dataclasses.replace(defaults, vehicle=vehicle, model=model)


def default_design(constants, mission: Mission | None = None) -> Design:
    """
    Return the vehicle's own geometry with the aquatic gait of the first swimming phase.

    (or gait_water).
    """
    gait = constants.gait_water
    if mission is not None:
        swim = [p for p in mission.phases if p.is_swimming]
        if swim:
            gait = swim[0].gait
    return Design(
        constants.vehicle.semi_span,
        constants.vehicle.chord,
        gait.retraction,
        gait.roll_amplitude,
        gait.pitch_amplitude,
        gait.frequency,
    )


def aerial_phase_power(speed, semi_span, chord, constants) -> AerialPower:
    """
    Eq 26 power [W] at airspeed ``speed`` [m/s] for wings of ``semi_span``, ``chord`` [m].

    (any shape).

    Uses b = 2 semi_span + hull_diameter and S = b chord (see module docstring), and the profile
    power convention ``constants.model.profile_power`` ("paper" or "pennycuick", docs/model.md
    §12).
    """
    v, m, e = constants.vehicle, constants.model, constants.environment
    return vehicle_aerial_power(
        speed,
        semi_span,
        chord,
        mass=v.mass,
        hull_diameter=v.hull_diameter,
        k_induced=m.k_induced,
        cd_profile=m.cd_profile,
        cd_body=m.cd_body,
        rho_air=e.rho_air,
        g=e.g,
        profile_power=m.profile_power,
    )


#: The keyword arguments of :func:`vehicle_aerial_power` besides speed and wing geometry.
AERIAL_POWER_INPUTS = (
    'mass',
    'hull_diameter',
    'k_induced',
    'cd_profile',
    'cd_body',
    'rho_air',
    'g',
    'profile_power',
)


def vehicle_aerial_power(
    speed,
    semi_span,
    chord,
    *,
    mass,
    hull_diameter,
    k_induced,
    cd_profile,
    cd_body,
    rho_air,
    g,
    profile_power,
) -> AerialPower:
    """
    :func:`aerial_phase_power` from plain values (the power monitor's parameters).

    Kg, m, SI, and the profile power convention ("paper" or "pennycuick").
    """
    return aerial_power(
        speed,
        mass,
        wingspan(semi_span, hull_diameter),
        chord,
        hull_diameter,
        k_induced=k_induced,
        cd_profile=cd_profile,
        cd_body=cd_body,
        rho_air=rho_air,
        g=g,
        profile_power=profile_power,
    )


def swim_drag(speed, constants):
    """
    Body drag in water D = 1/2 rho_w U^2 S_b C_Db [N] at ``speed`` [m/s].

    (S_b from the hull diameter).
    """
    u = np.asarray(speed, dtype=float)
    return (
        0.5
        * constants.environment.rho_water
        * u**2
        * frontal_area(constants.vehicle.hull_diameter)
        * constants.model.cd_body
    )


def _water_condition(phase: Phase, use_design: bool):
    """
    Hashable key of a water phase's flow condition.

    Identical keys share one physics evaluation.
    """
    if use_design and phase.is_swimming:
        return ('design', phase.speed, phase.gait.phase)
    g = phase.gait
    return (
        'fixed',
        phase.speed,
        g.phase,
        g.frequency,
        g.roll_amplitude,
        g.pitch_amplitude,
        g.retraction,
    )


def evaluate_batch(
    mission: Mission,
    design: Design | None = None,
    *,
    constants,
    n_steps: int | None = None,
    _cycle=None,
) -> BatchEnergy:
    """
    Per-phase power and energy for a batch of designs (one physics call for all water conditions).

    Parameters
    ----------
    mission
        loaded mission.
    design
        batch of designs (fields broadcast to ``(B,)``); ``None`` = the vehicle as
        configured with each phase's own gait.
    constants
        :class:`wing_model.config.Defaults` (see :func:`mission_constants`).
    n_steps
        time samples per cycle (default: the model's ``n_steps``, at least 64).
    _cycle
        replacement for ``cycle_performance`` (tests count calls through it).

    """
    if _cycle is None:
        from wing_model.physics import cycle_performance as _cycle
    use_design = design is not None
    if design is None:
        design = default_design(constants)
    fields = np.broadcast_arrays(
        *(
            np.atleast_1d(np.asarray(getattr(design, f.name), dtype=float))
            for f in dataclasses.fields(Design)
        )
    )
    s, c, beta, phi0, theta0, freq = fields
    n_batch = s.shape[0]
    steps = max(MIN_STEPS, int(n_steps or constants.model.n_steps))

    phases = mission.phases
    power = np.zeros((len(phases), n_batch))
    conditions: dict[tuple, list[int]] = {}
    for i, phase in enumerate(phases):
        if phase.medium == 'air':
            power[i] = aerial_phase_power(phase.speed, s, c, constants).total
        elif not (phase.gait.is_still and not (use_design and phase.is_swimming)):
            conditions.setdefault(_water_condition(phase, use_design), []).append(i)

    swim_speeds = sorted({p.speed for p in phases if p.is_swimming})
    keys = list(conditions)
    # Make sure every swimming speed has a designed-gait condition so the thrust constraint is
    # known.
    thrust_rows: dict[float, int] = {}
    for k, key in enumerate(keys):
        if phases[conditions[key][0]].is_swimming:
            thrust_rows.setdefault(key[1], k)
    cond_thrust = np.zeros((0, n_batch))
    if keys:
        rows = []
        for key in keys:
            phase = phases[conditions[key][0]]
            g = phase.gait
            if key[0] == 'design':
                rows.append((s, c, beta, phi0, theta0, phase.gait.phase, freq, phase.speed))
            else:
                one = np.ones(n_batch)
                rows.append(
                    (
                        s,
                        c,
                        g.retraction * one,
                        g.roll_amplitude * one,
                        g.pitch_amplitude * one,
                        g.phase,
                        g.frequency * one,
                        phase.speed,
                    )
                )
        # cycle_performance argument order: semi_span, chord, retraction, roll, pitch, phase,
        # frequency, speed
        cat = [np.concatenate([np.broadcast_to(r[j], (n_batch,)) for r in rows]) for j in range(8)]
        m, e, v = constants.model, constants.environment, constants.vehicle
        perf = _cycle(
            cat[0],
            cat[1],
            cat[2],
            cat[3],
            cat[4],
            cat[5],
            cat[6],
            cat[7],
            fluid_density=e.rho_water,
            cl_max=m.cl_max,
            cd_max=m.cd_max,
            wing_thickness=v.wing_thickness,
            wing_density=v.wing_density,
            n_steps=steps,
            n_elements=m.n_elements,
            power_mode=m.power_mode,
            retraction_model=m.retraction_model,
            hydro_model=m.hydro_model,
        )
        cond_power = np.asarray(perf.power, dtype=float).reshape(len(keys), n_batch)
        cond_thrust = np.asarray(perf.thrust, dtype=float).reshape(len(keys), n_batch)
        for k, key in enumerate(keys):
            power[conditions[key]] = cond_power[k]
    # A swimming phase whose (fixed) gait is still produces no thrust.
    thrust = np.array(
        [
            cond_thrust[thrust_rows[u]] if u in thrust_rows else np.zeros(n_batch)
            for u in swim_speeds
        ]
    ).reshape(len(swim_speeds), n_batch)
    drag = np.array([np.full(n_batch, swim_drag(u, constants)) for u in swim_speeds]).reshape(
        thrust.shape
    )

    durations = np.array([p.duration for p in phases])
    energy = power * durations[:, None]
    is_air = np.array([p.medium == 'air' for p in phases])
    return BatchEnergy(
        phase_power=power,
        phase_energy=energy,
        total=energy.sum(axis=0),
        aerial=energy[is_air].sum(axis=0),
        aquatic=energy[~is_air].sum(axis=0),
        swim_speeds=tuple(swim_speeds),
        thrust=thrust,
        drag=drag,
    )


def mission_energy(
    mission: Mission, design: Design | None = None, *, constants, n_steps: int | None = None
) -> MissionEnergy:
    """
    Total and per-phase energy of one design (``None`` = the vehicle as configured).

    Parameters
    ----------
    mission
        loaded mission.
    design
        scalar :class:`Design`; its gait replaces the gait of swimming phases.
    constants
        :class:`wing_model.config.Defaults` (see :func:`mission_constants`).
    n_steps
        samples per wingbeat cycle (>= 64).

    Returns
    -------
        MissionEnergy with the contract keys (J, W, s, m).

    """
    batch = evaluate_batch(mission, design, constants=constants, n_steps=n_steps)
    phases = tuple(
        PhaseEnergy(
            name=p.name,
            medium=p.medium,
            duration_s=float(p.duration),
            distance_m=float(p.distance),
            mean_power_W=float(batch.phase_power[i, 0]),
            energy_J=float(batch.phase_energy[i, 0]),
        )
        for i, p in enumerate(mission.phases)
    )
    margin = {
        f'{u:g}': float(batch.thrust[k, 0] - batch.drag[k, 0])
        for k, u in enumerate(batch.swim_speeds)
    }
    return MissionEnergy(
        mission=mission.name,
        total_energy_J=float(math.fsum(p.energy_J for p in phases)),
        phases=phases,
        thrust_margin_N=margin,
    )
