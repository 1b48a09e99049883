"""Mission planner logic on simulated time, free of ROS (the node in ``nodes/mission_planner.py`` is a shell).

The planner drives the node graph chunk by chunk. Simulated time is cut into chunks of
``chunk_duration`` seconds (``samples_per_message / sample_rate`` of the kinematics generator); chunk
*k* covers ``[k dt, (k+1) dt)``. States::

    IDLE --start()--> RUNNING(phase i) --last chunk acknowledged--> COMPLETE
                          |
                          +--battery <= reserve / no acknowledgement for stale_timeout / abort()--> ABORTED

* Phases switch only at chunk boundaries: a phase of nominal duration ``T`` (a distance phase has
  ``T = distance / speed``) gets ``n = round(T / dt)`` chunks (at least one), i.e. it ends at the boundary
  nearest its exact end. The report gives the ACTUAL simulated duration ``n dt`` and distance ``n dt U``.
* Window: chunk *k* may be issued once chunk ``k - W`` is acknowledged by the power monitor
  (``W = max_chunks_in_flight``). A chunk whose gait differs from the previous chunk's waits until chunk
  ``k - 1`` is acknowledged, so the generator has produced every earlier chunk before its gait parameters
  change: the gait of every chunk is then fixed by the plan, independent of scheduling.
* Energy: each acknowledgement carries the power monitor's energy counter (J, cumulative since the first
  chunk). A phase's energy is the counter after its last chunk minus the counter after the previous
  phase's last chunk (0 before the first chunk); mean power = energy / actual duration.

Wall time enters only the stale-input check (``check_stale(now)``), passed in by the caller, so the
whole machine is testable with a fake clock.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import Protocol


class State(StrEnum):
    IDLE = "IDLE"
    RUNNING = "RUNNING"
    COMPLETE = "COMPLETE"
    ABORTED = "ABORTED"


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


@dataclass
class _Progress:
    issued: int = 0  # chunks issued so far (next index to issue)
    acked: int = 0  # chunks acknowledged in order (0..acked-1 all acknowledged)
    energy_after: dict[int, float] = field(default_factory=dict)  # chunk index -> counter (J)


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


class MissionStateMachine:
    """The planner: which chunk to issue next, phase switching, abort, the report.

    Args:
        phases: ordered mission phases (``Mission.phases``).
        chunk_duration: s per chunk (> 0).
        max_chunks_in_flight: W >= 1.
        battery_reserve: abort when the battery state of charge (0..1) is <= this (0 disables: empty
            battery, percentage 0, still aborts).
        stale_timeout: abort when RUNNING and no acknowledgement arrived for this many wall seconds
            (<= 0 or inf disables).
        safe_retraction: retraction (rad) of the safe hold gait commanded on abort.
        mission_name: shown in the report.
    """

    def __init__(self, phases: Sequence[PhaseLike], chunk_duration: float, *, max_chunks_in_flight: int = 1,
                 battery_reserve: float = 0.0, stale_timeout: float = math.inf, safe_retraction: float = 0.0,
                 mission_name: str = "mission"):
        if not phases:
            raise ValueError("a mission needs at least one phase")
        if not chunk_duration > 0.0:
            raise ValueError(f"chunk_duration must be > 0 s, got {chunk_duration}")
        if max_chunks_in_flight < 1:
            raise ValueError(f"max_chunks_in_flight must be >= 1, got {max_chunks_in_flight}")
        self.dt = float(chunk_duration)
        self.window = int(max_chunks_in_flight)
        self.battery_reserve = float(battery_reserve)
        self.stale_timeout = float(stale_timeout)
        self.safe_retraction = float(safe_retraction)
        self.mission_name = mission_name
        self.plan: list[PhasePlan] = []
        first = 0
        for phase in phases:
            n = chunks_for_phase(phase, self.dt)
            self.plan.append(PhasePlan(phase, first, n))
            first += n
        self.total_chunks = first
        self.state = State.IDLE
        self.abort_reason: str | None = None
        self._p = _Progress()
        self._last_ack_wall = 0.0  # wall time (s) of the last acknowledgement, or of start()
        self._last_gait: GaitCommand | None = None
        self._current_phase = 0  # phase of the latest issued chunk
        self.battery_percentage: float | None = None

    # ------------------------------------------------------------------ queries

    @property
    def total_duration(self) -> float:
        """Planned simulated duration (s), whole chunks."""
        return self.total_chunks * self.dt

    @property
    def acknowledged_chunks(self) -> int:
        return self._p.acked

    @property
    def issued_chunks(self) -> int:
        return self._p.issued

    @property
    def sim_time(self) -> float:
        """Simulated time done: end of the last acknowledged chunk (s)."""
        return self._p.acked * self.dt

    @property
    def progress(self) -> float:
        """Share of the mission done (0..1) in simulated time."""
        return self._p.acked / self.total_chunks

    @property
    def phase_index(self) -> int:
        """Index of the phase being run (of the latest issued chunk)."""
        return self._current_phase

    @property
    def phase(self) -> PhaseLike:
        return self.plan[self._current_phase].phase

    @property
    def finished(self) -> bool:
        return self.state in (State.COMPLETE, State.ABORTED)

    @property
    def safe_gait(self) -> GaitCommand:
        """The hold gait commanded on abort."""
        base = self._last_gait or GaitCommand.of(self.plan[0].phase.gait)
        return base.safe_hold(self.safe_retraction)

    def phase_of_chunk(self, index: int) -> int:
        """Index of the phase chunk ``index`` belongs to."""
        lo, hi = 0, len(self.plan) - 1
        while lo < hi:  # last phase whose first chunk <= index
            mid = (lo + hi + 1) // 2
            if self.plan[mid].first_chunk <= index:
                lo = mid
            else:
                hi = mid - 1
        return lo

    def chunk_index(self, stamp: float) -> int:
        """Chunk index of a chunk stamp t_k (s)."""
        return int(round(stamp / self.dt))

    # ------------------------------------------------------------------ transitions

    def start(self, now: float) -> list[Event]:
        """IDLE -> RUNNING at wall time ``now`` (s). Raises RuntimeError in any other state."""
        if self.state is not State.IDLE:
            raise RuntimeError(f"mission is {self.state.value}, it can only start when IDLE")
        self.state = State.RUNNING
        self._last_ack_wall = now
        first = self.plan[0].phase
        return [Event("started", 0.0, 0, first.name, f"mission {self.mission_name} started: phase {first.name}")]

    def abort(self, reason: str) -> list[Event]:
        """Any non-final state -> ABORTED with ``reason``. No effect (no event) once finished."""
        if self.finished:
            return []
        self.state = State.ABORTED
        self.abort_reason = reason
        return [Event("aborted", self.sim_time, self._current_phase, self.phase.name, f"mission aborted: {reason}")]

    def next_commands(self) -> tuple[list[ChunkCommand], list[Event]]:
        """Chunks that may be issued now (window and gait-change rule) and the phase events they start.

        Each returned chunk counts as issued: the caller must send them in order.
        """
        commands: list[ChunkCommand] = []
        events: list[Event] = []
        if self.state is not State.RUNNING:
            return commands, events
        p = self._p
        while p.issued < self.total_chunks and p.issued - p.acked < self.window:
            k = p.issued
            phase_index = self.phase_of_chunk(k)
            plan = self.plan[phase_index]
            gait = GaitCommand.of(plan.phase.gait)
            changed = gait != self._last_gait
            if changed and p.acked < k:
                break  # drain: the generator must have produced chunk k-1 before its gait changes
            local = k - plan.first_chunk
            distance = self._distance_before(phase_index) + local * self.dt * plan.phase.speed
            commands.append(ChunkCommand(k, k * self.dt, phase_index, plan.phase.name, plan.phase.medium,
                                         float(plan.phase.speed), distance, plan.phase.depth, gait, changed))
            if phase_index != self._current_phase:
                previous = self.plan[self._current_phase].phase.name
                events.append(Event("phase", k * self.dt, phase_index, plan.phase.name,
                                    f"phase {previous} -> {plan.phase.name} at t={k * self.dt:.3f} s"))
                self._current_phase = phase_index
            self._last_gait = gait
            p.issued += 1
        return commands, events

    def on_power(self, stamp: float, energy: float, now: float) -> list[Event]:
        """A power-monitor acknowledgement of the chunk stamped ``stamp`` (s), counter ``energy`` (J).

        Acknowledgements of chunks not issued, or repeated ones, are ignored. Returns the 'complete'
        event when the last chunk is acknowledged.
        """
        if self.state is not State.RUNNING:
            return []
        k = self.chunk_index(stamp)
        p = self._p
        if k < 0 or k >= p.issued or k in p.energy_after:
            return []
        p.energy_after[k] = float(energy)
        self._last_ack_wall = now
        while p.acked in p.energy_after:
            p.acked += 1
        if p.acked == self.total_chunks:
            self.state = State.COMPLETE
            last = self.plan[-1].phase
            return [Event("complete", self.sim_time, len(self.plan) - 1, last.name,
                          f"mission {self.mission_name} complete at t={self.sim_time:.3f} s")]
        return []

    def on_battery(self, percentage: float) -> list[Event]:
        """Battery state of charge (0..1). Aborts a RUNNING mission at or below the reserve."""
        self.battery_percentage = float(percentage)
        if self.state is State.RUNNING and percentage <= self.battery_reserve:
            return self.abort(f"battery exhausted: charge {100.0 * percentage:.1f} % <= reserve "
                              f"{100.0 * self.battery_reserve:.1f} % at t={self.sim_time:.3f} s")
        return []

    def check_stale(self, now: float) -> list[Event]:
        """Abort a RUNNING mission whose last acknowledgement is older than stale_timeout (wall s)."""
        if self.state is not State.RUNNING or not (0.0 < self.stale_timeout < math.inf):
            return []
        if now - self._last_ack_wall > self.stale_timeout:
            return self.abort(f"stale input: no power acknowledgement for {now - self._last_ack_wall:.1f} s "
                              f"(stale_timeout {self.stale_timeout:g} s) at t={self.sim_time:.3f} s")
        return []

    # ------------------------------------------------------------------ report

    def _distance_before(self, phase_index: int) -> float:
        return math.fsum(pl.n_chunks * self.dt * pl.phase.speed for pl in self.plan[:phase_index])

    def _counter_after(self, k: int) -> float:
        return 0.0 if k < 0 else self._p.energy_after[k]

    def report(self) -> dict:
        """The mission report: phases run so far (acknowledged chunks only) and totals.

        Shape shared with ``mission-energy --json``: ``total_energy_J`` and ``phases`` (name, medium,
        duration_s, distance_m, mean_power_W, energy_J), plus mission, state, aborted (reason or None),
        total_duration_s, total_distance_m, chunk_duration_s.
        """
        phases = []
        acked = self._p.acked
        for plan in self.plan:
            done = min(plan.n_chunks, acked - plan.first_chunk)
            if done <= 0:
                break
            energy = self._counter_after(plan.first_chunk + done - 1) - self._counter_after(plan.first_chunk - 1)
            duration = done * self.dt
            phases.append({
                "name": plan.phase.name,
                "medium": plan.phase.medium,
                "duration_s": duration,
                "distance_m": duration * float(plan.phase.speed),
                "mean_power_W": energy / duration,
                "energy_J": energy,
            })
        return {
            "mission": self.mission_name,
            "state": self.state.value,
            "aborted": self.abort_reason,
            "chunk_duration_s": self.dt,
            "total_duration_s": math.fsum(ph["duration_s"] for ph in phases),
            "total_distance_m": math.fsum(ph["distance_m"] for ph in phases),
            "total_energy_J": self._counter_after(acked - 1),
            "phases": phases,
        }
