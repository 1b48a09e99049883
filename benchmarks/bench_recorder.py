"""Recorder benchmark: zero-loss message rate, bytes per message on disk, recorder CPU share.

For each target rate, a publisher process sends sensor_msgs/JointState (6 joints) on 4 topics for
``--seconds`` s; the recorder (separate process, like in a mission) records them. Reported per rate:
sent, stored, loss, bytes/message of the .mcap, and the recorder's CPU time per wall second (its
share of one core, which on this 2-core machine is the upper bound of what recording takes from the
graph). Last line with ``--json``: one JSON object.

    .venv/bin/python benchmarks/bench_recorder.py --rates 500 1000 2000 4000 --json
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from wing_model.bag import bag_info, recorder_command
from wing_model.ros_env import ensure_ros_environment

PUBLISHER = r"""
import sys, time
from wing_model.ros_env import ensure_ros_environment; ensure_ros_environment()
import rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
rate, seconds = float(sys.argv[1]), float(sys.argv[2])
rclpy.init(); node = rclpy.create_node('bench_pub')
pubs = [node.create_publisher(JointState, f'/bench/js{i}', QoSProfile(depth=1000)) for i in range(4)]
while any(p.get_subscription_count() == 0 for p in pubs):
    rclpy.spin_once(node, timeout_sec=0.05)
n = int(rate * seconds / 4); start = time.monotonic(); msg = JointState(name=[f'j{i}' for i in range(6)])
for k in range(n):
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(k * 1000, 10**9)[0], (k * 1000) % 10**9
    msg.position = [0.001 * k + i for i in range(6)]; msg.velocity = [0.1 * i for i in range(6)]
    for p in pubs:
        p.publish(msg)
    time.sleep(max(0.0, start + (k + 1) * 4 / rate - time.monotonic()))
for p in pubs:
    p.wait_for_all_acked(Duration(seconds=30))
print(n * 4)
"""


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_rate(rate: float, seconds: float, env: dict, workdir: Path) -> dict:
    out = workdir / f"bench_{int(rate)}"
    rec = subprocess.Popen(recorder_command(out, regex="^/bench/", flush_interval=0.5), env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.monotonic()
    pub = subprocess.run([sys.executable, "-c", PUBLISHER, str(rate), str(seconds)], env=env,
                         capture_output=True, text=True, timeout=seconds * 10 + 60, check=True)
    wall = time.monotonic() - t0
    cpu = cpu_seconds(rec.pid)
    rec.send_signal(signal.SIGINT)
    rec.wait(timeout=60)
    sent = int(pub.stdout.strip().splitlines()[-1])
    info = bag_info(out)
    size = info.size_bytes
    return {"rate_hz": rate, "sent": sent, "stored": info.message_count, "lost": sent - info.message_count,
            "bytes_per_msg": round(size / max(1, info.message_count), 1),
            "recorder_cpu_share": round(cpu / wall, 3)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rates", type=float, nargs="+", default=[500, 1000, 2000, 4000], help="total msg/s")
    parser.add_argument("--seconds", type=float, default=3.0, help="publishing time per rate")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    env = ensure_ros_environment(dict(os.environ))
    env.setdefault("ROS_DOMAIN_ID", "59")
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for rate in args.rates:
            r = run_rate(rate, args.seconds, env, Path(tmp))
            results.append(r)
            print(f"{r['rate_hz']:7.0f} msg/s: sent {r['sent']}, stored {r['stored']}, lost {r['lost']}, "
                  f"{r['bytes_per_msg']} B/msg, recorder CPU {100 * r['recorder_cpu_share']:.1f}% of a core")
    lossless = [r["rate_hz"] for r in results if r["lost"] == 0]
    summary = {"max_zero_loss_rate_hz": max(lossless) if lossless else 0, "results": results}
    print(f"highest zero-loss rate tested: {summary['max_zero_loss_rate_hz']:.0f} msg/s")
    if args.json:
        print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
