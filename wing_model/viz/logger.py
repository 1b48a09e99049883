# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
RunLogger: serialized graph messages -> Rerun entities.

The ONE code path for live and offline views.

Fed with ``(topic, [serialized messages])`` batches by the live bridge node (what arrived since its
last tick) and by the bag converter (windows of the bag). Each batch is decoded into numpy columns
at once (:mod:`wing_model.viz.decode`) and its rows are queued per entity in a
:class:`ColumnBuffer`, which sends them in few large ``send_columns`` calls. Everything is logged
on the ``sim_time`` timeline (duration) taken from message stamps (+ ``time_from_start`` per
trajectory point), so live and replayed views line up; results do not depend on how messages are
split into batches. The 3D wing pose, force arrows and water surface are decimated to
``mesh_rate_hz`` of simulated time; static geometry is logged once.

Entity layout (units SI, angles rad): see docs/visualisation.md.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import rerun as rr
from scipy.spatial.transform import Rotation
from wing_model.interfaces.diagnostics import level_of
from wing_model.viz import entities as ent
from wing_model.viz.browser import BROWSER_MESH_RATE_HZ, BrowserTee
from wing_model.viz.buffer import ColumnBuffer, PeriodDecimator, TIMELINE
from wing_model.viz.decode import Columns, decode_batch
from wing_model.viz.entities import DOFS, JOINT_INDEX
from wing_model.viz.geometry import point_in_body, SIDES, wing_to_body, WingGeometry
from wing_model.viz.overview import Overview
from wing_model.viz.scene import log_static_scene
from wing_model.viz.topics import Route, route_for, ROUTES

__all__ = ['TIMELINE', 'RunLogger']
POSE_HISTORY_NS = (
    2_000_000_000  # joint-angle samples kept before a setpoint batch, for force arrows
)


class RunLogger:
    """
    Logs one run into ``recording`` (a ``rr.RecordingStream`` whose sinks the caller chose).

    Parameters
    ----------
    recording
        target stream (None: only ``browser`` is written).
    geometry
        vehicle geometry for the 3D view.
    mesh_rate_hz
        3D animation rate in simulated time, Hz (> 0).
    force_scale
        arrow length per newton, m/N.
    routes
        topic table (default :data:`wing_model.viz.topics.ROUTES`).
    flush_sim_s
        rows are sent to Rerun once they span this much simulated time, s (> 0); also
        on :meth:`flush` / :meth:`close`.
    max_rows
        rows per entity that trigger a send regardless of time.
    overview_s
        bin of the wingbeat-resolved ``overview/...`` series (mean, min, max per bin),
        s (> 0).
    browser
        stream of the light browser file (:mod:`wing_model.viz.browser`), or None.
    browser_mesh_rate_hz
        3D rate of the browser file, Hz of simulated time (> 0).

    """

    def __init__(
        self,
        recording: rr.RecordingStream,
        geometry: WingGeometry,
        *,
        mesh_rate_hz: float = 30.0,
        force_scale: float = 0.02,
        routes: tuple[Route, ...] = ROUTES,
        flush_sim_s: float = 10.0,
        max_rows: int = 8192,
        overview_s: float = 0.4,
        browser: rr.RecordingStream | None = None,
        browser_mesh_rate_hz: float = BROWSER_MESH_RATE_HZ,
    ):
        self.rec = recording
        self.streams = [r for r in (recording, browser) if r is not None]
        self.geometry = geometry
        self.mesh = PeriodDecimator(round(1e9 / mesh_rate_hz))
        self.force_scale = float(force_scale)
        self.routes = routes
        full = None
        if recording is not None:
            full = ColumnBuffer(recording, int(round(flush_sim_s * 1e9)), max_rows)
        self.buffer = full if browser is None else BrowserTee(full, browser, browser_mesh_rate_hz)
        self.overview = Overview(self.buffer, max(1, int(round(overview_s * 1e9))))
        self.counts: dict[str, int] = {}
        self._pose_t = np.zeros(0, dtype=np.int64)
        self._pose_q = np.zeros((0, 2, 3))
        self._pending: list[
            tuple[np.ndarray, np.ndarray, str, str]
        ] = []  # arrows waiting for a pose
        self._medium: str | None = None
        self._phase: tuple[str, str, str] | None = None
        self._diag_levels: dict[str, int] = {}
        for rec in self.streams:
            log_static_scene(rec, geometry, full_rate=rec is recording)

    # ------------------------------------------------------------------ dispatch
    def log_serialized(self, topic: str, blobs: Sequence[bytes]) -> bool:
        """
        Log serialized messages (CDR bytes, in publication order) of one topic.

        False if not routed.
        """
        route = route_for(topic, self.routes)
        if route is None:
            return False
        if blobs:
            getattr(self, route.handler)(decode_batch(route.type_name, blobs), **route.options)
            self.counts[route.topic] = self.counts.get(route.topic, 0) + len(blobs)
        return True

    def log_batches(self, batches: dict[str, Sequence[bytes]]) -> None:
        """
        Several topics' messages of one stretch of the run, logged in route-table order.

        (setpoints before the wrenches whose arrows they place).
        """
        bare = {t.lstrip('/'): blobs for t, blobs in batches.items()}
        for route in self.routes:
            blobs = bare.get(route.topic.lstrip('/'))
            if blobs:
                self.log_serialized(route.topic, blobs)

    def flush(self) -> None:
        """Send the buffered rows now (a live viewer shows them)."""
        self.buffer.flush()

    def close(self) -> None:
        """Log what still waits for a pose (force arrows past the last setpoint) and flush."""
        self._resolve_arrows(force=True)
        self.overview.flush_all()
        getattr(self.buffer, 'close', self.buffer.flush)()
        for rec in self.streams:
            rec.flush()

    # ------------------------------------------------------------------ helpers
    def _scalars(self, path: str, t_ns, values) -> None:
        """One row per time with ``values`` (n,) or (n, k) on ``path``, and its overview bins."""
        values = np.asarray(values, dtype=float)
        self.buffer.append(path, rr.Scalars, t_ns, scalars=values)
        self.overview.add(path, t_ns, values)

    def _set_time(self, t_ns: int) -> None:
        for rec in self.streams:
            rec.set_time(TIMELINE, duration=np.timedelta64(int(t_ns), 'ns'))

    def _log(self, path: str, archetype) -> None:
        """Log an event-like row (text, hull colour) at the current time into every stream."""
        for rec in self.streams:
            rec.log(path, archetype)

    @staticmethod
    def _sides(values: np.ndarray) -> np.ndarray:
        """(n, 6) in joint order -> (n, 2, 3) [side (starboard, port), dof]."""
        return values[:, np.array(JOINT_INDEX)]

    # ------------------------------------------------------------------ handlers
    def joint_setpoints(self, cols: Columns) -> None:
        """Joint angle series and the decimated 3D wing pose; resolves waiting force arrows."""
        t = cols.t
        if not len(t) or cols.positions is None:
            return
        q = self._sides(cols.positions)
        for k, dof in enumerate(DOFS):
            self._scalars(ent.ANGLE[dof], t, q[:, :, k])
        idx = self.mesh.keep('pose', t)
        if len(idx):
            tips = []
            for s, side in enumerate(SIDES):
                # quaternions, not mat3x3: rerun converts a mat3x3 batch row by row in Python
                # (slow)
                rotations = Rotation.from_matrix(wing_to_body(q[idx, s], side))
                self.buffer.append(
                    ent.WING[side], rr.Transform3D, t[idx], quaternion=rotations.as_quat()
                )
                tips.append(point_in_body(self.geometry, q[idx, s], side, self.geometry.tip(side)))
            self.buffer.append(
                ent.TIPS,
                rr.Points3D,
                t[idx],
                per_row=2,
                positions=np.stack(tips, axis=1).reshape(-1, 3),
            )
        keep = self._pose_t >= t[0] - POSE_HISTORY_NS
        self._pose_t = np.concatenate([self._pose_t[keep], t])
        self._pose_q = np.concatenate([self._pose_q[keep], q])
        order = np.argsort(self._pose_t, kind='stable')
        self._pose_t, self._pose_q = self._pose_t[order], self._pose_q[order]
        self._resolve_arrows()

    def joint_torques(self, cols: Columns) -> None:
        """Motor torque series (effort), N·m."""
        if len(cols.t) and cols.effort is not None:
            tau = self._sides(cols.effort)
            for k, dof in enumerate(DOFS):
                self._scalars(ent.TORQUE[dof], cols.t, tau[:, :, k])

    def fluid_wrench(self, cols: Columns, name: str, anchor: str | None = None) -> None:
        """
        Force [x, y, z] N and thrust (= force x) series.

        A 3D arrow at ``anchor`` once per mesh period.

        ``anchor``: 'starboard' | 'port' (arrow from that wing's plate centre, posed by the
        setpoints at or before the stamp), 'origin', or None (series only).
        """
        t, f = cols.t, cols.force
        self._scalars(f'{ent.FLUID_FORCE}/{name}', t, f)
        self._scalars(f'{ent.THRUST}/{name}', t, f[:, 0])
        if anchor is not None:
            idx = self.mesh.keep(f'wrench/{name}', t)
            if len(idx):
                self._pending.append((t[idx], f[idx], name, anchor))
                self._resolve_arrows()

    def _resolve_arrows(self, force: bool = False) -> None:
        """Log the waiting arrows whose pose is known (all of them with ``force``)."""
        waiting, self._pending = self._pending, []
        latest = self._pose_t[-1] if len(self._pose_t) else None
        for t, f, name, anchor in waiting:
            ready = (
                np.ones(len(t), dtype=bool)
                if force or anchor == 'origin'
                else (np.zeros(len(t), dtype=bool) if latest is None else t <= latest)
            )
            if not ready.all():
                self._pending.append((t[~ready], f[~ready], name, anchor))
            if ready.any():
                self._log_arrows(t[ready], f[ready], name, anchor)

    def _log_arrows(self, t: np.ndarray, f: np.ndarray, name: str, anchor: str) -> None:
        origin = np.zeros((len(t), 3))
        if anchor != 'origin':
            q = np.zeros((len(t), 3))
            if len(self._pose_t):
                i = np.maximum(np.searchsorted(self._pose_t, t, side='right') - 1, 0)
                q = self._pose_q[i, SIDES.index(anchor)]
            origin = point_in_body(self.geometry, q, anchor, self.geometry.centroid(anchor))
        self.buffer.append(
            f'{ent.FORCES}/{name}',
            rr.Arrows3D,
            t,
            origins=origin,
            vectors=f * self.force_scale,
            colors=np.tile(np.array(ent.FORCE_COLOR, dtype=np.uint8), (len(t), 1)),
        )

    def joint_power(self, cols: Columns) -> None:
        """
        Per-sample power (velocities, W) and energy used (positions, J).

        Joints 0-5 then 'total'.
        """
        t = cols.t
        if not len(t) or cols.velocities is None or cols.positions is None:
            return
        p = self._sides(cols.velocities)
        for k, dof in enumerate(DOFS):
            self._scalars(ent.JOINT_POWER[dof], t, p[:, :, k])
        self._scalars(f'{ent.POWER}/instantaneous', t, cols.velocities[:, 6])
        self._scalars(f'{ent.ENERGY}/used', t, cols.positions[:, 6])

    def power_summary(self, cols: Columns) -> None:
        """
        Per-chunk summary (sensor_msgs/JointState).

        Cycle-mean power of 'total' (velocity, W).
        """
        if cols.velocity is not None:
            names = list(cols.names)
            k = names.index('total') if 'total' in names else len(names) - 1
            self._scalars(f'{ent.POWER}/cycle_mean', cols.t, cols.velocity[:, k])
            return
        # joint names changed within the batch
        for t, msg in zip(cols.t, cols.messages, strict=True):
            names = list(msg.name)
            if len(msg.velocity):
                k = names.index('total') if 'total' in names else len(names) - 1
                self._scalars(f'{ent.POWER}/cycle_mean', [t], [msg.velocity[k]])

    def battery(self, cols: Columns) -> None:
        """State of charge (0..1), voltage V, current A, remaining charge Ah."""
        for name in ('percentage', 'voltage', 'current', 'charge'):
            self._scalars(f'{ent.BATTERY}/{name}', cols.t, cols[name])

    def odometry(self, cols: Columns) -> None:
        """
        Forward speed m/s, depth m (= −altitude), the water surface in the body view.

        Medium events.
        """
        t, z = cols.t, cols.z
        self._scalars(ent.SPEED, t, cols.vx)
        self._scalars(ent.DEPTH, t, -z)
        idx = self.mesh.keep('surface', t)
        if len(idx):
            # altitude z above the surface -> the surface is z below the body origin (+Z is down)
            translation = np.stack([np.zeros(len(idx)), np.zeros(len(idx)), z[idx]], axis=1)
            self.buffer.append(ent.SURFACE, rr.Transform3D, t[idx], translation=translation)
        water = z < 0.0
        for i in np.flatnonzero(np.diff(water.astype(np.int8), prepend=np.int8(-1))):
            medium = 'water' if water[i] else 'air'
            if medium == self._medium:
                continue
            self._medium = medium
            self._set_time(t[i])
            color = ent.WATER_HULL_COLOR if medium == 'water' else ent.AIR_COLOR
            self._log(ent.HULL, rr.Ellipsoids3D.from_fields(colors=[color]))
            self._log(
                ent.EVENTS_MEDIUM,
                rr.TextLog(f'medium: {medium} (altitude {z[i]:.3f} m)', level='INFO'),
            )

    def mission_state(self, cols: Columns) -> None:
        """
        Mission state (DiagnosticArray, KeyValues state / phase / medium).

        Logged when they change.
        """
        for t, msg in zip(cols.t, cols.messages, strict=True):
            for status in msg.status:
                values = {kv.key: kv.value for kv in status.values}
                key = (values.get('state', ''), values.get('phase', ''), values.get('medium', ''))
                if key == self._phase:
                    continue
                self._phase = key
                self._set_time(t)
                self._log(
                    ent.EVENTS_MISSION,
                    rr.TextLog(
                        f'{key[0]}: phase {key[1]!r} ({key[2]})',
                        level=ent.DIAG_LEVELS.get(level_of(status.level), 'INFO'),
                    ),
                )
                self._log(
                    ent.STATUS,
                    rr.TextDocument(
                        f'**mission:** {key[0]}  \n**phase:** {key[1]}  \n**medium:** {key[2]}',
                        media_type='text/markdown',
                    ),
                )

    def mission_events(self, cols: Columns) -> None:
        """Mission events (DiagnosticArray: message = text, KeyValue kind) as marked events."""
        for t, msg in zip(cols.t, cols.messages, strict=True):
            self._set_time(t)
            for status in msg.status:
                kind = next((kv.value for kv in status.values if kv.key == 'kind'), 'event')
                self._log(
                    ent.EVENTS_MISSION,
                    rr.TextLog(
                        f'[{kind}] {status.message}',
                        level=ent.DIAG_LEVELS.get(level_of(status.level), 'INFO'),
                    ),
                )

    def diagnostics(self, cols: Columns) -> None:
        """Diagnostic status changes (level per name) as text-log events."""
        for t, msg in zip(cols.t, cols.messages, strict=True):
            for status in msg.status:
                level = level_of(status.level)
                if self._diag_levels.get(status.name) == level:
                    continue
                self._diag_levels[status.name] = level
                self._set_time(t)
                self._log(
                    ent.EVENTS_DIAGNOSTICS,
                    rr.TextLog(
                        f'{status.name}: {status.message}',
                        level=ent.DIAG_LEVELS.get(level, 'INFO'),
                    ),
                )
