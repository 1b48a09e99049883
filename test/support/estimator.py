# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A force estimator built in the test's own process, and the loads its parameters give.

:func:`estimator_builder` makes ForceEstimator nodes from argv tails (no spinning: the test hands
chunks to their callbacks) and destroys them after; :func:`loads` is :func:`evaluate_wing` with a
node's parameter values, the independent answer the node's output is compared with.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
import sys

import wing_model.nodes  # noqa: F401

# isort: split

import rclpy  # noqa: I100 (after the ROS environment fix)
from wing_model.physics import evaluate_wing, JointKinematics, WingLoads


@contextmanager
def estimator_builder(monkeypatch) -> Iterator:
    """Yield make(argv tail) -> a ForceEstimator built here (argv as its own); shut down after."""
    made = []

    def make(tail):
        from wing_model.nodes.force_estimator import ForceEstimator

        argv = ['force_estimator', '--ros-args', *tail]
        monkeypatch.setattr(sys, 'argv', argv)  # the stamp gate reads the node's files from argv
        rclpy.init(args=argv)
        made.append(None)
        node = ForceEstimator()
        made[-1] = node
        return node

    try:
        yield make
    finally:
        for node in made:
            if node is not None:
                node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()


def loads(v: dict, kin: JointKinematics, speed, rho, **model) -> WingLoads:
    """
    Return the loads of ``kin`` from the node parameter values ``v``.

    ``speed`` m/s and ``rho`` kg/m^3 (broadcast against the batch of ``kin``), ``model``: the
    keyword arguments that are not parameters (``hydro_model``, ``lift_deficiency``).
    """
    return evaluate_wing(
        kin,
        v['vehicle.semi_span'],
        v['vehicle.chord'],
        speed,
        rho,
        cl_max=v['model.cl_max'],
        cd_max=v['model.cd_max'],
        wing_thickness=v['vehicle.wing_thickness'],
        wing_density=v['vehicle.wing_density'],
        n_elements=v['model.n_elements'],
        added_mass=v['added_mass'],
        gyroscopic=v['gyroscopic'],
        retraction_model=v['model.retraction_model'],
        **model,
    )
