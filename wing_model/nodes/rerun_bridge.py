# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
rerun_bridge: the graph's topics shown live in Rerun.

(vehicle and wings in 3D, forces, design series).

Subscribes every topic of :data:`wing_model.viz.topics.ROUTES` (the topics of
:mod:`wing_model.interfaces.topics` read by ``rerun_bridge``) with ``raw=True`` (the callback only
keeps the serialized bytes) and every ``batch_period`` wall seconds hands what arrived to the same
:class:`wing_model.viz.logger.RunLogger` that ``wing-model view`` uses offline, which decodes each
topic's batch at once and sends the rows to Rerun (so the view lags the graph by about that
period). Writes an ``.rrd`` file by default (parameter ``mode: file``); ``spawn`` starts a native
viewer, ``connect`` streams to ``connect_url``, ``web`` serves the web viewer on 127.0.0.1 only
(``output`` is written as well when set). Beside ``output`` it writes the light browser file
``<stem>.overview.rrd`` (``browser_output``, :mod:`wing_model.viz.browser`) for whole-run
viewing in a web browser.
"""

from __future__ import annotations

import wing_model.nodes  # noqa: F401  (ROS environment fix before rclpy)

# isort: split

import sys  # noqa: I100 (after the ROS environment fix)
import time

from rclpy.node import Node
from rclpy.parameter import Parameter
from wing_model.errors import ConfigError, UserError
from wing_model.interfaces.qos import OBSERVER_DEPTH, PROFILES
from wing_model.nodes import common, runner, vehicle_parameters
from wing_model.nodes.common import ParameterSpec as P
from wing_model.nodes.intake import RawIntake
from wing_model.viz.browser import browser_path
from wing_model.viz.geometry import WingGeometry
from wing_model.viz.logger import RunLogger
from wing_model.viz.sinks import MODES, open_recording
from wing_model.viz.topics import ROUTES

#: Reader history of every topic (wing_model.interfaces.qos.OBSERVER_DEPTH: the bridge takes its
#: queues once per batch period, the publishers' depth would drop samples between two batches).
BRIDGE_DEPTH = OBSERVER_DEPTH
HOUSEKEEPING_S = (
    0.1  # wall seconds between executor passes (parameter services) and shutdown checks
)
#: The bridge's reader profiles by table QoS name: the publisher's reliability and durability,
#: BRIDGE_DEPTH.
QOS = {
    name: common.qos_profile(profile.with_depth(BRIDGE_DEPTH))
    for name, profile in PROFILES.items()
}


def _choice(value) -> str | None:
    return None if value in MODES else f'allowed: {", ".join(MODES)}'


def _rrd(value) -> str | None:
    return (
        None
        if value == '' or str(value).endswith('.rrd')
        else "expected '' or a path ending in .rrd"
    )


def _browser_rrd(value) -> str | None:
    return None if value == 'auto' else _rrd(value)


def _browser_output(value: str, output: str) -> str | None:
    """Return the browser file to write: 'auto' = beside ``output`` (none without one)."""
    if value == 'auto':
        return str(browser_path(output)) if output else None
    return value or None


def _defaults() -> dict:
    from wing_model.config import guillemot_defaults

    v = guillemot_defaults().vehicle
    return {
        'vehicle.semi_span': v.semi_span,
        'vehicle.chord': v.chord,
        'vehicle.hull_diameter': v.hull_diameter,
    }


PARAMETERS = [
    P(
        'mode',
        Parameter.Type.STRING,
        common.plain_descriptor(
            'Where the view goes: file (.rrd, headless), spawn (native '
            'viewer), connect (connect_url), '
            'web (web viewer on 127.0.0.1)',
            read_only=True,
            choices=MODES,
        ),
        _choice,
    ),
    P(
        'output',
        Parameter.Type.STRING,
        common.plain_descriptor(
            "Recording file (.rrd) written in every mode; '' = none (not allowed with mode file)",
            read_only=True,
        ),
        _rrd,
    ),
    P(
        'browser_output',
        Parameter.Type.STRING,
        common.plain_descriptor(
            "Light browser file (.rrd: overview series, events, 1 Hz 3D); 'auto' = "
            "<output stem>.overview.rrd beside output, '' = none",
            read_only=True,
        ),
        _browser_rrd,
    ),
    P(
        'connect_url',
        Parameter.Type.STRING,
        common.plain_descriptor(
            "Viewer gRPC URL for mode connect; '' = rerun+http://127.0.0.1:9876/proxy",
            read_only=True,
        ),
    ),
    P(
        'web_port',
        Parameter.Type.INTEGER,
        common.int_descriptor('Web viewer HTTP port (mode web)', 1, 65535, read_only=True),
    ),
    P(
        'grpc_port',
        Parameter.Type.INTEGER,
        common.int_descriptor('gRPC proxy port (mode web)', 1, 65535, read_only=True),
    ),
    P(
        'recording_id',
        Parameter.Type.STRING,
        common.plain_descriptor("Rerun recording id; '' = random", read_only=True),
    ),
    P(
        'mesh_rate_hz',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            '3D wing animation rate in simulated time, Hz (time series keep every sample)',
            0.1,
            1000.0,
        ),
        common.positive,
    ),
    P(
        'force_scale',
        Parameter.Type.DOUBLE,
        common.float_descriptor('Force arrow length per newton, m/N', 0.0001, 10.0),
        common.positive,
    ),
    P(
        'batch_period',
        Parameter.Type.DOUBLE,
        common.float_descriptor(
            'Wall seconds between decoding the received messages and '
            'sending them to Rerun (view latency)',
            0.01,
            10.0,
            read_only=True,
        ),
        common.positive,
    ),
] + vehicle_parameters.constants('vehicle.semi_span', 'vehicle.chord', 'vehicle.hull_diameter')
DEFAULTS = {
    'mode': 'file',
    'output': 'wing_model.rrd',
    'browser_output': 'auto',
    'connect_url': '',
    'web_port': 9090,
    'grpc_port': 9876,
    'recording_id': '',
    'mesh_rate_hz': 30.0,
    'force_scale': 0.02,
    'batch_period': 0.25,
}


class RerunBridge(Node):
    """Logs the graph's topics into one Rerun recording on the sim_time timeline."""

    def __init__(self):
        super().__init__('rerun_bridge')
        v = common.declare_all(self, PARAMETERS, {**DEFAULTS, **_defaults()})
        self.add_on_set_parameters_callback(common.validating_callback(PARAMETERS))
        self.add_post_set_parameters_callback(self._apply)
        try:
            self.target = open_recording(
                v['mode'],
                v['output'] or None,
                connect_url=v['connect_url'] or None,
                grpc_port=v['grpc_port'],
                web_port=v['web_port'],
                recording_id=v['recording_id'] or None,
                browser_output=_browser_output(v['browser_output'], v['output']),
            )
        except UserError as exc:
            raise ConfigError(f'rerun_bridge: {exc}') from None
        geometry = WingGeometry(
            v['vehicle.semi_span'], v['vehicle.chord'], v['vehicle.hull_diameter']
        )
        self.logger_ = RunLogger(
            self.target.recording,
            geometry,
            mesh_rate_hz=v['mesh_rate_hz'],
            force_scale=v['force_scale'],
            routes=ROUTES,
            browser=self.target.browser,
        )
        self._received: dict[str, list[bytes]] = {}
        # Messages are taken in bulk once per batch period (RawIntake), not one executor callback
        # each: the callback only runs for a message an executor pass happens to take between
        # batches.
        self.intake = RawIntake(self, BRIDGE_DEPTH)
        self.batch_period = v['batch_period']
        self._cpu_at_first = None  # process CPU seconds at the first batch (start-up excluded)
        for route in ROUTES:
            self.intake.add(
                route.topic,
                common.subscription(
                    self,
                    route.topic,
                    lambda data, topic=route.topic: self._received.setdefault(topic, []).append(
                        data
                    ),
                    raw=True,
                    depth=BRIDGE_DEPTH,
                ),
            )
        where = self.target.url or v['output'] or v['connect_url'] or v['mode']
        self.get_logger().info(f'logging {len(ROUTES)} topics to Rerun ({v["mode"]}): {where}')

    def _apply(self, params: list[Parameter]) -> None:
        for p in params:
            if p.name == 'mesh_rate_hz':
                self.logger_.mesh.period_ns = max(1, int(round(1e9 / p.value)))
            elif p.name == 'force_scale':
                self.logger_.force_scale = float(p.value)

    def spin_with(self, executor) -> None:
        """
        Until the context shuts down (SIGINT/SIGTERM).

        Every ``batch_period`` wall seconds (steady clock, whatever /clock does) take what is
        queued and log it; between, serve services.
        """
        next_batch = time.monotonic() + self.batch_period
        while self.context.ok():
            time.sleep(max(0.0, min(HOUSEKEEPING_S, next_batch - time.monotonic())))
            executor.spin_once(timeout_sec=0)
            if time.monotonic() >= next_batch:
                self._log_received()
                next_batch = time.monotonic() + self.batch_period

    def _log_received(self) -> None:
        """
        Take what is queued, decode and log what arrived since the last batch.

        Send it to Rerun.
        """
        self._take_queued()
        self._log_pending()

    def _take_queued(self) -> None:
        for topic, (data, _info) in self.intake.take():
            self._received.setdefault(topic, []).append(data)

    def _log_pending(self) -> None:
        received, self._received = self._received, {}
        if received:
            if self._cpu_at_first is None:
                self._cpu_at_first = time.process_time()
            self.logger_.log_batches(received)
            self.logger_.flush()

    def on_shutdown(self) -> None:
        """Log what is pending, finish the .rrd, stop the web server (runner.run_node calls it)."""
        try:
            self._take_queued()
        # rclpy cannot take any more once the context is gone: log what was taken
        except RuntimeError:
            pass
        self._log_pending()
        self.logger_.close()
        self.target.close()
        cpu = time.process_time()
        # stderr, not the node logger: the context is already shut down (its rosout publisher is
        # gone)
        print(
            f'[rerun_bridge] closed: {sum(self.logger_.counts.values())} messages logged, process '
            f'cpu_s={cpu:.2f}, since the first batch {cpu - (self._cpu_at_first or cpu):.2f}',
            file=sys.stderr,
            flush=True,
        )


def main(args=None) -> int:
    return runner.run_node(RerunBridge, args, defaults=__spec__.name)


if __name__ == '__main__':
    raise SystemExit(main())
