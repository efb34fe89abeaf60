"""The lighting model in float64 numpy: the oracle the GPU renders are held to.

docs/lighting-model.md is the equation; app.reference.terms is it term by term, with
the names shaders/lighting.glsl uses, and app.reference.shading sums it over the lights
(`shade_terms`, at any number of points). `render` here ray-casts a scene
(app.reference.world_meshes, app.reference.raycast, app.reference.surface) and shades it
at the frequency the scene asks for, as OpenGL would.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import numpy.typing as npt

from app.arrays import BoolArray, FloatArray, IntArray
from app.geometry.meshes import MeshData
from app.model.scene import Frequency, Scene, Sides
from app.model.transmission import drawing_order, is_transmissive
from app.reference.raycast import cast_exact, cast_triangles, view_depth
from app.reference.shading import TermImages, ambient, shade_objects, shade_terms
from app.reference.surface import flat_normals, interpolate, surface_at
from app.reference.terms import (
    ATTENUATION_MIN_DENOMINATOR,
    attenuation,
    diffuse,
    finish,
    pow_guarded,
    safe_normalize,
    specular_blinn,
    specular_phong,
    spot_warn,
    view_vector,
)
from app.reference.world_meshes import WorldMeshes, world_meshes

Geometry = Literal["same", "exact"]


# The terms (app.reference.terms), the sum (app.reference.shading) and the hit -> surface step
# (app.reference.surface) live in their own modules; their names stay importable from
# here, where the tests and the instruments have always found them.
__all__ = [
    "ATTENUATION_MIN_DENOMINATOR", "Geometry", "ReferenceImage", "TermImages", "ambient",
    "attenuation", "diffuse", "flat_normals", "pow_guarded", "render", "safe_normalize",
    "shade_objects", "shade_terms", "specular_blinn", "specular_phong", "spot_warn",
    "view_vectors",
]

view_vectors = view_vector  # GLSL's name is view_vector


# ---------------------------------------------------------------- rendering


@dataclass
class ReferenceImage:
    """A reference render; (H, W) images, row 0 at the top."""

    color: FloatArray  # (H, W, 3) clamped if asked; the background where nothing is hit
    terms: TermImages  # (H, W, 3) each, before clamping; 0 where nothing is hit
    object_id: IntArray  # index into scene.objects, -1 for the background
    triangle_id: IntArray  # index into that object's mesh, -1 (background, exact geometry)
    edge_distance: FloatArray  # pixels to the nearest edge of the triangle hit, else inf
    # Distance along the view axis to the surface shown (view-space -z), inf
    # for the background: what the compositing of transmissive objects compares.
    depth: FloatArray | None = None

    def interior(self, margin: int = 1) -> BoolArray:
        """Covered pixels whose every neighbour within `margin` (a square) shows
        the same object: masks silhouettes and object-object contours, where a
        rasteriser and a ray caster may disagree on who owns a pixel. The image
        border is not a contour: outside pixels repeat the border ones."""
        ids = self.object_id
        inside = ids >= 0
        if margin <= 0:
            return inside
        padded = np.pad(ids, margin, mode="edge")
        h, w = ids.shape
        for dy in range(2 * margin + 1):
            for dx in range(2 * margin + 1):
                inside &= padded[dy : dy + h, dx : dx + w] == ids
        return inside

    def to_u8(self) -> npt.NDArray[np.uint8]:
        """OpenGL's conversion to an 8-bit normalised integer: round(255 · I)."""
        return np.rint(255.0 * np.clip(self.color, 0.0, 1.0)).astype(np.uint8)


def render(
    scene: Scene,
    width: int,
    height: int,
    *,
    geometry: Geometry = "same",
    clamp: bool = True,
    mesh: MeshData | None = None,
) -> ReferenceImage:
    """Ray-cast and shade `scene` at width x height.

    geometry="same": the scene's own triangles, shaded at scene.shading.frequency
    exactly as the doc's table says. geometry="exact": the analytic sphere,
    plane and cube, always lit per pixel (ValueError for any other mesh kind).
    clamp=False leaves the colour unclamped, so that terms.total() == color on
    every covered pixel. `mesh` (same geometry only) is drawn for every object
    in place of its generated mesh: mesh input the generators cannot make,
    such as the broken normals of lightlab check's catalogue."""
    if geometry not in ("same", "exact"):
        raise ValueError(f"geometry must be 'same' or 'exact', got {geometry!r}")
    if any(is_transmissive(o.material) for o in scene.objects):
        return _composite(scene, width, height, geometry, clamp, mesh)
    return _render_opaque(scene, width, height, geometry, clamp, mesh)


def _render_opaque(scene: Scene, width: int, height: int, geometry: Geometry, clamp: bool,
                   mesh: MeshData | None) -> ReferenceImage:
    if geometry == "same":
        return _render_meshes(scene, width, height, clamp, mesh)
    return _render_exact(scene, width, height, clamp)


def _composite(scene: Scene, width: int, height: int, geometry: Geometry, clamp: bool,
               mesh: MeshData | None) -> ReferenceImage:
    """app.model.transmission's order: the opaque objects, then each transmissive one's
    nearest surface in front of what is there, as (1 - t) I + t behind."""
    order = drawing_order(scene)
    opaque = [i for i in order if not is_transmissive(scene.objects[i].material)]
    image = _render_subset(scene, opaque, width, height, geometry, clamp, mesh)
    for i in order[len(opaque):]:
        layer = _render_subset(scene, [i], width, height, geometry, clamp, mesh)
        assert layer.depth is not None and image.depth is not None
        front = (layer.object_id >= 0) & (layer.depth < image.depth)
        t = np.asarray(scene.objects[i].material.transmission, dtype=np.float64)
        image.color[front] = (1.0 - t) * layer.color[front] + t * image.color[front]
        for whole, part in zip(_fields(image.terms), _fields(layer.terms), strict=True):
            whole[front] = (1.0 - t) * part[front] + t * whole[front]
        for name in ("object_id", "triangle_id", "edge_distance", "depth"):
            getattr(image, name)[front] = getattr(layer, name)[front]
    return image


def _render_subset(scene: Scene, indices: list[int], width: int, height: int,
                   geometry: Geometry, clamp: bool, mesh: MeshData | None) -> ReferenceImage:
    """Only the objects `indices` (lighting is per surface: objects cast no
    shadows, so each one's colour is its own), object ids as in the scene."""
    if not indices:
        return _background(scene, width, height)
    sub = replace(scene, objects=tuple(scene.objects[i] for i in indices))
    image = _render_opaque(sub, width, height, geometry, clamp, mesh)
    ids = image.object_id
    image.object_id = np.where(ids >= 0, np.asarray(indices)[np.maximum(ids, 0)], -1)
    return image


def _render_meshes(
    scene: Scene, width: int, height: int, clamp: bool, mesh: MeshData | None
) -> ReferenceImage:
    if not scene.objects:
        return _background(scene, width, height)
    world = world_meshes(scene.objects, mesh)
    hits = cast_triangles(world.corners, scene.camera, width, height)
    tri_image = hits.triangle.reshape(-1)
    pixels = np.flatnonzero(tri_image >= 0)
    tri = tri_image[pixels]
    at = _Hits(tri, hits.bary.reshape(-1, 3)[pixels], hits.front_facing.reshape(-1)[pixels])
    shade = _FREQUENCIES[scene.shading.frequency]
    terms, colour = shade(scene, world, at, clamp)
    image = _assemble(scene, width, height, pixels, terms, colour, world.triangle_object[tri])
    image.triangle_id.reshape(-1)[pixels] = world.triangle_local[tri]
    image.edge_distance = hits.edge_distance
    points = interpolate(world.positions[world.triangles[tri]], at.bary)
    _set_depth(image, scene, pixels, points)
    return image


def _set_depth(image: ReferenceImage, scene: Scene, pixels: IntArray, points: FloatArray) -> None:
    assert image.depth is not None
    image.depth.reshape(-1)[pixels] = view_depth(scene.camera, points)


def _render_exact(scene: Scene, width: int, height: int, clamp: bool) -> ReferenceImage:
    hits = cast_exact(scene, width, height)
    ids = hits.object_id.reshape(-1)
    pixels = np.flatnonzero(ids >= 0)
    terms = shade_objects(
        scene,
        ids[pixels],
        hits.point.reshape(-1, 3)[pixels],
        hits.normal.reshape(-1, 3)[pixels],
        hits.front_facing.reshape(-1)[pixels],
    )
    # The continuum limit of every shading frequency is per-pixel lighting.
    colour = finish(terms.total(), clamp)
    image = _assemble(scene, width, height, pixels, terms, colour, ids[pixels])
    _set_depth(image, scene, pixels, hits.point.reshape(-1, 3)[pixels])
    return image


@dataclass(frozen=True)
class _Hits:
    """The covered pixels, flattened: the triangle each hit, its barycentrics
    (the perspective-correct interpolation weights) and its facing."""

    triangle: IntArray  # (n,) index into WorldMeshes.triangles
    bary: FloatArray  # (n, 3)
    front_facing: BoolArray  # (n,)


def _shade_phong(
    scene: Scene, world: WorldMeshes, at: _Hits, clamp: bool
) -> tuple[TermImages, FloatArray]:
    """Position and normal interpolated, the normal renormalised, lit per pixel."""
    here = surface_at(scene, world, at.triangle, at.bary)
    terms = shade_objects(scene, here.object_of, here.point, here.normal, at.front_facing)
    return terms, finish(terms.total(), clamp)


def _shade_gouraud(
    scene: Scene, world: WorldMeshes, at: _Hits, clamp: bool
) -> tuple[TermImages, FloatArray]:
    """Lit at every vertex with its vertex normal, clamped there, interpolated."""
    corners = world.triangles[at.triangle]

    def side(front: bool) -> tuple[TermImages, FloatArray]:
        facing = np.full(len(world.positions), front)
        lit = shade_objects(scene, world.vertex_object, world.positions, world.normals, facing)
        colour = finish(lit.total(), clamp)
        terms = _map_terms(lambda t: interpolate(t[corners], at.bary), lit)
        # Convex weights keep clamped colours in [0, 1] up to rounding; clamp
        # again so that rounding never shows as 1 + 2e-16.
        return terms, finish(interpolate(colour[corners], at.bary), clamp)

    return _by_side(scene, side, at.front_facing)


def _shade_flat(
    scene: Scene, world: WorldMeshes, at: _Hits, clamp: bool
) -> tuple[TermImages, FloatArray]:
    """Lit once per triangle, at its last (provoking) vertex, with the triangle's
    face normal (`face`) or that vertex's own normal (`vertex`: GL_FLAT)."""
    provoking = world.positions[world.triangles[:, 2]]
    normals = flat_normals(scene, world.normals, world.triangles, world.face_normals)

    def side(front: bool) -> tuple[TermImages, FloatArray]:
        facing = np.full(len(world.triangles), front)
        lit = shade_objects(scene, world.triangle_object, provoking, normals, facing)
        colour = finish(lit.total(), clamp)
        return _map_terms(lambda t: t[at.triangle], lit), colour[at.triangle]

    return _by_side(scene, side, at.front_facing)


ShadeSide = Callable[[bool], tuple[TermImages, FloatArray]]


def _by_side(
    scene: Scene, side: ShadeSide, front_facing: BoolArray
) -> tuple[TermImages, FloatArray]:
    """Per-vertex lighting for one side, or for both under `two` (OpenGL's
    front and back colours), chosen per pixel by the facing of the triangle."""
    front_terms, front_colour = side(True)
    if scene.shading.sides is not Sides.TWO:
        return front_terms, front_colour
    back_terms, back_colour = side(False)
    pick = front_facing[:, None]
    terms = TermImages.of(
        np.where(pick, f, b) for f, b in zip(_fields(front_terms), _fields(back_terms), strict=True)
    )
    return terms, np.where(pick, front_colour, back_colour)


_FREQUENCIES: dict[Frequency, Callable[..., tuple[TermImages, FloatArray]]] = {
    Frequency.FLAT: _shade_flat,
    Frequency.GOURAUD: _shade_gouraud,
    Frequency.PHONG: _shade_phong,
}


def _assemble(
    scene: Scene,
    width: int,
    height: int,
    pixels: IntArray,
    terms: TermImages,
    colour: FloatArray,
    object_of: IntArray,
) -> ReferenceImage:
    """Scatter the shaded covered pixels into full images over the background."""
    image = _background(scene, width, height)
    image.color.reshape(-1, 3)[pixels] = colour
    for whole, part in zip(_fields(image.terms), _fields(terms), strict=True):
        whole.reshape(-1, 3)[pixels] = part
    image.object_id.reshape(-1)[pixels] = object_of
    return image


def _background(scene: Scene, width: int, height: int) -> ReferenceImage:
    shape = (height, width)
    return ReferenceImage(
        color=np.broadcast_to(np.asarray(scene.background, dtype=np.float64), (*shape, 3)).copy(),
        terms=TermImages.of(np.zeros((*shape, 3)) for _ in range(4)),
        object_id=np.full(shape, -1, dtype=np.int64),
        triangle_id=np.full(shape, -1, dtype=np.int64),
        edge_distance=np.full(shape, np.inf),
        depth=np.full(shape, np.inf),
    )


def _fields(t: TermImages) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    return t.fields()


def _map_terms(f: Callable[[FloatArray], FloatArray], t: TermImages) -> TermImages:
    return TermImages.of(f(x) for x in _fields(t))
