# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Bounded node exits: a node that hangs on its way out prints its stacks and exits.

It prints every thread's stack and exits by itself. ROS-free apart from the rclpy context it
watches; used by :func:`wing_model.nodes.runner.run_node` and the recorder.
"""

from __future__ import annotations

import sys

#: Wall seconds a node may take for its own shutdown (``on_shutdown``: closing files) once
#: SIGINT/SIGTERM arrived, before it prints every thread's stack and exits 1; below the launcher's
#: 10 s SIGINT -> SIGTERM grace.
SHUTDOWN_DEADLINE_S = 8.0
#: Wall seconds for the ROS/DDS teardown (destroy_node, rclpy.shutdown) after the node closed its
#: outputs. Fast DDS participant destruction has been seen to hang under heavy load (a
#: power_monitor stuck in destroy_node); the outputs are complete by then, so the node exits with
#: its own code and a warning.
TEARDOWN_DEADLINE_S = 5.0


class ShutdownGuard:
    """
    Bounds how long a node takes to exit; every stuck exit prints every thread's stack first.

    * Stuck before its outputs are closed (in spin after the context shut down, or in
      ``on_shutdown``): faulthandler's own C thread dumps the stacks and exits 1 after
      SHUTDOWN_DEADLINE_S.
    * Stuck in the ROS/DDS teardown afterwards: a watchdog thread warns, dumps the stacks and exits
      with the node's exit code after TEARDOWN_DEADLINE_S; should that thread never get the GIL
      again (a native call that hangs holding it), faulthandler dumps the stacks and a native timer
      exits with that code.
    """

    def __init__(self, context, watch: bool = True):
        """
        ``watch``: arm the SHUTDOWN_DEADLINE_S countdown as soon as ``context`` shuts down.

        (off for the recorder, which handles its signals itself and must not be cut off while it
        closes its bag).
        """
        import threading

        self._context = context
        self._teardown = False
        self._exit_timer = None
        self._released = (
            threading.Event()
        )  # set by end_teardown: the teardown watchdog stands down
        if watch:
            threading.Thread(target=self._watch, name='shutdown_deadline', daemon=True).start()

    def _watch(self) -> None:
        import time

        while self._context.ok():
            time.sleep(0.2)
        if not self._teardown:
            self.arm()

    def arm(self) -> None:
        """
        Start the SHUTDOWN_DEADLINE_S countdown.

        (SIGINT/SIGTERM seen, or the node ends by itself).
        """
        import faulthandler

        if not self._teardown:
            faulthandler.dump_traceback_later(SHUTDOWN_DEADLINE_S, exit=True)

    def begin_teardown(self, name: str, code: int) -> None:
        """
        Mark the node's outputs closed: from now on a hang ends in exit ``code``.

        The watchdog thread warns and exits after TEARDOWN_DEADLINE_S. Fast DDS's participant
        teardown can hang holding the GIL, where no Python thread runs again: then faulthandler's C
        thread dumps the stacks half a second later and a native timer
        (:mod:`wing_model.nodes.native_exit`) ends the process with ``code`` half a second after
        that (where no such timer exists, faulthandler exits 1 instead).
        """
        import faulthandler
        import threading

        from wing_model.nodes.native_exit import arm_exit_timer

        self._teardown = True
        self._exit_timer = arm_exit_timer(TEARDOWN_DEADLINE_S + 1.0, code)
        if self._exit_timer is None:
            faulthandler.dump_traceback_later(TEARDOWN_DEADLINE_S + 3.0, exit=True)
        else:
            faulthandler.dump_traceback_later(TEARDOWN_DEADLINE_S + 0.5, exit=False)
        threading.Thread(
            target=self._release, args=(name, code), name='teardown_deadline', daemon=True
        ).start()

    def end_teardown(self) -> None:
        """
        destroy_node and rclpy.shutdown returned.

        Disarm every deadline (the process may live on, e.g. ``wing-model bag record`` after its
        recorder).
        """
        import faulthandler

        if not self._teardown:
            return
        self._released.set()
        faulthandler.cancel_dump_traceback_later()
        if self._exit_timer is not None:
            self._exit_timer.cancel()

    def _release(self, name: str, code: int) -> None:
        import faulthandler
        import os

        if self._released.wait(TEARDOWN_DEADLINE_S):
            return
        print(
            f'[{name}] warning: ROS/DDS teardown did not finish within '
            f'{TEARDOWN_DEADLINE_S:g} s after the '
            f'node closed its outputs; exiting with code {code} (stacks follow)',
            file=sys.stderr,
            flush=True,
        )
        faulthandler.dump_traceback(all_threads=True)
        os._exit(code)
