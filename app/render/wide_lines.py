"""Line segments as screen-space quads of a given width in pixels.

A core-profile OpenGL context draws GL_LINES one pixel wide (glLineWidth above
1 is not part of the core profile), which vanishes on a projector. The light
glyphs and the probe's arrows are drawn instead as two triangles per segment,
`width_px` wide on the screen whatever their depth, with square caps so a
polyline's joints close. The vertices come out in normalised device
coordinates (x, y, z): draw them with identity matrices, depth-tested as the
segments would be.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

EPS = 1e-6


def quads(segments: npt.ArrayLike, view_proj: np.ndarray, size: tuple[int, int],
          width_px: float) -> np.ndarray:
    """World-space segments (K, 2, 3) -> triangle vertices (6 K', 3) in NDC,
    for the K' segments (or parts) in front of the near plane."""
    seg = np.asarray(segments, dtype=np.float64).reshape(-1, 2, 3)
    if len(seg) == 0:
        return np.zeros((0, 3), np.float32)
    ones = np.ones((*seg.shape[:2], 1))
    clip = np.concatenate([seg, ones], axis=-1) @ np.asarray(view_proj, np.float64).T
    a, b = clip[:, 0], clip[:, 1]
    # Keep the part on the near plane's visible side, z >= -w in GL's clip space.
    da, db = a[:, 2] + a[:, 3], b[:, 2] + b[:, 3]
    keep = (da > EPS) | (db > EPS)
    a, b, da, db = a[keep], b[keep], da[keep], db[keep]
    t = np.where(da * db < 0.0, da / np.where(da - db == 0.0, 1.0, da - db), 0.0)[:, None]
    crossing = a + t * (b - a)
    a = np.where((da <= EPS)[:, None], crossing, a)
    b = np.where((db <= EPS)[:, None], crossing, b)
    ok = (a[:, 3] > EPS) & (b[:, 3] > EPS)
    a, b = a[ok], b[ok]
    na, nb = a[:, :3] / a[:, 3:4], b[:, :3] / b[:, 3:4]
    half = np.array([size[0], size[1]], np.float64) / 2.0
    d = (nb[:, :2] - na[:, :2]) * half  # the segment on the screen, in pixels
    length = np.linalg.norm(d, axis=1)
    shown = length > EPS
    na, nb, d, length = na[shown], nb[shown], d[shown], length[shown]
    along = d / length[:, None] * (width_px / 2.0)
    across = np.stack([-along[:, 1], along[:, 0]], axis=1)
    # Back to NDC: a pixel is 2 / size there.
    along_ndc = np.concatenate([along / half, np.zeros((len(along), 1))], axis=1)
    across_ndc = np.concatenate([across / half, np.zeros((len(across), 1))], axis=1)
    p0 = na - along_ndc
    p1 = nb + along_ndc
    corners = np.stack([p0 - across_ndc, p0 + across_ndc, p1 + across_ndc,
                        p0 - across_ndc, p1 + across_ndc, p1 - across_ndc], axis=1)
    return corners.reshape(-1, 3).astype(np.float32)
