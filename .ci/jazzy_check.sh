#!/usr/bin/env bash
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

# The second supported ROS 2 distribution, Jazzy Jalisco (LTS): the package in a venv of its own
# (.venv-jazzy, next to .venv: requirements/lock.txt plus the ros-jazzy-* wheels of
# requirements/jazzy.txt instead of ros.txt), then the process tests of the graph, the missions, the
# bags and the Rerun view (with the unit tests, the executor switch and the loopback-only DDS check)
# under Jazzy's rclpy 7.1. Kilted (ros.txt, .venv) stays the pinned default that `make test` runs.
set -euo pipefail
cd "$(dirname "$0")/.."
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
# Domain ids of its own (the main suite defaults to 1-100), so the two never share a domain even when
# they run at once; WING_MODEL_JAZZY_DOMAIN_RANGE overrides it.
export WING_MODEL_DOMAIN_RANGE="${WING_MODEL_JAZZY_DOMAIN_RANGE:-150-199}"
# The venv is the whole ROS install: nothing of a sourced one (its distro name, prefixes, modules).
unset ROS_DISTRO ROS_VERSION AMENT_PREFIX_PATH PYTHONPATH
PYTHON="${PYTHON:-python3.11}"
VENV=.venv-jazzy
STAMP="$VENV/.installed"
start=$SECONDS
if [ ! -f "$STAMP" ] || [ requirements/lock.txt -nt "$STAMP" ] || [ requirements/jazzy.txt -nt "$STAMP" ] \
  || [ setup.py -nt "$STAMP" ]; then
  test -x "$VENV/bin/python" || "$PYTHON" -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet -r requirements/lock.txt -r requirements/jazzy.txt
  "$VENV/bin/python" -m pip install --quiet --no-deps -e .
  touch "$STAMP"
  echo "jazzy_check: $VENV installed in $((SECONDS - start)) s"
fi
# Which distribution runs, as the bag writer detects it (the installed rclpy); anything but Jazzy is
# an error (a Kilted wheel in this venv would make the run below a second Kilted run).
distro="$("$VENV/bin/python" -c '
import importlib.metadata as md
from wing_model.bag.writer import ros_distro
import rclpy  # noqa: F401  (the wheels load)
print(ros_distro(), md.version("ros-rclpy"), md.version("ros-rmw-fastrtps-cpp"))
')"
read -r name rclpy_version rmw_version <<<"$distro"
echo "jazzy_check: ROS 2 $name (rclpy $rclpy_version, rmw_fastrtps_cpp $rmw_version)," \
  "domains $WING_MODEL_DOMAIN_RANGE"
if [ "$name" != jazzy ]; then
  echo "jazzy_check: $VENV runs ROS 2 '$name', not jazzy: remove $VENV and run again"
  exit 1
fi
export WING_MODEL_EXPECT_ROS_DISTRO=jazzy   # test_bag_distro.py checks the recorded bag against it
# The unit tests (under a minute: codecs and message definitions against this rclpy), then the
# process tests: graph, missions, bags, Rerun view, executors, DDS bound to loopback. Not
# test_viz_web_demo.py: no ROS in it (a browser file drawn in Chromium, minutes), `make test` runs it.
tests=(test/unit test/process/test_graph_*.py test/process/test_mission_*.py
  test/process/test_bag_*.py test/process/test_executor_*.py test/process/test_faults_dds_loopback.py)
for viz in test/process/test_viz_*.py; do
  [ "$viz" = test/process/test_viz_web_demo.py ] || tests+=("$viz")
done
"$VENV/bin/python" -m pytest "${tests[@]}" "$@"
echo "jazzy_check: passed in $((SECONDS - start)) s"
