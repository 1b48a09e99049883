# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Vehicle geometry for the 3D view.

Wing plates, joint placement and wing poses (ROS-free, rerun-free).

Body axes FRD (X forward, Y starboard, Z down). Each wing rotates about its root joint, which sits
on the hull side at ``(0, ±hull_diameter/2, 0)``; tip-to-tip span is ``2 semi_span +
hull_diameter`` as in :class:`wing_model.config.Vehicle`. In wing axes the starboard plate spans
``y`` from 0 to ``semi_span``; the pitch axis (wing y) lies ``pitch_axis`` chords aft of the
leading edge, so the chord covers ``x`` from ``(a − 1) c`` (trailing edge) to ``a c`` (leading
edge), docs/model.md §2. A point ``p`` in wing axes is at ``root + Rᵀ p`` in body axes, ``R = Rβ Rθ
Rφ`` from :func:`wing_model.physics.kinematics.rotation_matrix`. The port wing is the mirror image
(Y → −Y) with the same joint values: with ``M = diag(1, −1, 1)`` a port point is at ``M (root_s +
Rᵀ p) = root_p + (M Rᵀ M)(M p)``, so the port plate is logged mirrored (``y`` from 0 to −semi_span)
under the proper rotation ``M Rᵀ M``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from wing_model.physics import DEFAULT_PITCH_AXIS, rotation_matrix

MIRROR = np.diag([1.0, -1.0, 1.0])
SIDES = ('starboard', 'port')


@dataclass(frozen=True)
class WingGeometry:
    """What the 3D view needs of the vehicle [m]."""

    semi_span: float
    chord: float
    hull_diameter: float
    hull_length: float = 0.40  # guillemot body length (mean 0.403 m), display only
    pitch_axis: float = (
        DEFAULT_PITCH_AXIS  # chords aft of the leading edge (physics default: quarter chord)
    )

    @classmethod
    def from_vehicle(cls, vehicle, hull_length: float = 0.40) -> WingGeometry:
        """From a :class:`wing_model.config.Vehicle` (or anything with the same attributes)."""
        return cls(
            float(vehicle.semi_span),
            float(vehicle.chord),
            float(vehicle.hull_diameter),
            hull_length,
        )

    def root(self, side: str) -> np.ndarray:
        """Root joint of ``side`` ('starboard'|'port') in body axes, m, shape (3,)."""
        return np.array([0.0, (0.5 if side == 'starboard' else -0.5) * self.hull_diameter, 0.0])

    def plate_vertices(self, side: str) -> np.ndarray:
        """
        Plate corners in the side's (mirrored for port) wing axes, m, shape (4, 3).

        Order: root leading edge, tip leading edge, tip trailing edge, root trailing edge.
        """
        y = self.semi_span if side == 'starboard' else -self.semi_span
        le, te = self.pitch_axis * self.chord, (self.pitch_axis - 1.0) * self.chord
        return np.array([[le, 0.0, 0.0], [le, y, 0.0], [te, y, 0.0], [te, 0.0, 0.0]])

    def tip(self, side: str) -> np.ndarray:
        """Leading-edge tip in the side's wing axes, m, shape (3,)."""
        return self.plate_vertices(side)[1]

    def centroid(self, side: str) -> np.ndarray:
        """Plate centre in the side's wing axes, m, shape (3,)."""
        return self.plate_vertices(side).mean(axis=0)


PLATE_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)


def wing_to_body(angle: np.ndarray, side: str) -> np.ndarray:
    """
    Rotation taking the side's wing-axis components to body components.

    Parameters
    ----------
    angle
        joint angles [roll φ, pitch θ, retraction β], rad, shape (..., 3).
    side
        'starboard' (Rᵀ) or 'port' (M Rᵀ M).

    Returns
    -------
        shape (..., 3, 3).

    """
    rt = np.swapaxes(rotation_matrix(angle), -1, -2)
    return rt if side == 'starboard' else MIRROR @ rt @ MIRROR


def point_in_body(
    geometry: WingGeometry, angle: np.ndarray, side: str, p_wing: np.ndarray
) -> np.ndarray:
    """
    Body position of a point given in the side's wing axes.

    Parameters
    ----------
    geometry
        vehicle geometry.
    angle
        joint angles of that side, rad, shape (..., 3).
    side
        'starboard' | 'port'.
    p_wing
        point in (mirrored for port) wing axes, m, shape (3,) or (..., 3).

    Returns
    -------
        m, shape (..., 3).

    """
    return geometry.root(side) + np.einsum('...ij,...j->...i', wing_to_body(angle, side), p_wing)


def tip_in_body(geometry: WingGeometry, angle: np.ndarray, side: str) -> np.ndarray:
    """Leading-edge wing tip in body axes, m, shape (..., 3), for joint angles (..., 3) rad."""
    return point_in_body(geometry, angle, side, geometry.tip(side))
