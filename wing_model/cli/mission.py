# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
``wing-model mission``.

Run a mission through the node graph (one process per node) and print the report.

Arguments and printing only; the run is :func:`wing_model.graph.mission_run.run_mission`. Exit code
0 when the mission completes, 1 (one line on stderr) when it aborts or a node fails, 2 for bad
input (one line), before
anything starts or when a node refuses its configuration. The ROS domain:
    :mod:`wing_model.graph.domain`
(a free one when ROS_DOMAIN_ID is unset, a refusal when another wing_model graph lives on it).
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys

from wing_model.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        'mission',
        help='run a mission through the ROS 2 node graph and print its report',
        description='Launch the node graph (every node its own process) with the '
        'mission planner, run the '
        'mission to its end, print the per-phase report. Exit 0 when complete, 1 on abort.',
    )
    p.add_argument(
        'mission',
        help='shipped mission name (see config/missions/) or path to a mission YAML file',
    )
    p.add_argument(
        '--speed',
        metavar='FACTOR|max',
        default=None,
        help="simulated seconds per wall second, or 'max' (default: graph.yaml, 1.0)",
    )
    p.add_argument(
        '--record',
        metavar='DIR',
        default=None,
        help='record every topic into the MCAP bag DIR (must not exist) and write '
        'DIR/mission_report.json',
    )
    p.add_argument(
        '--rerun',
        metavar='FILE',
        default=None,
        help='write a Rerun recording FILE (.rrd, must not exist)',
    )
    p.add_argument(
        '--params',
        metavar='FILE',
        action='append',
        default=[],
        help='extra ROS 2 parameter file applied after the defaults and the mission settings '
        '(repeatable; only --speed beats it)',
    )
    p.add_argument(
        '--mock-hardware',
        action=argparse.BooleanOptionalAction,
        default=False,
        help='also run mock_actuator (servo models) and count power from '
        'its measured joint_states; '
        'its /diagnostics ERROR aborts the mission (default: no mock)',
    )
    p.add_argument(
        '--verbose',
        action='store_true',
        help="print the nodes' log lines (default: only on failure)",
    )
    from wing_model.cli.launch import add_domain_argument
    from wing_model.cli.model_options import add_model_flags, BOTH_MEDIA

    add_model_flags(p, *BOTH_MEDIA)
    add_domain_argument(p)
    p.set_defaults(func=run)


def _check_inputs(args) -> tuple[object, list[Path]]:
    """Validate everything before a process starts; returns (mission, extra parameter files)."""
    from wing_model.cli.launch import check_params_file, parse_speed
    from wing_model.cli.model_options import BOTH_MEDIA, model_flag_values
    from wing_model.cli.output import check_parent_writable
    from wing_model.mission.model import load_mission

    mission = load_mission(args.mission)  # ConfigError: one line naming the file / phase / key
    model_flag_values(args, *BOTH_MEDIA)  # UserError: one line naming the flag
    if args.speed is not None:
        parse_speed(args.speed)
    extra = [check_params_file(name) for name in args.params]
    if args.record is not None:
        if Path(args.record).exists():
            raise UserError(
                f'--record {args.record!r} already exists; give a new directory (a bag is never '
                'overwritten)'
            )
        check_parent_writable(Path(args.record), f'--record {args.record!r}')
    if args.rerun is not None:
        if not args.rerun.endswith('.rrd'):
            raise UserError(f'--rerun {args.rerun!r}: expected a file name ending in .rrd')
        if Path(args.rerun).exists():
            raise UserError(f'--rerun {args.rerun!r} already exists; give a new file name')
        check_parent_writable(Path(args.rerun), f'--rerun {args.rerun!r}')
    return mission, extra


def run(args: argparse.Namespace) -> int:
    mission, extra = _check_inputs(args)
    from wing_model.cli.launch import run_environment
    from wing_model.cli.mission_energy import format_table
    from wing_model.cli.output import MissionProgress
    from wing_model.graph.domain import run_domain
    from wing_model.graph.mission_run import run_mission

    env = run_environment()
    with run_domain(env, share=args.share_domain) as domain:  # held until every node has stopped
        if domain.picked or domain.shared:
            print(f'wing-model mission: {domain.describe()}', file=sys.stderr, flush=True)
        progress = MissionProgress()
        try:
            outcome = run_mission(args, mission, extra, on_progress=progress.update, env=env)
        finally:
            progress.close()
    report, code = outcome.report, outcome.code
    refused = outcome.config_error()
    # a node refused its configuration (a --params value): the user's mistake
    if refused is not None:
        outcome.settle(failed=False)
        raise UserError(refused)
    if report is None:
        log = outcome.settle(failed=True)
        if not args.verbose:
            print(outcome.log_tail(20), file=sys.stderr)
        print(
            'wing-model mission: error: the graph stopped before the '
            f'mission ended (launcher exit {code}); '
            f'node log: {log}',
            file=sys.stderr,
        )
        return 1
    print(f'mission {report["mission"]}: {report["state"]}')
    print(format_table(report))
    for value, what in ((args.record, 'bag and report'), (args.rerun, 'rerun recording')):
        if value is not None:
            print(f'{what}: {value}')
    if report['state'] != 'COMPLETE' or code != 0 or outcome.save_error:
        log = outcome.settle(failed=True)
        failure = outcome.node_failure() or outcome.save_error  # e.g. the recorder on a full disk
        if report['state'] != 'COMPLETE':
            failure = f'aborted: {report["aborted"]}'
        elif failure is None:
            failure = f'error: a node failed while stopping (launcher exit {code})'
        else:
            failure = f'error: {failure}'
        print(f'wing-model mission: {failure} (node log: {log})', file=sys.stderr)
        return 1
    outcome.settle(failed=False)
    return 0
