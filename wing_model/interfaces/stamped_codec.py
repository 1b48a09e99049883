# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
CDR codec for the graph's fixed-layout stamped messages (numpy in and out; no ROS import).

nav_msgs/Odometry and geometry_msgs/WrenchStamped are a std_msgs/Header, for Odometry a
``child_frame_id`` string, then only float64 values with no sequence in between: 85 of them for
Odometry (pose position 3, orientation 4, pose covariance 36, twist linear 3, angular 3, twist
covariance 36), 6 for a wrench (force, torque). After the strings the values are one aligned block,
so a node reads or writes an odometry message with one ``frombuffer`` / pack and writes a wrench
with one pack instead of building nested rclpy message objects per message. A
sensor_msgs/BatteryState starts the same way: after its header seven float32 (:data:`BATTERY`),
which is all the planner reads of it. The primitives are :mod:`wing_model.interfaces.cdr`'s
(XCDR1 little endian, as rmw_fastrtps writes).
:mod:`wing_model.viz.decode` reads whole batches with the same offsets.
"""

from __future__ import annotations

from functools import lru_cache
import struct
from typing import NamedTuple

import numpy as np
from wing_model.interfaces.cdr import (
    read_header,
    read_string,
    write_header,
    write_stamp,
    write_string,
)

#: float64 values of a nav_msgs/Odometry after its child_frame_id, in message order.
ODOMETRY_VALUES = 3 + 4 + 36 + 3 + 3 + 36
#: indices in those values of pose.pose.position x and z, pose.pose.orientation.w and
#: twist.twist.linear.x
ODOMETRY_X, ODOMETRY_Z, ODOMETRY_QW, ODOMETRY_VX = 0, 2, 6, 3 + 4 + 36
#: float64 values of a geometry_msgs/WrenchStamped after its header (force xyz, torque xyz).
WRENCH_VALUES = 6
_WRENCH = struct.Struct('<6d')
#: the float32 fields right after a sensor_msgs/BatteryState's header, in message order
BATTERY = (
    'voltage',
    'temperature',
    'current',
    'charge',
    'capacity',
    'design_capacity',
    'percentage',
)
_BATTERY = struct.Struct('<7f')
#: the seven float32, then power_supply_status, power_supply_health, power_supply_technology and
#: present (uint8, uint8, uint8, bool)
_BATTERY_FIXED = struct.Struct('<7f4B')


def _values_index(pos: int, count: int, buf) -> int:
    """Buffer index of ``count`` float64 values at payload offset ``pos`` (8-aligned first)."""
    pos += -pos % 8
    if pos + 4 + 8 * count > len(buf):
        raise ValueError(
            f'truncated message: {count} doubles at byte {pos + 4} run past its {len(buf)} bytes'
        )
    return pos + 4


def _odometry_start(buf) -> tuple[int, str, str, int]:
    """``(stamp ns, frame_id, child_frame_id, buffer index of the 85 values)`` of an Odometry."""
    stamp, frame_id, pos = read_header(buf)
    child, pos = read_string(buf, pos)
    return stamp, frame_id, child, _values_index(pos, ODOMETRY_VALUES, buf)


def odometry_values_index(buf) -> int:
    """Return the buffer index of an Odometry's 85 values; ValueError when it is not one."""
    return _odometry_start(buf)[3]


def _battery_start(buf) -> tuple[int, int]:
    """``(stamp ns, buffer index of the seven float32)`` of a BatteryState."""
    stamp, _, pos = read_header(buf)
    pos += -pos % 4
    if pos + 4 + _BATTERY.size > len(buf):
        raise ValueError(f'truncated message: {len(buf)} bytes end inside the battery values')
    return stamp, pos + 4


def battery_values_index(buf) -> int:
    """Return the buffer index of a BatteryState's seven float32 (:data:`BATTERY`)."""
    return _battery_start(buf)[1]


def decode_battery(buf) -> tuple[int, dict[str, float]]:
    """Return ``(stamp ns, {field: value})`` of the :data:`BATTERY` fields of a BatteryState."""
    stamp, at = _battery_start(buf)
    return stamp, dict(zip(BATTERY, _BATTERY.unpack_from(buf, at), strict=True))


@lru_cache(maxsize=8)
def _battery_template(frame_id: str, location: str, serial_number: str) -> tuple[bytes, int]:
    """Return a BatteryState with zero stamp and fixed fields, no cells; and their index."""
    out = write_header(0, frame_id)
    out += b'\x00' * (-(len(out) - 4) % 4)
    at = len(out)
    out += bytes(_BATTERY_FIXED.size)
    out += bytes(8)  # cell_voltage, cell_temperature: empty sequences
    write_string(out, location)
    write_string(out, serial_number)
    return bytes(out), at


def encode_battery(
    stamp: int,
    values,
    status: int,
    health: int,
    technology: int,
    present: bool,
    *,
    location: str = '',
    serial_number: str = '',
    frame_id: str = '',
) -> bytes:
    """
    Serialize a sensor_msgs/BatteryState without cell values (the bytes a DDS writer puts out).

    ``stamp`` ns; ``values``: the seven :data:`BATTERY` floats in that order (V, °C, A, Ah, Ah,
    Ah, fraction); ``status``, ``health``, ``technology``: the message's POWER_SUPPLY_* codes.
    """
    template, at = _battery_template(frame_id, location, serial_number)
    out = bytearray(template)
    write_stamp(out, stamp)
    _BATTERY_FIXED.pack_into(out, at, *values, status, health, technology, bool(present))
    return bytes(out)


def wrench_values_index(buf) -> int:
    """Return the buffer index of a WrenchStamped's 6 values; ValueError when it is not one."""
    _, _, pos = read_header(buf)
    return _values_index(pos, WRENCH_VALUES, buf)


class OdometryArrays(NamedTuple):
    """A decoded nav_msgs/Odometry: ``stamp`` ns, the two frame ids, ``values`` (85,) SI."""

    stamp: int
    frame_id: str
    child_frame_id: str
    values: np.ndarray

    @property
    def z(self) -> float:
        """pose.pose.position.z, m (the odom frame's z, up; the surface at 0)."""
        return float(self.values[ODOMETRY_Z])

    @property
    def forward_speed(self) -> float:
        """twist.twist.linear.x, m/s (body x)."""
        return float(self.values[ODOMETRY_VX])


def decode_odometry(buf) -> OdometryArrays:
    """Parse one serialized Odometry (ValueError when the bytes are not one)."""
    stamp, frame_id, child, at = _odometry_start(buf)
    values = np.frombuffer(buf, dtype='<f8', count=ODOMETRY_VALUES, offset=at).copy()
    return OdometryArrays(stamp, frame_id, child, values)


def encode_odometry(stamp: int, frame_id: str, child_frame_id: str, values) -> bytes:
    """
    Serialize a nav_msgs/Odometry (the bytes a DDS writer puts on the wire, padding zeroed).

    ``stamp`` ns; ``values``: the 85 float64 in message order (see :class:`OdometryArrays`).
    """
    values = np.ascontiguousarray(values, dtype='<f8')
    if values.shape != (ODOMETRY_VALUES,):
        raise ValueError(
            f'odometry values have shape {values.shape}, expected ({ODOMETRY_VALUES},)'
        )
    out = write_header(stamp, frame_id)
    write_string(out, child_frame_id)
    out += b'\x00' * (-(len(out) - 4) % 8)
    return bytes(out) + values.tobytes()


def encode_wrench(stamp: int, frame_id: str, force, torque) -> bytes:
    """
    Serialize a geometry_msgs/WrenchStamped (the bytes a DDS writer puts on the wire).

    ``stamp`` ns, ``force`` (3,) N and ``torque`` (3,) N m, any sequences of floats.
    """
    out = write_header(stamp, frame_id)
    out += b'\x00' * (-(len(out) - 4) % 8)
    fx, fy, fz = force
    tx, ty, tz = torque
    out += _WRENCH.pack(fx, fy, fz, tx, ty, tz)
    return bytes(out)
