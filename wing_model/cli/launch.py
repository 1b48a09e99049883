# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model launch``.

start the node graph, each node its own process (nodes: wing_model.graph.topology, processes:
wing_model.graph.supervisor).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import re

from wing_model.errors import UserError
from wing_model.graph.launch_arguments import DURATION_RANGE, SPEED_RANGE

#: A ROS namespace: ``/``-separated names of letters, digits and ``_``, none starting with a digit.
NAMESPACE = re.compile(r'/?([A-Za-z_][A-Za-z0-9_]*)(/[A-Za-z_][A-Za-z0-9_]*)*')


def parse_speed(text: str) -> float:
    """``max`` -> 0 (as fast as possible), else a factor in :data:`SPEED_RANGE`."""
    if text.strip().lower() == 'max':
        return 0.0
    try:
        value = float(text)
    except ValueError:
        value = float('nan')
    lo, hi = SPEED_RANGE
    if not lo <= value <= hi:
        raise UserError(
            f"--speed {text!r} is invalid: use a factor from {lo:g} to {hi:g} (e.g. 10) or 'max'"
        )
    return value


def check_duration(value: float) -> float:
    """
    ``--duration`` in :data:`DURATION_RANGE` simulated seconds.

    (a shorter one would produce no chunk).
    """
    lo, hi = DURATION_RANGE
    if not lo <= value <= hi:
        raise UserError(
            f'--duration {value!r} is invalid: use simulated seconds from {lo:g} to {hi:g}'
        )
    return value


def check_namespace(text: str) -> str:
    """
    ``--namespace``: empty or a valid ROS namespace.

    (rcl would refuse it only once the nodes start).
    """
    if text and not NAMESPACE.fullmatch(text):
        raise UserError(
            f'--namespace {text!r} is invalid: use names of letters, '
            "digits and '_' separated by '/', "
            f'none starting with a digit (e.g. robot1 or /fleet/robot1)'
        )
    return text


def add_domain_argument(p) -> None:
    p.add_argument(
        '--share-domain',
        action='store_true',
        help='run even if another wing_model graph is live on ROS_DOMAIN_ID (deliberate sharing; '
        'default: refuse; with ROS_DOMAIN_ID unset the run picks a free domain)',
    )


def run_environment() -> dict:
    """
    Return the environment of a run's nodes.

    This process's, with the ROS fixes (wing_model.ros_env).
    """
    from wing_model.ros_env import ensure_ros_environment

    return ensure_ros_environment(dict(os.environ))


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        'launch',
        help='run the ROS 2 node graph (one process per node)',
        description='Start kinematics_generator, force_estimator and '
        'power_monitor as separate processes '
        'with config/guillemot.yaml and config/graph.yaml (then every --params FILE).',
    )
    p.add_argument(
        '--params',
        metavar='FILE',
        action='append',
        default=[],
        help='extra ROS 2 parameter file, applied after the defaults (repeatable)',
    )
    p.add_argument(
        '--duration',
        metavar='SIM_SECONDS',
        type=float,
        default=None,
        help='stop after this much simulated time (default: run until Ctrl-C)',
    )
    p.add_argument(
        '--speed',
        metavar='FACTOR|max',
        default=None,
        help="simulated seconds per wall second, or 'max' (default: graph.yaml, 1.0)",
    )
    p.add_argument(
        '--mock-hardware',
        action=argparse.BooleanOptionalAction,
        default=False,
        help='also run mock_actuator (servo models) and compute power '
        'from its measured joint_states '
        '(default: no mock; a real driver may provide joint_states, docs/hardware_interface.md)',
    )
    p.add_argument(
        '--namespace', metavar='NS', default='', help='run the whole graph under this namespace'
    )
    from wing_model.cli.model_options import add_model_flags, BOTH_MEDIA

    add_model_flags(p, *BOTH_MEDIA)
    add_domain_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import tempfile

    from wing_model.cli.model_options import BOTH_MEDIA, model_flag_values
    from wing_model.graph.domain import run_domain
    from wing_model.graph.mission_run import model_flag_entries, write_params
    from wing_model.graph.supervisor import stop_when_exited, Supervisor
    from wing_model.graph.topology import GRAPH, launch_specs

    user = [check_params_file(name) for name in args.params]
    overrides: dict = {}
    if args.duration is not None:
        overrides.update(duration=check_duration(args.duration), exit_when_done=True)
    if args.speed is not None:
        overrides['speed_factor'] = parse_speed(args.speed)
    check_namespace(args.namespace)
    model = model_flag_values(args, *BOTH_MEDIA)
    env = run_environment()
    with (
        tempfile.TemporaryDirectory(prefix='wing_model_launch_') as workdir,
        run_domain(env, share=args.share_domain) as domain,  # held until every node has stopped
    ):
        if model:  # a flag beats the files: after every --params
            entries = model_flag_entries(model)
            user.append(write_params(Path(workdir) / 'model_flags.yaml', entries))
        supervisor = Supervisor(
            launch_specs(user, overrides, mock_hardware=args.mock_hardware),
            namespace=args.namespace,
            env=env,
        )
        if domain.picked or domain.shared:
            supervisor.say(domain.describe())
        # the generator exits 0 only once its last chunk is acknowledged (duration reached)
        code = supervisor.run(stop_when_exited(GRAPH.ends_run))
    raise_config_error(supervisor)
    return code


def check_params_file(name: str) -> Path:
    """
    Return the resolved path of a ``--params`` file that exists.

    Parses as YAML and has the ROS 2 parameter-file structure (``<node>: {ros__parameters:
    {...}}``); UserError (one line) otherwise. Which nodes its keys match and the values are the
    nodes' business (a file for any node is fine here).
    """
    from wing_model.interfaces.parameter_files import ParameterFileError, read_parameter_file

    path = Path(name)
    if not path.is_file():
        raise UserError(f'--params {name!r}: no such file (give a ROS 2 parameter YAML file)')
    try:
        read_parameter_file(path)
    except ParameterFileError as exc:
        raise UserError(f'--params {name!r}: {exc}') from None
    return path.resolve()


def raise_config_error(supervisor) -> None:
    """
    Tell whether a node that exited 2 refused its configuration.

    Re-raise its one-line error (the CLI exits 2).
    """
    for name, error in supervisor.errors.items():
        if supervisor.returncode(name) == 2:
            raise UserError(error)
