# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
The mission planner's parameters: the ParameterSpec table and their declaration.

The generator's chunking (``sample_rate``, ``samples_per_message``, ``max_chunks_in_flight``) is
set in one place, the generator's entry of the parameter files; :func:`declare` takes it from there
(matched as rcl does) and refuses a planner value that differs.
"""

from __future__ import annotations

import sys

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

from rclpy.node import Node  # noqa: I100 (after the ROS environment fix)
from rclpy.parameter import Parameter
from wing_model.errors import ConfigError
from wing_model.interfaces.parameter_files import (
    fully_qualified_name,
    parameters_for,
    params_files_in,
)
from wing_model.nodes import common
from wing_model.nodes.common import ParameterSpec as P


def _unit_interval(value) -> str | None:
    return None if 0.0 <= value < 1.0 else 'must be in [0, 1)'


#: The generator's chunking, shared by the planner: set in one place, the generator's entry of the
#: parameter files (config/graph.yaml, mission settings, user files), read from the planner's own
#: list (declare).
CHUNKING = ('sample_rate', 'samples_per_message', 'max_chunks_in_flight')
PARAMETERS = [
    P(
        'mission',
        Parameter.Type.STRING,
        common.plain_descriptor(
            'Mission: a shipped name (config/missions/<name>.yaml) or a YAML path', read_only=True
        ),
        lambda v: None if v else 'must not be empty',
    ),
    P(
        'autostart',
        Parameter.Type.BOOL,
        common.plain_descriptor(
            "Start the mission as soon as the generator's parameter "
            'service is up (else call ~/start)',
            read_only=True,
        ),
    ),
    P(
        'report_path',
        Parameter.Type.STRING,
        common.plain_descriptor(
            "Write the mission report JSON here when the mission ends ('' = do not write)"
        ),
    ),
    P(
        'run_id',
        Parameter.Type.STRING,
        common.plain_descriptor(
            'Id of the run this planner belongs to, echoed in '
            "mission_state, mission_report and ~/start's answer so "
            "a watcher acts only on its own run (wing-model mission sets one per run; '' = none)",
            read_only=True,
        ),
    ),
    P(
        'sample_rate',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            "Generator sample rate, Hz (must equal the generator's)", 1.0, 100000.0, read_only=True
        ),
        common.positive,
    ),
    P(
        'samples_per_message',
        Parameter.Type.INTEGER,
        common.int_descriptor(
            "Generator samples per chunk (must equal the generator's)", 1, 10000, read_only=True
        ),
    ),
    P(
        'max_chunks_in_flight',
        Parameter.Type.INTEGER,
        common.int_descriptor(
            'Chunks issued (odom sent) but not yet acknowledged on joint_power',
            1,
            common.CHAIN_DEPTH // 2,
            read_only=True,
        ),
    ),
    P(
        'battery_reserve',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Abort when the battery state of charge (0..1) falls to or below this', 0.0, 1.0
        ),
        _unit_interval,
    ),
    P(
        'stale_timeout',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Abort when RUNNING and no joint_power acknowledgement '
            'arrived for this long (wall clock), s',
            0.0,
            3600.0,
        ),
        common.positive,
    ),
    P(
        'safe_retraction_deg',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Retraction of the safe hold gait commanded on abort, degrees', 0.0, 90.0
        ),
    ),
    P(
        'air_altitude',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'odom position.z during air phases, m (> 0: the force estimator reads z >= 0 as air)',
            0.0,
            10000.0,
            read_only=True,
        ),
        common.positive,
    ),
    P(
        'surface_depth',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Depth used for water phases without a depth (surface '
            'swimming, rest), m (> 0: z < 0 is water)',
            0.0,
            100.0,
            read_only=True,
        ),
        common.positive,
    ),
    P(
        'generator_node',
        Parameter.Type.STRING,
        common.plain_descriptor(
            'Name of the kinematics generator whose gait parameters are '
            'set (relative to the namespace)',
            read_only=True,
        ),
        lambda v: None if v else 'must not be empty',
    ),
    P(
        'actuator_status_suffix',
        Parameter.Type.STRING,
        common.plain_descriptor(
            '/diagnostics statuses whose name ends with this come from '
            'an actuator driver (docs/hardware_interface'
            '.md): ERROR or STALE aborts',
            read_only=True,
        ),
        lambda v: None if v else 'must not be empty',
    ),
    P(
        'actuator_timeout',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Abort when RUNNING and an actuator that has reported is '
            'silent on /diagnostics this long (wall), s',
            0.0,
            3600.0,
        ),
        common.positive,
    ),
]


def declare(node: Node) -> dict:
    """
    Declare PARAMETERS, the chunking defaulting to the generator's.

    Declare PARAMETERS; the CHUNKING defaults to what the node's --params-file files give the
    generator (``generator_node`` in this namespace, matched as rcl does), and a planner value must
    equal it.
    """
    v = common.declare_all(node, [s for s in PARAMETERS if s.name not in CHUNKING])
    fqn = fully_qualified_name(v['generator_node'], node.get_namespace())
    found = parameters_for(params_files_in(sys.argv), fqn)
    generator = {name: found[name] for name in CHUNKING if name in found}
    chunk_specs = [s for s in PARAMETERS if s.name in CHUNKING]
    v.update(
        common.declare_all(
            node, chunk_specs, {s.name: generator.get(s.name, s.ptype) for s in chunk_specs}
        )
    )
    for name, value in generator.items():
        if v[name] != value:
            raise ConfigError(
                f"{node.get_name()}: parameter '{name}' = {v[name]!r} differs "
                "from the generator's "
                f'{value!r}; set the chunking in the {v["generator_node"]} entry only'
            )
    return v
