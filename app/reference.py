"""The lighting model in float64 numpy: the oracle the GPU renders are held to.

docs/lighting-model.md is the equation; this module is it term by term, with
the names shaders/lighting.glsl uses, vectorised over leading axes (arrays
(..., 3)). `shade_terms` evaluates the whole sum at any number of points (one
included, for the pixel probe); `render` ray-casts a scene (app.raycast) and
shades it at the frequency the scene asks for, as OpenGL would.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import numpy.typing as npt

from app.arrays import BoolArray, FloatArray, IntArray
from app.meshes import MeshData, object_mesh
from app.raycast import cast_exact, cast_triangles, view_depth
from app.scene import (
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Sides,
    SpecularModel,
)
from app.transforms import model_matrix, normal_matrix, view_direction
from app.transmission import drawing_order, is_transmissive

ArrayLike = npt.ArrayLike

Geometry = Literal["same", "exact"]


# ---------------------------------------------------------------- the terms


def safe_normalize(v: ArrayLike) -> FloatArray:
    """v / |v|, and the zero vector for a zero-length v, so no NaN enters the sum."""
    v = np.asarray(v, dtype=np.float64)
    length = np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return np.where(length > 0.0, v / np.where(length > 0.0, length, 1.0), 0.0)


def pow_guarded(x: ArrayLike, n: ArrayLike) -> FloatArray:
    """x^n with OpenGL's x^0 = 1 (0^0 included) and 0^n = 0 for n > 0; x <= 0
    never reaches np.power, which is undefined there for fractional n; x is a
    cosine, capped at 1."""
    x = np.asarray(x, dtype=np.float64)
    n = np.asarray(n, dtype=np.float64)
    positive = x > 0.0
    # Every x here is a cosine: rounding may put it just above 1, which x^n
    # would blow up with n. Capped as the GLSL caps it.
    with np.errstate(over="ignore", under="ignore"):
        powered = np.power(np.where(positive, np.minimum(x, 1.0), 1.0), n)
    return np.where(n == 0.0, 1.0, np.where(positive, powered, 0.0))


def ambient(ka: ArrayLike, ia: ArrayLike) -> FloatArray:
    """ka ∘ Ia: light that has bounced around the room, the same everywhere."""
    return np.asarray(ka, dtype=np.float64) * np.asarray(ia, dtype=np.float64)


def diffuse(n: ArrayLike, l: ArrayLike) -> FloatArray:  # noqa: E741 (the doc's L)
    """Lambert's max(N·L, 0); one-sided."""
    return np.maximum(_dot(n, l), 0.0)


def specular_phong(n: ArrayLike, l: ArrayLike, v: ArrayLike, shininess: ArrayLike) -> FloatArray:  # noqa: E741
    """The course notes' max(R·V, 0)^n, R = 2(N·L)N - L; 0 where N·L <= 0."""
    n = np.asarray(n, dtype=np.float64)
    l = np.asarray(l, dtype=np.float64)  # noqa: E741
    n_dot_l = _dot(n, l)
    r = 2.0 * n_dot_l[..., None] * n - l
    lit = pow_guarded(np.maximum(_dot(r, v), 0.0), shininess)
    return np.where(n_dot_l > 0.0, lit, 0.0)


def specular_blinn(n: ArrayLike, l: ArrayLike, v: ArrayLike, shininess: ArrayLike) -> FloatArray:  # noqa: E741
    """OpenGL's max(N·H, 0)^n, H = normalize(L + V); 0 where N·L <= 0."""
    l = np.asarray(l, dtype=np.float64)  # noqa: E741
    h = safe_normalize(l + np.asarray(v, dtype=np.float64))
    lit = pow_guarded(np.maximum(_dot(n, h), 0.0), shininess)
    return np.where(_dot(n, l) > 0.0, lit, 0.0)


# attenuation's denominator is floored here (both codes): with kc = 0 and d = 0
# it is 0, and 1/0 = inf times a zero colour channel is NaN. The factor stays
# <= 1e24, so 8 lights of 1e12 (colour 1e6 x intensity 1e6) stay finite in float32.
ATTENUATION_MIN_DENOMINATOR = 1e-24


def attenuation(k: ArrayLike, d: ArrayLike) -> FloatArray:
    """1 / (kc + kl d + kq d²) of a point or spot light, k = (kc, kl, kq); the
    denominator floored at ATTENUATION_MIN_DENOMINATOR."""
    kc, kl, kq = np.asarray(k, dtype=np.float64)
    d = np.asarray(d, dtype=np.float64)
    return 1.0 / np.maximum(kc + d * (kl + d * kq), ATTENUATION_MIN_DENOMINATOR)


def spot_warn(axis: ArrayLike, l: ArrayLike, cos_cutoff: float, p: float) -> FloatArray:  # noqa: E741
    """Warn's max(c, 0)^p inside the cone c >= cos(cutoff), 0 outside, where
    c = (-L)·normalize(axis) is the cosine from the axis to the ray light -> P.
    A cutoff of 0 is a cone of no width and lights nothing: float32 rounds c
    to 1 near the axis, which would light a spurious dot. The test is on the
    cosine the GPU receives, a float32, which is 1 for every cutoff below
    0.014 degrees: those light nothing in both codes."""
    c = -_dot(l, safe_normalize(axis))
    inside = (c >= cos_cutoff) & (np.float32(cos_cutoff) < np.float32(1.0))
    return np.where(inside, pow_guarded(np.maximum(c, 0.0), p), 0.0)


# ---------------------------------------------------------------- the sum


@dataclass(frozen=True)
class TermImages:
    """The equation's four terms, each (..., 3); the per-light ambient
    ka ∘ Laᵢ is part of `ambient`, as the term switch treats it."""

    emission: FloatArray
    ambient: FloatArray
    diffuse: FloatArray
    specular: FloatArray

    def total(self) -> FloatArray:
        return self.emission + self.ambient + self.diffuse + self.specular


def view_vectors(scene: Scene, points: ArrayLike) -> FloatArray:
    """V at each point (..., 3): towards the eye for a local viewer, else the
    one direction for the whole frame."""
    p = np.asarray(points, dtype=np.float64)
    cam = scene.camera
    if scene.shading.local_viewer:
        return safe_normalize(np.asarray(cam.eye, dtype=np.float64) - p)
    return np.broadcast_to(view_direction(cam), p.shape).copy()


def shade_terms(
    scene: Scene,
    material: Material,
    P: ArrayLike,  # noqa: N803 (the doc's symbols)
    N: ArrayLike,  # noqa: N803
    V: ArrayLike,  # noqa: N803
    front_facing: ArrayLike,
) -> TermImages:
    """The equation at points P with unit normals N (as the mesh gives them,
    before any side flip), view vectors V and facing, all broadcast together.
    A single point (arrays (3,), a bool) gives terms of shape (3,)."""
    p, n, v, front = _broadcast(P, N, V, front_facing)
    shading = scene.shading
    switch = shading.terms
    # `two` flips the normal for every light on a back face; `abs` flips it
    # per light below, so the side a light sees is decided with that light's L.
    n_side = np.where(front[..., None], n, -n) if shading.sides is Sides.TWO else n
    amb, dif, spec = np.zeros(p.shape), np.zeros(p.shape), np.zeros(p.shape)
    for light in scene.active_lights():
        if light.type is LightType.AMBIENT:
            continue  # only through Ia (scene.ambient_intensity)
        la, ld, ls = _light_terms(light, material, shading.sides, shading.specular, p, n_side, v)
        amb += la
        dif += ld
        spec += ls
    emission = np.broadcast_to(np.asarray(material.emission, dtype=np.float64), p.shape)
    return TermImages(
        emission=_switched(switch.emission, emission.copy()),
        ambient=_switched(switch.ambient, ambient(material.ka, scene.ambient_intensity()) + amb),
        diffuse=_switched(switch.diffuse, dif),
        specular=_switched(switch.specular, spec),
    )


def _switched(on: bool, term: FloatArray) -> FloatArray:
    """[term] of the equation: the term, or zeros of its shape when switched off."""
    return term if on else np.zeros(term.shape)


def _light_terms(
    light: Light,
    material: Material,
    sides: Sides,
    model: SpecularModel,
    p: FloatArray,
    n_side: FloatArray,
    v: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """att · spot · (ka ∘ La, kd ∘ Ld · diffuse, ks ∘ Ls · specular) of one light."""
    to_light, weight = _towards_light(light, p, n_side)
    n_i = n_side
    if sides is Sides.ABS:
        n_i = np.where((_dot(n_side, to_light) < 0.0)[..., None], -n_side, n_side)
    specular = specular_blinn if model is SpecularModel.BLINN else specular_phong
    w = weight[..., None]
    ka, kd, ks = (np.asarray(c, dtype=np.float64) for c in (material.ka, material.kd, material.ks))
    la = w * ka * np.asarray(light.ambient_rgb())
    ld = w * kd * np.asarray(light.diffuse_rgb()) * diffuse(n_i, to_light)[..., None]
    highlight = specular(n_i, to_light, v, material.shininess)
    ls = w * ks * np.asarray(light.specular_rgb()) * highlight[..., None]
    return la, ld, ls


def _towards_light(
    light: Light, p: FloatArray, n_side: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """L (..., 3) and the light's att · spot (...)."""
    if light.type is LightType.DIRECTIONAL:
        towards = safe_normalize(-np.asarray(light.direction, dtype=np.float64))
        return np.broadcast_to(towards, p.shape), np.ones(p.shape[:-1])
    to = np.asarray(light.position, dtype=np.float64) - p
    d = np.sqrt(np.sum(to * to, axis=-1))
    # On the light itself the direction is undefined: take it as straight above.
    towards = np.where((d > 0.0)[..., None], to / np.where(d > 0.0, d, 1.0)[..., None], n_side)
    weight = attenuation(light.attenuation, d)
    if light.type is LightType.SPOT:
        cos_cutoff = math.cos(math.radians(light.spot_cutoff))
        weight = weight * spot_warn(light.direction, towards, cos_cutoff, light.spot_exponent)
    return towards, weight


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
    """app.transmission's order: the opaque objects, then each transmissive one's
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


@dataclass(frozen=True)
class _WorldMeshes:
    """Every object's mesh in world space, concatenated; triangles index the
    concatenated vertices."""

    positions: FloatArray  # (V, 3)
    normals: FloatArray  # (V, 3) unit, through the normal matrix
    vertex_object: IntArray  # (V,)
    triangles: IntArray  # (T, 3)
    face_normals: FloatArray  # (T, 3) unit, through the normal matrix
    triangle_object: IntArray  # (T,)
    triangle_local: IntArray  # (T,) index within its object's mesh


def _world_meshes(scene: Scene, mesh: MeshData | None = None) -> _WorldMeshes:
    """All objects' meshes in world space (the scene has at least one object)."""
    parts = [_object_in_world(i, obj, mesh) for i, obj in enumerate(scene.objects)]
    offsets = np.cumsum([0] + [len(m.positions) for m in parts[:-1]])

    def join(name: str) -> np.ndarray:
        return np.concatenate([getattr(m, name) for m in parts])

    return _WorldMeshes(
        positions=join("positions"),
        normals=join("normals"),
        vertex_object=join("vertex_object"),
        triangles=np.concatenate([m.triangles + o for m, o in zip(parts, offsets, strict=True)]),
        face_normals=join("face_normals"),
        triangle_object=join("triangle_object"),
        triangle_local=join("triangle_local"),
    )


def _object_in_world(index: int, obj: SceneObject, given: MeshData | None) -> _WorldMeshes:
    # object_mesh caches: a fine sphere or the teapot costs more than casting it.
    mesh = given if given is not None else object_mesh(obj)
    model = model_matrix(obj.transform)
    # Row vectors: p_world = M p_obj becomes p @ M.T; normals go through M⁻ᵀ.
    to_world = normal_matrix(model).T
    n_vertices, n_triangles = len(mesh.positions), len(mesh.triangles)
    # A degenerate triangle's face normal is 0/0: NaN, which safe_normalize
    # turns into the zero vector (and no ray hits it anyway); say nothing.
    with np.errstate(invalid="ignore", divide="ignore"):
        faces = mesh.face_normals()
    return _WorldMeshes(
        positions=mesh.positions @ model[:3, :3].T + model[:3, 3],
        normals=safe_normalize(mesh.normals @ to_world),
        vertex_object=np.full(n_vertices, index, dtype=np.int64),
        triangles=np.asarray(mesh.triangles, dtype=np.int64),
        face_normals=safe_normalize(faces @ to_world),
        triangle_object=np.full(n_triangles, index, dtype=np.int64),
        triangle_local=np.arange(n_triangles, dtype=np.int64),
    )


def _render_meshes(
    scene: Scene, width: int, height: int, clamp: bool, mesh: MeshData | None
) -> ReferenceImage:
    if not scene.objects:
        return _background(scene, width, height)
    world = _world_meshes(scene, mesh)
    hits = cast_triangles(world.positions[world.triangles], scene.camera, width, height)
    tri_image = hits.triangle.reshape(-1)
    pixels = np.flatnonzero(tri_image >= 0)
    tri = tri_image[pixels]
    at = _Hits(tri, hits.bary.reshape(-1, 3)[pixels], hits.front_facing.reshape(-1)[pixels])
    shade = _FREQUENCIES[scene.shading.frequency]
    terms, colour = shade(scene, world, at, clamp)
    image = _assemble(scene, width, height, pixels, terms, colour, world.triangle_object[tri])
    image.triangle_id.reshape(-1)[pixels] = world.triangle_local[tri]
    image.edge_distance = hits.edge_distance
    corners = world.positions[world.triangles[tri]]
    points = np.einsum("nk,nkc->nc", at.bary, corners)
    _set_depth(image, scene, pixels, points)
    return image


def _set_depth(image: ReferenceImage, scene: Scene, pixels: IntArray, points: FloatArray) -> None:
    assert image.depth is not None
    image.depth.reshape(-1)[pixels] = view_depth(scene.camera, points)


def _render_exact(scene: Scene, width: int, height: int, clamp: bool) -> ReferenceImage:
    hits = cast_exact(scene, width, height)
    ids = hits.object_id.reshape(-1)
    pixels = np.flatnonzero(ids >= 0)
    terms = _shade_objects(
        scene,
        ids[pixels],
        hits.point.reshape(-1, 3)[pixels],
        hits.normal.reshape(-1, 3)[pixels],
        hits.front_facing.reshape(-1)[pixels],
    )
    # The continuum limit of every shading frequency is per-pixel lighting.
    colour = _finish(terms.total(), clamp)
    image = _assemble(scene, width, height, pixels, terms, colour, ids[pixels])
    _set_depth(image, scene, pixels, hits.point.reshape(-1, 3)[pixels])
    return image


@dataclass(frozen=True)
class _Hits:
    """The covered pixels, flattened: the triangle each hit, its barycentrics
    (the perspective-correct interpolation weights) and its facing."""

    triangle: IntArray  # (n,) index into _WorldMeshes.triangles
    bary: FloatArray  # (n, 3)
    front_facing: BoolArray  # (n,)


def _shade_phong(
    scene: Scene, world: _WorldMeshes, at: _Hits, clamp: bool
) -> tuple[TermImages, FloatArray]:
    """Position and normal interpolated, the normal renormalised, lit per pixel."""
    corners = world.triangles[at.triangle]
    p = _interpolate(world.positions[corners], at.bary)
    n = safe_normalize(_interpolate(world.normals[corners], at.bary))
    terms = _shade_objects(scene, world.triangle_object[at.triangle], p, n, at.front_facing)
    return terms, _finish(terms.total(), clamp)


def _shade_gouraud(
    scene: Scene, world: _WorldMeshes, at: _Hits, clamp: bool
) -> tuple[TermImages, FloatArray]:
    """Lit at every vertex with its vertex normal, clamped there, interpolated."""
    corners = world.triangles[at.triangle]

    def side(front: bool) -> tuple[TermImages, FloatArray]:
        facing = np.full(len(world.positions), front)
        lit = _shade_objects(scene, world.vertex_object, world.positions, world.normals, facing)
        colour = _finish(lit.total(), clamp)
        terms = _map_terms(lambda t: _interpolate(t[corners], at.bary), lit)
        # Convex weights keep clamped colours in [0, 1] up to rounding; clamp
        # again so that rounding never shows as 1 + 2e-16.
        return terms, _finish(_interpolate(colour[corners], at.bary), clamp)

    return _by_side(scene, side, at.front_facing)


def _shade_flat(
    scene: Scene, world: _WorldMeshes, at: _Hits, clamp: bool
) -> tuple[TermImages, FloatArray]:
    """Lit once per triangle, at its last (provoking) vertex with its face normal."""
    provoking = world.positions[world.triangles[:, 2]]

    def side(front: bool) -> tuple[TermImages, FloatArray]:
        facing = np.full(len(world.triangles), front)
        lit = _shade_objects(scene, world.triangle_object, provoking, world.face_normals, facing)
        colour = _finish(lit.total(), clamp)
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
    terms = TermImages(
        *(
            np.where(pick, f, b)
            for f, b in zip(_fields(front_terms), _fields(back_terms), strict=True)
        )
    )
    return terms, np.where(pick, front_colour, back_colour)


_FREQUENCIES: dict[Frequency, Callable[..., tuple[TermImages, FloatArray]]] = {
    Frequency.FLAT: _shade_flat,
    Frequency.GOURAUD: _shade_gouraud,
    Frequency.PHONG: _shade_phong,
}


def _shade_objects(
    scene: Scene, object_of: IntArray, p: FloatArray, n: FloatArray, front: BoolArray
) -> TermImages:
    """shade_terms at points (k, 3), each with the material of its object."""
    out = [np.zeros(p.shape) for _ in range(4)]
    for index in np.unique(object_of):
        mine = object_of == index
        material = scene.objects[int(index)].material
        here = p[mine]
        lit = shade_terms(scene, material, here, n[mine], view_vectors(scene, here), front[mine])
        for whole, part in zip(out, _fields(lit), strict=True):
            whole[mine] = part
    return TermImages(*out)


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
        terms=TermImages(*(np.zeros((*shape, 3)) for _ in range(4))),
        object_id=np.full(shape, -1, dtype=np.int64),
        triangle_id=np.full(shape, -1, dtype=np.int64),
        edge_distance=np.full(shape, np.inf),
        depth=np.full(shape, np.inf),
    )


def _finish(colour: FloatArray, clamp: bool) -> FloatArray:
    """Clamped to [0, 1] where the equation is evaluated, as OpenGL does."""
    return np.clip(colour, 0.0, 1.0) if clamp else colour


def _interpolate(values: FloatArray, bary: FloatArray) -> FloatArray:
    """Σₖ bary[:, k] · values[:, k]: values (n, 3 corners, 3), bary (n, 3)."""
    return np.einsum("nk,nkc->nc", bary, values)


def _fields(t: TermImages) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    return t.emission, t.ambient, t.diffuse, t.specular


def _map_terms(f: Callable[[FloatArray], FloatArray], t: TermImages) -> TermImages:
    return TermImages(*(f(x) for x in _fields(t)))


def _broadcast(
    P: ArrayLike, N: ArrayLike, V: ArrayLike, front_facing: ArrayLike  # noqa: N803
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    p, n, v = (np.asarray(a, dtype=np.float64) for a in (P, N, V))
    front = np.asarray(front_facing, dtype=bool)
    lead = np.broadcast_shapes(p.shape[:-1], n.shape[:-1], v.shape[:-1], front.shape)
    return (
        np.broadcast_to(p, (*lead, 3)),
        np.broadcast_to(n, (*lead, 3)),
        np.broadcast_to(v, (*lead, 3)),
        np.broadcast_to(front, lead),
    )


def _dot(a: ArrayLike, b: ArrayLike) -> FloatArray:
    return np.sum(np.asarray(a, dtype=np.float64) * np.asarray(b, dtype=np.float64), axis=-1)
