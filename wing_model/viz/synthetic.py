# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A synthetic run as the graph would publish it (tests and benchmarks): ROS message objects in order.

Imports ROS message packages (call ``wing_model.ros_env.ensure_ros_environment()`` first).
Harmonic gait from :func:`wing_model.physics.kinematics.harmonic_joint_kinematics`; loads and
powers are simple closed forms so tests can compute every logged value by hand.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from wing_model.interfaces.stamps import NS_PER_S as NS
from wing_model.physics.kinematics import harmonic_joint_kinematics

JOINT_NAMES = [
    'left_roll',
    'left_pitch',
    'left_retraction',
    'right_roll',
    'right_pitch',
    'right_retraction',
]


def _time(ns: int):
    from builtin_interfaces.msg import Time

    return Time(sec=int(ns // NS), nanosec=int(ns % NS))


def _duration(ns: int):
    from builtin_interfaces.msg import Duration

    return Duration(sec=int(ns // NS), nanosec=int(ns % NS))


def trajectory(
    stamp_ns: int,
    offsets_ns,
    positions,
    velocities=None,
    accelerations=None,
    effort=None,
    names=JOINT_NAMES,
):
    """trajectory_msgs/JointTrajectory with one point per row of the (T, J) arrays."""
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    msg = JointTrajectory(joint_names=list(names))
    msg.header.stamp = _time(stamp_ns)
    for i, off in enumerate(offsets_ns):
        p = JointTrajectoryPoint(time_from_start=_duration(int(off)))
        p.positions = [float(x) for x in positions[i]]
        for name, arr in (
            ('velocities', velocities),
            ('accelerations', accelerations),
            ('effort', effort),
        ):
            if arr is not None:
                setattr(p, name, [float(x) for x in arr[i]])
        msg.points.append(p)
    return msg


def wrench(stamp_ns: int, force, moment=(0.0, 0.0, 0.0), frame: str = 'base_link_frd'):
    from geometry_msgs.msg import WrenchStamped

    msg = WrenchStamped()
    msg.header.stamp = _time(stamp_ns)
    msg.header.frame_id = frame
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = (float(x) for x in force)
    msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = (float(x) for x in moment)
    return msg


def synthetic_run(
    duration: float = 2.0,
    sample_rate: float = 200.0,
    samples_per_message: int = 20,
    frequency: float = 2.5,
    roll_amplitude: float = 0.6,
    pitch_amplitude: float = 0.4,
    retraction: float = 0.2,
    dive_at: float = 1.0,
) -> Iterator[tuple[str, object]]:
    """
    Yield ``(topic, msg)`` for a run of ``duration`` s.

    Per chunk setpoints, torques (= 0.1 × angle N·m), wrenches (right force = (chunk index, 0.5,
    −1) N; left mirrored), joint power (= angle W, energy = t J), a power summary, battery, odom
    (speed 1.5 m/s, altitude 1 − t m) and mission state (DiagnosticArray) phase 'cruise' (air) then
    'dive' (water) at ``dive_at``.
    """
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import BatteryState, JointState

    n = int(round(duration * sample_rate))
    period = int(round(NS / sample_rate))
    for k, start in enumerate(range(0, n, samples_per_message)):
        idx = np.arange(start, min(n, start + samples_per_message))
        t_ns = idx * period
        stamp = int(t_ns[0])
        offsets = t_ns - stamp
        kin = harmonic_joint_kinematics(
            t_ns / NS, frequency, roll_amplitude, pitch_amplitude, retraction=retraction
        )
        q = np.concatenate([kin.angle, kin.angle], axis=1)  # left == right (symmetric gait)
        rates = np.concatenate([kin.rate, kin.rate], axis=1)
        acc = np.concatenate([kin.accel, kin.accel], axis=1)
        yield 'setpoints', trajectory(stamp, offsets, q, rates, acc)
        yield 'estimated_torques', trajectory(stamp, offsets, q, rates, acc, effort=0.1 * q)
        yield 'fluid_wrench/right', wrench(stamp, (float(k), 0.5, -1.0))
        yield 'fluid_wrench/left', wrench(stamp, (float(k), -0.5, -1.0))
        yield 'fluid_wrench/total', wrench(stamp, (2.0 * k, 0.0, -2.0))
        power = np.concatenate([q, q.sum(axis=1, keepdims=True)], axis=1)
        energy = np.repeat((t_ns / NS)[:, None], 7, axis=1)
        yield (
            'joint_power',
            trajectory(stamp, offsets, energy, power, names=[*JOINT_NAMES, 'total']),
        )
        end = int(t_ns[-1])
        summary = JointState(name=[*JOINT_NAMES, 'total'])
        summary.header.stamp = _time(end)
        summary.position = [float(end / NS)] * 7
        summary.velocity = [0.0] * 6 + [float(k)]
        yield 'power_summary', summary
        bat = BatteryState(
            voltage=7.4, current=-0.5, charge=2.0 - end / NS / 100, percentage=1.0 - end / NS / 100
        )
        bat.header.stamp = _time(end)
        yield 'battery', bat
        odom = Odometry()
        odom.header.stamp = _time(stamp)
        odom.pose.pose.position.z = 1.0 - stamp / NS
        odom.twist.twist.linear.x = 1.5
        yield 'odom', odom
        phase, medium = ('cruise', 'air') if stamp / NS < dive_at else ('dive', 'water')
        state = DiagnosticArray(
            status=[
                DiagnosticStatus(
                    name='mission_planner: mission',
                    message='running',
                    values=[
                        KeyValue(key='state', value='running'),
                        KeyValue(key='phase', value=phase),
                        KeyValue(key='medium', value=medium),
                    ],
                )
            ]
        )
        state.header.stamp = _time(stamp)
        yield 'mission_state', state


def log_mission_shaped(
    logger,
    duration: float = 3732.0,
    sample_rate: float = 360.0,
    frequency: float = 9.0,
    batch_s: float = 2.0,
    dive_at: float = 600.0,
) -> int:
    """
    Feed ``logger`` a run shaped like the guillemot demo mission, fast.

    Feed ``logger`` (a :class:`wing_model.viz.logger.RunLogger`) a run shaped like the guillemot
    demo mission, fast: decoded columns straight into its handlers (no ROS messages), ``batch_s``
    of simulated time per call. Per sample (``sample_rate``): joint angles, torques, joint and
    total power, energy; per wingbeat chunk (``frequency``): the three wrenches, power summary,
    battery, odometry (dives at ``dive_at`` s). Same closed forms as :func:`synthetic_run`.
    ROS-free. Returns the samples per series.
    """
    from wing_model.viz.decode import Columns

    n = int(round(duration * sample_rate))
    period = int(round(NS / sample_rate))
    per_chunk = max(1, int(round(sample_rate / frequency)))
    per_batch = max(per_chunk, int(round(batch_s * sample_rate)) // per_chunk * per_chunk)
    for start in range(0, n, per_batch):
        idx = np.arange(start, min(n, start + per_batch))
        t_ns = idx * period
        kin = harmonic_joint_kinematics(t_ns / NS, frequency, 0.6, 0.4, retraction=0.2)
        q = np.concatenate([kin.angle, kin.angle], axis=1)
        logger.joint_setpoints(Columns(t=t_ns, positions=q, velocities=None, effort=None))
        logger.joint_torques(Columns(t=t_ns, positions=q, velocities=None, effort=0.1 * q))
        power = np.concatenate([q, q.sum(axis=1, keepdims=True)], axis=1)
        energy = np.repeat((t_ns / NS)[:, None], 7, axis=1)
        logger.joint_power(Columns(t=t_ns, positions=energy, velocities=power, effort=None))
        chunk = idx[::per_chunk] // per_chunk
        tc = t_ns[::per_chunk]
        ones = np.ones(len(tc))
        for name, side in (('right', 1.0), ('left', -1.0)):
            force = np.stack([chunk.astype(float), 0.5 * side * ones, -ones], axis=1)
            logger.fluid_wrench(
                Columns(t=tc, force=force), name=name, anchor='starboard' if side > 0 else 'port'
            )
        logger.fluid_wrench(
            Columns(t=tc, force=np.stack([2.0 * chunk, 0 * ones, -2 * ones], axis=1)), name='total'
        )
        velocity = np.zeros((len(tc), 7))
        velocity[:, 6] = chunk
        logger.power_summary(Columns(t=tc, names=[*JOINT_NAMES, 'total'], velocity=velocity))
        logger.battery(
            Columns(
                t=tc,
                voltage=7.4 * ones,
                current=-0.5 * ones,
                charge=2.0 - tc / NS / 3600,
                percentage=1.0 - tc / NS / 7200,
            )
        )
        logger.odometry(Columns(t=tc, z=np.where(tc / NS < dive_at, 1.0, -0.5), vx=1.5 * ones))
    logger.close()
    return n


def write_mission_shaped(
    out, browser_out=None, duration: float = 3732.0, recording_id: str | None = None
) -> int:
    """
    Write a demo-shaped run (:func:`log_mission_shaped`) through the one logging code path.

    Parameters
    ----------
    out
        full ``.rrd``, or None: only the browser file is written (fast: no full-rate rows).
    browser_out
        the light browser file (:mod:`wing_model.viz.browser`), or None.
    duration
        simulated seconds (the demo mission: 3732 s).
    recording_id
        fixed recording id (None: random).

    Returns
    -------
        samples per full-rate series.

    """
    from wing_model.viz.convert import default_geometry
    from wing_model.viz.logger import RunLogger
    from wing_model.viz.sinks import open_browser_file, open_recording

    if out is not None:
        target = open_recording('file', out, browser_output=browser_out, recording_id=recording_id)
        streams = (target.recording, target.browser)
    else:
        streams = (None, open_browser_file(browser_out, recording_id))
    try:
        return log_mission_shaped(
            RunLogger(streams[0], default_geometry(), browser=streams[1]), duration
        )
    finally:
        for rec in streams:
            if rec is not None:
                rec.flush()
                rec.disconnect()
