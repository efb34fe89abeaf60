"""A frame's error against the float64 reference: the numbers behind the GUI's
Measure button and the `lightlab report` sweep, and the heat map of where.

Error is per pixel and per channel, `|gpu - reference|`, with the reference in
float64 and the frame as the GPU wrote it (an 8-bit frame counts as value/255,
so its error includes the rounding to 8 bits). A pixel's error is the largest
of its three channels; RMSE runs over pixels and channels.

Interior and silhouette pixels are reported apart: along a silhouette the
rasteriser and the ray caster disagree on who owns a pixel (and a coarse mesh's
outline lies inside the smooth surface's), so one wrong pixel there is a
geometry error worth a full contrast step, which would swamp the shading error
inside. The interior is what both agree is well inside an object.

No GL here: the GUI may call `frame_error` from a worker thread.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from app.arrays import BoolArray, FloatArray
from app.model.scene import Frequency, Scene
from app.reference import render as reference
from app.reference.raycast import EXACT_KINDS

U8Array = npt.NDArray[np.uint8]

ONE_LEVEL = 1.0 / 255.0  # one step of an 8-bit channel


@dataclass(frozen=True)
class RegionError:
    """Error statistics over one set of pixels (all zero when the set is empty)."""

    max_abs: float
    rmse: float
    share_over_1_255: float  # fraction of the pixels with some channel off by > 1/255
    pixels: int


@dataclass(frozen=True)
class FrameError:
    """What the Measure button shows: the interior's error, and the heat map."""

    max_abs: float
    rmse: float
    share_over_1_255: float
    heatmap_rgb_u8: U8Array  # (H, W, 3), top row first, like the frame
    reference: str  # which reference the frame was held against
    pixels: int  # interior pixels the three numbers run over
    silhouette: RegionError  # the pixels left out of them, on their own
    reference_seconds: float  # what the float64 reference cost (about 1 s at 1280x720)


def frame_error(scene: Scene, gpu_rgb: npt.NDArray[np.generic], width: int,
                height: int) -> FrameError:
    """The error of a rendered frame (H, W, 3; float32 or uint8, top row first,
    as `Renderer.render_image` returns it) against the float64 reference.

    The reference has the exact geometry where every object is a sphere, plane
    or cube, so the numbers include what the mesh and the shading frequency
    cost; other meshes have no analytic form, and the frame is held against
    the same mesh lit per pixel (the shading frequency's error, not the mesh's).
    """
    frame = np.asarray(gpu_rgb)
    if frame.shape != (height, width, 3):
        raise ValueError(f"expected a ({height}, {width}, 3) frame, got {frame.shape}")
    start = time.perf_counter()
    ref, label = _reference(scene, width, height)
    seconds = time.perf_counter() - start
    gpu = as_unit_float(frame)
    interior, silhouette = regions(ref.object_id >= 0, covered(frame, scene.background))
    diff = np.abs(gpu - ref.color)
    inside = region_error(diff, interior)
    return FrameError(
        max_abs=inside.max_abs,
        rmse=inside.rmse,
        share_over_1_255=inside.share_over_1_255,
        heatmap_rgb_u8=heatmap(diff.max(axis=-1), interior | silhouette),
        reference=label,
        pixels=inside.pixels,
        silhouette=region_error(diff, silhouette),
        reference_seconds=seconds,
    )


def _reference(scene: Scene, width: int, height: int) -> tuple[reference.ReferenceImage, str]:
    if all(obj.mesh in EXACT_KINDS for obj in scene.objects):
        return reference.render(scene, width, height, geometry="exact"), "exact geometry, float64"
    # The same triangles lit per pixel: the continuum limit of the shading
    # frequency on this mesh, which is as close to the truth as a mesh gets.
    per_pixel = replace(scene, shading=replace(scene.shading, frequency=Frequency.PHONG))
    label = "same mesh, lit per pixel, float64"
    if any(obj.mesh == "file" for obj in scene.objects):
        label += "; exact geometry: not applicable (a mesh from a file)"
    return reference.render(per_pixel, width, height), label


# ---------------------------------------------------------------- pieces the report shares


def as_unit_float(frame: npt.NDArray[np.generic]) -> FloatArray:
    """The frame's values in [0, 1] as float64: uint8 / 255, floats as they are."""
    if frame.dtype == np.uint8:
        return frame.astype(np.float64) / 255.0
    return frame.astype(np.float64)


def covered(frame: npt.NDArray[np.generic], background: tuple[float, float, float]) -> BoolArray:
    """Pixels the GPU drew an object into: any channel differs from the
    background. The sweep's materials have ambient > 0, so a lit object is never
    exactly the background colour; a partly covered MSAA pixel differs too."""
    if frame.dtype == np.uint8:
        bg = np.rint(255.0 * np.clip(np.asarray(background), 0.0, 1.0)).astype(np.uint8)
        differs = frame != bg
    else:
        differs = np.asarray(frame, dtype=np.float64) != np.asarray(background)
    # np.any with an axis is typed Any; the answer is one bool per pixel.
    return np.asarray(np.any(differs, axis=-1), dtype=np.bool_)


def regions(ref_covered: BoolArray, gpu_covered: BoolArray, margin: int = 1,
            contours: BoolArray | None = None) -> tuple[BoolArray, BoolArray]:
    """(interior, silhouette) masks. Interior: pixels whose whole (2 margin + 1)²
    neighbourhood is covered in both the reference and the GPU frame, and
    touches none of `contours` (an object's outline over itself, which one
    object against the background does not show). Silhouette: every other
    pixel within `margin` of something either covered; pixels that both leave
    as background, far from any object, are in neither."""
    interior = erode(ref_covered, margin) & erode(gpu_covered, margin)
    if contours is not None:
        interior &= ~dilate(contours, margin)
    silhouette = dilate(ref_covered | gpu_covered, margin) & ~interior
    return interior, silhouette


def region_error(diff: FloatArray, mask: BoolArray) -> RegionError:
    """Statistics of |gpu - reference| (H, W, 3) over the pixels in `mask`."""
    d = diff[mask]
    if d.size == 0:
        return RegionError(0.0, 0.0, 0.0, 0)
    per_pixel = d.max(axis=-1)
    return RegionError(
        max_abs=float(per_pixel.max()),
        rmse=float(np.sqrt(np.mean(d * d))),
        share_over_1_255=float(np.mean(per_pixel > ONE_LEVEL)),
        pixels=len(d),
    )


def erode(mask: BoolArray, margin: int) -> BoolArray:
    """Pixels whose every neighbour within `margin` (a square) is in `mask`;
    outside the image counts as the border pixel (the border is no contour)."""
    if margin <= 0:
        return mask.copy()
    padded = np.pad(mask, margin, mode="edge")
    h, w = mask.shape
    out = mask.copy()
    for dy in range(2 * margin + 1):
        for dx in range(2 * margin + 1):
            out &= padded[dy : dy + h, dx : dx + w]
    return out


def dilate(mask: BoolArray, margin: int) -> BoolArray:
    return ~erode(~mask, margin)


# The heat map's scale: log10 of a pixel's error from 1e-5 (black) to 1e-1 (red).
# Below one 8-bit step the colours are cool (invisible on a screen), above it warm.
_LOG_LOW, _LOG_HIGH = -5.0, -1.0
_RAMP_AT = np.array([0.0, (np.log10(ONE_LEVEL) - _LOG_LOW) / (_LOG_HIGH - _LOG_LOW), 1.0])
_COOL = (np.array([0.0, 0.0, 0.0]), np.array([40.0, 110.0, 230.0]))
_WARM = (np.array([255.0, 225.0, 0.0]), np.array([255.0, 0.0, 0.0]))
_OUTSIDE = np.array([48, 48, 48], dtype=np.uint8)  # background in both images


def heatmap(error: FloatArray, shown: BoolArray) -> U8Array:
    """(H, W) per-pixel error -> (H, W, 3) colours on a log scale; pixels not
    `shown` (background in both images) grey, so 'no error' (black) stands out."""
    with np.errstate(divide="ignore"):
        level = (np.log10(error) - _LOG_LOW) / (_LOG_HIGH - _LOG_LOW)
    t = np.clip(level, 0.0, 1.0)[..., None]
    split = _RAMP_AT[1]
    cool = _COOL[0] + (_COOL[1] - _COOL[0]) * (t / split)
    warm = _WARM[0] + (_WARM[1] - _WARM[0]) * ((t - split) / (1.0 - split))
    rgb = np.where(error[..., None] > ONE_LEVEL, warm, cool)
    out: U8Array = np.rint(np.clip(rgb, 0.0, 255.0)).astype(np.uint8)
    out[~shown] = _OUTSIDE
    return out
