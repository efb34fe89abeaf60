"""The float64 references a frame is held against: the exact sphere, cast once
per image size, and the same-geometry reference on a finer mesh."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from app.arrays import BoolArray, FloatArray
from app.geometry.meshes import build_mesh
from app.model.scene import (
    Frequency,
    Scene,
)
from app.model.transforms import model_matrix, normal_matrix
from app.reference import render as reference
from app.reference.compare import (
    dilate,
)
from app.reference.raycast import SurfaceHits, cast_exact


@dataclass
class Reference:
    colour: FloatArray  # (H, W, 3) at pixel centres, clamped as the GPU clamps
    covered: BoolArray  # (H, W) the reference's object covers the pixel centre
    # MSAA's target: where the 2x2 sub-samples of the exact geometry disagree on
    # the object, their average; elsewhere the pixel-centre value, because MSAA
    # runs the fragment shader once per pixel, at its centre (no sample shading).
    msaa_colour: FloatArray | None
    label: str
    # Same-geometry references: the image (its triangle ids) and the scene at
    # the reference's level, for the long-double check.
    image: reference.ReferenceImage | None = None
    scene: Scene | None = None
    contours: BoolArray | None = None  # self-occlusion outlines (same-geometry ones)


class ExactGeometry:
    """The exact sphere's hits at one image size, cast once: they depend on the
    camera and the object's shape and transform, not on the mesh resolution,
    the exponent or the model, which only change the shading."""

    def __init__(self, scene: Scene, width: int, height: int, supersample: bool) -> None:
        self.width, self.height = width, height
        self.hits = cast_exact(scene, width, height)
        self.fine: SurfaceHits | None = None
        self.mixed: BoolArray | None = None
        if supersample:
            self.fine = cast_exact(scene, 2 * width, 2 * height)
            ids = _blocks(self.fine.object_id, height, width)  # (H, W, 4)
            self.mixed = np.any(ids != ids[..., :1], axis=-1)

    def shade(self, scene: Scene) -> Reference:
        h, w = self.height, self.width
        colour = np.broadcast_to(np.asarray(scene.background, dtype=np.float64),
                                 (h, w, 3)).copy()
        hit = self.hits.object_id >= 0
        colour[hit] = shade_hits(scene, self.hits, hit)
        msaa = None
        if self.fine is not None and self.mixed is not None:
            # Shade the fine grid only under mixed pixels: a thin ring along the
            # silhouette, a few thousand samples instead of four times the image.
            under = np.repeat(np.repeat(self.mixed, 2, axis=0), 2, axis=1)
            fine = np.broadcast_to(np.asarray(scene.background, dtype=np.float64),
                                   (2 * h, 2 * w, 3)).copy()
            fine_hit = under & (self.fine.object_id >= 0)
            fine[fine_hit] = shade_hits(scene, self.fine, fine_hit)
            msaa = colour.copy()
            msaa[self.mixed] = _blocks(fine, h, w).mean(axis=-2)[self.mixed]
        return Reference(colour, hit, msaa, "exact geometry")


def _blocks(a: np.ndarray, height: int, width: int) -> np.ndarray:
    """(2H, 2W, ...) -> (H, W, 4, ...): each pixel's 2x2 sub-samples."""
    rest = a.shape[2:]
    b = a.reshape(height, 2, width, 2, *rest)
    b = np.moveaxis(b, 2, 1)  # (H, W, 2, 2, ...)
    return b.reshape(height, width, 4, *rest)


def shade_hits(scene: Scene, hits: SurfaceHits, mask: BoolArray) -> FloatArray:
    """reference.shade_objects at the hits in `mask`, clamped: what
    reference.render(geometry="exact") computes there (the tests hold the two
    equal), so a cast can be shaded for many materials."""
    return reference.shade_objects(scene, hits.object_id[mask], hits.point[mask],
                                   hits.normal[mask], hits.front_facing[mask], clamp=True).total()


def same_geometry_reference(scene: Scene, level: int, width: int, height: int) -> Reference:
    """The scene's mesh at `level`, ray-cast and lit per pixel in float64."""
    fine = replace(scene,
                   shading=replace(scene.shading, frequency=Frequency.PHONG),
                   objects=tuple(replace(o, resolution=level) for o in scene.objects))
    image = reference.render(fine, width, height, geometry="same")
    label = f"{scene.objects[0].mesh} at {level}, per pixel"
    return Reference(image.color, image.object_id >= 0, None, label, image, fine,
                      occlusion_contours(fine, image))


# Neighbouring pixels whose triangles' centres lie further apart than this (in
# world units, the meshes' size being 2) see different parts of the surface:
# the teapot's handle over its body, the torus's near tube over its far one.
# Far above a fine reference mesh's triangle (~0.01) and a pixel's footprint
# (~0.005 at 1280x720), far below the jump at any such outline.
CONTOUR_JUMP = 0.1
CONTOUR_MARGIN = 2  # pixels each side of it, besides the interior's own margin
CREASE_COS = math.cos(math.radians(30.0))  # neighbours' normals further apart: a crease


def occlusion_contours(scene: Scene, image: reference.ReferenceImage) -> BoolArray:
    """Pixels on either side of an object's outline over itself. The exact
    sphere has none; a teapot or a torus does, and there a coarse mesh's
    outline lies a pixel or more from the fine one's, which would put a
    silhouette's full-contrast error among the interior's shading errors."""
    obj = scene.objects[0]
    mesh = build_mesh(obj.mesh, obj.resolution)
    m = model_matrix(obj.transform)
    centres = mesh.positions[mesh.triangles].mean(axis=1) @ m[:3, :3].T + m[:3, 3]
    normals = reference.safe_normalize(
        mesh.normals[mesh.triangles].mean(axis=1) @ normal_matrix(m).T)
    tri = image.triangle_id
    hit = tri >= 0
    c = np.zeros((*tri.shape, 3))
    c[hit] = centres[tri[hit]]
    n = np.zeros((*tri.shape, 3))
    n[hit] = normals[tri[hit]]
    out = np.zeros(tri.shape, dtype=bool)
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(None, -1), slice(1, None)
        both = hit[tuple(a)] & hit[tuple(b)]
        jump = np.linalg.norm(c[tuple(a)] - c[tuple(b)], axis=-1) > CONTOUR_JUMP
        # A crease, where one surface meets another (the spout the body):
        # a coarse mesh moves it, and either side is lit differently.
        crease = np.sum(n[tuple(a)] * n[tuple(b)], axis=-1) < CREASE_COS
        edge = both & (jump | crease)
        out[tuple(a)] |= edge
        out[tuple(b)] |= edge
    # Widened: a coarse mesh (the teapot at 2 x 2 quads a patch) puts its
    # outline a few pixels from the fine one's, at the spout and the lid.
    return dilate(out, CONTOUR_MARGIN)
