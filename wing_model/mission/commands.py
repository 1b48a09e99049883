# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Plain data of the mission planner.

Gaits as commanded, chunk commands, events, the phase plan, and the pure planning rules (chunks per
phase, where gait ramps go). No ROS.

Split from :mod:`wing_model.mission.state_machine`, which re-exports every name here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
import math
from typing import Protocol


class GaitLike(Protocol):
    """A gait in SI: frequency Hz, angles rad (``wing_model.mission.model.Gait`` fits)."""

    frequency: float
    roll_amplitude: float
    pitch_amplitude: float
    phase: float
    retraction: float


class PhaseLike(Protocol):
    """
    A mission phase (``wing_model.mission.model.Phase`` fits).

    Speed m/s, duration s, distance m.
    """

    name: str
    medium: str
    speed: float
    duration: float
    distance: float
    gait: GaitLike
    depth: float | None


@dataclass(frozen=True)
class GaitCommand:
    """Gait parameters as the kinematics generator takes them: Hz and radians."""

    frequency: float
    roll_amplitude: float
    pitch_amplitude: float
    phase: float
    retraction: float

    @classmethod
    def of(cls, gait: GaitLike) -> GaitCommand:
        return cls(
            float(gait.frequency),
            float(gait.roll_amplitude),
            float(gait.pitch_amplitude),
            float(gait.phase),
            float(gait.retraction),
        )

    def as_parameters(self) -> dict[str, float]:
        """Return the generator's parameter names and values (degrees at this edge)."""
        return {
            'frequency': self.frequency,
            'roll_amplitude_deg': math.degrees(self.roll_amplitude),
            'pitch_amplitude_deg': math.degrees(self.pitch_amplitude),
            'phase_deg': math.degrees(self.phase),
            'retraction_deg': math.degrees(self.retraction),
        }

    def safe_hold(self, retraction: float) -> GaitCommand:
        """
        Return this gait without flapping (roll and pitch amplitudes 0) at ``retraction`` (rad).

        Frequency and phase stay the same.
        """
        return replace(self, roll_amplitude=0.0, pitch_amplitude=0.0, retraction=float(retraction))


@dataclass(frozen=True)
class ChunkCommand:
    """
    What the planner tells the graph for chunk ``index``.

    stamp: chunk start t_k (s). distance: along-track distance at t_k (m). speed: forward speed
    (m/s). depth: phase depth (m) or None. gait_changed: the gait differs from the previous chunk's
    (or this is the first chunk), so the generator's parameters must be set before this chunk's
    odometry is sent.
    """

    index: int
    stamp: float
    phase_index: int
    phase_name: str
    medium: str
    speed: float
    distance: float
    depth: float | None
    gait: GaitCommand
    gait_changed: bool


@dataclass(frozen=True)
class Event:
    """A mission event: kind is 'started', 'phase', 'complete' or 'aborted'. sim_time in s."""

    kind: str
    sim_time: float
    phase_index: int
    phase_name: str
    text: str


@dataclass
class PhasePlan:
    """One phase as run: chunks [first_chunk, first_chunk + n_chunks)."""

    phase: PhaseLike
    first_chunk: int
    n_chunks: int


def chunks_for_phase(phase: PhaseLike, chunk_duration: float) -> int:
    """
    Chunks of a phase ending at the boundary nearest its exact end (at least one).

    Parameters
    ----------
    phase
        with ``duration`` (s) > 0.
    chunk_duration
        dt (s) > 0.

    Returns
    -------
        round(duration / dt), ties to the later boundary, at least 1.

    """
    ratio = float(phase.duration) / float(chunk_duration)
    return max(1, int(math.floor(ratio + 0.5 + 1e-9)))


#: :func:`ramp_placement` results: command the incoming gait before the phase boundary, or at it.
BEFORE, AT = 'before', 'at'


def _still(gait: GaitLike) -> bool:
    """Tell whether the wing does not flap: zero frequency or zero roll and pitch amplitude."""
    return gait.frequency == 0.0 or (gait.roll_amplitude == 0.0 and gait.pitch_amplitude == 0.0)


def ramp_placement(previous: PhaseLike, following: PhaseLike) -> str:
    """
    Where the gait ramp between two consecutive phases goes.

    :data:`BEFORE` or :data:`AT` the boundary.

    The ramp goes where it does not change the per-phase energy of the offline model:

    * an air side takes it (air energy is the eq-26 aerial model, independent of the gait):
      air -> water BEFORE the boundary, water -> air AT it (ramp at the start of the air phase);
    * else a still side (zero roll and pitch amplitude, or 0 Hz) gives it to the moving side:
      moving -> still BEFORE, still -> moving AT;
    * else (both moving, both still, air -> air) AT the boundary: the ramp is in the incoming
      phase.

    Parameters
    ----------
    previous, following
        the phases before and after the boundary (``medium``, ``gait``).

    """
    if previous.medium == 'air' or following.medium == 'air':
        return BEFORE if previous.medium == 'air' and following.medium != 'air' else AT
    if _still(following.gait) and not _still(previous.gait):
        return BEFORE
    return AT


def lead_chunks(ramp_time: float, chunk_duration: float) -> int:
    """
    Chunks a BEFORE gait change precedes its boundary: ``ceil(ramp_time / dt)`` (0 without ramps).

    Parameters
    ----------
    ramp_time
        generator ramp duration (s, >= 0).
    chunk_duration
        dt (s, > 0).

    """
    return max(0, math.ceil(float(ramp_time) / float(chunk_duration) - 1e-9))


def gait_switch_chunks(plan: Sequence[PhasePlan], lead: int) -> list[int]:
    """
    First chunk commanded with each phase's gait (non-decreasing; phase 0 from chunk 0).

    A boundary whose :func:`ramp_placement` is BEFORE moves the switch ``lead`` chunks earlier, but
    never before the start of the outgoing phase nor before the previous switch (a phase shorter
    than the lead may then never have its own gait commanded: it is an air or moving phase, whose
    offline energy does not depend on it or which is dominated by the ramp anyway).

    Parameters
    ----------
    plan
        the phases as run (``first_chunk``, ``phase``).
    lead
        chunks, >= 0.

    """
    switches = [0]
    for i in range(1, len(plan)):
        boundary = plan[i].first_chunk
        same = GaitCommand.of(plan[i].phase.gait) == GaitCommand.of(plan[i - 1].phase.gait)
        if not same and ramp_placement(plan[i - 1].phase, plan[i].phase) == BEFORE:
            boundary -= lead
        switches.append(max(boundary, plan[i - 1].first_chunk, switches[-1]))
    return switches
