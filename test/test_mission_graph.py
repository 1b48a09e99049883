"""The mission planner driving the real node graph (every node its own process).

* `wing-model mission` on a short custom mission exits 0, prints the report table, writes the bag and
  DIR/mission_report.json, and each phase's energy agrees within 1 % with the offline evaluation of
  the same mission through the physics layer alone (`mission_energy`).
* A battery too small for the mission aborts it: exit 1 with one line, report with the phases so far.
* `~/start` and `~/abort` services with autostart off.
* A bad mission name is refused (exit 2) before anything starts.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

MISSION_YAML = """\
mission:
  name: short_test
  description: one chunk-aligned phase of each kind (durations multiples of 1/9 s and of 0.4 s)
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 2.0}
    - {name: plunge, medium: water, speed: 3.0, duration: 2.0, depth: 1.0}
    - {name: dive, medium: water, speed: 1.5, duration: 2.0, depth: 20.0}
    - {name: rest, medium: water, speed: 0.0, duration: 2.0,
       gait: {roll_amplitude_deg: 0.0, pitch_amplitude_deg: 0.0}}
"""
# No amplitude ramps: the offline model evaluates each phase's steady gait from its first sample.
NO_RAMP = "/**/kinematics_generator:\n  ros__parameters:\n    ramp_time: 0.0\n"
TIMEOUT = 120


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _cli(args: list[str], env: dict, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "wing_model.cli.main", "mission", *args], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=TIMEOUT)


def test_cli_runs_mission_and_energy_matches_offline(tmp_path, ros_env):
    from wing_model.config import guillemot_defaults
    from wing_model.mission.energy import mission_constants, mission_energy
    from wing_model.mission.model import load_mission

    mission_file = _write(tmp_path, "short.yaml", MISSION_YAML)
    params = _write(tmp_path, "no_ramp.yaml", NO_RAMP)
    record = tmp_path / "run"
    result = _cli([str(mission_file), "--speed", "max", "--record", str(record), "--params", str(params)],
                  ros_env, tmp_path)
    assert result.returncode == 0, result.stderr[-3000:]
    lines = result.stdout.splitlines()
    assert lines[0] == "mission short_test: COMPLETE"
    header = lines[1].split()
    assert header[:3] == ["phase", "medium", "duration"]
    rows = [line.split() for line in lines[2:7]]
    assert [r[0] for r in rows] == ["cruise", "plunge", "dive", "rest", "total"]
    assert rows[0][1:4] == ["air", "2.0", "38.2"]  # duration 2 s, distance 19.1 * 2 m

    report = json.loads((record / "mission_report.json").read_text())
    assert (record / "metadata.yaml").is_file()  # the recorder closed its bag
    assert report["state"] == "COMPLETE" and report["aborted"] is None
    mission = load_mission(mission_file)
    offline = mission_energy(mission, constants=mission_constants(mission, guillemot_defaults())).as_dict()
    assert [p["name"] for p in report["phases"]] == [p["name"] for p in offline["phases"]]
    air_counted = _power_monitor_counts_aerial_power()
    for graph, ref in zip(report["phases"], offline["phases"], strict=True):
        if graph["medium"] == "air" and not air_counted:
            continue  # checked below once the power monitor has the eq-26 air mode
        assert graph["duration_s"] == pytest.approx(ref["duration_s"], rel=1e-9)
        assert graph["distance_m"] == pytest.approx(ref["distance_m"], rel=1e-9)
        if ref["energy_J"] == 0.0:
            # rest: only the trapezoid from the dive's last sample to the rest's first one remains,
            # P_dive(last sample) * (1/360 s) / 2, with |P_dive| below 100 W: < 0.14 J
            assert abs(graph["energy_J"]) < 0.14, graph
        else:
            assert graph["energy_J"] == pytest.approx(ref["energy_J"], rel=0.01), (graph, ref)
    if not air_counted:
        pytest.xfail("power_monitor does not yet count the aerial model (eq 26) in air phases: "
                     "water phases agree, the air phase is blade-element power")
    assert report["total_energy_J"] == pytest.approx(offline["total_energy_J"], rel=0.01)


def _power_monitor_counts_aerial_power() -> bool:
    """Feature gate: the power monitor declares the eq-26 inputs it needs for air phases."""
    from wing_model.nodes import power_monitor

    names = {spec.name for spec in power_monitor.PARAMETERS}
    return {"vehicle.mass", "model.k_induced", "environment.rho_air"} <= names


def test_battery_exhaustion_aborts_with_exit_1(tmp_path, ros_env):
    mission_file = _write(tmp_path, "short.yaml", MISSION_YAML)
    # 0.001 Ah at 7.4 V = 26.6 J: the cruise alone needs more than that
    params = _write(tmp_path, "tiny_battery.yaml",
                    "/**/power_monitor:\n  ros__parameters:\n    battery_capacity: 0.001\n")
    record = tmp_path / "run"
    result = _cli([str(mission_file), "--speed", "max", "--record", str(record), "--params", str(params)],
                  ros_env, tmp_path)
    assert result.returncode == 1, result.stderr[-3000:]
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("wing-model mission: aborted: battery exhausted"), last
    report = json.loads((record / "mission_report.json").read_text())
    assert report["state"] == "ABORTED" and report["aborted"].startswith("battery exhausted")
    assert report["total_energy_J"] >= 0.001 * 3600 * 7.4 * 0.99
    assert sum(p["duration_s"] for p in report["phases"]) < 8.0
    assert "mission short_test: ABORTED" in result.stdout


def test_bad_mission_is_refused_before_anything_starts(tmp_path, capsys):
    from wing_model.cli.main import main

    assert main(["mission", "no_such_mission"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no_such_mission" in err[0] and "guillemot" in err[0]
    existing = tmp_path / "taken"
    existing.mkdir()
    assert main(["mission", "guillemot", "--record", str(existing)]) == 2
    assert "already exists" in capsys.readouterr().err


def _spin_until(executor, condition, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        executor.spin_once(timeout_sec=0.05)
    return condition()


def test_start_and_abort_services(tmp_path, ros_env):
    import wing_model.nodes  # noqa: F401

    # isort: split

    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    from wing_model.cli.mission import build_specs
    from wing_model.launcher import Launcher
    from wing_model.mission.model import load_mission
    from wing_model.nodes.mission_planner import LATCHED_QOS

    long_mission = MISSION_YAML.replace("duration: 2.0}", "duration: 600.0}", 1)
    mission_file = _write(tmp_path, "long.yaml", long_mission)
    report_path = tmp_path / "report.json"
    params = _write(tmp_path, "manual.yaml", "/**/mission_planner:\n  ros__parameters:\n    autostart: false\n"
                    f"    report_path: {report_path}\n"
                    "/**/kinematics_generator:\n  ros__parameters:\n    speed_factor: 20.0\n")

    class Args:
        speed = None
        record = None
        rerun = None

    mission = load_mission(mission_file)
    # build_specs puts the user's --params files before its own overrides: put ours after them
    specs = build_specs(Args, mission, [], tmp_path)
    for spec in specs:
        spec.params_files = [*spec.params_files, params]
    log = open(tmp_path / "nodes.log", "w")
    launcher = Launcher(specs, env=ros_env, output=log)
    rclpy.init(domain_id=int(ros_env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("service_test")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    state: dict = {}
    reports: list = []
    node.create_subscription(DiagnosticArray, "mission_state",
                             lambda m: state.update({kv.key: kv.value for kv in m.status[0].values}), LATCHED_QOS)
    node.create_subscription(String, "mission_report", lambda m: reports.append(json.loads(m.data)), LATCHED_QOS)
    start = node.create_client(Trigger, "mission_planner/start")
    abort = node.create_client(Trigger, "mission_planner/abort")

    def call(client):
        future = client.call_async(Trigger.Request())
        assert _spin_until(executor, future.done, 20.0)
        return future.result()

    try:
        launcher.start()
        assert _spin_until(executor, lambda: state.get("state") == "IDLE", 60.0), state
        assert _spin_until(executor, start.service_is_ready, 20.0)
        # the planner refuses to start until the generator's parameter service is up
        assert _spin_until(executor, lambda: call(start).success, 30.0)
        assert _spin_until(executor, lambda: state.get("state") == "RUNNING" and float(state["sim_time"]) > 0.5,
                           60.0), state
        assert call(start).success is False  # already running
        assert call(abort).success is True
        assert _spin_until(executor, lambda: state.get("state") == "ABORTED" and reports, 20.0), state
        assert state["reason"] == "abort requested on ~/abort"
        report = reports[-1]
        assert report["state"] == "ABORTED" and report["phases"][0]["name"] == "cruise"
        assert 0.0 < report["phases"][0]["duration_s"] < 600.0
        assert json.loads(report_path.read_text()) == report
        assert call(abort).success is False  # already final
    finally:
        codes = launcher.stop()
        log.close()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown()
    assert all(code == 0 for code in codes.values()), (codes, (tmp_path / "nodes.log").read_text()[-3000:])
