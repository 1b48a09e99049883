# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
An exit timer that fires while the GIL is held.

A POSIX timer whose expiry calls libc ``_exit(code)``.

Why: Fast DDS can deadlock inside participant destruction (``rmw_destroy_node`` ->
``DomainParticipant::set_listener`` spinning against a discovery callback of a peer that exits at
the same moment). rclpy makes that call without releasing the GIL, so no Python thread (a watchdog,
a signal handler) ever runs again; only native threads do (faulthandler's, and this timer's). glibc
runs a ``SIGEV_THREAD`` timer's function on a thread of its own, with the timer's ``sigval`` as the
one argument: with ``_exit`` as the function and the exit code as the value, the process ends with
that code however stuck its main thread is.

Linux/glibc only; :func:`arm_exit_timer` returns None elsewhere and the caller falls back to
faulthandler.
"""

from __future__ import annotations

import ctypes

_SIGEV_THREAD = 2
_CLOCK_MONOTONIC = 1


class _SigevThread(ctypes.Structure):
    _fields_ = [('function', ctypes.c_void_p), ('attribute', ctypes.c_void_p)]


class _SigevUnion(ctypes.Union):
    _fields_ = [('pad', ctypes.c_int * 12), ('thread', _SigevThread)]


class _Sigevent(ctypes.Structure):
    """
    ``struct sigevent`` (64 bytes on 64-bit Linux).

    Sigval, signo, notify, then the notify union.
    """

    _fields_ = [
        ('value', ctypes.c_void_p),
        ('signo', ctypes.c_int),
        ('notify', ctypes.c_int),
        ('un', _SigevUnion),
    ]


class _Timespec(ctypes.Structure):
    _fields_ = [('sec', ctypes.c_long), ('nsec', ctypes.c_long)]


class _Itimerspec(ctypes.Structure):
    _fields_ = [('interval', _Timespec), ('value', _Timespec)]


class ExitTimer:
    """
    An armed timer: the process ``_exit``s with ``code`` when it expires.

    Unless :meth:`cancel` ran first.
    """

    def __init__(self, libc, timer_id: ctypes.c_void_p):
        self._libc, self._timer_id = libc, timer_id

    def cancel(self) -> None:
        if self._timer_id is not None:
            self._libc.timer_delete(self._timer_id)
            self._timer_id = None


def _libc():
    libc = ctypes.CDLL(None, use_errno=True)
    for name in ('timer_create', 'timer_settime', 'timer_delete', '_exit'):
        if not hasattr(libc, name):  # glibc < 2.34 keeps the timer calls in librt
            libc = ctypes.CDLL('librt.so.1', use_errno=True)
            break
    return libc


def arm_exit_timer(seconds: float, code: int) -> ExitTimer | None:
    """
    End the process with exit status ``code`` after ``seconds`` wall seconds (monotonic clock).

    From a native thread, GIL or not. Returns the timer (keep it to cancel) or None where it cannot
    be armed.
    """
    if ctypes.sizeof(_Sigevent) != 64:
        return None
    try:
        libc = _libc()
        exit_address = ctypes.cast(libc._exit, ctypes.c_void_p).value
    except (OSError, AttributeError):
        return None
    event = _Sigevent(value=int(code) & 0xFF, signo=0, notify=_SIGEV_THREAD)
    event.un.thread.function = exit_address
    timer_id = ctypes.c_void_p()
    if libc.timer_create(_CLOCK_MONOTONIC, ctypes.byref(event), ctypes.byref(timer_id)) != 0:
        return None
    whole = int(seconds)
    spec = _Itimerspec(value=_Timespec(whole, int((seconds - whole) * 1e9)))
    if libc.timer_settime(timer_id, 0, ctypes.byref(spec), None) != 0:
        libc.timer_delete(timer_id)
        return None
    return ExitTimer(libc, timer_id)
