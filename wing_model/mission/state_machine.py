# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Mission planner logic on simulated time, free of ROS.

(the node in ``nodes/mission_planner.py`` is a shell).

The planner drives the node graph chunk by chunk. Simulated time is cut into chunks of
``chunk_duration`` seconds (``samples_per_message / sample_rate`` of the kinematics generator);
chunk *k* covers ``[k dt, (k+1) dt)``. States::

    IDLE --start()--> RUNNING(phase i) --last chunk acknowledged--> COMPLETE
                          |
                          +--battery <= reserve / no acknowledgement for stale_timeout /
                          |  actuator diagnostics ERROR, STALE or silent for actuator_timeout /
                          |  abort() --> ABORTED

* Phases switch only at chunk boundaries: a phase of nominal duration ``T`` (a distance phase has
  ``T = distance / speed``) gets ``n = round(T / dt)`` chunks (at least one), i.e. it ends at the
  boundary nearest its exact end. The report gives the ACTUAL simulated duration ``n dt`` and
  distance ``n dt U``.
* Gait changes (the generator ramps amplitudes, phase offset and retraction over ``ramp_time`` from
  the chunk it is commanded on) are PLACED so the ramp does not distort the per-phase energy:
  :func:`ramp_placement` says, per phase boundary, whether the new gait is commanded ``lead``
  chunks (``ceil(ramp_time / dt)``) BEFORE the boundary (ramp at the end of the outgoing phase) or
  AT it; the medium and speed (odom) always change exactly at the boundary.
  :func:`gait_switch_chunks` turns that into the first chunk of each phase's gait.
* Window: chunk *k* may be issued once chunk ``k - W`` is acknowledged by the power monitor
  (``W = max_chunks_in_flight``). A chunk whose gait differs from the previous chunk's waits until
  chunk ``k - 1`` is acknowledged, so the generator has produced every earlier chunk before its
  gait parameters
  change: the gait of every chunk is then fixed by the plan, independent of scheduling.
* Energy: each acknowledgement carries the power monitor's energy counter (J, cumulative since the
  first chunk). A phase's energy is the counter after its last chunk minus the counter after the
  previous phase's last chunk (0 before the first chunk); mean power = energy / actual duration.

* Battery: a ``battery`` message belongs to the chunk whose last sample it is stamped with. A low
  battery aborts once that chunk is also acknowledged (``joint_power`` and ``battery`` travel on
  separate topics, in either order), so the report always includes the chunk that drained it.

Wall time enters only the stale-input checks (``check_stale(now)``), passed in by the caller, so
the whole machine is testable with a fake clock.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
import math

from wing_model.mission.commands import (  # noqa: F401  (re-exported)
    AT,
    BEFORE,
    ChunkCommand,
    chunks_for_phase,
    Event,
    gait_switch_chunks,
    GaitCommand,
    GaitLike,
    lead_chunks,
    PhaseLike,
    PhasePlan,
    ramp_placement,
)

#: diagnostic_msgs/DiagnosticStatus levels (the values of the ROS message constants).
LEVEL_ERROR, LEVEL_STALE = 2, 3


class State(StrEnum):
    IDLE = 'IDLE'
    RUNNING = 'RUNNING'
    COMPLETE = 'COMPLETE'
    ABORTED = 'ABORTED'


@dataclass
class _Progress:
    issued: int = 0  # chunks issued so far (next index to issue)
    acked: int = 0  # chunks acknowledged in order (0..acked-1 all acknowledged)
    energy_after: dict[int, float] = field(default_factory=dict)  # chunk index -> counter (J)


class MissionStateMachine:
    """
    The planner: which chunk to issue next, phase switching, abort, the report.

    Parameters
    ----------
    phases
        ordered mission phases (``Mission.phases``).
    chunk_duration
        s per chunk (> 0).
    max_chunks_in_flight
        W >= 1.
    battery_reserve
        abort when the battery state of charge (0..1) is <= this (0 disables:
        empty battery, percentage 0, still aborts).
    stale_timeout
        abort when RUNNING and no acknowledgement arrived for this many wall seconds
        (<= 0 or inf disables).
    safe_retraction
        retraction (rad) of the safe hold gait commanded on abort.
    mission_name
        shown in the report.
    actuator_timeout
        abort when RUNNING and an actuator that has reported diagnostics has been
        silent for this many wall seconds (<= 0 or inf disables).
    ramp_time
        the generator's gait ramp (s, >= 0); sets where gait changes are placed
        (:func:`gait_switch_chunks`). May be changed until :meth:`start`.

    """

    def __init__(
        self,
        phases: Sequence[PhaseLike],
        chunk_duration: float,
        *,
        max_chunks_in_flight: int = 1,
        battery_reserve: float = 0.0,
        stale_timeout: float = math.inf,
        safe_retraction: float = 0.0,
        mission_name: str = 'mission',
        actuator_timeout: float = math.inf,
        ramp_time: float = 0.0,
    ):
        if not phases:
            raise ValueError('a mission needs at least one phase')
        if not chunk_duration > 0.0:
            raise ValueError(f'chunk_duration must be > 0 s, got {chunk_duration}')
        if max_chunks_in_flight < 1:
            raise ValueError(f'max_chunks_in_flight must be >= 1, got {max_chunks_in_flight}')
        self.dt = float(chunk_duration)
        self.window = int(max_chunks_in_flight)
        self.battery_reserve = float(battery_reserve)
        self.stale_timeout = float(stale_timeout)
        self.safe_retraction = float(safe_retraction)
        self.mission_name = mission_name
        self.actuator_timeout = float(actuator_timeout)
        if not ramp_time >= 0.0:
            raise ValueError(f'ramp_time must be >= 0 s, got {ramp_time}')
        self.ramp_time = float(ramp_time)
        self._switches: list[int] = []  # gait_switch_chunks, fixed at start()
        self._actuators: dict[
            str, float
        ] = {}  # actuator status name -> wall time of its last report
        self._actuator_fault: str | None = None  # latest ERROR/STALE report, if any
        self._battery_low: tuple[int, float] | None = (
            None  # (chunk index, percentage) awaiting its ack
        )
        self.plan: list[PhasePlan] = []
        first = 0
        for phase in phases:
            n = chunks_for_phase(phase, self.dt)
            self.plan.append(PhasePlan(phase, first, n))
            first += n
        self.total_chunks = first
        self._firsts = [pl.first_chunk for pl in self.plan]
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
    def lead_chunks(self) -> int:
        """Chunks a BEFORE gait change precedes its phase boundary (:func:`lead_chunks`)."""
        return lead_chunks(self.ramp_time, self.dt)

    @property
    def acknowledged_chunks(self) -> int:
        return self._p.acked

    @property
    def issued_chunks(self) -> int:
        return self._p.issued

    @property
    def sim_time(self) -> float:
        """Return the simulated time done: the end of the last acknowledged chunk (s)."""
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
        """Return the hold gait commanded on abort."""
        base = self._last_gait or GaitCommand.of(self.plan[0].phase.gait)
        return base.safe_hold(self.safe_retraction)

    def phase_of_chunk(self, index: int) -> int:
        """Index of the phase chunk ``index`` belongs to (its medium, speed and energy)."""
        return max(0, bisect.bisect_right(self._firsts, index) - 1)

    def gait_phase_of_chunk(self, index: int) -> int:
        """
        Index of the phase whose gait chunk ``index`` is commanded with.

        (after :meth:`start`).
        """
        return max(0, bisect.bisect_right(self._switches or self._firsts, index) - 1)

    def chunk_index(self, stamp: float) -> int:
        """Chunk index of a chunk stamp t_k (s)."""
        return int(round(stamp / self.dt))

    # ------------------------------------------------------------------ transitions

    def start(self, now: float) -> list[Event]:
        """IDLE -> RUNNING at wall time ``now`` (s). Raises RuntimeError in any other state."""
        if self.state is not State.IDLE:
            raise RuntimeError(f'mission is {self.state.value}, it can only start when IDLE')
        self.state = State.RUNNING
        self._switches = gait_switch_chunks(self.plan, self.lead_chunks)
        self._last_ack_wall = now
        self._actuators = dict.fromkeys(self._actuators, now)  # silence counts from the start
        first = self.plan[0].phase
        events = [
            Event(
                'started',
                0.0,
                0,
                first.name,
                f'mission {self.mission_name} started: phase {first.name}',
            )
        ]
        if self._actuator_fault is not None:
            events += self.abort(self._actuator_fault)
        return events

    def abort(self, reason: str) -> list[Event]:
        """Any non-final state -> ABORTED with ``reason``. No effect (no event) once finished."""
        if self.finished:
            return []
        self.state = State.ABORTED
        self.abort_reason = reason
        return [
            Event(
                'aborted',
                self.sim_time,
                self._current_phase,
                self.phase.name,
                f'mission aborted: {reason}',
            )
        ]

    def next_commands(self) -> tuple[list[ChunkCommand], list[Event]]:
        """
        Chunks that may be issued now.

        (window and gait-change rule) and the phase events they start.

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
            gait = GaitCommand.of(self.plan[self.gait_phase_of_chunk(k)].phase.gait)
            changed = gait != self._last_gait
            if changed and p.acked < k:
                break  # drain: the generator must have produced chunk k-1 before its gait changes
            local = k - plan.first_chunk
            distance = self._distance_before(phase_index) + local * self.dt * plan.phase.speed
            commands.append(
                ChunkCommand(
                    k,
                    k * self.dt,
                    phase_index,
                    plan.phase.name,
                    plan.phase.medium,
                    float(plan.phase.speed),
                    distance,
                    plan.phase.depth,
                    gait,
                    changed,
                )
            )
            if phase_index != self._current_phase:
                previous = self.plan[self._current_phase].phase.name
                events.append(
                    Event(
                        'phase',
                        k * self.dt,
                        phase_index,
                        plan.phase.name,
                        f'phase {previous} -> {plan.phase.name} at t={k * self.dt:.3f} s',
                    )
                )
                self._current_phase = phase_index
            self._last_gait = gait
            p.issued += 1
        return commands, events

    def on_power(self, stamp: float, energy: float, now: float) -> list[Event]:
        """
        Take a power-monitor acknowledgement of chunk ``stamp`` (s), counter ``energy`` (J).

        Acknowledgements of chunks not issued, or repeated ones, are ignored. Returns the
        'complete' event when the last chunk is acknowledged.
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
        if self._battery_low is not None and self._battery_low[0] < p.acked:
            return self._abort_battery(self._battery_low[1])
        if p.acked == self.total_chunks:
            self.state = State.COMPLETE
            last = self.plan[-1].phase
            return [
                Event(
                    'complete',
                    self.sim_time,
                    len(self.plan) - 1,
                    last.name,
                    f'mission {self.mission_name} complete at t={self.sim_time:.3f} s',
                )
            ]
        return []

    def on_battery(self, percentage: float, stamp: float | None = None) -> list[Event]:
        """
        Battery state of charge (0..1) after the chunk whose last sample is at ``stamp`` (s).

        At or below the reserve a RUNNING mission aborts: at once when ``stamp`` is None or that
        chunk is already acknowledged, else as soon as it is (see :meth:`on_power`).
        """
        self.battery_percentage = float(percentage)
        if self.state is not State.RUNNING or percentage > self.battery_reserve:
            return []
        if stamp is not None:
            k = int(math.floor(stamp / self.dt + 1e-9))
            if k >= self._p.acked:
                if self._battery_low is None or k < self._battery_low[0]:
                    self._battery_low = (k, float(percentage))
                return []
        return self._abort_battery(percentage)

    def _abort_battery(self, percentage: float) -> list[Event]:
        return self.abort(
            f'battery exhausted: charge {100.0 * percentage:.1f} % <= reserve '
            f'{100.0 * self.battery_reserve:.1f} % at t={self.sim_time:.3f} s'
        )

    def on_actuator_status(self, name: str, level: int, message: str, now: float) -> list[Event]:
        """
        Return a driver's /diagnostics status.

        (``level`` as diagnostic_msgs: 2 ERROR, 3 STALE) at wall ``now``.

        ERROR or STALE aborts a RUNNING mission (and, reported before the start, aborts it at
        start).
        """
        self._actuators[name] = now
        if level >= LEVEL_ERROR:
            kind = 'STALE' if level >= LEVEL_STALE else 'ERROR'
            self._actuator_fault = (
                f'actuator {name} reports {kind}: {message} at t={self.sim_time:.3f} s'
            )
            if self.state is State.RUNNING:
                return self.abort(self._actuator_fault)
        else:
            self._actuator_fault = None
        return []

    def check_stale(self, now: float) -> list[Event]:
        """
        Abort a RUNNING mission whose last acknowledgement is older than stale_timeout.

        Or whose actuator's last diagnostics are older than actuator_timeout (wall s).
        """
        if self.state is not State.RUNNING:
            return []
        if 0.0 < self.stale_timeout < math.inf and now - self._last_ack_wall > self.stale_timeout:
            return self.abort(
                f'stale input: no power acknowledgement for {now - self._last_ack_wall:.1f} s '
                f'(stale_timeout {self.stale_timeout:g} s) at t={self.sim_time:.3f} s'
            )
        if 0.0 < self.actuator_timeout < math.inf:
            for name, last in self._actuators.items():
                if now - last > self.actuator_timeout:
                    return self.abort(
                        f'actuator {name} stale: no diagnostics for {now - last:.1f} s '
                        f'(actuator_timeout {self.actuator_timeout:g} s) at '
                        f't={self.sim_time:.3f} s'
                    )
        return []

    # ------------------------------------------------------------------ report

    def _distance_before(self, phase_index: int) -> float:
        return math.fsum(pl.n_chunks * self.dt * pl.phase.speed for pl in self.plan[:phase_index])

    def _counter_after(self, k: int) -> float:
        return 0.0 if k < 0 else self._p.energy_after[k]

    def report(self) -> dict:
        """
        Return the mission report: phases run so far (acknowledged chunks only) and totals.

        Shape shared with ``mission-energy --json``: ``total_energy_J`` and ``phases`` (name,
        medium, duration_s, distance_m, mean_power_W, energy_J), plus mission, state, aborted
        (reason or None), total_duration_s, total_distance_m, chunk_duration_s.
        """
        phases = []
        acked = self._p.acked
        for plan in self.plan:
            done = min(plan.n_chunks, acked - plan.first_chunk)
            if done <= 0:
                break
            energy = self._counter_after(plan.first_chunk + done - 1) - self._counter_after(
                plan.first_chunk - 1
            )
            duration = done * self.dt
            phases.append(
                {
                    'name': plan.phase.name,
                    'medium': plan.phase.medium,
                    'duration_s': duration,
                    'distance_m': duration * float(plan.phase.speed),
                    'mean_power_W': energy / duration,
                    'energy_J': energy,
                }
            )
        return {
            'mission': self.mission_name,
            'state': self.state.value,
            'aborted': self.abort_reason,
            'chunk_duration_s': self.dt,
            'total_duration_s': math.fsum(ph['duration_s'] for ph in phases),
            'total_distance_m': math.fsum(ph['distance_m'] for ph in phases),
            'total_energy_J': self._counter_after(acked - 1),
            'phases': phases,
        }
