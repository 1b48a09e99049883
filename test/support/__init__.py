# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Shared helpers of the test suite, imported as ``support.<module>``.

test/conftest.py puts test/ on the path.

* :mod:`support.probe`: the one rclpy probe node (records graph topics and diagnostics, publishes
  odometry, waits, calls services).
* :mod:`support.wait`: the one wait loop for conditions outside ROS (files, processes, ports).
* :mod:`support.missions`: the short mission the process tests run, and where to write it.
* :mod:`support.nodes`: one node process under test (command, start, stop, ``node_under_test``).
* :mod:`support.cli`: ``wing-model`` runs in a child process and free test domains.
* :mod:`support.bags`: recorder / publisher processes and the messages of the bag tests.
* :mod:`support.viz`: small bags and ``.rrd`` checks of the Rerun tests.
* :mod:`support.disks`: a small (full or read-only) tmpfs, root only.
"""
