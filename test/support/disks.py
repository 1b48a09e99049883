# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
A full or read-only disk for the tests, on a real small tmpfs.

Mounting one needs root: the tests skip otherwise.
"""

from __future__ import annotations

import contextlib
import os
import subprocess

import pytest


@contextlib.contextmanager
def small_tmpfs(path, size: str, read_only: bool = False):
    """
    Yield a tmpfs of ``size`` mounted on ``path`` for the block, read-only if asked.

    A read-only mount, because a chmod'ed directory does not stop root. Skips the test when the
    tmpfs cannot be mounted.
    """
    if os.geteuid() != 0:
        pytest.skip(
            'a full or read-only disk is simulated with a small tmpfs, and mounting one needs root'
        )
    path.mkdir()
    options = f'{"ro," if read_only else ""}size={size}'
    mounted = subprocess.run(
        ['mount', '-t', 'tmpfs', '-o', options, 'tmpfs', str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    if mounted.returncode != 0:
        pytest.skip(f'cannot mount a tmpfs: {mounted.stderr.strip()}')
    try:
        yield path
    finally:
        if subprocess.run(['umount', str(path)], capture_output=True, check=False).returncode != 0:
            subprocess.run(['umount', '-l', str(path)], capture_output=True, check=False)


def fill_up(directory) -> None:
    """
    Take every free byte of ``directory``'s file system, which must be a small one.

    It must be the test's tmpfs: never fill a real disk, should the mount have gone.
    """
    fs = os.statvfs(directory)
    assert fs.f_blocks * fs.f_frsize <= 64 << 20, f"{directory} is not the test's small tmpfs"
    fd = os.open(directory / 'filler', os.O_WRONLY | os.O_CREAT)
    try:
        for size in (1 << 16, 4096, 1):
            with contextlib.suppress(OSError):
                while True:
                    os.write(fd, b'\0' * size)
    finally:
        os.close(fd)
