# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Whether a screenshot of the web viewer shows drawn plots (the browser tests and the benchmark).

The viewer draws into a canvas, so the plots are found by colour: the joint-angle series are drawn
in the wing colours (mean lines, full-rate lines) and their lighter shades (overview min / max).
Only the plot area is counted, right of the 3D view (whose wing plates have the same colours) and
above the time panel; the loading screen has none of these colours.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

MIN_PIXELS = 200  # pixels of one colour group that make a drawn line


def colour_pixels(img: np.ndarray, rgb, tol: int = 30) -> int:
    """Count the pixels of ``img`` (h, w, 3 ints) within ``tol`` of ``rgb`` in every channel."""
    return int(np.all(np.abs(img - np.array(rgb[:3])) <= tol, axis=-1).sum())


def plot_pixels(png: Path) -> dict[str, int]:
    """
    Count the line pixels in the plot area of ``png``.

    Returns
    -------
        {'lines': pixels of the wing colours, 'envelope': of their light shades}.

    """
    import matplotlib.image
    from wing_model.viz import entities as ent

    img = (matplotlib.image.imread(png)[..., :3] * 255).astype(int)
    h, w = img.shape[:2]
    area = img[: int(0.72 * h), w // 3:]
    return {
        'lines': sum(colour_pixels(area, c) for c in ent.SIDE_COLORS),
        'envelope': sum(colour_pixels(area, c, tol=12) for c in ent.SIDE_ENVELOPE_COLORS),
    }


def drawn(pixels: dict[str, int]) -> bool:
    """Tell whether both the lines and their envelopes are drawn."""
    return bool(pixels) and min(pixels.values()) > MIN_PIXELS
