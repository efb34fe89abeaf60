"""Helpers shared by the tests (one home each)."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from tests.conftest import ROOT

if TYPE_CHECKING:
    from app.geometry.meshes import MeshData
    from app.model.scene import Camera
    from app.reference.render import ReferenceImage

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


def face_ids(image: ReferenceImage) -> np.ndarray:
    """One id per triangle of every object (-1 off them): interior() of it keeps
    the pixels off the faces' edges, where two renderers may legitimately give a
    pixel to different triangles of a flat-shaded mesh."""
    ids: np.ndarray = np.where(image.object_id >= 0,
                               image.object_id * 1_000_000 + image.triangle_id, -1)
    return ids


# u8 levels above the ambient picture (every light off) that count as lit.
LIFT = 6


def lit_share(image: np.ndarray, ambient: np.ndarray, mask: np.ndarray,
              lift: int = LIFT) -> float:
    """The share of `mask`'s pixels where the u8 `image` is more than `lift`
    levels above `ambient` in some channel (0 for an empty mask)."""
    lifted = (image.astype(int) - ambient.astype(int)).max(axis=-1) > lift
    return float((lifted & mask).sum() / max(int(mask.sum()), 1))


# ---------------------------------------------------------------- mesh geometry


def corners(mesh: MeshData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each triangle's three corner positions, as three (T, 3) arrays."""
    t = mesh.triangles
    return mesh.positions[t[:, 0]], mesh.positions[t[:, 1]], mesh.positions[t[:, 2]]


def triangle_areas(mesh: MeshData) -> np.ndarray:
    """(T,): each triangle's area."""
    a, b, c = corners(mesh)
    areas: np.ndarray = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    return areas


def signed_volume(mesh: MeshData) -> float:
    """Divergence theorem: the sum of the tetrahedra (origin, a, b, c); > 0 if wound outwards."""
    a, b, c = corners(mesh)
    return float(np.einsum("ij,ij->", a, np.cross(b, c)) / 6.0)


def crossings(origins: np.ndarray, direction: np.ndarray, mesh: MeshData) -> np.ndarray:
    """How many triangles of ``mesh`` each ray from ``origins`` along ``direction`` crosses.

    Where the ray meets each triangle's plane, then whether that point is inside
    all three edges; written as matrix products so that it is quick.
    """
    a, b, c = corners(mesh)
    n = np.cross(b - a, c - a)
    towards = n @ direction
    ok = np.abs(towards) > 1e-15
    t = (np.einsum("ij,ij->i", n, a) - origins @ n.T) / np.where(ok, towards, 1.0)
    inside = ok & (t > 1e-9)
    for p, q in ((a, b), (b, c), (c, a)):
        into = np.cross(n, q - p)  # points into the triangle from its edge pq
        inside &= origins @ into.T + t * (into @ direction) >= np.einsum("ij,ij->i", p, into)
    counts: np.ndarray = inside.sum(axis=1)
    return counts


def lightlab(*args: str, cwd: Path | None = None,
             timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """`lightlab ARGS` as a user runs it: a child process, in the repository
    (or `cwd`), its output as text. (In this process: tests/files_support.run_cli.)"""
    return subprocess.run([sys.executable, "-m", "app", *args], capture_output=True, text=True,
                          cwd=cwd or ROOT, timeout=timeout)


def camera_pixel(camera: Camera, width: int, height: int,
                 point: np.ndarray) -> tuple[float, float]:
    """Where a perspective camera pictures world `point`, in pixels from the
    view's top left (a pixel's centre at +0.5): from the camera's own basis
    and field of view, not app.model.transforms' matrices."""
    eye, target = np.asarray(camera.eye, float), np.asarray(camera.target, float)
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, camera.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    q = np.asarray(point, float) - eye
    depth = q @ forward
    half = math.tan(math.radians(camera.fov_y) / 2.0)
    ndc_x = (q @ right) / (depth * half * width / height)
    ndc_y = (q @ up) / (depth * half)
    return (float((ndc_x + 1.0) / 2.0 * width), float((1.0 - ndc_y) / 2.0 * height))
