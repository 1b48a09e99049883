# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
What long commands show and write: progress, output directories.

:class:`Progress` is a tqdm bar on a terminal and plain ``label: done/total ...`` lines otherwise,
one class for every command (chart panels, optimiser generations, reproduce steps), so a log or a
pipe gets the same kind of line everywhere. :func:`output_dir` makes an ``--out`` directory or says
in one line why it cannot; :func:`check_parent_writable` does the same for a file or bag about to
be created.
"""

from __future__ import annotations

import os
from pathlib import Path
import sys

from wing_model.errors import UserError


def output_dir(text: str, flag: str = '--out') -> Path:
    """
    Return the directory ``text`` (created with its parents).

    Or a one-line UserError naming ``flag``.
    """
    out = Path(text)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(
            f'{flag} {text}: cannot create directory ({exc.strerror or exc})'
        ) from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise UserError(f'{flag} {text}: directory is not writable')
    return out


def check_parent_writable(path: Path, what: str) -> None:
    """
    Return a one-line UserError naming ``what``.

    (e.g. ``"--rerun 'x.rrd'"``) unless ``path``'s directory exists and is writable: checked before
    anything starts, not found out by a node half-way through a run.
    """
    parent = path.resolve().parent
    if not parent.is_dir():
        raise UserError(f'{what}: directory {str(parent)!r} does not exist')
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UserError(f'{what}: directory {str(parent)!r} is not writable')


class Progress:
    """
    Progress towards ``total``; :meth:`update` takes the absolute count reached.

    Parameters
    ----------
    label
        what runs, e.g. ``"chart fig6"`` (the bar's description, the lines' prefix).
    total
        count at the end.
    unit
        what is counted (``"panels"``); lines read ``label: done/total unit text``.
    before
        text between the colon and the count in lines (``"generation "``).
    every
        print a plain line at the first count, every ``every`` counts and at the end.
    leave
        keep the bar on the terminal after :meth:`close`.
    stream
        default ``sys.stderr``.

    """

    def __init__(
        self,
        label: str,
        total: int,
        unit: str = '',
        *,
        before: str = '',
        every: int = 1,
        leave: bool = True,
        stream=None,
    ):
        self.label, self.total, self.unit, self.before, self.every = (
            label,
            total,
            unit,
            before,
            every,
        )
        self.stream = sys.stderr if stream is None else stream
        self.done = 0
        self.bar = None
        if self.stream.isatty():
            from tqdm import tqdm

            self.bar = tqdm(
                total=total,
                desc=label,
                unit=unit.rstrip('s') or 'it',
                file=self.stream,
                leave=leave,
            )

    def update(self, done: int, text: str = '') -> None:
        """
        Report that the count reached ``done``.

        ``text`` is the bar's postfix or the end of the plain line.
        """
        self.done = done
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
            if text:
                self.bar.set_postfix_str(text)
        elif done == 1 or done % self.every == 0 or done == self.total:
            words = ' '.join(w for w in (self.unit, text) if w)
            print(
                f'{self.label}: {self.before}{done}/{self.total}{" " + words if words else ""}',
                file=self.stream,
                flush=True,
            )

    def advance(self, n: int = 1, text: str = '') -> None:
        """Report that the count grew by ``n``."""
        self.update(self.done + n, text)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class MissionProgress:
    """
    A mission's progress (``mission_state`` dicts) through :class:`Progress`.

    (a tqdm bar on a terminal, plain lines otherwise, on stderr): the count is the percentage, a
    plain line every 10 % and the text the simulated time and the phase.
    """

    def __init__(self, stream=None):
        self.stream = stream
        self._bar = None
        self._last: tuple | None = None

    def update(self, state: dict) -> None:
        if not state or state.get('state') == 'IDLE':
            return
        if self._bar is None:
            self._bar = Progress(
                f'mission {state.get("mission", "")}'.strip(),
                100,
                '%',
                every=10,
                stream=self.stream,
            )
        percent = min(int(100 * float(state['progress']) + 1e-9), 100)
        phase = (
            f'{state["phase"]} '
            f'({int(state["phase_index"]) + 1}/{state["phase_count"]}, '
            f'{state["medium"]})'
        )
        text = (
            f't={float(state["sim_time"]):.1f}/{float(state["total_duration"]):.1f} '
            f's, phase {phase}'
        )
        if (percent, phase) != self._last:  # the plain lines print on a count, not on every poll
            self._last = (percent, phase)
            self._bar.update(percent, text)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
