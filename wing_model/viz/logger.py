"""RunLogger: decoded graph messages -> Rerun entities, the ONE code path for live and offline views.

Fed with ``(topic, message object)`` pairs by the live bridge node and by the bag converter; reads
message fields only (no ROS import). Everything is logged on the ``sim_time`` timeline (duration)
taken from message stamps (+ ``time_from_start`` per trajectory point), so live and replayed views
line up. Time series of a whole chunk go in one ``send_columns`` call per entity; the 3D wing pose
is decimated to ``mesh_rate_hz`` of simulated time.

Entity layout (units SI, angles rad): see docs/visualisation.md.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from wing_model.viz import entities as ent
from wing_model.viz.entities import DOFS, JOINT_INDEX
from wing_model.viz.geometry import SIDES, WingGeometry, point_in_body, wing_to_body
from wing_model.viz.topics import ROUTES, Route, route_for

TIMELINE = "sim_time"
POSE_HISTORY_NS = 2_000_000_000  # joint-angle samples kept for placing force arrows


def stamp_ns(stamp) -> int:
    """builtin_interfaces/Time or Duration -> int ns."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _level(status) -> int:
    """DiagnosticStatus level as int (rclpy gives a 1-byte ``bytes``)."""
    return int.from_bytes(status.level, "little") if isinstance(status.level, bytes) else int(status.level)


def _time_column(t_ns) -> rr.TimeColumn:
    return rr.TimeColumn(TIMELINE, duration=np.asarray(t_ns, dtype=np.int64).astype("timedelta64[ns]"))


class RunLogger:
    """Logs one run into ``recording`` (a ``rr.RecordingStream`` whose sinks the caller chose).

    Args:
        recording: target stream.
        geometry: vehicle geometry for the 3D view.
        mesh_rate_hz: 3D animation rate in simulated time, Hz (> 0).
        force_scale: arrow length per newton, m/N.
        routes: topic table (default :data:`wing_model.viz.topics.ROUTES`).
    """

    def __init__(self, recording: rr.RecordingStream, geometry: WingGeometry, *, mesh_rate_hz: float = 30.0,
                 force_scale: float = 0.02, routes: tuple[Route, ...] = ROUTES):
        self.rec = recording
        self.geometry = geometry
        self.mesh_period_ns = max(1, int(round(1e9 / mesh_rate_hz)))
        self.force_scale = float(force_scale)
        self.routes = routes
        self.counts: dict[str, int] = {}
        self._last_bin: dict[str, int] = {}
        self._pose_t = np.zeros(0, dtype=np.int64)
        self._pose_q = np.zeros((0, 2, 3))
        self._pending_wrenches: list[tuple[int, np.ndarray, str, str]] = []
        self._medium: str | None = None
        self._phase: tuple[str, str, str] | None = None
        self._diag_levels: dict[str, int] = {}
        self._log_static()

    # ------------------------------------------------------------------ dispatch
    def log_message(self, topic: str, msg) -> bool:
        """Log one decoded message; False when the topic is not in the table."""
        route = route_for(topic, self.routes)
        if route is None:
            return False
        getattr(self, route.handler)(msg, **route.options)
        self.counts[route.topic] = self.counts.get(route.topic, 0) + 1
        return True

    def close(self) -> None:
        """Log what still waits for a pose (force arrows past the last setpoint) and flush."""
        for item in self._pending_wrenches:
            self._log_arrow(*item, force=True)
        self._pending_wrenches.clear()
        self.rec.flush()

    # ------------------------------------------------------------------ static scene
    def _log_static(self) -> None:
        g, rec = self.geometry, self.rec
        rec.log(ent.BODY, rr.ViewCoordinates.FRD, static=True)
        rec.log(ent.HULL, rr.Ellipsoids3D(half_sizes=[[g.hull_length / 2, g.hull_diameter / 2, g.hull_diameter / 2]],
                                          colors=[ent.AIR_COLOR], fill_mode="solid"), static=True)
        for side in SIDES:
            rec.log(ent.WING[side], rr.Transform3D(translation=g.root(side)), static=True)
            rec.log(ent.PLATE[side], rr.Mesh3D(vertex_positions=g.plate_vertices(side),
                                               triangle_indices=[[0, 1, 2], [0, 2, 3]],
                                               albedo_factor=ent.WING_COLOR[side]), static=True)
        for path, names in ent.SERIES_NAMES.items():
            rec.log(path, rr.SeriesLines(names=names, colors=ent.SIDE_COLORS), static=True)
        rec.log(ent.SURFACE, rr.Boxes3D(half_sizes=[[2.0, 2.0, 0.0005]], colors=[ent.WATER_COLOR],
                                        fill_mode="solid"), static=True)

    # ------------------------------------------------------------------ helpers
    def _scalars(self, path: str, t_ns, values) -> None:
        """One row per time with ``values`` (n,) or (n, k) on ``path``."""
        self.rec.send_columns(path, indexes=[_time_column(t_ns)], columns=rr.Scalars.columns(scalars=values))

    def _decimate(self, key: str, t_ns: np.ndarray) -> np.ndarray:
        """Indices of the first sample in each new mesh period (independent of chunking and order)."""
        bins = t_ns // self.mesh_period_ns
        keep = np.ones(len(bins), dtype=bool)
        keep[1:] = bins[1:] != bins[:-1]
        keep &= bins > self._last_bin.get(key, -1)
        if keep.any():
            self._last_bin[key] = int(bins[keep][-1])
        return np.flatnonzero(keep)

    def _set_time(self, t_ns: int) -> None:
        self.rec.set_time(TIMELINE, duration=np.timedelta64(int(t_ns), "ns"))

    # ------------------------------------------------------------------ handlers
    def _trajectory(self, msg, field: str) -> tuple[np.ndarray, np.ndarray]:
        """Times (n,) int ns and values (n, 2, 3) of one field, reordered [side, dof]."""
        t0 = stamp_ns(msg.header.stamp)
        t = np.array([t0 + stamp_ns(p.time_from_start) for p in msg.points], dtype=np.int64)
        values = np.array([getattr(p, field) for p in msg.points], dtype=float).reshape(len(t), -1)
        return t, values[:, np.array(JOINT_INDEX)]

    def joint_setpoints(self, msg) -> None:
        """Joint angle series and the decimated 3D wing pose; resolves waiting force arrows."""
        if not msg.points:
            return
        t, q = self._trajectory(msg, "positions")
        for k, dof in enumerate(DOFS):
            self._scalars(ent.ANGLE[dof], t, q[:, :, k])
        idx = self._decimate("pose", t)
        if len(idx):
            cols = [_time_column(t[idx])]
            tips = []
            for s, side in enumerate(SIDES):
                mats = wing_to_body(q[idx, s], side)
                self.rec.send_columns(ent.WING[side], indexes=cols,
                                      columns=rr.Transform3D.columns(mat3x3=mats.reshape(-1, 9)))
                tips.append(point_in_body(self.geometry, q[idx, s], side, self.geometry.tip(side)))
            tips = np.stack(tips, axis=1)  # (n, 2, 3)
            self.rec.send_columns(ent.TIPS, indexes=cols, columns=rr.Points3D.columns(
                positions=tips.reshape(-1, 3)).partition([2] * len(idx)))
        keep = self._pose_t >= t[-1] - POSE_HISTORY_NS
        self._pose_t = np.concatenate([self._pose_t[keep], t])
        self._pose_q = np.concatenate([self._pose_q[keep], q])
        order = np.argsort(self._pose_t, kind="stable")
        self._pose_t, self._pose_q = self._pose_t[order], self._pose_q[order]
        waiting, self._pending_wrenches = self._pending_wrenches, []
        for item in waiting:
            self._log_arrow(*item)

    def joint_torques(self, msg) -> None:
        """Motor torque series (effort), N·m."""
        if not msg.points:
            return
        t, tau = self._trajectory(msg, "effort")
        for k, dof in enumerate(DOFS):
            self._scalars(ent.TORQUE[dof], t, tau[:, :, k])

    def fluid_wrench(self, msg, name: str, anchor: str | None = None) -> None:
        """Force [x, y, z] N and thrust (= force x) series; a 3D arrow at ``anchor`` once per mesh period.

        ``anchor``: 'starboard' | 'port' (arrow from that wing's plate centre, posed by the setpoints
        at or before the stamp), 'origin', or None (series only).
        """
        t = stamp_ns(msg.header.stamp)
        f = np.array([msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z])
        self._scalars(f"{ent.FLUID_FORCE}/{name}", [t], f[None, :])
        self._scalars(f"{ent.THRUST}/{name}", [t], f[:1])
        if anchor is not None and len(self._decimate(f"wrench/{name}", np.array([t]))):
            self._log_arrow(t, f, name, anchor)

    def _log_arrow(self, t: int, f: np.ndarray, name: str, anchor: str, force: bool = False) -> None:
        origin = np.zeros(3)
        if anchor != "origin":
            if not force and (len(self._pose_t) == 0 or self._pose_t[-1] < t):
                self._pending_wrenches.append((t, f, name, anchor))  # wait for the setpoints of time t
                return
            i = max(0, int(np.searchsorted(self._pose_t, t, side="right")) - 1)
            q = self._pose_q[i, SIDES.index(anchor)] if len(self._pose_t) else np.zeros(3)
            origin = point_in_body(self.geometry, q, anchor, self.geometry.centroid(anchor))
        self._set_time(t)
        self.rec.log(f"{ent.FORCES}/{name}", rr.Arrows3D(origins=[origin], vectors=[f * self.force_scale],
                                                         colors=[ent.FORCE_COLOR]))

    def joint_power(self, msg) -> None:
        """Per-sample power (velocities, W) and energy used (positions, J); joints 0-5 then 'total'."""
        if not msg.points:
            return
        t, p = self._trajectory(msg, "velocities")
        for k, dof in enumerate(DOFS):
            self._scalars(ent.JOINT_POWER[dof], t, p[:, :, k])
        power = np.array([pt.velocities[6] for pt in msg.points], dtype=float)
        energy = np.array([pt.positions[6] for pt in msg.points], dtype=float)
        self._scalars(f"{ent.POWER}/instantaneous", t, power)
        self._scalars(f"{ent.ENERGY}/used", t, energy)

    def power_summary(self, msg) -> None:
        """Per-chunk summary (sensor_msgs/JointState): cycle-mean power of 'total' (velocity, W)."""
        names = list(msg.name)
        k = names.index("total") if "total" in names else len(names) - 1
        self._scalars(f"{ent.POWER}/cycle_mean", [stamp_ns(msg.header.stamp)], [msg.velocity[k]])

    def battery(self, msg) -> None:
        """State of charge (0..1), voltage V, current A, remaining charge Ah."""
        t = [stamp_ns(msg.header.stamp)]
        for name in ("percentage", "voltage", "current", "charge"):
            self._scalars(f"{ent.BATTERY}/{name}", t, [getattr(msg, name)])

    def odometry(self, msg) -> None:
        """Forward speed m/s, depth m (= −altitude), the water surface in the body view, medium events."""
        t = stamp_ns(msg.header.stamp)
        z = float(msg.pose.pose.position.z)
        self._scalars(ent.SPEED, [t], [msg.twist.twist.linear.x])
        self._scalars(ent.DEPTH, [t], [-z])
        if len(self._decimate("surface", np.array([t]))):
            # altitude z above the surface -> the surface is z below the body origin (+Z is down)
            self.rec.send_columns(ent.SURFACE, indexes=[_time_column([t])],
                                  columns=rr.Transform3D.columns(translation=[[0.0, 0.0, z]]))
        medium = "water" if z < 0.0 else "air"
        if medium != self._medium:
            self._medium = medium
            self._set_time(t)
            color = ent.WATER_HULL_COLOR if medium == "water" else ent.AIR_COLOR
            self.rec.log(ent.HULL, rr.Ellipsoids3D.from_fields(colors=[color]))
            self.rec.log(ent.EVENTS_MEDIUM, rr.TextLog(f"medium: {medium} (altitude {z:.3f} m)", level="INFO"))

    def mission_state(self, msg) -> None:
        """Mission state (DiagnosticArray, KeyValues state / phase / medium): logged when they change."""
        t = stamp_ns(msg.header.stamp)
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            key = (values.get("state", ""), values.get("phase", ""), values.get("medium", ""))
            if key == self._phase:
                continue
            self._phase = key
            self._set_time(t)
            self.rec.log(ent.EVENTS_MISSION, rr.TextLog(
                f"{key[0]}: phase {key[1]!r} ({key[2]})", level=ent.DIAG_LEVELS.get(_level(status), "INFO")))
            self._log_status(t)

    def mission_events(self, msg) -> None:
        """Mission events (DiagnosticArray: message = text, KeyValue kind) as marked events."""
        t = stamp_ns(msg.header.stamp)
        self._set_time(t)
        for status in msg.status:
            kind = next((kv.value for kv in status.values if kv.key == "kind"), "event")
            self.rec.log(ent.EVENTS_MISSION, rr.TextLog(f"[{kind}] {status.message}",
                                                        level=ent.DIAG_LEVELS.get(_level(status), "INFO")))

    def diagnostics(self, msg) -> None:
        """Diagnostic status changes (level per name) as text-log events."""
        t = stamp_ns(msg.header.stamp)
        for status in msg.status:
            level = _level(status)
            if self._diag_levels.get(status.name) == level:
                continue
            self._diag_levels[status.name] = level
            self._set_time(t)
            self.rec.log(ent.EVENTS_DIAGNOSTICS, rr.TextLog(f"{status.name}: {status.message}",
                                                            level=ent.DIAG_LEVELS.get(level, "INFO")))

    def _log_status(self, t: int) -> None:
        self._set_time(t)
        state, phase, planned = self._phase or ("n/a", "n/a", "n/a")
        self.rec.log(ent.STATUS, rr.TextDocument(
            f"**mission:** {state}  \n**phase:** {phase}  \n**medium:** {planned}", media_type="text/markdown"))
