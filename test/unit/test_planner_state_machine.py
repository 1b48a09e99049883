# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Mission planner state machine on simulated time with a fake wall clock (no ROS)."""

from __future__ import annotations

import math

import pytest
from wing_model.mission.model import Gait, Phase
from wing_model.mission.state_machine import (
    AT,
    BEFORE,
    chunks_for_phase,
    gait_switch_chunks,
    lead_chunks,
    MissionStateMachine,
    PhasePlan,
    ramp_placement,
    State,
)

AIR = Gait(9.0, math.radians(31.0), math.radians(10.0), math.radians(90.0), 0.0)
WATER = Gait(2.5, math.radians(10.7), math.radians(23.6), math.radians(90.0), math.radians(20.0))
REST = Gait(2.5, 0.0, 0.0, math.radians(90.0), 0.0)
DT = 0.1


def phase(name, medium, speed, duration, gait, depth=None):
    return Phase(
        name=name,
        medium=medium,
        speed=speed,
        duration=duration,
        distance=speed * duration,
        gait=gait,
        depth=depth,
    )


def mission():
    # chunk counts at dt = 0.1 s: 0.30 -> 3, 0.24 -> 2 (nearest boundary 0.2), 0.46 -> 5, 0.10 -> 1
    return [
        phase('cruise', 'air', 19.1, 0.30, AIR),
        phase('plunge', 'water', 5.0, 0.24, WATER),
        phase('dive', 'water', 1.5, 0.46, WATER, depth=40.0),
        phase('rest', 'water', 0.0, 0.10, REST),
    ]


POWER = {'cruise': 60.0, 'plunge': 8.0, 'dive': 5.0, 'rest': 0.0}  # W per phase, made up


def run_lockstep(sm: MissionStateMachine, clock: list[float], stop_after: int | None = None):
    """Issue and acknowledge chunks like the graph would; energy counter = sum of POWER * dt."""
    energy = 0.0
    issued, events = [], []
    events += sm.start(clock[0])
    while not sm.finished:
        commands, evs = sm.next_commands()
        events += evs
        assert commands, 'a RUNNING machine with nothing in flight must issue a chunk'
        for cmd in commands:
            issued.append(cmd)
            energy += POWER[cmd.phase_name] * DT
            clock[0] += 0.01
            events += sm.on_power(cmd.stamp, energy, clock[0])
            if stop_after is not None and len(issued) == stop_after:
                return issued, events
    return issued, events


def test_phase_ends_at_nearest_chunk_boundary():
    assert chunks_for_phase(phase('a', 'air', 10.0, 1.04, AIR), DT) == 10
    assert chunks_for_phase(phase('a', 'air', 10.0, 1.06, AIR), DT) == 11
    assert chunks_for_phase(phase('a', 'air', 10.0, 1.05, AIR), DT) == 11  # tie -> later boundary
    assert chunks_for_phase(phase('a', 'air', 10.0, 0.01, AIR), DT) == 1  # never zero chunks
    # distance phase: 100 m at 19.1 m/s = 5.2356 s -> 52 chunks
    p = Phase('d', 'air', 19.1, 100.0 / 19.1, 100.0, AIR)
    assert chunks_for_phase(p, DT) == 52


def test_transitions_stamps_and_report_on_simulated_time():
    sm = MissionStateMachine(mission(), DT, mission_name='test')
    assert sm.state is State.IDLE
    assert sm.next_commands() == ([], [])  # nothing before start
    issued, events = run_lockstep(sm, [100.0])
    assert sm.state is State.COMPLETE
    assert [c.phase_name for c in issued] == ['cruise'] * 3 + ['plunge'] * 2 + ['dive'] * 5 + [
        'rest'
    ]
    assert [c.index for c in issued] == list(range(11))
    assert [c.stamp for c in issued] == pytest.approx([0.1 * k for k in range(11)])
    # gait is (re)commanded on the first chunk and where it changes: plunge->dive keeps the same
    # gait
    assert [c.index for c in issued if c.gait_changed] == [0, 3, 10]
    # distance along track at each chunk start
    assert issued[3].distance == pytest.approx(3 * 0.1 * 19.1)
    assert issued[5].distance == pytest.approx(3 * 0.1 * 19.1 + 2 * 0.1 * 5.0)
    assert issued[5].depth == 40.0
    kinds = [(e.kind, e.phase_name, round(e.sim_time, 9)) for e in events]
    assert kinds == [
        ('started', 'cruise', 0.0),
        ('phase', 'plunge', 0.3),
        ('phase', 'dive', 0.5),
        ('phase', 'rest', 1.0),
        ('complete', 'rest', 1.1),
    ]
    report = sm.report()
    assert report['state'] == 'COMPLETE' and report['aborted'] is None
    rows = {p['name']: p for p in report['phases']}
    assert list(rows) == ['cruise', 'plunge', 'dive', 'rest']
    assert rows['plunge']['duration_s'] == pytest.approx(0.2)  # actual, not the nominal 0.24 s
    assert rows['dive']['distance_m'] == pytest.approx(0.5 * 1.5)
    assert rows['cruise']['energy_J'] == pytest.approx(60.0 * 0.3)
    assert rows['cruise']['mean_power_W'] == pytest.approx(60.0)
    assert rows['dive']['energy_J'] == pytest.approx(5.0 * 0.5)
    assert rows['rest']['energy_J'] == pytest.approx(0.0, abs=1e-12)
    assert report['total_energy_J'] == pytest.approx(18.0 + 1.6 + 2.5)
    assert report['total_duration_s'] == pytest.approx(1.1)
    assert sm.progress == 1.0


def test_window_limits_chunks_in_flight_and_drains_before_gait_change():
    sm = MissionStateMachine(mission(), DT, max_chunks_in_flight=2)
    sm.start(0.0)
    commands, _ = sm.next_commands()
    assert [c.index for c in commands] == [0, 1]  # W = 2 in flight
    assert sm.next_commands() == ([], [])
    sm.on_power(0.0, 6.0, 0.1)
    assert [c.index for c in sm.next_commands()[0]] == [2]
    sm.on_power(0.1, 12.0, 0.2)
    # chunk 3 changes the gait: it waits until chunk 2 is acknowledged although the window has room
    assert sm.next_commands() == ([], [])
    sm.on_power(0.2, 18.0, 0.3)
    commands, events = sm.next_commands()
    assert [c.index for c in commands] == [3, 4] and commands[0].gait_changed
    assert [e.phase_name for e in events] == ['plunge']


def test_out_of_order_and_duplicate_acknowledgements():
    sm = MissionStateMachine(mission(), DT, max_chunks_in_flight=3)
    sm.start(0.0)
    sm.next_commands()
    sm.on_power(0.1, 12.0, 0.1)  # chunk 1 before chunk 0
    assert sm.acknowledged_chunks == 0
    sm.on_power(0.0, 6.0, 0.2)
    assert sm.acknowledged_chunks == 2
    sm.on_power(0.0, 99.0, 0.3)  # repeat: ignored
    sm.on_power(0.9, 99.0, 0.3)  # not issued: ignored
    assert sm.acknowledged_chunks == 2 and sm.sim_time == pytest.approx(0.2)


def test_abort_on_battery_exhaustion_keeps_phases_so_far():
    sm = MissionStateMachine(
        mission(), DT, battery_reserve=0.05, safe_retraction=math.radians(45.0)
    )
    issued, _ = run_lockstep(sm, [0.0], stop_after=4)  # 3 cruise chunks + 1 plunge chunk done
    assert sm.on_battery(0.20) == [] and sm.state is State.RUNNING
    events = sm.on_battery(0.05)
    assert sm.state is State.ABORTED
    assert [e.kind for e in events] == ['aborted']
    assert 'battery' in sm.abort_reason and '5.0 %' in sm.abort_reason
    assert sm.next_commands() == ([], [])  # nothing more is issued
    hold = sm.safe_gait
    assert (hold.roll_amplitude, hold.pitch_amplitude) == (0.0, 0.0)
    assert hold.retraction == pytest.approx(math.radians(45.0))
    assert hold.as_parameters()['retraction_deg'] == pytest.approx(45.0)
    report = sm.report()
    assert report['state'] == 'ABORTED' and report['aborted'] == sm.abort_reason
    assert [(p['name'], round(p['duration_s'], 9)) for p in report['phases']] == [
        ('cruise', 0.3),
        ('plunge', 0.1),
    ]
    assert report['phases'][1]['energy_J'] == pytest.approx(8.0 * 0.1)
    assert sm.abort('again') == []  # already final


def test_abort_on_stale_input_uses_wall_clock_only_while_running():
    sm = MissionStateMachine(mission(), DT, stale_timeout=2.0)
    assert sm.check_stale(1e9) == []  # IDLE: never stale
    sm.start(10.0)
    sm.next_commands()
    assert sm.check_stale(11.9) == []
    sm.on_power(0.0, 6.0, 11.5)  # acknowledgement resets the timer
    sm.next_commands()
    assert sm.check_stale(13.4) == [] and sm.state is State.RUNNING
    events = sm.check_stale(13.6)
    assert sm.state is State.ABORTED and events[0].kind == 'aborted'
    assert sm.abort_reason.startswith('stale input') and 't=0.100 s' in sm.abort_reason
    assert sm.report()['phases'][0]['duration_s'] == pytest.approx(0.1)


def test_stale_check_disabled_and_no_abort_after_complete():
    sm = MissionStateMachine(mission()[:1], DT, stale_timeout=math.inf, battery_reserve=0.5)
    run_lockstep(sm, [0.0])
    assert sm.state is State.COMPLETE
    assert sm.on_battery(0.0) == [] and sm.check_stale(1e9) == [] and sm.state is State.COMPLETE


def test_start_twice_is_refused():
    sm = MissionStateMachine(mission(), DT)
    sm.start(0.0)
    with pytest.raises(RuntimeError, match='RUNNING'):
        sm.start(1.0)


def test_low_battery_waits_for_its_chunk_acknowledgement():
    """
    A low battery of chunk k aborts only once chunk k is acknowledged.

    battery and joint_power are separate topics; waiting for the acknowledgement makes the report
    hold the energy that drained the battery.
    """
    sm = MissionStateMachine(mission(), DT)
    sm.start(0.0)
    commands, _ = sm.next_commands()
    assert len(commands) == 1
    sm.on_power(0.0, 6.0, 0.1)
    sm.next_commands()
    # chunk 1's battery message (stamped with its last sample, 0.1 + 39/360 s... any time in [0.1,
    # 0.2))
    assert sm.on_battery(0.0, stamp=0.1 + 0.099) == [] and sm.state is State.RUNNING
    events = sm.on_power(0.1, 12.0, 0.2)
    assert [e.kind for e in events] == ['aborted'] and 'battery exhausted' in sm.abort_reason
    assert sm.report()['total_energy_J'] == 12.0 and sm.acknowledged_chunks == 2
    # a battery message for an already acknowledged chunk aborts at once
    sm2 = MissionStateMachine(mission(), DT)
    sm2.start(0.0)
    sm2.next_commands()
    sm2.on_power(0.0, 6.0, 0.1)
    assert [e.kind for e in sm2.on_battery(0.0, stamp=0.05)] == ['aborted']


def test_actuator_error_stale_level_and_silence_abort():
    sm = MissionStateMachine(mission(), DT, actuator_timeout=3.0)
    assert sm.on_actuator_status('/mock_actuator: actuator', 0, 'tracking', 0.0) == []
    sm.start(1.0)
    sm.next_commands()
    assert (
        sm.on_actuator_status('/mock_actuator: actuator', 1, 'hold', 2.0) == []
    )  # WARN: carry on
    assert sm.check_stale(4.9) == [] and sm.state is State.RUNNING
    events = sm.check_stale(5.1)  # 3.1 s since the last report
    assert [e.kind for e in events] == ['aborted'] and sm.abort_reason.startswith(
        'actuator /mock_actuator: actuator stale: no diagnostics for 3.1 s'
    )

    sm = MissionStateMachine(mission(), DT)
    sm.start(0.0)
    sm.next_commands()
    events = sm.on_actuator_status('/drv: actuator', 2, 'e-stop', 0.5)
    assert (
        sm.state is State.ABORTED
        and sm.abort_reason == 'actuator /drv: actuator reports ERROR: e-stop at t=0.000 s'
    )
    sm = MissionStateMachine(mission(), DT)
    sm.start(0.0)
    sm.on_actuator_status('/drv: actuator', 3, 'no data', 0.5)
    assert 'reports STALE: no data' in sm.abort_reason


def test_actuator_error_before_start_aborts_at_start():
    sm = MissionStateMachine(mission(), DT)
    assert (
        sm.on_actuator_status('/drv: actuator', 2, 'e-stop', 0.0) == [] and sm.state is State.IDLE
    )
    events = sm.start(1.0)
    assert [e.kind for e in events] == ['started', 'aborted'] and sm.state is State.ABORTED
    sm = MissionStateMachine(mission(), DT)
    sm.on_actuator_status('/drv: actuator', 2, 'e-stop', 0.0)
    sm.on_actuator_status('/drv: actuator', 0, 'reset', 0.5)  # recovered before the start
    assert [e.kind for e in sm.start(1.0)] == ['started']


# -------------------------------------------------------------------------------------- gait ramps

P_CRUISE, P_PLUNGE, P_DIVE, P_REST = mission()
STILL_FREQ = Gait(
    0.0, math.radians(10.0), math.radians(20.0), math.radians(90.0), math.radians(20.0)
)


def test_ramp_placement_for_each_kind_of_boundary():
    swim = phase('swim', 'water', 1.0, 1.0, Gait(2.0, 0.2, 0.3, 1.0, 0.1))
    # an air side takes the ramp: air -> water before the boundary, water -> air at it
    assert ramp_placement(P_CRUISE, P_PLUNGE) == BEFORE
    assert (
        ramp_placement(P_CRUISE, P_REST) == BEFORE
    )  # air -> still water: still the air phase's ramp
    assert ramp_placement(P_DIVE, P_CRUISE) == AT
    assert ramp_placement(P_REST, P_CRUISE) == AT
    assert (
        ramp_placement(P_CRUISE, phase('land', 'air', 12.0, 1.0, REST)) == AT
    )  # air -> air: incoming
    # else a still side gives it to the moving side: moving -> still before, still -> moving at
    assert ramp_placement(P_DIVE, P_REST) == BEFORE
    assert (
        ramp_placement(P_DIVE, phase('hover', 'water', 0.0, 1.0, STILL_FREQ)) == BEFORE
    )  # 0 Hz is still
    assert ramp_placement(P_REST, P_DIVE) == AT
    # both moving (or both still): at the boundary, the ramp starts the incoming phase
    assert ramp_placement(P_DIVE, swim) == AT
    assert ramp_placement(P_REST, phase('rest2', 'water', 0.0, 1.0, STILL_FREQ)) == AT


def test_lead_chunks_is_the_ramp_in_whole_chunks():
    assert lead_chunks(0.0, 0.5) == 0  # no ramp: gait changes exactly at the boundary
    assert lead_chunks(0.5, 0.5) == 1
    assert lead_chunks(0.5, 1.0) == 1
    assert lead_chunks(0.5, 0.25) == 2
    assert lead_chunks(0.5, 0.2) == 3  # 2.5 chunks -> 3
    assert lead_chunks(0.3 * 3, 0.3) == 3  # float round-off does not add a chunk


def plan_of(*spec):
    """Build PhasePlans from (phase, n_chunks) pairs, back to back from chunk 0."""
    plans, first = [], 0
    for ph, n in spec:
        plans.append(PhasePlan(ph, first, n))
        first += n
    return plans


def test_gait_switch_chunks_moves_before_boundaries_by_the_lead():
    swim = phase('swim', 'water', 1.5, 1.0, Gait(2.0, 0.2, 0.3, 1.0, 0.1))
    # chunks: cruise 0-4, plunge 5-6, dive 7-14, rest 15-17, dive 18-21, swim 22-23, cruise 24-25
    plan = plan_of(
        (P_CRUISE, 5),
        (P_PLUNGE, 2),
        (P_DIVE, 8),
        (P_REST, 3),
        (P_DIVE, 4),
        (swim, 2),
        (P_CRUISE, 2),
    )
    assert gait_switch_chunks(plan, 2) == [0, 3, 7, 13, 18, 22, 24]
    #                                       air->water 5-2 | plunge->dive same gait: boundary (no
    # ramp) dive->rest 15-2 | rest->dive, dive->swim, swim->air: boundary
    assert gait_switch_chunks(plan, 0) == [p.first_chunk for p in plan]


def test_gait_switch_never_reaches_before_the_outgoing_phase():
    # a 1-chunk air phase before water with a 3-chunk lead: the switch stops at the air phase's
    # start, so that phase never gets its own gait (its energy is eq 26, independent of the gait)
    plan = plan_of((P_DIVE, 4), (P_CRUISE, 1), (P_PLUNGE, 4), (P_REST, 1))
    assert gait_switch_chunks(plan, 3) == [0, 4, 4, 6]


def test_state_machine_commands_gaits_ahead_but_odometry_at_the_boundary():
    # DT 0.1 s, ramp 0.15 s -> lead 2 chunks. cruise 0-2, plunge 3-4, dive 5-9, rest 10
    sm = MissionStateMachine(mission(), DT, ramp_time=0.15)
    assert sm.lead_chunks == 2
    issued, events = run_lockstep(sm, [0.0])
    assert sm.state is State.COMPLETE
    # the medium, speed and phase change exactly at the phase boundaries ...
    assert [c.medium for c in issued] == ['air'] * 3 + ['water'] * 8
    assert [c.phase_name for c in issued] == ['cruise'] * 3 + ['plunge'] * 2 + ['dive'] * 5 + [
        'rest'
    ]
    assert [round(e.sim_time, 9) for e in events if e.kind == 'phase'] == [0.3, 0.5, 1.0]
    # ... the gait two chunks earlier where the ramp belongs to the outgoing phase (air -> water,
    # moving -> still)
    assert [c.index for c in issued if c.gait_changed] == [0, 1, 8]
    assert [c.gait.frequency for c in issued] == [9.0] + [2.5] * 10
    assert [c.gait.roll_amplitude for c in issued[7:]] == [WATER.roll_amplitude] + [0.0] * 3
    assert sm.gait_phase_of_chunk(1) == 1 and sm.phase_of_chunk(1) == 0
    # per-phase energy still counts by phase (odom) boundaries
    rows = {p['name']: p for p in sm.report()['phases']}
    assert rows['cruise']['energy_J'] == pytest.approx(60.0 * 0.3)


def test_ramp_time_zero_changes_gaits_at_the_boundaries():
    sm = MissionStateMachine(mission(), DT, ramp_time=0.0)
    issued, _ = run_lockstep(sm, [0.0])
    assert [c.index for c in issued if c.gait_changed] == [0, 3, 10]
    with pytest.raises(ValueError, match='ramp_time'):
        MissionStateMachine(mission(), DT, ramp_time=-1.0)
