# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""Window means of both wings' body-axis wrenches (the port wing mirrored from its own loads)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from wing_model.physics.wing import mirror_to_port


class WindowWrenches(NamedTuple):
    """Window and chunk means of a batch of chunks (k chunks, W windows)."""

    force: np.ndarray  #: (k, 2, W, 3) N, body axes, [port, starboard] wing per window
    moment: np.ndarray  #: (k, 2, W, 3) N m, about each wing's root
    total_force: np.ndarray  #: (k, 3) N, chunk mean of both wings
    total_moment: np.ndarray  #: (k, 3) N m


def window_wrenches(force, moment, samples_per_window: int) -> WindowWrenches:
    """
    Means over windows of ``samples_per_window`` samples, and over the chunk, of both wings.

    Parameters
    ----------
    force, moment
        (k, 2, T, 3) body-axis force (N) and moment (N m) of k chunks; index 0 of axis 1 is the
        port wing evaluated as a starboard wing (it is mirrored here), 1 the starboard wing.
    samples_per_window
        d, a divisor of T (else the window is the whole chunk).

    """
    force, moment = np.asarray(force, dtype=float), np.asarray(moment, dtype=float)
    k, _, n, _ = force.shape
    d = samples_per_window if n % samples_per_window == 0 else n
    # window means first, then the mirror (a sign per component commutes with them); sum / d is
    # what ndarray.mean computes, without its Python wrapper per call
    f_win = force.reshape(k, 2, n // d, d, 3).sum(axis=3) / d
    m_win = moment.reshape(k, 2, n // d, d, 3).sum(axis=3) / d
    f_win[:, 0] = mirror_to_port(f_win[:, 0])
    m_win[:, 0] = mirror_to_port(m_win[:, 0], pseudo=True)
    # equal windows: the chunk mean of both wings
    total_f = (f_win[:, 0] + f_win[:, 1]).sum(axis=1) / (n // d)
    total_m = (m_win[:, 0] + m_win[:, 1]).sum(axis=1) / (n // d)
    return WindowWrenches(f_win, m_win, total_f, total_m)
