# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Imports point down: physics <- interfaces <- nodes (docs/architecture.md).

The interfaces layer imports no rclpy and no message package when imported, and neither it nor the
viz code imports the nodes.
"""

from __future__ import annotations

import ast
from pathlib import Path
import subprocess
import sys

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / 'wing_model'
INTERFACES = sorted(p.stem for p in (PACKAGE / 'interfaces').glob('*.py') if p.stem != '__init__')
ROS_PACKAGES = (
    'rclpy',
    'rosidl',
    'builtin_interfaces',
    'std_msgs',
    'trajectory_msgs',
    'sensor_msgs',
    'geometry_msgs',
    'nav_msgs',
    'diagnostic_msgs',
    'rosgraph_msgs',
    'rcl_interfaces',
    'std_srvs',
)


def _imports(path: Path) -> set[str]:
    """Modules a source file imports at module level (not inside functions)."""
    out = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
            out |= {f'{node.module}.{a.name}' for a in node.names}
    return out


def test_importing_the_interfaces_loads_no_ros():
    code = (
        'import sys\n'
        + ''.join(f'import wing_model.interfaces.{m}\n' for m in INTERFACES)
        + f"bad = sorted(m for m in sys.modules if m.split('.')[0] in {ROS_PACKAGES!r})\n"
        'print(bad)\nraise SystemExit(1 if bad else 0)\n'
    )
    done = subprocess.run(
        [sys.executable, '-c', code], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stdout + done.stderr


@pytest.mark.parametrize('module', INTERFACES)
def test_interfaces_import_only_physics_and_interfaces(module):
    mine = {
        m for m in _imports(PACKAGE / 'interfaces' / f'{module}.py') if m.startswith('wing_model')
    }
    allowed = ('wing_model.interfaces', 'wing_model.physics', 'wing_model.errors')
    assert all(m.startswith(allowed) for m in mine), mine


@pytest.mark.parametrize('path', sorted((PACKAGE / 'viz').glob('*.py')), ids=lambda p: p.name)
def test_viz_does_not_import_the_nodes(path):
    assert not any(m.startswith('wing_model.nodes') for m in _imports(path))


@pytest.mark.parametrize('path', sorted((PACKAGE / 'nodes').glob('*.py')), ids=lambda p: p.name)
def test_a_node_imports_no_other_node(path):
    """
    Nodes share code through nodes/common.py, the framework modules and wing_model.interfaces.

    They never share it through another node's module.
    """
    nodes = {
        'kinematics_generator',
        'force_estimator',
        'power_monitor',
        'mission_planner',
        'mock_actuator',
        'recorder',
        'rerun_bridge',
    }
    imported = {m.split('.')[2] for m in _imports(path) if m.startswith('wing_model.nodes.')}
    assert not (imported & nodes) - {path.stem}, imported
