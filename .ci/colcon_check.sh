#!/usr/bin/env bash
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

# The package as a ROS user meets it: colcon build and colcon test in a fresh workspace (a temporary
# directory), with colcon and the ament pieces from PyPI in a venv of their own (.venv-colcon, next to
# .venv: the same pinned requirements plus colcon). The unit tests run under colcon test; the process
# tests already ran under `make test`. The ROS linters (flake8, pep257, copyright) run here as on a
# ROS build farm, and test_ros2_run.py starts every installed executable with no arguments, as
# `ros2 run wing_model <node>` does (its defaults from install/wing_model/share, found through the
# ament index).
set -euo pipefail
cd "$(dirname "$0")/.."
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
PYTHON="${PYTHON:-python3.11}"
VENV=.venv-colcon
STAMP="$VENV/.installed"
if [ ! -f "$STAMP" ] || [ requirements/lock.txt -nt "$STAMP" ] || [ requirements/colcon.txt -nt "$STAMP" ]; then
  test -x "$VENV/bin/python" || "$PYTHON" -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet -r requirements/lock.txt -r requirements/ros.txt -r requirements/colcon.txt
  touch "$STAMP"
fi
ws="$(mktemp -d)"
trap 'rm -rf "$ws"' EXIT
mkdir -p "$ws/src"
git ls-files -z | (tar --null -T - -cf - ) | (mkdir -p "$ws/src/wing_model" && tar -xf - -C "$ws/src/wing_model")
cd "$ws"
export AMENT_PREFIX_PATH="$OLDPWD/$VENV"   # the wheels set none (their prefix is the venv)
"$OLDPWD/$VENV/bin/colcon" build --packages-select wing_model
for node in kinematics_generator force_estimator power_monitor mission_planner recorder rerun_bridge mock_actuator; do
  test -x "install/wing_model/lib/wing_model/$node" || { echo "colcon_check: no executable $node"; exit 1; }
done
"$OLDPWD/$VENV/bin/colcon" test --packages-select wing_model --event-handlers console_cohesion+ \
  --pytest-args test/unit test/test_flake8.py test/test_pep257.py test/test_copyright.py \
  test/process/test_ros2_run.py
"$OLDPWD/$VENV/bin/colcon" test-result --verbose
