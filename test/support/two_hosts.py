# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
One host's part of a mission graph, run inside a network namespace by test_two_hosts.py.

    python test/support/two_hosts.py vehicle SPECS.json
    python test/support/two_hosts.py ground SPECS.json OUT.json RUN_ID

``vehicle`` supervises its nodes until SIGINT. ``ground`` supervises its nodes (planner, recorder)
with a :class:`wing_model.mission.client.MissionClient` that starts the mission once they are ready
and stops at the report, which it writes with the supervisor's exit code to OUT.json. The DDS
settings come from the environment (``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET``, ``ROS_STATIC_PEERS``:
docs/deployment.md).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import sys


def main(argv: list[str]) -> int:
    from wing_model.graph.supervisor import ProcessSpec, Supervisor

    role, specs_file = argv[0], Path(argv[1])
    specs = [ProcessSpec(**spec) for spec in json.loads(specs_file.read_text())]
    supervisor = Supervisor(specs, output=sys.stdout)
    if role == 'vehicle':
        return supervisor.run(None)
    from wing_model.graph import topology
    from wing_model.mission.client import MissionClient

    subscribers, services = topology.readiness(specs)
    client = MissionClient(
        domain_id=int(os.environ['ROS_DOMAIN_ID']),
        subscribers=subscribers,
        services=services,
        node_name='ground_watcher',
        run_id=argv[3],
    )
    try:
        client.start_when_ready(90.0)
        code = supervisor.run(lambda _s: client.is_complete())
        Path(argv[2]).write_text(json.dumps({'code': code, 'report': client.result()}))
    finally:
        client.shutdown()
    return code


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
