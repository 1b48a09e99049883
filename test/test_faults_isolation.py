"""Issue 18, two runs on one machine and orphaned nodes (process tests where processes are involved).

* The domain probe: UDP ports of a domain's block in /proc/net, the run claim (atomic bind), the pick of a
  free domain when ROS_DOMAIN_ID is unset, the refusal (one line, exit 2) when another run holds the domain
  or a wing_model graph is live on it, ``--share-domain``; bad ROS_DOMAIN_ID / WING_MODEL_DOMAIN_RANGE.
* Two ``wing-model mission`` runs at once with ROS_DOMAIN_ID unset: each says which domain it picked, they
  differ, both complete and each bag holds only its own run's setpoints.
* SIGKILL of ``wing-model launch`` / ``mission``: every node ends (PR_SET_PDEATHSIG, SIGTERM: the recorder
  still closes its bag) and the domain is free again; nodes started from a thread that then ended live on
  until their process dies.
* CLI values outside their ranges: one line, exit 2, nothing started.
* An aborted mission without ``--record`` keeps its node log and names it; with ``--record`` the log is in
  the bag directory and no work directory is left.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from wing_model.cli.main import main
from wing_model.errors import UserError
from wing_model.graph import domain as dom

pytestmark = pytest.mark.timeout(240)

MISSION_YAML = """\
mission:
  name: iso_test
  phases:
    - {name: cruise, medium: air, speed: 19.1, duration: 2.0}
    - {name: swim, medium: water, speed: 1.5, duration: 2.0, depth: 1.0}
"""
CHUNKS = 8  # 4 s simulated in chunks of 180 samples at 360 Hz


def _range_env() -> str:
    return os.environ.get(dom.RANGE_VARIABLE, "1-100")


def _cli(args: list[str], env: dict, cwd: Path, timeout: float = 180) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "wing_model.cli.main", *args], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def _gone(pid: int) -> bool:
    """The process has ended (a zombie waiting for a reaper counts as ended)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return True
    return "\nState:\tZ" in status or "\nState:\tX" in status


def _wait(condition, timeout: float, what: str, proc=None) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if proc is not None:
            assert proc.poll() is None, f"exited early ({proc.returncode}) waiting for {what}"
        assert time.monotonic() < deadline, f"no {what} within {timeout} s"
        time.sleep(0.05)  # polling a condition


def _free_test_domain() -> int:
    """A domain of the suite's range, free now (not reserved: the caller binds what it needs)."""
    lo, hi = dom.domain_range({dom.RANGE_VARIABLE: _range_env()})
    taken = dom.free_domain(lo, hi, dom.RESERVE_CLAIM, lo + os.getpid() % (hi - lo + 1))
    assert taken is not None
    taken.close()
    return taken.domain


# ---------------------------------------------------------------------------------------------- the probe
def test_ports_of_a_domain_are_read_from_proc_net(tmp_path):
    d = 5
    udp = tmp_path / "udp"
    udp.write_text(
        "  sl  local_address rem_address   st tx_queue rx_queue tr tm->when retrnsmt   uid  timeout inode\n"
        f"   1: 0100007F:{dom.port_of(d, 12):04X} 00000000:0000 07 00000000:00000000 00:00000000 00000000  0 0 4242 2\n"
        f"   2: 00000000:{dom.port_of(d + 1, 3):04X} 00000000:0000 07 00000000:00000000 00:00000000 00000000  0 0 77 2\n")
    ports = dom.bound_udp_ports([udp, tmp_path / "missing"])
    assert ports == {dom.port_of(d, 12): 4242, dom.port_of(d + 1, 3): 77}
    assert dom.used_offsets(d, ports) == {12} and dom.dds_in_use(d, ports)
    assert dom.used_offsets(d + 1, ports) == {3} and not dom.dds_in_use(d + 1, ports)  # a claim is not DDS
    assert dom.used_offsets(d + 2, ports) == set()

    # a live socket on a DDS port of a free domain makes it used; the pick skips it
    d = _free_test_domain()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", dom.port_of(d, 20)))
        assert 20 in dom.used_offsets(d) and dom.dds_in_use(d)
        taken = dom.free_domain(d, d)
        assert taken is None
    assert not dom.used_offsets(d)


def test_the_claim_is_exclusive_and_a_set_domain_that_is_held_is_refused():
    d = _free_test_domain()
    first = dom.claim(d)
    assert first is not None and dom.claim(d) is None  # bind is the atomic test
    try:
        with pytest.raises(UserError) as refused:
            dom.run_domain({"ROS_DOMAIN_ID": str(d)})
        text = str(refused.value)
        assert f"ROS_DOMAIN_ID={d} is taken" in text and f"pid {os.getpid()}" in text and "--share-domain" in text
        assert "\n" not in text
        shared = dom.run_domain({"ROS_DOMAIN_ID": str(d)}, share=True)
        assert shared.claim is None and shared.domain == d and "holds it" in shared.shared
        assert "shared on purpose" in shared.describe()
    finally:
        first.close()
    with dom.run_domain({"ROS_DOMAIN_ID": str(d)}) as mine:  # free again: claimed by this run
        assert mine.claim is not None and not mine.picked and dom.claim(d) is None
    again = dom.claim(d)  # the run's claim went with it
    assert again is not None
    again.close()


def test_the_suites_domains_are_probed_and_reserved():
    """test/conftest.py's next_domain_id: a domain with nothing bound but this suite's own reservation
    (7403 + 250 d), so a parallel suite probing the same range skips it; a busy domain is skipped."""
    from conftest import next_domain_id

    d = next_domain_id()
    assert dom.used_offsets(d) == {dom.RESERVE_CLAIM} and dom.claim(d, dom.RESERVE_CLAIM) is None
    assert not dom.dds_in_use(d)
    lo, hi = dom.domain_range({dom.RANGE_VARIABLE: _range_env()})
    assert lo <= d <= hi
    run = dom.claim(d)  # a command run on the suite's domain still gets its run claim
    assert run is not None
    run.close()


def test_an_unset_domain_picks_a_free_one_and_two_picks_differ():
    env_a, env_b = ({dom.RANGE_VARIABLE: _range_env()} for _ in range(2))
    with dom.run_domain(env_a) as a, dom.run_domain(env_b) as b:
        assert a.picked and b.picked and a.domain != b.domain
        assert env_a["ROS_DOMAIN_ID"] == str(a.domain) and env_b["ROS_DOMAIN_ID"] == str(b.domain)
        assert f"running on free domain {a.domain}" in a.describe()
        lo, hi = dom.domain_range(env_a)
        assert lo <= a.domain <= hi and lo <= b.domain <= hi
    assert dom.DEFAULT_RANGE == (0, 101) and dom.domain_range({}) == (0, 101)


@pytest.mark.parametrize("env, message", [
    ({"ROS_DOMAIN_ID": "abc"}, "ROS_DOMAIN_ID='abc' is invalid: use an integer 0-232"),
    ({"ROS_DOMAIN_ID": "233"}, "ROS_DOMAIN_ID='233' is invalid"),
    ({"ROS_DOMAIN_ID": "-1"}, "ROS_DOMAIN_ID='-1' is invalid"),
    ({"WING_MODEL_DOMAIN_RANGE": "9-2"}, "WING_MODEL_DOMAIN_RANGE='9-2' is invalid"),
    ({"WING_MODEL_DOMAIN_RANGE": "1-300"}, "WING_MODEL_DOMAIN_RANGE='1-300' is invalid"),
    ({"WING_MODEL_DOMAIN_RANGE": "x"}, "WING_MODEL_DOMAIN_RANGE='x' is invalid"),
])
def test_bad_domain_settings_are_one_line_exit_2(monkeypatch, capsys, env, message):
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    for argv in (["launch", "--duration", "1"], ["mission", "guillemot"]):
        start = time.monotonic()
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert message in err and "\n" not in err, err
        assert time.monotonic() - start < 10  # refused before anything started


@pytest.mark.parametrize("argv, message", [
    (["mission", "guillemot", "--speed", "1e7"], "--speed '1e7' is invalid: use a factor from 0.1 to 1e+06"),
    (["mission", "guillemot", "--speed", "1e-300"], "--speed '1e-300' is invalid"),
    (["mission", "guillemot", "--speed", "nan"], "--speed 'nan' is invalid"),
    (["mission", "guillemot", "--speed", "inf"], "--speed 'inf' is invalid"),
    (["launch", "--speed", "1e-300"], "--speed '1e-300' is invalid"),
    (["launch", "--speed", "0.01"], "--speed '0.01' is invalid"),
    (["launch", "--speed", "1e7"], "--speed '1e7' is invalid"),
    (["launch", "--duration", "1e-12"], "--duration 1e-12 is invalid: use simulated seconds from 0.001 to 1e+07"),
    (["launch", "--duration", "1e8"], "--duration 100000000.0 is invalid"),
    (["launch", "--duration", "nan"], "--duration nan is invalid"),
    (["launch", "--duration", "inf"], "--duration inf is invalid"),
    (["launch", "--namespace", "a b"], "--namespace 'a b' is invalid"),
    (["launch", "--namespace", "1robot"], "--namespace '1robot' is invalid"),
    (["launch", "--namespace", "/robot/"], "--namespace '/robot/' is invalid"),
])
def test_cli_values_out_of_range_are_one_line_exit_2(capsys, argv, message):
    start = time.monotonic()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err, err
    assert time.monotonic() - start < 10  # nothing started


def test_a_node_refusing_its_configuration_in_a_mission_is_one_line_exit_2(tmp_path, ros_env):
    """A --params value outside a node's range: the node's own one line, exit 2 (was exit 1, generic)."""
    params = tmp_path / "fast.yaml"
    params.write_text("/**/kinematics_generator:\n  ros__parameters:\n    speed_factor: 1.0e7\n")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    done = _cli(["mission", "guillemot", "--params", str(params)], dict(ros_env, TMPDIR=str(tmp)), tmp_path)
    assert done.returncode == 2, done.stderr[-3000:]
    line = done.stderr.strip()
    assert "\n" not in line and line.startswith("wing-model mission: error: ") and "speed_factor" in line, line
    assert "Traceback" not in done.stdout + done.stderr and not list(tmp.iterdir())


def test_the_extremes_accepted_finish(tmp_path, ros_env):
    """The smallest --duration and the largest --speed are accepted and end (exit 0), as --speed max."""
    done = _cli(["launch", "--duration", "0.001", "--speed", "1e6"], ros_env, tmp_path, timeout=120)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr
    assert "finished: chunks=1 " in done.stdout and "stop condition reached" in done.stdout
    assert "Traceback" not in done.stdout


# ---------------------------------------------------------------------------------------- two runs, one host
def test_two_runs_with_the_domain_unset_pick_different_domains_and_stay_apart(tmp_path):
    mission = tmp_path / "iso.yaml"
    mission.write_text(MISSION_YAML)
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    env.update(PYTHONUNBUFFERED="1", TMPDIR=str(tmp_path), **{dom.RANGE_VARIABLE: _range_env()})
    runs = [subprocess.Popen([sys.executable, "-m", "wing_model.cli.main", "mission", str(mission), "--speed", "max",
                              "--record", str(tmp_path / f"bag{i}")], env=env, cwd=tmp_path,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for i in range(2)]
    outputs = [run.communicate(timeout=200) for run in runs]
    domains = []
    for run, (out, err) in zip(runs, outputs, strict=True):
        assert run.returncode == 0, err[-3000:]
        assert out.splitlines()[0] == "mission iso_test: COMPLETE", out
        picked = re.search(r"ROS_DOMAIN_ID unset: running on free domain (\d+)", err)
        assert picked, err
        domains.append(int(picked.group(1)))
    assert domains[0] != domains[1]
    from wing_model.bag import bag_info

    for i in range(2):  # each bag holds its own run's chunks only (shared, it held both generators')
        topics = bag_info(tmp_path / f"bag{i}").topics
        assert topics["/setpoints"].count == CHUNKS and topics["/odom"].count == CHUNKS, i
    assert not list(tmp_path.glob("wing_model_mission_*"))  # completed runs leave no work directory


def test_a_live_graph_or_run_on_a_set_domain_is_refused_with_one_line(tmp_path, ros_env):
    """Another ``wing-model launch`` (it holds the run claim) and a graph started without the CLI (found by
    the node look-up) both refuse a run on their domain."""
    from wing_model.graph.supervisor import ProcessSpec, Supervisor
    from wing_model.graph.topology import shared_files

    log = tmp_path / "launch.log"
    with log.open("w") as out:
        launch = subprocess.Popen([sys.executable, "-m", "wing_model.cli.main", "launch"], env=ros_env,
                                  stdout=out, stderr=subprocess.STDOUT, text=True)
    other_env = dict(ros_env, ROS_DOMAIN_ID=str(_free_test_domain()))
    graph_log = open(tmp_path / "graph.log", "w")  # noqa: SIM115 - closed below
    graph = Supervisor([ProcessSpec("kinematics_generator", "kinematics_generator", shared_files())],
                       env=other_env, output=graph_log)
    try:
        graph.start()
        _wait(lambda: "started kinematics_generator" in log.read_text(), 60, "launch", launch)
        _wait(lambda: "samples/message" in (tmp_path / "graph.log").read_text(), 60, "the bare graph")
        held = _cli(["mission", "guillemot"], ros_env, tmp_path, timeout=60)
        assert held.returncode == 2
        line = held.stderr.strip()
        assert "\n" not in line and f"another run, wing-model launch (pid {launch.pid}), holds it" in line, line
        found = _cli(["launch", "--duration", "1"], other_env, tmp_path, timeout=60)
        assert found.returncode == 2
        line = found.stderr.strip()
        assert "\n" not in line and "a wing_model graph is live on it (/kinematics_generator)" in line, line
    finally:
        launch.send_signal(signal.SIGINT)
        launch.wait(timeout=60)
        graph.stop()
        graph_log.close()
    assert launch.returncode == 0, log.read_text()[-3000:]


# ---------------------------------------------------------------------------------- children die with parents
def _started_pids(text: str) -> dict[str, int]:
    return {name: int(pid) for name, pid in re.findall(r"\[launcher\] started (\w+) \(pid (\d+)\)", text)}


@pytest.mark.parametrize("command", ["launch", "mission"])
def test_sigkill_of_the_cli_ends_every_node_and_frees_the_domain(tmp_path, ros_env, command):
    bag = tmp_path / "bag"
    argv = ["launch", "--mock-hardware"] if command == "launch" else \
        ["mission", "guillemot", "--speed", "1", "--record", str(bag), "--verbose"]
    expected = 4 if command == "launch" else 5
    log = tmp_path / "out.log"
    with log.open("w") as out:
        cli = subprocess.Popen([sys.executable, "-m", "wing_model.cli.main", *argv], env=dict(ros_env, TMPDIR=str(tmp_path)),
                               stdout=out, stderr=subprocess.STDOUT, text=True)
    try:
        _wait(lambda: len(_started_pids(log.read_text())) == expected, 60, "every node started", cli)
        if command == "mission":
            _wait(lambda: re.search(r"mission guillemot started: phase", log.read_text()), 90, "the start", cli)
            _wait(lambda: "subscribed to /setpoints" in log.read_text(), 60, "the recorder", cli)
        else:
            _wait(lambda: "estimating loads" in log.read_text(), 90, "the force estimator", cli)
        pids = _started_pids(log.read_text())
        assert not any(_gone(pid) for pid in pids.values())
        os.kill(cli.pid, signal.SIGKILL)
        cli.wait(timeout=10)
        _wait(lambda: all(_gone(pid) for pid in pids.values()), 40, "every node to end")
    finally:
        if cli.poll() is None:
            cli.kill()
            cli.wait()
    text = log.read_text()
    assert "Traceback" not in text
    domain = int(ros_env["ROS_DOMAIN_ID"])
    _wait(lambda: not dom.dds_in_use(domain), 20, "the domain's ports to be released")
    if command == "mission":  # SIGTERM from the kernel: the recorder closed its bag as on a normal stop
        assert (bag / "metadata.yaml").is_file()
        info = _cli(["bag", "info", str(bag)], ros_env, tmp_path, timeout=60)
        assert info.returncode == 0, info.stdout + info.stderr


CHILD = """\
import sys, threading, time
from wing_model.graph.supervisor import ProcessSpec, Supervisor
from wing_model.graph.topology import shared_files
supervisor = Supervisor([ProcessSpec("kinematics_generator", "kinematics_generator", shared_files())],
                        output=sys.stdout)
starter = threading.Thread(target=supervisor.start)
starter.start()
starter.join()
print("starter thread ended", flush=True)
time.sleep(600)
"""


def test_nodes_outlive_the_thread_that_started_them_and_die_with_their_process(tmp_path, ros_env):
    """PR_SET_PDEATHSIG follows the forking thread: the supervisor's own spawner thread forks, so a node
    started from a short-lived thread keeps running; a SIGKILL of the process ends it."""
    log = tmp_path / "out.log"
    with log.open("w") as out:
        parent = subprocess.Popen([sys.executable, "-c", CHILD], env=ros_env, stdout=out, stderr=subprocess.STDOUT)
    try:
        _wait(lambda: "starter thread ended" in log.read_text(), 60, "the starter thread", parent)
        (pid,) = _started_pids(log.read_text()).values()
        _wait(lambda: "samples/message" in log.read_text(), 90, "the node running", parent)  # constructed after
        assert not _gone(pid)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        _wait(lambda: _gone(pid), 40, "the node to end")
    finally:
        if parent.poll() is None:
            parent.kill()
            parent.wait()


# ---------------------------------------------------------------------------------------- aborted missions
def test_an_aborted_mission_names_its_node_log(tmp_path, ros_env):
    """Without --record the work directory stays (it holds the only node log) and the one line names it;
    with --record the log is in the bag directory and nothing is left in TMPDIR."""
    mission = tmp_path / "iso.yaml"
    mission.write_text(MISSION_YAML)
    params = tmp_path / "tiny_battery.yaml"
    params.write_text("/**/power_monitor:\n  ros__parameters:\n    battery_capacity: 0.0001\n")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    done = _cli(["mission", str(mission), "--speed", "max", "--params", str(params)], dict(ros_env, TMPDIR=str(tmp)),
                tmp_path)
    assert done.returncode == 1, done.stderr[-3000:]
    last = done.stderr.strip().splitlines()[-1]
    match = re.fullmatch(r"wing-model mission: aborted: battery exhausted.* \(node log: (\S+)\)", last)
    assert match, last
    kept = Path(match.group(1))
    assert kept.is_file() and kept.parent.parent == tmp and "[mission_planner]" in kept.read_text()
    assert [p.name for p in tmp.iterdir()] == [kept.parent.name]
