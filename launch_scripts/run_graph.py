#!/usr/bin/env python3
# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Pure-python launcher for pip installs (no ``ros2 launch``): same as ``wing-model launch``.

python launch_scripts/run_graph.py [--params FILE ...] [--duration SIM_SECONDS] [--speed
FACTOR|max]
"""

import sys

from wing_model.cli.main import main

if __name__ == '__main__':
    sys.exit(main(['launch', *sys.argv[1:]]))
