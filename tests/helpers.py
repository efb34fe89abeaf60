"""Helpers shared by the tests (one home each)."""

from __future__ import annotations

import numpy as np

# The pixels that must show a pixel's object for it to be interior: itself and
# its 4 edge neighbours, or the whole 3x3 square.
_NEIGHBOURS = {
    4: ((0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)),
    8: tuple((dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1)),
}


def interior(ids: np.ndarray, *also: np.ndarray, neighbourhood: int = 4,
             background: int = -1) -> np.ndarray:
    """Pixels off silhouettes: covered (`ids > background`), and whose 4 (or 8)
    neighbours show the same object in `ids` and in every map in `also`
    (another renderer's id map of the same view). The image's border is never
    interior. Where a one-pixel difference in coverage between two renderers
    is legitimate, comparisons use these pixels only."""
    height, width = ids.shape
    inner = ids > background
    for other in (ids, *also):
        padded = np.pad(other, 1, constant_values=background)
        for dy, dx in _NEIGHBOURS[neighbourhood]:
            inner &= padded[1 + dy:1 + dy + height, 1 + dx:1 + dx + width] == ids
    return inner


# u8 levels above the ambient picture (every light off) that count as lit.
LIFT = 6


def lit_share(image: np.ndarray, ambient: np.ndarray, mask: np.ndarray,
              lift: int = LIFT) -> float:
    """The share of `mask`'s pixels where the u8 `image` is more than `lift`
    levels above `ambient` in some channel (0 for an empty mask)."""
    lifted = (image.astype(int) - ambient.astype(int)).max(axis=-1) > lift
    return float((lifted & mask).sum() / max(int(mask.sum()), 1))
