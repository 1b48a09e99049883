"""A forged setpoints stamp on a real mock_actuator process (graph parameter files, so the stamp gate has the
generator's chunking): a chunk stamped 1e6 s is refused and counted, never integrated; the actuator keeps
following the real chunks and SIGTERM ends it with exit 0 (issue 18)."""

from __future__ import annotations

import os
import signal

import pytest
from conftest import next_domain_id
from fault_harness import NAMES, N, node_command, node_under_test
from test_faults_actuator import _actuator_probe, chunk

from wing_model.interfaces import trajectory_codec
from wing_model.nodes import common
from wing_model.paths import config_file

pytestmark = pytest.mark.timeout(120)
FORGED_S = 1.0e6


def _forged() -> object:
    msg = chunk(0)
    msg.header.stamp = common.time_msg(common.seconds_to_ns(FORGED_S))  # valid content, stamp 1e6 s
    return msg


def test_forged_stamp_is_refused_counted_and_sigterm_exits_zero():
    env = dict(os.environ, ROS_DOMAIN_ID=str(next_domain_id()), PYTHONUNBUFFERED="1")
    # graph.yaml gives the generator's chunking: 40 samples at 360 Hz, window 8
    cmd = node_command("mock_actuator", [config_file("mock_actuator.yaml")],
                       ["diagnostics_period:=0.2", "use_sim_time:=false", "setpoint_timeout:=30.0"])
    with node_under_test(cmd, env, _actuator_probe, lambda h: h.pub.get_subscription_count() > 0,
                         "mock_actuator to subscribe") as (h, proc):
        for k in range(2):
            h.pub.publish(chunk(k))
        h.spin_until(lambda: len(h.states) >= 2 * N, what="the states of chunks 0 and 1")
        h.pub.publish(_forged())
        h.spin_until(lambda: h.last("actuator").get("rejected/setpoints/stamp") == "1", what="the forged chunk refused")
        d = h.last("actuator")
        assert d["accepted/setpoints"] == "2" and d["chunks"] == "2"
        assert "chunk periods ahead" in d["last_rejection"] and "invalid input" in d["_message"]
        assert float(d["sim_time_s"]) == pytest.approx((2 * N - 1) / 360.0, abs=1e-6)  # not moved to 1e6 s
        for k in (2, 3):  # the real chunks after it are followed, sample by sample
            h.pub.publish(chunk(k))
        h.spin_until(lambda: len(h.states) >= 4 * N, what="the states of chunks 2 and 3")
        stamps = [common.stamp_ns(m.header.stamp) for _, m in h.states]
        assert stamps == [common.seconds_to_ns(i / 360.0) for i in range(4 * N)]
        assert list(h.states[-1][1].name) == NAMES
        h.spin_until(lambda: h.last("actuator").get("chunks") == "4", what="4 chunks on /diagnostics")
        assert h.last("actuator")["rejected/setpoints"] == "1"
        proc.send_signal(signal.SIGTERM)
        out, _ = proc.communicate(timeout=20)
        assert proc.returncode == 0, out
        assert "Traceback" not in out


def _state(stamp_ns: int, velocity: float = 1.0, effort: float = 0.5):
    from sensor_msgs.msg import JointState

    msg = JointState(name=list(NAMES), position=[0.0] * 6, velocity=[velocity] * 6, effort=[effort] * 6)
    msg.header.stamp = common.time_msg(stamp_ns)
    return msg


def _measured_probe(h) -> None:
    from sensor_msgs.msg import JointState
    from test_faults_power_monitor import _monitor_probe

    _monitor_probe(h)
    h.states_pub = h.node.create_publisher(JointState, "joint_states", common.JOINT_STATES_QOS)


def test_power_monitor_refuses_forged_stamps_of_its_measured_inputs(ros_env, tmp_path):
    """The actuator's output side: the power monitor (power_source measured) refuses a joint state and an
    estimated_torques chunk stamped 1e6 s, counts them, and pairs the real states with the real chunks."""
    from test_faults_power_monitor import torque_chunk

    forged = common.seconds_to_ns(FORGED_S)
    measured = tmp_path / "measured.yaml"  # a file: a plain -p loses against graph.yaml's node key
    measured.write_text("/**/power_monitor:\n  ros__parameters:\n    power_source: measured\n")
    cmd = node_command("power_monitor", [measured])
    with node_under_test(cmd, ros_env, _measured_probe,
                         lambda h: h.torques.get_subscription_count() and h.states_pub.get_subscription_count(),
                         "power_monitor discovery") as (h, proc):
        for i in range(N):
            h.states_pub.publish(_state(common.seconds_to_ns(i / 360.0)))
        h.states_pub.publish(_state(forged, velocity=1e3))  # would end every pairing
        h.spin_until(lambda: h.last("power").get("invalid_inputs") == "1", what="the forged state refused")
        h.torques.publish(torque_chunk(0))
        h.spin_until(lambda: h.last("power").get("chunks") == "1", what="chunk 0 counted")
        # 6 joints x 0.5 N m x 1 rad/s over the chunk's 39 sample intervals, from the real states only
        assert float(h.last("power")["energy_used_J"]) == pytest.approx(3.0 * (N - 1) / 360.0, rel=1e-5)
        forged_chunk = trajectory_codec.decode(torque_chunk(1))
        h.torques.publish(trajectory_codec.encode(forged, forged_chunk.joint_names, forged_chunk.offsets,
                                                  [forged_chunk.positions, forged_chunk.velocities,
                                                   forged_chunk.accelerations, forged_chunk.effort]))
        h.spin_until(lambda: h.last("power").get("invalid_inputs") == "2", what="the forged chunk refused")
        for i in range(N, 2 * N):
            h.states_pub.publish(_state(common.seconds_to_ns(i / 360.0)))
        h.torques.publish(torque_chunk(1))
        h.spin_until(lambda: h.last("power").get("chunks") == "2", what="chunk 1 counted")
        d = h.last("power")
        assert float(d["energy_used_J"]) == pytest.approx(3.0 * (2 * N - 1) / 360.0, rel=1e-5)
        assert d["measured_gaps"] == "0" and d["invalid_inputs"] == "2"
        assert proc.poll() is None
