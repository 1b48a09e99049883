# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Recycled float64 work arrays for chunked batch loops.

(no module state: one instance per loop/thread).

A batch split into cache-sized chunks makes the same temporaries, in the same order, for every
chunk. Allocating them afresh costs page faults, because the C allocator hands freed pages of such
sizes back to the OS and takes new ones. A :class:`Scratch` keeps the buffers: arrays handed back
with :meth:`Scratch.give` are reused first (last in, first out, so recently touched memory stays in
cache), and :meth:`Scratch.start` makes every buffer free again for the next chunk.
"""

from __future__ import annotations

import math

import numpy as np


class Scratch:
    """
    Hands out arrays from recycled buffers.

    Call :meth:`start` at the beginning of each chunk.
    """

    def __init__(self):
        self._all: dict[
            int, list[np.ndarray]
        ] = {}  # size class (k rows of the chunk shape) -> buffers
        self._free: dict[int, list[np.ndarray]] = {}
        self._key: dict[int, int] = {}  # id(buffer) -> its size class
        self._shape: tuple[int, ...] = ()
        self._size = 0

    def start(self, shape) -> None:
        """Begin a chunk whose arrays have the given shape: every buffer is free again."""
        self._shape = tuple(int(v) for v in shape)
        self._size = math.prod(self._shape)
        self._free = {k: list(bufs) for k, bufs in self._all.items()}

    def __call__(self, k: int | None = None, shape=None) -> np.ndarray:
        """
        Return an uninitialised float64 array of the chunk shape, (k, *chunk shape).

        Or an explicit shape.
        """
        if shape is None:
            shape = self._shape if k is None else (k,) + self._shape
        size = math.prod(shape)
        key = -(-size // max(self._size, 1))  # size class: chunk-sized rows needed
        free = self._free.setdefault(key, [])
        buf = free.pop() if free else None
        if buf is None or buf.size < size:
            buf = np.empty(max(size, key * self._size))
            self._all.setdefault(key, []).append(buf)
            self._key[id(buf)] = key
        return buf[:size].reshape(shape)

    def give(self, *arrays) -> None:
        """
        Hand arrays obtained from this Scratch back for reuse within the chunk.

        (callers must not use them).
        """
        for a in arrays:
            base = a.base if a.base is not None else a
            while base.base is not None:
                base = base.base
            key = self._key.get(id(base))
            if key is not None:  # arrays from elsewhere are ignored
                self._free[key].append(base)


def fresh(take):
    """
    ``take()`` if a Scratch (or any array factory) is given, else None.

    (numpy then allocates).
    """
    return None if take is None else take()


def give(take, *arrays) -> None:
    """Hand arrays back to ``take`` if it is a Scratch (no-op for None)."""
    if take is not None:
        take.give(*arrays)
