# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
ROS 2 nodes: thin shells around :mod:`wing_model.physics`.

Importing this package fixes the ROS environment (loopback discovery, ament prefix)
before any node module imports rclpy. When a process was started to run a node
(``python -m wing_model.nodes.<node>`` or a ``<node>`` console script) it also installs
:func:`quiet_early_exit`: a SIGINT/SIGTERM that arrives while the node is still importing
(numpy, scipy, rclpy take seconds on a loaded machine) ends the process with code 0 and no
traceback. :func:`wing_model.nodes.runner.run_node` hands the signals back to rclpy.
"""

import faulthandler
import os
import signal
import sys

from wing_model.ros_env import ensure_ros_environment

ensure_ros_environment()

_NODE_PREFIX = 'wing_model.nodes.'


def _exit_quietly(_signum, _frame):
    # os._exit, not SystemExit: an exception raised here can be swallowed (e.g. inside compile() of
    # the __main__ module by runpy), and before rclpy.init there is nothing to clean up.
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(0)


def quiet_early_exit() -> None:
    """Make SIGINT and SIGTERM exit 0 silently (until :func:`signals_for_rclpy`)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _exit_quietly)


#: SIGINTs this process received since :func:`signals_for_rclpy`.
INTERRUPTS: list[int] = []


def _record_interrupt(signum, _frame):
    """
    SIGINT under rclpy, which chains to this handler after shutting the context down.

    Remember it, and raise nothing. Python's KeyboardInterrupt would land wherever the main thread
    is, e.g. inside rclpy's C++ conversion of a message (a SystemError or a pybind RuntimeError
    follows) or a ``__del__`` ("Exception ignored"); the context shutdown ends spin cleanly
    instead, as it does for SIGTERM.
    """
    INTERRUPTS.append(signum)


def signals_for_rclpy() -> None:
    """
    Install the handlers rclpy.init chains its own to.

    SIGINT only recorded in :data:`INTERRUPTS` (no KeyboardInterrupt), SIGTERM Python's default.
    """
    signal.signal(signal.SIGINT, _record_interrupt)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _started_as_node() -> bool:
    argv = list(getattr(sys, 'orig_argv', ()))
    if '-m' in argv[:-1]:
        return argv[argv.index('-m') + 1].startswith(_NODE_PREFIX)
    script = os.path.basename(sys.argv[0]) if sys.argv else ''
    return bool(script) and os.path.isfile(os.path.join(os.path.dirname(__file__), f'{script}.py'))


if _started_as_node():
    quiet_early_exit()
    # A node that ignores SIGINT/SIGTERM (a hang) prints every thread's stack on SIGUSR1; the
    # launcher sends it before its last resort, SIGKILL, so the log says where the node was stuck.
    faulthandler.register(signal.SIGUSR1, all_threads=True)
