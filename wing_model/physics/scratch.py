"""Recycled float64 work arrays for chunked batch loops (no module state: one instance per loop/thread).

A batch split into cache-sized chunks makes the same temporaries, in the same order, for every chunk.
Allocating them afresh costs page faults, because the C allocator hands freed pages of such sizes back
to the OS and takes new ones; with a :class:`Scratch` the n-th array of every chunk reuses one buffer.
"""

from __future__ import annotations

import math

import numpy as np


class Scratch:
    """Hands out arrays from recycled buffers; call :meth:`start` at the beginning of each chunk."""

    def __init__(self):
        self._bufs: list[np.ndarray] = []
        self._next = 0
        self._shape: tuple[int, ...] = ()

    def start(self, shape) -> None:
        """Begin a chunk whose arrays have the given shape: every buffer is free again."""
        self._shape = tuple(int(v) for v in shape)
        self._next = 0

    def __call__(self, k: int | None = None, shape=None) -> np.ndarray:
        """An uninitialised float64 array of the chunk shape, (k, *chunk shape), or an explicit shape."""
        if shape is None:
            shape = self._shape if k is None else (k,) + self._shape
        size = math.prod(shape)
        if self._next == len(self._bufs):
            self._bufs.append(np.empty(size))
        elif self._bufs[self._next].size < size:
            self._bufs[self._next] = np.empty(size)
        buf = self._bufs[self._next]
        self._next += 1
        return buf[:size].reshape(shape)


def fresh(take):
    """``take()`` if a Scratch (or any array factory) is given, else None (numpy then allocates)."""
    return None if take is None else take()
