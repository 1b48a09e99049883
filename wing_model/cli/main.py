# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model``: one console script, one module per subcommand.

Each subcommand module exposes ``add_parser(subparsers)`` which registers its parser and
sets ``func(args) -> int``. Modules must not import rclpy at import time so that the
offline tools work without ROS.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from wing_model import __version__
from wing_model.errors import UserError
from wing_model.ros_env import ensure_ros_environment

# Order is the order shown in --help.
SUBCOMMAND_MODULES = [
    'wing_model.cli.aquatic',
    'wing_model.cli.aerial',
    'wing_model.cli.chart',
    'wing_model.cli.mission_energy',
    'wing_model.cli.optimize',
    'wing_model.cli.reproduce',
    'wing_model.cli.bag',
    'wing_model.cli.launch',
    'wing_model.cli.mission',
    'wing_model.cli.view',
]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='wing-model',
        description='Multi-modal flapping-wing model and ROS 2 vehicle-controller graph.',
    )
    parser.add_argument('--version', action='version', version=f'wing-model {__version__}')
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND')
    subparsers.required = True
    for module_name in SUBCOMMAND_MODULES:
        importlib.import_module(module_name).add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    # before any subcommand imports rclpy: loopback-only DDS for this process and every child it
    # starts
    ensure_ros_environment()
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = int(args.func(args) or 0)
        sys.stdout.flush()  # inside the try: a closed pipe (`| head`) surfaces here, not at exit
        return code
    except UserError as exc:
        print(f'wing-model {args.command}: error: {exc}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # the reader of stdout went away: quiet, as the Python docs recommend (signal module, "Note
        # on SIGPIPE"): point stdout at devnull so the interpreter's final flush cannot fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # 128 + SIGPIPE, what a shell reports for a command killed by the closed pipe


if __name__ == '__main__':
    sys.exit(main())
