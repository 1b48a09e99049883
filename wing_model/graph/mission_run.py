# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
One ``wing-model mission`` run.

Its parameter files, the graph from the topology, the mission client.

:func:`build_specs` writes the mission settings and returns the processes
(:func:`topology.process_specs` with the mission options); :func:`run_mission` starts them under
the :class:`Supervisor`, follows the run through a :class:`wing_model.mission.client.MissionClient`
(which starts the planner itself once the recorder and the Rerun bridge have subscribed) and stops
every node once the report arrived. The command (:mod:`wing_model.cli.mission`) only checks the
arguments and prints. No ROS import at module level.

Each run has its own id (:func:`new_run_id`), given to the planner as its read-only ``run_id``
parameter; the planner echoes it in every ``mission_state`` and in ``mission_report``, and the
run's client acts on nothing without it, so another graph on the same domain (or a previous run's
latched report) is never taken for this run's.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
import json
from pathlib import Path
import shutil
import sys
import tempfile
import uuid

from wing_model.config import CHOICES
from wing_model.graph import topology
from wing_model.graph.supervisor import ProcessSpec, Supervisor
from wing_model.graph.topology import GENERATOR, Options, PLANNER
from wing_model.interfaces import node_files
import yaml

#: Mission settings a user --params file may change. Chunks of 180 samples at 360 Hz = 0.5 s, equal
#: to graph.yaml's 0.5 s gait ramp: the planner commands a gait change whose ramp belongs to the
#: outgoing phase (air -> water, moving -> still) one chunk before the boundary, so the ramp ends
#: exactly there and the per-phase energy stays within 1 % of the offline mission energy (with 1 s
#: chunks the moving phase would also hold the still gait for the chunk's remaining 0.5 s: the
#: guillemot's dives came out 1.6 % low). Phases end within half a chunk of their nominal end; the
#: cross-process wake-ups per chunk, not the physics, limit the speed (docs/benchmarks.md).
#: Missions keep the configured gait ramp (graph.yaml).
MISSION_SAMPLES_PER_MESSAGE = 180
MISSION_WINDOW = 16


def options(args) -> Options:
    """
    Return the topology options of a mission run.

    (``args``: ``record``, ``rerun``, ``mock_hardware``).
    """
    return Options(
        mission=True,
        mock_hardware=bool(getattr(args, 'mock_hardware', False)),
        record=args.record is not None,
        rerun=args.rerun is not None,
    )


def observers(args, user: Sequence[Path]) -> dict[str, set[str]]:
    """
    ``{node: topics}`` each observer.

    (recorder, Rerun bridge) must have subscribed before the start.
    """
    subscribers, _services = topology.readiness(topology.process_specs(options(args), user=user))
    return subscribers


def speed_factor(text: str) -> float:
    """
    ``--speed``: ``max`` -> 0 (as fast as possible), else the factor.

    (checked by the CLI's parse_speed).
    """
    return 0.0 if str(text).strip().lower() == 'max' else float(text)


def mission_overrides(mission) -> dict:
    """Return the mission's vehicle/model overrides as nested ROS parameters for every node."""
    from wing_model.mission.model import VEHICLE_KEYS

    vehicle = {k: v for k, v in mission.vehicle.items() if k in VEHICLE_KEYS}
    model = {k: v for k, v in mission.vehicle.items() if k not in VEHICLE_KEYS}
    return {key: values for key, values in (('vehicle', vehicle), ('model', model)) if values}


def model_flag_entries(model: dict) -> dict:
    """
    Return ``{'/**/<node>': {'model': model}}`` for every node that reads the model config.

    The graph commands' model flags (``--hydro-model`` ...); one dict per node, so that the YAML
    written holds no aliases (rcl refuses them).
    """
    return {
        f'/**/{node}': {'model': dict(model)}
        for node in topology.GRAPH.names
        if node_files.reads_model_config(node)
    }


def write_params(path: Path, entries: dict) -> Path:
    path.write_text(
        yaml.safe_dump(
            {node: {'ros__parameters': values} for node, values in entries.items() if values}
        )
    )
    return path


def new_run_id() -> str:
    """Return a run id: 32 hex digits (uuid4), unique per run."""
    return uuid.uuid4().hex


def build_specs(
    args, mission, extra: list[Path], workdir: Path, run_id: str = ''
) -> list[ProcessSpec]:
    """
    Return the processes of the mission graph.

    (``args``: ``speed``, ``record``, ``rerun``, ``mock_hardware``).

    Parameter files in order (later wins, topology module docstring): config/guillemot.yaml,
    config/graph.yaml (and the node's own: mission_planner.yaml, mock_actuator.yaml), the mission
    command's own settings (``mission_settings.yaml``: odometry waits, chunking, the mission's
    ``vehicle:`` overrides, the planner's mission, the options' parameters), the user's
    ``--params`` files, then ``--speed`` (a flag beats a file). Keys are node names
    (``/**/<node>``): a node-specific entry wins over a plain ``-p`` (which ROS applies as
    ``/**``). The planner takes its chunking (sample_rate, samples_per_message,
    max_chunks_in_flight) from the generator's entries of these same files: nothing copies it.
    ``run_id`` goes to the planner's ``run_id`` through the flag files (no user file can change
    it).
    """
    run = options(args)
    watching = observers(args, extra)
    generator = {
        'wait_for_odometry': True,
        'duration': 0.0,
        'exit_when_done': False,
        'samples_per_message': MISSION_SAMPLES_PER_MESSAGE,
        'max_chunks_in_flight': MISSION_WINDOW,
        # the observers must be matched by the setpoints writer itself before the first chunk
        'wait_for_subscribers': [n for n, topics in watching.items() if '/setpoints' in topics]
        or [''],
    }
    settings = {
        '/**': mission_overrides(mission),
        f'/**/{GENERATOR}': generator,
        # one wrench per chunk and wing (graph.yaml's 40 would be 9 messages per wing and 1 s
        # chunk)
        '/**/force_estimator': {
            'wait_for_odometry': True,
            'wrench_decimation': MISSION_SAMPLES_PER_MESSAGE,
        },
        '/**/power_monitor': {'wait_for_odometry': True},
        # with a recorder or bridge the client starts the planner, once they subscribed
        f'/**/{PLANNER}': {
            'mission': str(Path(mission.source).resolve()),
            'autostart': not watching,
            'report_path': '',
        },
    }
    for node, values in topology.GRAPH.option_parameters(
        run
    ).items():  # e.g. power_source: measured
        settings.setdefault(f'/**/{node}', {}).update(values)
    flags = []
    flag_values: dict[str, dict] = {}
    if args.speed is not None:
        flag_values[f'/**/{GENERATOR}'] = {'speed_factor': speed_factor(args.speed)}
    if run_id:
        flag_values[f'/**/{PLANNER}'] = {'run_id': run_id}
    model = {k: getattr(args, k) for k in CHOICES if getattr(args, k, None) is not None}
    if model:  # --hydro-model, --retraction-model, --profile-power
        for node, values in model_flag_entries(model).items():
            flag_values.setdefault(node, {}).update(values)
    if flag_values:
        flags.append(write_params(workdir / 'mission_flags.yaml', flag_values))
    parameters = {}
    if args.record is not None:
        parameters['recorder'] = {'output': str(Path(args.record).resolve()), 'use_sim_time': True}
    if args.rerun is not None:
        parameters['rerun_bridge'] = {'mode': 'file', 'output': str(Path(args.rerun).resolve())}
    return topology.process_specs(
        run,
        settings=[write_params(workdir / 'mission_settings.yaml', settings)],
        user=extra,
        flags=flags,
        parameters=parameters,
    )


@dataclass
class MissionOutcome:
    """
    What a run left: the supervisor's exit code, the report.

    (None if the graph stopped before the end), the node log, the run's work directory (holding the
    log and the generated parameter files), the log's copy in ``--record DIR`` (None without), the
    run id, the nodes' one-line ``error:`` lines with their exit codes and why saving into
    ``--record DIR`` failed (None if it did not).
    """

    code: int
    report: dict | None
    log_path: Path
    workdir: Path
    saved_log: Path | None = None
    run_id: str = ''
    refusals: dict[str, tuple[str, int | None]] = field(default_factory=dict)
    save_error: str | None = None

    def node_failure(self) -> str | None:
        """
        Return the ``error:`` line of a node that exited non-zero (e.g. the recorder, disk full).

        Else None.
        """
        return next(
            (error for error, code in self.refusals.values() if code not in (0, None)), None
        )

    def log_tail(self, lines: int) -> str:
        path = self.log_path if self.log_path.is_file() else self.saved_log
        if path is None or not path.is_file():
            return ''
        return '\n'.join(path.read_text(encoding='utf-8', errors='replace').splitlines()[-lines:])

    def config_error(self) -> str | None:
        """Return the error line of a node that exited 2 (refused its configuration), else None."""
        return next((error for error, code in self.refusals.values() if code == 2), None)

    def settle(self, failed: bool) -> Path | None:
        """
        Remove the work directory.

        Except after a failure when it holds the only copy of the node log; returns the log to
        point the user at (``--record DIR``'s copy if any) after a failure, else None.
        """
        if self.saved_log is not None or not failed:
            self.cleanup()
        if not failed:
            return None
        return self.saved_log if self.saved_log is not None else self.log_path

    def cleanup(self) -> None:
        shutil.rmtree(self.workdir, ignore_errors=True)


def _warn_not_subscribed(names: list[str]) -> None:
    from wing_model.mission.client import START_TIMEOUT

    print(
        f'wing-model mission: warning: {", ".join(names)} not subscribed to every topic after '
        f'{START_TIMEOUT:g} s; starting anyway (the bag/view may miss the first chunks)',
        file=sys.stderr,
        flush=True,
    )


def run_mission(
    args,
    mission,
    extra: list[Path],
    on_progress: Callable[[dict], None] | None = None,
    env: dict | None = None,
    run_id: str | None = None,
) -> MissionOutcome:
    """
    Run the mission graph to the report.

    (``args`` as :func:`build_specs`, plus ``verbose``: node log lines also to stderr). With
    ``--record DIR`` the node log and ``mission_report.json`` land in DIR. ``run_id``: default a
    new one (:func:`new_run_id`). The work directory goes if this raises; otherwise
    :meth:`MissionOutcome.settle` removes it.
    """
    from wing_model.mission.client import MissionClient, START_TIMEOUT

    run_id = new_run_id() if run_id is None else run_id
    workdir = Path(tempfile.mkdtemp(prefix='wing_model_mission_'))
    log_path = workdir / 'nodes.log'
    try:
        specs = build_specs(args, mission, extra, workdir, run_id)
        subscribers, services = topology.readiness(specs)
        domain = int(env['ROS_DOMAIN_ID']) if env and env.get('ROS_DOMAIN_ID') else None
        clients: list[MissionClient] = []

        def make_client() -> None:
            # built while the node processes import (about as long on this machine as the
            # client's own rclpy start): the planner waits for it, autostart off
            client = MissionClient(
                domain_id=domain,
                subscribers=subscribers,
                services=services,
                node_name='mission_watcher',
                run_id=run_id,
            )
            clients.append(client)
            if subscribers:
                client.start_when_ready(START_TIMEOUT, _warn_not_subscribed)

        def stop(_supervisor) -> bool:
            client = clients[0]
            if on_progress is not None:
                on_progress(client.progress())
            return client.is_complete()

        try:
            with open(log_path, 'w', encoding='utf-8') as log:
                output = _Tee(log, sys.stderr) if getattr(args, 'verbose', False) else log
                supervisor = Supervisor(specs, env=env, output=output)
                code = supervisor.run(stop, on_started=make_client)
        finally:
            for client in clients:
                client.shutdown()
    except BaseException:
        shutil.rmtree(workdir, ignore_errors=True)
        raise
    client = clients[0]
    report = client.result()
    saved, save_error = None, None
    if args.record is not None and Path(args.record).is_dir():
        saved, save_error = _save_into(Path(args.record), log_path, report)
    refusals = {
        name: (error, supervisor.returncode(name)) for name, error in supervisor.errors.items()
    }
    return MissionOutcome(code, report, log_path, workdir, saved, run_id, refusals, save_error)


def _save_into(
    record: Path, log_path: Path, report: dict | None
) -> tuple[Path | None, str | None]:
    """
    Copy the node log and write ``mission_report.json`` into the bag directory ``record``.

    Returns (the log's copy or None, None or why it failed, e.g. a full disk: then the work
    directory's log is kept).
    """
    saved = record / 'nodes.log'
    try:
        shutil.copy(log_path, saved)
        if report is not None:
            (record / 'mission_report.json').write_text(json.dumps(report, indent=2) + '\n')
    except OSError as exc:
        return None, f'could not save the node log and report into {record}: {exc.strerror or exc}'
    return saved, None


class _Tee:
    """Write to several text streams (node log file and, with --verbose, stderr)."""

    def __init__(self, *streams):
        self.streams = streams

    def write(self, text: str) -> None:
        for s in self.streams:
            s.write(text)

    def flush(self) -> None:
        for s in self.streams:
            s.flush()
