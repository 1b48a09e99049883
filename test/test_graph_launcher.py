"""Launcher library and CLI: commands, dead-node report, bad flags, the guarded launch file."""

from __future__ import annotations

import io
import runpy
import sys

import pytest

from wing_model.cli.launch import parse_speed
from wing_model.cli.main import main
from wing_model.errors import UserError
from wing_model.launcher import Launcher, NodeSpec, default_params_files, describe_exit, graph_specs
from wing_model.paths import share_dir


def test_node_command_line_and_overrides(tmp_path):
    spec = NodeSpec("gen", "kinematics_generator", ["a.yaml"], {"duration": 3.0}, {"setpoints": "sp"})
    cmd = spec.command("/robot", tmp_path / "o.yaml")
    assert cmd[:3] == [sys.executable, "-m", "wing_model.nodes.kinematics_generator"]
    assert cmd[3:] == ["--ros-args", "-r", "__node:=gen", "-r", "__ns:=/robot", "--params-file", "a.yaml",
                       "--params-file", str(tmp_path / "o.yaml"), "-r", "setpoints:=sp"]
    assert "/**/gen:" in spec.overrides_yaml() and "duration: 3.0" in spec.overrides_yaml()
    names = [s.name for s in graph_specs(default_params_files(), {"speed_factor": 0.0})]
    assert names == ["power_monitor", "force_estimator", "kinematics_generator"]
    assert describe_exit(-2) == "code -2 (signal SIGINT)" and describe_exit(3) == "code 3"


def test_dead_node_is_named_and_the_rest_stopped(ros_env, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**/force_estimator:\n  ros__parameters:\n    medium: lava\n")
    out = io.StringIO()
    specs = [NodeSpec("power_monitor", "power_monitor", default_params_files()),
             NodeSpec("force_estimator", "force_estimator", [*default_params_files(), bad])]
    code = Launcher(specs, env=ros_env, output=out, grace=20.0).run()
    text = out.getvalue()
    assert code == 1, text
    assert "force_estimator exited with code 2" in text
    assert "[force_estimator] error: force_estimator: parameter 'medium' = 'lava': use one of air, water" in text
    assert "power_monitor exited" not in text  # stopped by the launcher, cleanly


@pytest.mark.parametrize("argv, message", [
    (["launch", "--speed", "fast"], "--speed 'fast' is invalid"),
    (["launch", "--speed", "-2"], "--speed '-2' is invalid"),
    (["launch", "--duration", "-1"], "--duration -1.0 is invalid"),
    (["launch", "--params", "/nonexistent.yaml"], "--params '/nonexistent.yaml': no such file"),
])
def test_bad_flags_exit_2_with_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_parse_speed():
    assert parse_speed("max") == 0.0 and parse_speed("12.5") == 12.5
    with pytest.raises(UserError):
        parse_speed("0")


def test_launch_file_is_guarded():
    ns = runpy.run_path(str(share_dir() / "launch_scripts" / "wing_model.launch.py"))
    if ns["LaunchDescription"] is None:
        with pytest.raises(RuntimeError, match="wing-model launch"):
            ns["generate_launch_description"]()
    else:  # a full ROS 2 install
        assert ns["generate_launch_description"]() is not None
