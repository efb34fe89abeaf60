"""Term views: false-colour images of the equation's parts, and an
overexposure mask. numpy only; a GUI uploads the arrays as textures.

Colour maps are small tables of RGB anchors interpolated linearly:

- VIRIDIS: matplotlib's viridis (CC0, by van der Walt and Smith), 17 samples
  at t = 0, 1/16, ..., 1: perceptually uniform, readable in grey and by
  most colour-blind viewers. For values in [0, 1]: a term, max(N·L, 0).
- COOLWARM: Moreland's diverging cool-warm map (matplotlib's "coolwarm"), 9
  samples: blue below the middle, grey at it, red above. For signed values in
  [-1, 1], so that N·L = 0, the terminator, is the grey line between lit
  (red) and turned away (blue).

NaN marks "no surface here" throughout and is drawn in the background colour.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from app.arrays import BoolArray, FloatArray, IntArray
from app.model import colourmaps
from app.model.scene import LightType, Scene
from app.reference import render as reference
from app.reference.light_geometry import light_geometry
from app.reference.raycast import cast_triangles
from app.reference.surface import surface_at
from app.reference.terms import view_vector
from app.reference.world_meshes import world_meshes

TermName = Literal["emission", "ambient", "diffuse", "specular", "total"]

# The tables live in app.model.colourmaps (the renderer uploads COOLWARM too).
VIRIDIS = colourmaps.VIRIDIS
COOLWARM = colourmaps.COOLWARM

# Magenta: no lit surface is that colour under a white light, so it reads as a marker.
OVEREXPOSED_COLOUR = (1.0, 0.0, 1.0)


# ---------------------------------------------------------------- colour maps


def false_colour(
    values: npt.ArrayLike,
    lo: float = 0.0,
    hi: float = 1.0,
    table: npt.ArrayLike = VIRIDIS,
    background: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> FloatArray:
    """values (...) -> RGB (..., 3) in [0, 1]: lo maps to the table's first
    colour, hi to its last, linearly between its anchors; values outside
    [lo, hi] take the end colour; NaN takes `background`."""
    if not hi > lo:
        raise ValueError(f"need hi > lo, got lo={lo}, hi={hi}")
    v = np.asarray(values, dtype=np.float64)
    colours = np.asarray(table, dtype=np.float64)
    missing = np.isnan(v)
    t = np.clip((np.where(missing, lo, v) - lo) / (hi - lo), 0.0, 1.0)
    anchors = np.linspace(0.0, 1.0, len(colours))
    rgb = np.stack([np.interp(t, anchors, colours[:, c]) for c in range(3)], axis=-1)
    return np.where(missing[..., None], np.asarray(background, dtype=np.float64), rgb)


def signed_false_colour(
    values: npt.ArrayLike, background: tuple[float, float, float] = (0.0, 0.0, 0.0)
) -> FloatArray:
    """Values in [-1, 1] (a cosine: N·L, R·V, N·H) in the diverging COOLWARM."""
    return false_colour(values, -1.0, 1.0, COOLWARM, background)


# ---------------------------------------------------------------- from a reference image


def term_values(
    image: reference.ReferenceImage, term: TermName = "total", channel: int | None = None
) -> FloatArray:
    """(H, W) values of one term of a reference render, before clamping: one
    channel, or the mean of the three; NaN where no surface is hit. For
    Gouraud and flat renders the terms are the vertices' (interpolated)."""
    terms = image.terms
    rgb = terms.total() if term == "total" else getattr(terms, term)
    v = rgb.mean(axis=-1) if channel is None else rgb[..., channel]
    return np.where(image.object_id >= 0, v, np.nan)


def overexposure_mask(image: reference.ReferenceImage | npt.ArrayLike) -> BoolArray:
    """(H, W): pixels whose sum exceeded 1 in any channel before clamping.

    From a ReferenceImage: terms.total() over covered pixels (the per-pixel
    sum for Phong; for Gouraud and flat, the interpolated vertex sums, which
    exceed 1 only where a vertex that contributes was clamped). Or from an
    unclamped (H, W, 3) colour (a clamp=False render, reference or GPU f32),
    where NaN pixels count as not exposed."""
    if isinstance(image, reference.ReferenceImage):
        return (image.object_id >= 0) & (image.terms.total() > 1.0).any(axis=-1)
    total = np.asarray(image, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.asarray((total > 1.0).any(axis=-1), dtype=bool)


def mark(
    image: npt.ArrayLike,
    mask: npt.ArrayLike,
    colour: tuple[float, float, float] = OVEREXPOSED_COLOUR,
) -> FloatArray:
    """A copy of `image` (H, W, 3), floats in [0, 1], with `mask` painted `colour`."""
    out = np.array(image, dtype=np.float64)
    out[np.asarray(mask, dtype=bool)] = colour
    return out


def amplified_difference(a: npt.ArrayLike, b: npt.ArrayLike, gain: float = 8.0) -> FloatArray:
    """The split view's difference image: clip(gain · |A - B|, 0, 1) per channel.
    Either image may be uint8 (divided by 255) or float in [0, 1]."""

    def as_float(x: npt.ArrayLike) -> FloatArray:
        arr = np.asarray(x)
        return arr / 255.0 if arr.dtype == np.uint8 else arr.astype(np.float64)

    return np.clip(gain * np.abs(as_float(a) - as_float(b)), 0.0, 1.0)


# ---------------------------------------------------------------- N·L, R·V, N·H images


@dataclass(frozen=True, eq=False)
class DotImages:
    """(H, W) cosines of one light at every pixel; NaN where nothing is hit.
    Signed (before the max with 0), so the false colour shows the terminator."""

    n_dot_l: FloatArray
    r_dot_v: FloatArray
    n_dot_h: FloatArray
    object_id: IntArray  # index into scene.objects, -1 where nothing is hit


def dot_images(scene: Scene, width: int, height: int, light_index: int) -> DotImages:
    """N·L, R·V and N·H of scene.lights[light_index] at each pixel of a
    width x height view, at the pixel's own point: the interpolated normal
    (renormalised), or for flat shading the normal it lights with, with the scene's
    side rule and viewer. For Gouraud this is what per-pixel shading would
    use, not the vertices' values the colour is blended from: the difference
    is the lesson. The light must be directional, point or spot."""
    light = scene.lights[light_index]
    if light.type is LightType.AMBIENT:
        raise ValueError(f"lights[{light_index}] is ambient: it has no L")
    shape = (height, width)
    nan = np.full(shape, np.nan)
    if not scene.objects:
        return DotImages(nan, nan.copy(), nan.copy(), np.full(shape, -1, dtype=np.int64))
    geometry = world_meshes(scene.objects)
    hits = cast_triangles(geometry.corners, scene.camera, width, height)
    tri = hits.triangle.reshape(-1)
    pixels = np.flatnonzero(tri >= 0)
    t = tri[pixels]
    here = surface_at(scene, geometry, t, hits.bary.reshape(-1, 3)[pixels])
    v = view_vector(scene, here.point)
    vec = light_geometry(light, scene.shading.sides, here.point, here.normal, v,
                         hits.front_facing.reshape(-1)[pixels])

    def scatter(values: FloatArray) -> FloatArray:
        out = np.full(width * height, np.nan)
        out[pixels] = values
        return out.reshape(shape)

    object_id = np.full(width * height, -1, dtype=np.int64)
    object_id[pixels] = here.object_of

    return DotImages(
        n_dot_l=scatter(vec.n_dot_l),
        r_dot_v=scatter(vec.r_dot_v),
        n_dot_h=scatter(vec.n_dot_h),
        object_id=object_id.reshape(shape),
    )
