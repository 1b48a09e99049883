"""Plain data of the mission planner: gaits as commanded, chunk commands, events, the phase plan. No ROS.

Split from :mod:`wing_model.mission.state_machine`, which re-exports every name here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Protocol


class GaitLike(Protocol):
    """A gait in SI: frequency Hz, angles rad (``wing_model.mission.model.Gait`` fits)."""

    frequency: float
    roll_amplitude: float
    pitch_amplitude: float
    phase: float
    retraction: float


class PhaseLike(Protocol):
    """A mission phase (``wing_model.mission.model.Phase`` fits): speed m/s, duration s, distance m."""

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
        return cls(float(gait.frequency), float(gait.roll_amplitude), float(gait.pitch_amplitude),
                   float(gait.phase), float(gait.retraction))

    def as_parameters(self) -> dict[str, float]:
        """The generator's parameter names and values (degrees at this edge)."""
        return {
            "frequency": self.frequency,
            "roll_amplitude_deg": math.degrees(self.roll_amplitude),
            "pitch_amplitude_deg": math.degrees(self.pitch_amplitude),
            "phase_deg": math.degrees(self.phase),
            "retraction_deg": math.degrees(self.retraction),
        }

    def safe_hold(self, retraction: float) -> GaitCommand:
        """Same frequency and phase, no flapping (roll and pitch amplitudes 0), given retraction (rad)."""
        return replace(self, roll_amplitude=0.0, pitch_amplitude=0.0, retraction=float(retraction))


@dataclass(frozen=True)
class ChunkCommand:
    """What the planner tells the graph for chunk ``index``.

    stamp: chunk start t_k (s). distance: along-track distance at t_k (m). speed: forward speed (m/s).
    depth: phase depth (m) or None. gait_changed: the gait differs from the previous chunk's (or this is
    the first chunk), so the generator's parameters must be set before this chunk's odometry is sent.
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
    """Chunks of a phase ending at the boundary nearest its exact end (at least one).

    Args:
        phase: with ``duration`` (s) > 0.
        chunk_duration: dt (s) > 0.

    Returns:
        round(duration / dt), ties to the later boundary, at least 1.
    """
    ratio = float(phase.duration) / float(chunk_duration)
    return max(1, int(math.floor(ratio + 0.5 + 1e-9)))
