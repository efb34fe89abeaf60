"""The pixel probe: why one pixel of the 3D view has the colour it has.

`probe(scene, width, height, x, y)` casts the ray through pixel (x, y)'s centre
(row 0 at the top, the renderer's image convention) against the scene's own
triangles, the very geometry the renderer draws, and takes the equation of
docs/lighting-model.md apart at the point it hits: every vector, dot product,
angle and factor of every enabled light, and every term's RGB value.

The RGB values come from app.reference's public functions (`shade_terms`,
`view_vectors`, `diffuse`, `specular_*`, `attenuation`, `spot_warn`), so they
are the float64 oracle's numbers, not a third copy of the equation: each
light's terms are `shade_terms` of the scene with that light alone, and the
total is `shade_terms` of the whole scene; the tests hold the parts to the
whole. The vectors and factors shown beside them are recomputed here from the
same public term functions, and the tests hold those to the terms too.

The pixel's colour depends on where the scene is shaded (`shading.frequency`):

- phong: the equation at the pixel's point P with the interpolated normal;
- gouraud: the equation at the triangle's three vertices, each clamped, then
  blended with the pixel's barycentrics (`Probe.vertices`, `Probe.weights`);
- flat: the equation at the triangle's last (provoking) vertex with the face
  normal.

`Probe.at_pixel` is always the equation at P (with the face normal for flat
shading), what the vectors in the 3D view are drawn from; `Probe.reference`
is the pixel's value at the scene's actual frequency, equal to
`reference.render(scene, width, height).color[y, x]`. `Probe.gpu` is for the
caller to fill from the frame it read back (`Probe.read_gpu`).

Pure numpy: no GL, no GUI.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from app import reference
from app.arrays import FloatArray, IntArray
from app.meshes import object_mesh
from app.raycast import view_depth
from app.scene import (
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Sides,
    SpecularModel,
    Terms,
    Vec3,
)
from app.transforms import model_matrix, normal_matrix, projection_matrix, view_matrix

RGB = tuple[float, float, float]
Flags = tuple[bool, bool, bool]

CHANNEL_NAMES = ("R", "G", "B")


# ---------------------------------------------------------------- geometry


@dataclass(frozen=True, eq=False)
class WorldGeometry:
    """Every object's triangles in world space, concatenated, built exactly as
    app.reference builds them (so a probe and a render see the same surface)."""

    positions: FloatArray  # (V, 3)
    normals: FloatArray  # (V, 3) unit, through the normal matrix
    triangles: IntArray  # (T, 3) into positions
    face_normals: FloatArray  # (T, 3) unit, from the winding, through the normal matrix
    triangle_object: IntArray  # (T,) index into scene.objects
    triangle_local: IntArray  # (T,) index within that object's mesh

    @property
    def corners(self) -> FloatArray:
        """(T, 3, 3): corner k of triangle i."""
        return self.positions[self.triangles]


@functools.lru_cache(maxsize=4)
def world_geometry(objects: tuple[SceneObject, ...]) -> WorldGeometry:
    """The objects' meshes in world space. Cached on the (frozen, hashable)
    objects: hovering re-probes every frame while only the lights or the
    camera change, and a fine mesh costs more to transform than to cast."""
    parts = [_object_in_world(obj) for obj in objects]
    counts = [len(p[0]) for p in parts]
    offsets = np.cumsum([0, *counts[:-1]]).astype(np.int64)
    geometry = WorldGeometry(
        positions=np.concatenate([p[0] for p in parts]) if parts else np.zeros((0, 3)),
        normals=np.concatenate([p[1] for p in parts]) if parts else np.zeros((0, 3)),
        triangles=(
            np.concatenate([p[2] + o for p, o in zip(parts, offsets, strict=True)])
            if parts else np.zeros((0, 3), dtype=np.int64)
        ),
        face_normals=np.concatenate([p[3] for p in parts]) if parts else np.zeros((0, 3)),
        triangle_object=(
            np.concatenate([np.full(len(p[2]), i, dtype=np.int64) for i, p in enumerate(parts)])
            if parts else np.zeros(0, dtype=np.int64)
        ),
        triangle_local=(
            np.concatenate([np.arange(len(p[2]), dtype=np.int64) for p in parts])
            if parts else np.zeros(0, dtype=np.int64)
        ),
    )
    # Shared through the cache: nobody may edit it in place.
    for name in ("positions", "normals", "triangles", "face_normals",
                 "triangle_object", "triangle_local"):
        getattr(geometry, name).flags.writeable = False
    return geometry


def _object_in_world(obj: SceneObject) -> tuple[FloatArray, FloatArray, IntArray, FloatArray]:
    mesh = object_mesh(obj)
    model = model_matrix(obj.transform)
    # Row vectors: p_world = M p_obj is p @ M.T; normals go through M⁻ᵀ.
    to_world = normal_matrix(model).T
    return (
        mesh.positions @ model[:3, :3].T + model[:3, 3],
        reference.safe_normalize(mesh.normals @ to_world),
        np.asarray(mesh.triangles, dtype=np.int64),
        reference.safe_normalize(mesh.face_normals() @ to_world),
    )


def normal_segments(scene: Scene, length: float = 0.1) -> FloatArray:
    """(K, 2, 3) world-space line segments showing the normals the lighting
    uses (issue 7's "normals" overlay): each vertex normal from its vertex, or
    for flat shading each face normal from its triangle's centroid."""
    geometry = world_geometry(scene.objects)
    if scene.shading.frequency is Frequency.FLAT:
        start = geometry.corners.mean(axis=1)
        direction = geometry.face_normals
    else:
        start, direction = geometry.positions, geometry.normals
    return np.stack([start, start + length * direction], axis=1)


def pixel_ray(
    camera: Camera, width: int, height: int, x: int, y: int
) -> tuple[FloatArray, FloatArray]:
    """World origin (on the near plane) and unit direction of the ray through
    pixel (x, y)'s centre: app.transforms.pixel_rays for one pixel."""
    inv = np.linalg.inv(projection_matrix(camera, width / height) @ view_matrix(camera))
    nx = (x + 0.5) / width * 2.0 - 1.0
    ny = 1.0 - (y + 0.5) / height * 2.0

    def unproject(z: float) -> FloatArray:
        world: FloatArray = np.array([nx, ny, z, 1.0]) @ inv.T
        return world[:3] / world[3]

    near = unproject(-1.0)
    d = unproject(1.0) - near
    return near, d / np.linalg.norm(d)


@dataclass(frozen=True)
class PixelHit:
    triangle: int  # index into WorldGeometry.triangles
    t: float  # ray parameter (world units from the near-plane origin)
    bary: FloatArray  # (3,) weights of corners a, b, c: perspective-correct
    front_facing: bool  # counter-clockwise as seen along the ray


def cast_pixel(
    geometry: WorldGeometry, camera: Camera, width: int, height: int, x: int, y: int
) -> PixelHit | None:
    """The nearest triangle under pixel (x, y)'s centre, by the same rules as
    app.raycast.cast_triangles: Moller-Trumbore on the closed triangle, kept
    where the hit's view depth lies in [near, far], ties to the lower index."""
    if len(geometry.triangles) == 0:
        return None
    o, d = pixel_ray(camera, width, height, x, y)
    corners = geometry.corners
    a = corners[:, 0]
    e1 = corners[:, 1] - a
    e2 = corners[:, 2] - a
    pvec = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, pvec)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        tvec = o - a
        u = np.einsum("ij,ij->i", tvec, pvec) * inv
        qvec = np.cross(tvec, e1)
        v = (qvec @ d) * inv
        t = np.einsum("ij,ij->i", e2, qvec) * inv
    # Edges count as inside, so neighbouring triangles leave no cracks; a ray
    # parallel to a triangle (det 0) misses it, as a GPU rasterises nothing there.
    hit = (det != 0.0) & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & np.isfinite(t)
    if not hit.any():
        return None
    # View depth is affine on a triangle: interpolate its corners' depths.
    depth = view_depth(camera, corners[hit].reshape(-1, 3)).reshape(-1, 3)
    uh, vh = u[hit], v[hit]
    z = depth[:, 0] + uh * (depth[:, 1] - depth[:, 0]) + vh * (depth[:, 2] - depth[:, 0])
    keep = (z >= camera.near) & (z <= camera.far)
    if not keep.any():
        return None
    candidates = np.flatnonzero(hit)[keep]
    # argmin takes the first of equal t: the lower triangle index, as raycast does.
    best = int(candidates[np.argmin(t[candidates])])
    winding = np.cross(e1[best], e2[best])
    return PixelHit(
        triangle=best,
        t=float(t[best]),
        bary=np.array([1.0 - u[best] - v[best], u[best], v[best]]),
        front_facing=bool(winding @ d < 0.0),
    )


# ---------------------------------------------------------------- one light's vectors


@dataclass(frozen=True, eq=False)
class LightVectors:
    """The vectors and factors of one light at points (..., 3), vectorised so
    that a single probe and a whole term-view image share this code."""

    L: FloatArray  # (..., 3) unit, towards the light
    N: FloatArray  # (..., 3) the normal this light sees, after the side rule
    R: FloatArray  # (..., 3) L mirrored about N
    H: FloatArray  # (..., 3) normalize(L + V), the zero vector where L = -V
    n_dot_l: FloatArray  # (...)
    r_dot_v: FloatArray
    n_dot_h: FloatArray
    distance: FloatArray  # (...) |P_light - P|; nan for a directional light
    attenuation: FloatArray  # 1 / (kc + kl d + kq d²); 1 for a directional light
    spot: FloatArray  # Warn's factor; 1 for point and directional lights
    spot_cos: FloatArray  # cos(gamma) from the spot's axis; nan for other lights


def light_vectors(
    scene: Scene,
    light: Light,
    P: npt.ArrayLike,  # noqa: N803 (the doc's symbols)
    N: npt.ArrayLike,  # noqa: N803
    V: npt.ArrayLike,  # noqa: N803
    front_facing: npt.ArrayLike,
) -> LightVectors:
    """L, N (side-flipped), R, H and the dot products of a directional, point
    or spot `light` at points P with the mesh's unit normals N, as
    docs/lighting-model.md defines them (including its guards: d = 0 takes L
    as the side normal)."""
    p = np.asarray(P, dtype=np.float64)
    n = np.asarray(N, dtype=np.float64)
    v = np.asarray(V, dtype=np.float64)
    front = np.asarray(front_facing, dtype=bool)
    sides = scene.shading.sides
    # `two` flips the normal for every light on a back face; `abs` flips it
    # per light, with that light's L.
    n_side = np.where(front[..., None], n, -n) if sides is Sides.TWO else n
    shape = np.broadcast_shapes(p.shape, n_side.shape, v.shape)
    lead = shape[:-1]
    nan = np.full(lead, np.nan)
    if light.type is LightType.DIRECTIONAL:
        towards = np.broadcast_to(
            reference.safe_normalize(-np.asarray(light.direction, dtype=np.float64)), shape
        )
        distance, att, spot, spot_cos = nan, np.ones(lead), np.ones(lead), nan
    elif light.type in (LightType.POINT, LightType.SPOT):
        to = np.asarray(light.position, dtype=np.float64) - p
        distance = np.broadcast_to(np.sqrt(np.sum(to * to, axis=-1)), lead)
        # On the light itself the direction is undefined: straight above, as the doc says.
        safe_d = np.where(distance > 0.0, distance, 1.0)[..., None]
        towards = np.where((distance > 0.0)[..., None], to / safe_d, n_side)
        att = np.broadcast_to(reference.attenuation(light.attenuation, distance), lead)
        if light.type is LightType.SPOT:
            cos_cutoff = math.cos(math.radians(light.spot_cutoff))
            spot = reference.spot_warn(light.direction, towards, cos_cutoff, light.spot_exponent)
            axis = reference.safe_normalize(light.direction)
            spot_cos = -np.sum(towards * axis, axis=-1)
        else:
            spot, spot_cos = np.ones(lead), nan
    else:
        raise ValueError("an ambient light has no direction: it is part of Ia")
    n_i = np.broadcast_to(n_side, shape)
    if sides is Sides.ABS:
        n_i = np.where((_dot(n_i, towards) < 0.0)[..., None], -n_i, n_i)
    n_dot_l = _dot(n_i, towards)
    r = 2.0 * n_dot_l[..., None] * n_i - towards
    h = reference.safe_normalize(towards + v)
    return LightVectors(
        L=np.broadcast_to(towards, shape).copy(),
        N=np.asarray(n_i, dtype=np.float64).copy(),
        R=r,
        H=np.broadcast_to(h, shape).copy(),
        n_dot_l=n_dot_l,
        r_dot_v=_dot(r, v),
        n_dot_h=_dot(n_i, h),
        distance=np.asarray(distance, dtype=np.float64),
        attenuation=np.asarray(att, dtype=np.float64),
        spot=np.asarray(spot, dtype=np.float64),
        spot_cos=np.asarray(spot_cos, dtype=np.float64),
    )


def angle_deg(cosine: float, *vectors: FloatArray) -> float:
    """The angle (degrees) whose cosine is `cosine`; nan where any of the
    vectors it came from is the zero vector (H when L = -V): no angle exists."""
    if any(float(np.dot(w, w)) == 0.0 for w in vectors):
        return math.nan
    return math.degrees(math.acos(min(1.0, max(-1.0, cosine))))


# ---------------------------------------------------------------- the probe's records


@dataclass(frozen=True)
class LightProbe:
    """One enabled light at one point: its vectors, factors and terms."""

    index: int  # into scene.lights
    type: LightType
    L: Vec3  # unit, towards the light
    N: Vec3  # the normal this light sees (after the side rule)
    R: Vec3  # L mirrored about N
    H: Vec3  # Blinn's half vector
    n_dot_l: float
    r_dot_v: float
    n_dot_h: float
    angle_nl: float  # degrees between N and L
    angle_rv: float  # degrees between R and V
    angle_nh: float  # degrees between N and H (nan where H is the zero vector)
    distance: float | None  # d; None for a directional light
    attenuation: float  # 1 for a directional light
    spot: float  # 1 for point and directional lights
    spot_angle: float | None  # gamma, degrees from the spot's axis; None for other lights
    diffuse_factor: float  # max(N·L, 0)
    specular_base: float  # max(R·V, 0) or max(N·H, 0), by the scene's specular model
    specular_factor: float  # base^n, 0 where N·L <= 0
    la: RGB  # the light's ambient, diffuse, specular colours (times intensity)
    ld: RGB
    ls: RGB
    ambient: RGB  # att · spot · ka ∘ La, 0 if the ambient switch is off
    diffuse: RGB  # att · spot · kd ∘ Ld · max(N·L, 0)
    specular: RGB  # att · spot · ks ∘ Ls · specular_factor

    @property
    def weight(self) -> float:
        """att · spot: the factor on all three of this light's terms."""
        return self.attenuation * self.spot

    @property
    def total(self) -> RGB:
        return _rgb(np.add(np.add(self.ambient, self.diffuse), self.specular))


@dataclass(frozen=True)
class ShadedPoint:
    """The equation evaluated at one point: where, with which vectors, and its
    parts. emission + ambient + diffuse + specular == total (each switched)."""

    point: Vec3  # P, world space
    normal: Vec3  # N as the mesh gives it, before any side flip
    view: Vec3  # V
    front_facing: bool
    ia: RGB  # Ia: global ambient plus the ambient lights
    emission: RGB  # ke, 0 if switched off
    ambient_global: RGB  # ka ∘ Ia, 0 if switched off
    lights: tuple[LightProbe, ...]  # the enabled directional, point and spot lights
    ambient: RGB  # ka ∘ Ia + Σ att·spot·ka ∘ La: reference.TermImages' ambient
    diffuse: RGB
    specular: RGB
    total: RGB  # before clamping
    clamped: RGB  # to [0, 1]
    clipped: Flags  # per channel: the total left [0, 1]
    switches: Terms  # the scene's term switches, which the numbers above obey


@dataclass
class Probe:
    """Everything the probe panel shows about pixel (x, y) of a width x height view."""

    x: int
    y: int
    width: int
    height: int
    object_index: int  # into scene.objects
    triangle: int  # within that object's mesh (reference.ReferenceImage.triangle_id)
    barycentric: Vec3  # the pixel's weights of the triangle's corners
    frequency: Frequency
    specular_model: SpecularModel
    sides: Sides
    local_viewer: bool
    material: Material
    at_pixel: ShadedPoint  # the equation at P (interpolated N; the face normal for flat)
    vertices: tuple[ShadedPoint, ...]  # gouraud: the 3 corners; flat: the provoking one
    weights: tuple[float, ...]  # how `vertices` blend into the pixel (barycentrics; 1)
    reference: RGB  # reference.render(scene, width, height).color[y, x]
    reference_unclamped: RGB  # the same with clamp=False
    gpu: RGB | None = None  # the GPU's value, read back by the caller (read_gpu)

    @property
    def clipped(self) -> Flags:
        """Per channel: did clamping change the pixel? Per pixel for Phong; for
        Gouraud and flat, whether a vertex that contributes was clamped."""
        if self.frequency is Frequency.PHONG:
            return self.at_pixel.clipped
        flags = [False, False, False]
        for vertex, w in zip(self.vertices, self.weights, strict=True):
            if w > 0.0:
                flags = [f or c for f, c in zip(flags, vertex.clipped, strict=True)]
        return (flags[0], flags[1], flags[2])

    @property
    def reference_u8(self) -> tuple[int, int, int]:
        """The reference as the 8-bit frame stores it: round(255 · I)."""
        r, g, b = (int(np.rint(255.0 * min(1.0, max(0.0, c)))) for c in self.reference)
        return (r, g, b)

    @property
    def gpu_difference(self) -> RGB | None:
        """GPU minus reference, per channel; None until `gpu` is filled."""
        if self.gpu is None:
            return None
        return _rgb(np.subtract(self.gpu, self.reference))

    def read_gpu(self, frame: npt.ArrayLike) -> RGB:
        """Fill `gpu` from a read-back frame (height, width, 3 or 4), top row
        first as Renderer.render_image returns it: uint8 is divided by 255,
        floats are taken as they are."""
        image = np.asarray(frame)
        if image.ndim != 3 or image.shape[:2] != (self.height, self.width) or image.shape[2] < 3:
            raise ValueError(
                f"frame of shape {image.shape} is not the probed {self.height}x{self.width} view"
            )
        pixel = image[self.y, self.x, :3]
        value = pixel / 255.0 if image.dtype == np.uint8 else pixel.astype(np.float64)
        self.gpu = _rgb(value)
        return self.gpu

    def equation_text(self, channel: int | None = None, digits: int = 2) -> str:
        """The equation with the numbers put in, in the course notes' form, e.g.
        ``I = 0.20·0.20 + 1.00·0.80·0.71 + 1.00·1.00·0.93^50 = 0.89``.

        One line per channel (R, G, B), or a single line when all three read
        the same (a grey material under white light), or only `channel`. For
        Gouraud and flat shading a last line says how the vertices' colours
        make the pixel's, since the equation at P is then not what is shown."""
        lines = point_equation(self.at_pixel, self.material, self.specular_model,
                               channel=channel, digits=digits)
        if self.frequency is Frequency.FLAT:
            lines += "\nflat: the pixel shows the provoking vertex's colour:\n"
            lines += point_equation(self.vertices[0], self.material, self.specular_model,
                                    channel=channel, digits=digits)
        elif self.frequency is Frequency.GOURAUD:
            lines += "\ngouraud: the pixel blends the vertices' clamped colours:\n"
            lines += self._blend_text(channel, digits)
        return lines

    def vertex_equation_text(self, k: int, channel: int | None = None, digits: int = 2) -> str:
        """The equation at `vertices[k]` (Gouraud's corners, flat's provoking vertex)."""
        return point_equation(self.vertices[k], self.material, self.specular_model,
                              channel=channel, digits=digits)

    def equation_symbols(self) -> str:
        """The equation in symbols, for the line above `equation_text`."""
        spec = "(R·V)^n" if self.specular_model is SpecularModel.PHONG else "(N·H)^n"
        return f"I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·(N·L) + Ls·ks·{spec})"

    def _blend_text(self, channel: int | None, digits: int) -> str:
        def one(c: int) -> str:
            parts = " + ".join(
                f"{w:.{digits}f}·{vertex.clamped[c]:.{digits}f}"
                for w, vertex in zip(self.weights, self.vertices, strict=True)
            )
            return f"I = {parts} = {self.reference[c]:.{digits}f}"

        return _per_channel(one, channel)


# ---------------------------------------------------------------- probing


def probe(scene: Scene, width: int, height: int, x: float, y: float) -> Probe | None:
    """Probe pixel (x, y) of a width x height view of `scene`: row 0 at the top,
    a fractional mouse position taken as the pixel it falls in. None where the
    pixel shows the background or lies outside the view."""
    px, py = math.floor(x), math.floor(y)
    if not (0 <= px < width and 0 <= py < height) or not scene.objects:
        return None
    geometry = world_geometry(scene.objects)
    hit = cast_pixel(geometry, scene.camera, width, height, px, py)
    if hit is None:
        return None
    tri = hit.triangle
    obj_index = int(geometry.triangle_object[tri])
    material = scene.objects[obj_index].material
    corners = geometry.triangles[tri]
    bary = hit.bary
    front = hit.front_facing
    point = _interpolate(geometry.positions[corners], bary)
    frequency = scene.shading.frequency

    vertices: tuple[ShadedPoint, ...]
    weights: tuple[float, ...]
    if frequency is Frequency.FLAT:
        face = geometry.face_normals[tri]
        at_pixel = shade_point(scene, material, point, face, front)
        # OpenGL's provoking vertex is the triangle's last.
        vertices = (shade_point(scene, material, geometry.positions[corners[2]], face, front),)
        weights = (1.0,)
        unclamped = np.asarray(vertices[0].total)
        value = np.asarray(vertices[0].clamped)
    else:
        normal = reference.safe_normalize(_interpolate(geometry.normals[corners], bary))
        at_pixel = shade_point(scene, material, point, normal, front)
        if frequency is Frequency.GOURAUD:
            # Under `two` the reference lights the vertices for the side the
            # pixel's triangle shows (OpenGL's front or back colour).
            vertices = tuple(
                shade_point(scene, material, geometry.positions[c], geometry.normals[c], front)
                for c in corners
            )
            weights = (float(bary[0]), float(bary[1]), float(bary[2]))
            # Clamped per vertex, then blended; convex weights can round to
            # 1 + 2e-16, so clamp again as the reference does.
            unclamped = _blend(bary, [v.total for v in vertices])
            value = np.clip(_blend(bary, [v.clamped for v in vertices]), 0.0, 1.0)
        else:
            vertices, weights = (), ()
            unclamped = np.asarray(at_pixel.total)
            value = np.asarray(at_pixel.clamped)

    shading = scene.shading
    return Probe(
        x=px,
        y=py,
        width=width,
        height=height,
        object_index=obj_index,
        triangle=int(geometry.triangle_local[tri]),
        barycentric=_rgb(bary),
        frequency=frequency,
        specular_model=shading.specular,
        sides=shading.sides,
        local_viewer=shading.local_viewer,
        material=material,
        at_pixel=at_pixel,
        vertices=vertices,
        weights=weights,
        reference=_rgb(value),
        reference_unclamped=_rgb(unclamped),
    )


def shade_point(
    scene: Scene,
    material: Material,
    point: npt.ArrayLike,
    normal: npt.ArrayLike,
    front_facing: bool,
) -> ShadedPoint:
    """The equation at one point with the mesh's unit normal there, taken apart."""
    p = np.asarray(point, dtype=np.float64)
    n = np.asarray(normal, dtype=np.float64)
    v = reference.view_vectors(scene, p)
    whole = reference.shade_terms(scene, material, p, n, v, front_facing)
    switch = scene.shading.terms
    ia = np.asarray(scene.ambient_intensity(), dtype=np.float64)
    ambient_global = reference.ambient(material.ka, ia) if switch.ambient else np.zeros(3)
    lights = tuple(
        _probe_light(scene, material, index, light, p, n, v, front_facing)
        for index, light in enumerate(scene.lights)
        if light.enabled and light.type is not LightType.AMBIENT
    )
    total = whole.total()
    return ShadedPoint(
        point=_rgb(p),
        normal=_rgb(n),
        view=_rgb(v),
        front_facing=bool(front_facing),
        ia=_rgb(ia),
        emission=_rgb(whole.emission),
        ambient_global=_rgb(ambient_global),
        lights=lights,
        ambient=_rgb(whole.ambient),
        diffuse=_rgb(whole.diffuse),
        specular=_rgb(whole.specular),
        total=_rgb(total),
        clamped=_rgb(np.clip(total, 0.0, 1.0)),
        clipped=_flags((total > 1.0) | (total < 0.0)),
        switches=switch,
    )


def _probe_light(
    scene: Scene,
    material: Material,
    index: int,
    light: Light,
    p: FloatArray,
    n: FloatArray,
    v: FloatArray,
    front: bool,
) -> LightProbe:
    vec = light_vectors(scene, light, p, n, v, front)
    # This light's terms are the reference's own: the scene with this light
    # alone and no global ambient leaves exactly att·spot·(ka La, kd Ld.., ks Ls..).
    alone = dataclasses.replace(
        scene,
        lights=(light,),
        shading=dataclasses.replace(scene.shading, global_ambient=(0.0, 0.0, 0.0)),
    )
    terms = reference.shade_terms(alone, material, p, n, v, front)
    specular = (
        reference.specular_blinn if scene.shading.specular is SpecularModel.BLINN
        else reference.specular_phong
    )
    base = vec.n_dot_h if scene.shading.specular is SpecularModel.BLINN else vec.r_dot_v
    distance = float(vec.distance)
    spot_cos = float(vec.spot_cos)
    return LightProbe(
        index=index,
        type=light.type,
        L=_rgb(vec.L),
        N=_rgb(vec.N),
        R=_rgb(vec.R),
        H=_rgb(vec.H),
        n_dot_l=float(vec.n_dot_l),
        r_dot_v=float(vec.r_dot_v),
        n_dot_h=float(vec.n_dot_h),
        angle_nl=angle_deg(float(vec.n_dot_l), vec.N, vec.L),
        angle_rv=angle_deg(float(vec.r_dot_v), vec.R, v),
        angle_nh=angle_deg(float(vec.n_dot_h), vec.N, vec.H),
        distance=None if math.isnan(distance) else distance,
        attenuation=float(vec.attenuation),
        spot=float(vec.spot),
        spot_angle=None if math.isnan(spot_cos) else angle_deg(spot_cos),
        diffuse_factor=float(reference.diffuse(vec.N, vec.L)),
        specular_base=max(float(base), 0.0),
        specular_factor=float(specular(vec.N, vec.L, v, material.shininess)),
        la=light.ambient_rgb(),
        ld=light.diffuse_rgb(),
        ls=light.specular_rgb(),
        ambient=_rgb(terms.ambient),
        diffuse=_rgb(terms.diffuse),
        specular=_rgb(terms.specular),
    )


# ---------------------------------------------------------------- the equation as text


def point_equation(
    point: ShadedPoint,
    material: Material,
    model: SpecularModel,
    *,
    channel: int | None = None,
    digits: int = 2,
) -> str:
    """`point`'s equation with its numbers, one line per channel (or one line
    when the channels read alike, or only `channel`).

    Readability rules: a term that is switched off is left out (and named at
    the end); emission and a light's ambient part appear only when non-zero;
    att·spot is written in front of a light's bracket only when it is not 1;
    the bracket is dropped for a lone light with att·spot = 1. Diffuse shows
    max(N·L, 0); specular shows max(R·V, 0)^n (or N·H), its base with one more
    digit per decade of n, and 0 where N·L <= 0."""
    terms = point.switches
    # A base near 1 raised to a large n: 0.9985^50 = 0.93, but "1.00^50" would
    # read as 1. One more digit per decade of n keeps the power legible.
    decades = math.ceil(math.log10(material.shininess)) if material.shininess > 1.0 else 0
    base_digits = digits + decades

    def one(c: int) -> str:
        f = f".{digits}f"
        parts: list[str] = []
        if terms.emission and material.emission[c] != 0.0:
            parts.append(f"{material.emission[c]:{f}}")
        if terms.ambient:
            parts.append(f"{point.ia[c]:{f}}·{material.ka[c]:{f}}")
        lone = len(point.lights) == 1
        for light in point.lights:
            inner: list[str] = []
            if terms.ambient and light.la[c] != 0.0:
                inner.append(f"{light.la[c]:{f}}·{material.ka[c]:{f}}")
            if terms.diffuse:
                inner.append(f"{light.ld[c]:{f}}·{material.kd[c]:{f}}·{light.diffuse_factor:{f}}")
            if terms.specular:
                if light.n_dot_l > 0.0:
                    power = f"{light.specular_base:.{base_digits}f}^{material.shininess:g}"
                else:
                    power = "0"  # behind the surface as this light sees it: no highlight
                inner.append(f"{light.ls[c]:{f}}·{material.ks[c]:{f}}·{power}")
            if not inner:
                continue
            body = " + ".join(inner)
            if light.weight != 1.0:
                parts.append(f"{light.weight:{f}}·({body})")
            elif lone:
                parts.append(body)
            else:
                parts.append(f"({body})")
        total = point.total[c]
        text = f"I = {' + '.join(parts) or '0'} = {total:{f}}"
        if total > 1.0 or total < 0.0:
            text += f" → {point.clamped[c]:{f}} (clipped)"
        return text

    text = _per_channel(one, channel)
    off = [name for name in ("emission", "ambient", "diffuse", "specular")
           if not getattr(terms, name)]
    return f"{text}\n({', '.join(off)} switched off)" if off else text


def _per_channel(one: Callable[[int], str], channel: int | None) -> str:
    if channel is not None:
        return f"{CHANNEL_NAMES[channel]}: {one(channel)}"
    lines = [one(c) for c in range(3)]
    if lines[0] == lines[1] == lines[2]:
        return lines[0]
    return "\n".join(f"{name}: {line}" for name, line in zip(CHANNEL_NAMES, lines, strict=True))


# ---------------------------------------------------------------- helpers


def _interpolate(values: FloatArray, bary: FloatArray) -> FloatArray:
    """Σₖ bary[k] · values[k], in the reference's einsum form (same rounding)."""
    out: FloatArray = np.einsum("nk,nkc->nc", bary[None], values[None])[0]
    return out


def _blend(bary: FloatArray, colours: list[RGB]) -> FloatArray:
    return _interpolate(np.asarray(colours, dtype=np.float64), bary)


def _dot(a: npt.ArrayLike, b: npt.ArrayLike) -> FloatArray:
    return np.sum(np.asarray(a, dtype=np.float64) * np.asarray(b, dtype=np.float64), axis=-1)


def _rgb(v: npt.ArrayLike) -> RGB:
    a = np.asarray(v, dtype=np.float64).reshape(3)
    return (float(a[0]), float(a[1]), float(a[2]))


def _flags(v: npt.ArrayLike) -> Flags:
    a = np.asarray(v, dtype=bool).reshape(3)
    return (bool(a[0]), bool(a[1]), bool(a[2]))
