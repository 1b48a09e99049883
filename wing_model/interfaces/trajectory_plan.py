# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Index plans of one JointTrajectory layout: where every point's counts, doubles and duration are.

The graph sends thousands of messages that share one layout (same names, point count and sequence
lengths). CDR aligns every item to its size relative to the payload (the bytes after the 4-byte
encapsulation header), so each point's sequence lengths and time_from_start are whole 4-byte words
of the payload and each double a whole 8-byte word. A :class:`Plan` lists those word positions for
every point once; reading a message is then one gather per field from two word views of its
payload (after one comparison of every point's sequence lengths with the plan's), writing one is
one scatter per field into a copy of the message template: a few numpy calls per message, none per
point. :mod:`wing_model.interfaces.trajectory_codec` keeps the plans and falls back to its
layout walk whenever a message does not match one.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from wing_model.interfaces.stamps import NS_PER_S


class Plan(NamedTuple):
    """
    Word positions of one layout's items in its payload.

    ``count_words`` / ``counts``: every point's four sequence-length words (4 T,) and their bytes;
    ``data``: per field, the (T, n) 8-byte words of its doubles (None when the field is empty);
    ``joint_fields`` / ``joint_data``: the fields with one value per joint (J = ``n_joints``) and
    their words stacked (F, T, J), read in one gather; ``sec_words`` / ``nsec_words``: each point's
    time_from_start words (T,); ``lengths``: the distinct sequence length of each field, as
    :class:`~trajectory_codec.Trajectory` reports it.
    """

    sizes: tuple[int, int, int, int]
    count_words: np.ndarray
    counts: bytes
    data: tuple[np.ndarray | None, ...]
    joint_fields: tuple[int, ...]
    joint_data: np.ndarray
    sec_words: np.ndarray
    nsec_words: np.ndarray
    lengths: tuple[tuple[int, ...], ...]


def make_plan(first, rest, stride: int, n_points: int, sizes, n_joints: int) -> Plan:
    """
    Return the plan of a layout from its first two points' payload offsets.

    Parameters
    ----------
    first, rest
        the :class:`~trajectory_codec.PointOffsets` of point 0 and point 1 (``rest`` = ``first``
        for one point): ``counts`` and ``data`` per field, ``duration``, in payload bytes.
    stride
        bytes from one point to the next from point 1 on.
    n_points
        T, the number of points (>= 1).
    sizes
        each field's sequence length (the same in every point).
    n_joints
        J, the number of joint names.

    """
    t = int(n_points)
    later = np.arange(t - 1) * stride  # points 1.. from point 1's offsets

    def at(first_offset: int, rest_offset: int) -> np.ndarray:
        """(T,) payload offsets of one item in every point."""
        return np.concatenate(([first_offset], rest_offset + later))

    count_words = np.stack(
        [at(f, r) // 4 for f, r in zip(first.counts, rest.counts, strict=True)], axis=1
    )
    data = tuple(
        (at(f, r) // 8)[:, None] + np.arange(n) if n else None
        for f, r, n in zip(first.data, rest.data, sizes, strict=True)
    )
    seconds = at(first.duration, rest.duration) // 4
    joint_fields = tuple(i for i, n in enumerate(sizes) if n == n_joints and n)
    joint_data = np.stack([data[i] for i in joint_fields]) if joint_fields else np.zeros((0, t, 0))
    return Plan(
        sizes=tuple(int(n) for n in sizes),
        count_words=count_words.ravel(),
        counts=np.tile(np.asarray(sizes, dtype='<u4'), t).tobytes(),
        data=data,
        joint_fields=joint_fields,
        joint_data=joint_data.astype(np.intp),
        sec_words=seconds,
        nsec_words=seconds + 1,
        lengths=tuple((int(n),) for n in sizes),
    )


def read(plan: Plan, buf):
    """
    Return (offsets ns (T,), [positions, velocities, accelerations, effort]) of ``buf``.

    ``buf`` is as long as the message the plan was made from. Each field (T, J) when its sequence
    length is the joint count J, else None; None instead of the pair when any point's sequence
    lengths differ from the plan's (the caller then reads the message another way).
    """
    # the plan was made from a message of this length: every index is inside the payload
    payload = len(buf) - 4
    words = np.frombuffer(buf, dtype='<u4', count=payload // 4, offset=4)
    if words[plan.count_words].tobytes() != plan.counts:
        return None
    values = np.frombuffer(buf, dtype='<f8', count=payload // 8, offset=4)[plan.joint_data]
    fields = [None] * 4
    for k, i in enumerate(plan.joint_fields):
        fields[i] = values[k]
    offsets = np.multiply(words.view('<i4')[plan.sec_words], NS_PER_S, dtype=np.int64)
    offsets += words[plan.nsec_words]
    return offsets, fields


def write(plan: Plan, payload: np.ndarray, offsets: np.ndarray, rows) -> None:
    """
    Write the durations and values of ``rows`` into ``payload`` (a writable uint8 copy).

    ``payload``: the template's bytes after the encapsulation header; ``offsets`` (T,) ns;
    ``rows``: the four fields, (T, n) float64 each or None, as the plan's sizes say.
    """
    words = payload[: len(payload) // 4 * 4].view('<u4')
    words.view('<i4')[plan.sec_words] = offsets // NS_PER_S
    words[plan.nsec_words] = offsets % NS_PER_S
    doubles = payload[: len(payload) // 8 * 8].view('<f8')
    for index, values in zip(plan.data, rows, strict=True):
        if index is not None:
            doubles[index] = values
