"""``wing-model launch``: start the node graph, each node its own process (nodes: wing_model.graph.topology,
processes: wing_model.graph.supervisor)."""

from __future__ import annotations

import argparse
from pathlib import Path

from wing_model.errors import UserError


def parse_speed(text: str) -> float:
    """``max`` -> 0 (as fast as possible), else a factor > 0."""
    if text.strip().lower() == "max":
        return 0.0
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise UserError(f"--speed {text!r} is invalid: use a factor > 0 (e.g. 10) or 'max'")
    return value


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "launch", help="run the ROS 2 node graph (one process per node)",
        description="Start kinematics_generator, force_estimator and power_monitor as separate processes "
                    "with config/guillemot.yaml and config/graph.yaml (then every --params FILE).")
    p.add_argument("--params", metavar="FILE", action="append", default=[],
                   help="extra ROS 2 parameter file, applied after the defaults (repeatable)")
    p.add_argument("--duration", metavar="SIM_SECONDS", type=float, default=None,
                   help="stop after this much simulated time (default: run until Ctrl-C)")
    p.add_argument("--speed", metavar="FACTOR|max", default=None,
                   help="simulated seconds per wall second, or 'max' (default: graph.yaml, 1.0)")
    p.add_argument("--mock-hardware", action=argparse.BooleanOptionalAction, default=False,
                   help="also run mock_actuator (servo models) and compute power from its measured joint_states "
                        "(default: no mock; a real driver may provide joint_states, docs/hardware_interface.md)")
    p.add_argument("--namespace", metavar="NS", default="", help="run the whole graph under this namespace")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from wing_model.graph.supervisor import Supervisor, stop_when_exited
    from wing_model.graph.topology import GRAPH, launch_specs

    user = [check_params_file(name) for name in args.params]
    overrides: dict = {}
    if args.duration is not None:
        if not args.duration > 0:
            raise UserError(f"--duration {args.duration!r} is invalid: use simulated seconds > 0")
        overrides.update(duration=args.duration, exit_when_done=True)
    if args.speed is not None:
        overrides["speed_factor"] = parse_speed(args.speed)
    supervisor = Supervisor(launch_specs(user, overrides, mock_hardware=args.mock_hardware), namespace=args.namespace)
    # the generator exits 0 only once its last chunk is acknowledged (duration reached)
    code = supervisor.run(stop_when_exited(GRAPH.ends_run))
    raise_config_error(supervisor)
    return code


def check_params_file(name: str) -> Path:
    """The resolved path of a ``--params`` file that exists, parses as YAML and has the ROS 2 parameter-file
    structure (``<node>: {ros__parameters: {...}}``); UserError (one line) otherwise. Which nodes its keys
    match and the values are the nodes' business (a file for any node is fine here)."""
    from wing_model.interfaces.parameter_files import ParameterFileError, read_parameter_file

    path = Path(name)
    if not path.is_file():
        raise UserError(f"--params {name!r}: no such file (give a ROS 2 parameter YAML file)")
    try:
        read_parameter_file(path)
    except ParameterFileError as exc:
        raise UserError(f"--params {name!r}: {exc}") from None
    return path.resolve()


def raise_config_error(supervisor) -> None:
    """A node that exited 2 refused its configuration: re-raise its one-line error (the CLI exits 2)."""
    for name, error in supervisor.errors.items():
        if supervisor.returncode(name) == 2:
            raise UserError(error)
