"""``wing-model mission``: run a mission through the whole node graph, one process per node.

Starts power_monitor, force_estimator, kinematics_generator (waiting for odometry), mission_planner and,
when asked, recorder (``--record DIR``), rerun_bridge (``--rerun FILE``) and mock_actuator
(``--mock-hardware``) through
:class:`wing_model.launcher.Launcher`; a small rclpy node in this process follows ``mission_state`` to
draw the progress bar and takes the report from ``mission_report``. Exit code 0 when the mission
completes, 1 (one line on stderr) when it aborts or a node fails, 2 for bad input before anything starts.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import tempfile
import threading
from pathlib import Path

import yaml

from wing_model.cli.mission_start import (
    OBSERVED_TOPICS,
    Starter,
    observers,
    recorded_topics,
    setpoint_observers,
)
from wing_model.errors import UserError

GENERATOR = "kinematics_generator"
NODE_LOG_TAIL = 20
#: Mission settings a user --params file may change. Chunks of 180 samples at 360 Hz = 0.5 s, equal to
#: graph.yaml's 0.5 s gait ramp: the planner commands a gait change whose ramp belongs to the outgoing phase
#: (air -> water, moving -> still) one chunk before the boundary, so the ramp ends exactly there and the
#: per-phase energy stays within 1 % of the offline mission energy (with 1 s chunks the moving phase would
#: also hold the still gait for the chunk's remaining 0.5 s: the guillemot's dives came out 1.6 % low).
#: Phases end within half a chunk of their nominal end; the cross-process wake-ups per chunk, not the
#: physics, limit the speed (docs/benchmarks.md). Missions keep the configured gait ramp (graph.yaml).
MISSION_SAMPLES_PER_MESSAGE = 180
MISSION_WINDOW = 16


def add_parser(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "mission", help="run a mission through the ROS 2 node graph and print its report",
        description="Launch the node graph (every node its own process) with the mission planner, run the "
                    "mission to its end, print the per-phase report. Exit 0 when complete, 1 on abort.")
    p.add_argument("mission", help="shipped mission name (see config/missions/) or path to a mission YAML file")
    p.add_argument("--speed", metavar="FACTOR|max", default=None,
                   help="simulated seconds per wall second, or 'max' (default: graph.yaml, 1.0)")
    p.add_argument("--record", metavar="DIR", default=None,
                   help="record every topic into the MCAP bag DIR (must not exist) and write "
                        "DIR/mission_report.json")
    p.add_argument("--rerun", metavar="FILE", default=None, help="write a Rerun recording FILE (.rrd, must not exist)")
    p.add_argument("--params", metavar="FILE", action="append", default=[],
                   help="extra ROS 2 parameter file applied after the defaults and the mission settings "
                        "(repeatable; only --speed beats it)")
    p.add_argument("--mock-hardware", action=argparse.BooleanOptionalAction, default=False,
                   help="also run mock_actuator (servo models) and count power from its measured joint_states; "
                        "its /diagnostics ERROR aborts the mission (default: no mock)")
    p.add_argument("--verbose", action="store_true", help="print the nodes' log lines (default: only on failure)")
    p.set_defaults(func=run)
    return p


# ---------------------------------------------------------------------------------------- set-up

def _check_inputs(args) -> tuple[object, list[Path]]:
    """Validate everything before a process starts; returns (mission, extra parameter files)."""
    from wing_model.cli.launch import check_params_file, parse_speed
    from wing_model.mission.model import load_mission

    mission = load_mission(args.mission)  # ConfigError: one line naming the file / phase / key
    if args.speed is not None:
        parse_speed(args.speed)
    extra = [check_params_file(name) for name in args.params]
    if args.record is not None and Path(args.record).exists():
        raise UserError(f"--record {args.record!r} already exists; give a new directory (a bag is never overwritten)")
    if args.rerun is not None:
        if not args.rerun.endswith(".rrd"):
            raise UserError(f"--rerun {args.rerun!r}: expected a file name ending in .rrd")
        if Path(args.rerun).exists():
            raise UserError(f"--rerun {args.rerun!r} already exists; give a new file name")
    return mission, extra


def _mission_overrides(mission) -> dict:
    """The mission's vehicle/model overrides as nested ROS parameters for every node."""
    from wing_model.mission.model import VEHICLE_KEYS

    vehicle = {k: v for k, v in mission.vehicle.items() if k in VEHICLE_KEYS}
    model = {k: v for k, v in mission.vehicle.items() if k not in VEHICLE_KEYS}
    out = {}
    if vehicle:
        out["vehicle"] = vehicle
    if model:
        out["model"] = model
    return out


def _write_params(path: Path, entries: dict) -> Path:
    path.write_text(yaml.safe_dump({node: {"ros__parameters": values} for node, values in entries.items() if values}))
    return path


def build_specs(args, mission, extra: list[Path], workdir: Path) -> list:
    """NodeSpecs of the mission graph.

    Parameter files in order (later wins): config/guillemot.yaml, config/graph.yaml (and
    config/mission_planner.yaml for the planner), the mission command's own settings
    (``mission_settings.yaml``: odometry waits, chunking, the mission's ``vehicle:`` overrides, the
    planner's mission), the user's ``--params`` files, then ``--speed`` (a flag beats a file). Keys are
    node names (``/**/<node>``): a node-specific entry wins over a plain ``-p`` (which ROS applies as
    ``/**``). The planner takes its chunking (sample_rate, samples_per_message, max_chunks_in_flight) from
    the generator's entries of these same files (wing_model.nodes.mission_planner): nothing copies it.
    """
    from wing_model.cli.launch import parse_speed
    from wing_model.launcher import NodeSpec, default_params_files
    from wing_model.paths import config_file

    generator = {"wait_for_odometry": True, "duration": 0.0, "exit_when_done": False,
                 "samples_per_message": MISSION_SAMPLES_PER_MESSAGE, "max_chunks_in_flight": MISSION_WINDOW,
                 # the observers must be matched by the setpoints writer itself before the first chunk
                 "wait_for_subscribers": setpoint_observers(args, extra) or [""]}
    settings = {
        "/**": _mission_overrides(mission),
        f"/**/{GENERATOR}": generator,
        # one wrench per chunk and wing (graph.yaml's 40 would be 9 messages per wing and 1 s chunk)
        "/**/force_estimator": {"wait_for_odometry": True, "wrench_decimation": MISSION_SAMPLES_PER_MESSAGE},
        "/**/power_monitor": {"wait_for_odometry": True,
                              **({"power_source": "measured"} if getattr(args, "mock_hardware", False) else {})},
        # with a recorder or bridge the command starts the planner itself, once they subscribed
        "/**/mission_planner": {"mission": str(Path(mission.source).resolve()),
                                "autostart": not observers(args), "report_path": ""},
    }
    settings_file = _write_params(workdir / "mission_settings.yaml", settings)
    after = list(extra)
    if args.speed is not None:
        after.append(_write_params(workdir / "mission_flags.yaml",
                                   {f"/**/{GENERATOR}": {"speed_factor": parse_speed(args.speed)}}))
    common_files = [*default_params_files(), settings_file, *after]
    planner_files = [*default_params_files(), config_file("mission_planner.yaml"), settings_file, *after]
    specs = []
    if args.record is not None:  # first, so it is subscribed before the first chunk
        specs.append(NodeSpec("recorder", "recorder", list(extra), {"output": str(Path(args.record).resolve()),
                                                           "use_sim_time": True}))
    if args.rerun is not None:
        specs.append(NodeSpec("rerun_bridge", "rerun_bridge", common_files,
                              {"mode": "file", "output": str(Path(args.rerun).resolve())}))
    if getattr(args, "mock_hardware", False):  # follows estimated_torques (setpoints + feed-forward effort)
        specs.append(NodeSpec("mock_actuator", "mock_actuator",
                              [*default_params_files(), config_file("mock_actuator.yaml"), settings_file, *after],
                              remaps={"setpoints": "estimated_torques"}))
    specs += [
        NodeSpec("power_monitor", "power_monitor", common_files),
        NodeSpec("force_estimator", "force_estimator", common_files),
        NodeSpec(GENERATOR, GENERATOR, common_files),
        NodeSpec("mission_planner", "mission_planner", planner_files),
    ]
    return specs


# ---------------------------------------------------------------------------------------- watching

def make_watcher():
    """A node following mission_state and mission_report (rclpy imported here, not at module import)."""
    import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

    # isort: split

    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.node import Node
    from std_msgs.msg import String

    from wing_model.nodes.mission_planner import LATCHED_QOS

    class MissionWatcher(Node):
        def __init__(self):
            super().__init__("mission_watcher")
            self.state: dict[str, str] = {}
            self.report: dict | None = None
            self.create_subscription(DiagnosticArray, "mission_state", self._on_state, LATCHED_QOS)
            self.create_subscription(String, "mission_report", self._on_report, LATCHED_QOS)

        def _on_state(self, msg) -> None:
            if msg.status:
                self.state = {kv.key: kv.value for kv in msg.status[0].values}

        def _on_report(self, msg) -> None:
            self.report = json.loads(msg.data)

    return MissionWatcher()


class Progress:
    """tqdm bar on a terminal, plain lines (every 10 % and at each phase) otherwise; on stderr."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.tty = self.stream.isatty()
        self._bar = None
        self._last_phase = None
        self._last_decile = -1

    def update(self, state: dict) -> None:
        if not state or state.get("state") == "IDLE":
            return
        total, sim = float(state["total_duration"]), float(state["sim_time"])
        phase = f"{state['phase']} ({int(state['phase_index']) + 1}/{state['phase_count']}, {state['medium']})"
        if self.tty:
            if self._bar is None:
                from tqdm import tqdm

                self._bar = tqdm(total=round(total, 3), unit="sim s", file=self.stream, dynamic_ncols=True,
                                 bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")
            self._bar.set_description_str(phase, refresh=False)
            self._bar.n = round(sim, 3)
            self._bar.refresh()
            return
        decile = int(10 * float(state["progress"]) + 1e-9)
        if phase != self._last_phase or decile != self._last_decile:
            self._last_phase, self._last_decile = phase, decile
            print(f"mission: {100 * float(state['progress']):5.1f} %  t={sim:.1f}/{total:.1f} s  phase {phase}",
                  file=self.stream, flush=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


# ---------------------------------------------------------------------------------------- run

def run(args: argparse.Namespace) -> int:
    mission, extra = _check_inputs(args)
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    from wing_model.cli.mission_energy import format_table
    from wing_model.launcher import Launcher

    workdir = Path(tempfile.mkdtemp(prefix="wing_model_mission_"))
    log_path = workdir / "nodes.log"
    specs = build_specs(args, mission, extra, workdir)
    rclpy.init(args=[], signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    watcher = make_watcher()
    recorder_files = next((spec.params_files for spec in specs if spec.name == "recorder"), [])
    starter = Starter(watcher, {name: recorded_topics(recorder_files) if name == "recorder" else set(OBSERVED_TOPICS)
                                for name in observers(args)})
    executor = SingleThreadedExecutor()
    executor.add_node(watcher)

    def spin() -> None:
        try:
            executor.spin()
        except ExternalShutdownException:
            pass

    spinning = threading.Thread(target=spin, daemon=True)
    spinning.start()
    progress = Progress()
    try:
        with open(log_path, "w", encoding="utf-8") as log:
            output = _Tee(log, sys.stderr) if args.verbose else log
            launcher = Launcher(specs, output=output)

            def stop(_launcher) -> bool:
                starter.poll()
                progress.update(watcher.state)
                return watcher.report is not None

            code = launcher.run(stop)
    finally:
        progress.close()
        executor.shutdown(timeout_sec=1.0)
        # the spin thread must be out of rcl before the node and context go: destroying them under a
        # running wait aborts the process ("terminate called without an active exception")
        spinning.join(timeout=10.0)
        watcher.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    report = watcher.report
    if args.record is not None and Path(args.record).is_dir():
        shutil.copy(log_path, Path(args.record) / "nodes.log")
        if report is not None:
            (Path(args.record) / "mission_report.json").write_text(json.dumps(report, indent=2) + "\n")
    if report is None:
        tail = log_path.read_text(encoding="utf-8").splitlines()[-NODE_LOG_TAIL:]
        if not args.verbose:
            print("\n".join(tail), file=sys.stderr)
        print(f"wing-model mission: error: the graph stopped before the mission ended (launcher exit {code}); "
              f"node log: {log_path}", file=sys.stderr)
        return 1
    print(f"mission {report['mission']}: {report['state']}")
    print(format_table(report))
    if args.record is not None:
        print(f"bag and report: {args.record}")
    if args.rerun is not None:
        print(f"rerun recording: {args.rerun}")
    if report["state"] != "COMPLETE":
        print(f"wing-model mission: aborted: {report['aborted']}", file=sys.stderr)
        return 1
    if code != 0:
        print(f"wing-model mission: error: a node failed while stopping (launcher exit {code}); "
              f"node log: {log_path}", file=sys.stderr)
        return 1
    shutil.rmtree(workdir, ignore_errors=True)
    return 0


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
