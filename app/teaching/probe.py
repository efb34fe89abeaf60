"""The pixel probe: why one pixel of the 3D view has the colour it has.

`probe(scene, width, height, x, y)` casts the ray through pixel (x, y)'s centre
(row 0 at the top, the renderer's image convention) against the scene's own
triangles, the very geometry the renderer draws, and takes the equation of
docs/lighting-model.md apart at the point it hits: every vector, dot product,
angle and factor of every enabled light, and every term's RGB value.

The probe runs the reference's own steps on the reference's own arrays:
app.reference.world_meshes for the triangles, app.reference.raycast.cast_pixel (cast_triangles'
pair test for one ray), app.reference.surface for P and N, and app.reference.shading.shade with
per_light=True, whose per-light terms and app.reference.light_geometry vectors are the
very ones the render sums. So the probe shows the reference's numbers by
construction; the tests hold it to reference.render anyway.

The pixel's colour depends on where the scene is shaded (`shading.frequency`):

- phong: the equation at the pixel's point P with the interpolated normal;
- gouraud: the equation at the triangle's three vertices, each clamped, then
  blended with the pixel's barycentrics (`Probe.vertices`, `Probe.weights`);
- flat: the equation at the triangle's last (provoking) vertex with the face
  normal (`shading.flat_normal = "face"`) or that vertex's own normal
  (`"vertex"`, OpenGL's GL_FLAT).

`Probe.at_pixel` is always the equation at P (with flat shading's normal for
flat), what the vectors in the 3D view are drawn from; `Probe.reference`
is the pixel's value at the scene's actual frequency, equal to
`reference.render(scene, width, height).color[y, x]`. `Probe.gpu` is for the
caller to fill from the frame it read back (`Probe.read_gpu`).

`probe_surface` takes the same record at a given point of a triangle rather
than where a pixel's centre sees: the lab's probe holds a surface point
(app.teaching.surface_point) and follows it through the camera's moves, so
its P, N and terms are that point's, and `reference` is the value there (the
pixel's own centre lies within half a pixel of it).

Pure numpy: no GL, no GUI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from app.arrays import RGB, Flags, FloatArray
from app.model.scene import (
    FlatNormal,
    Frequency,
    LightType,
    Material,
    Scene,
    Sides,
    SpecularModel,
    Terms,
    Vec3,
)
from app.reference.raycast import cast_pixel
from app.reference.shading import LightTerms, ambient, shade
from app.reference.surface import interpolate, surface_at
from app.reference.terms import diffuse, specular, view_vector
from app.reference.world_meshes import world_meshes

CHANNEL_NAMES = ("R", "G", "B")

def normal_segments(scene: Scene, length: float = 0.1) -> FloatArray:
    """(K, 2, 3) world-space line segments showing the normals the lighting
    uses (issue 7's "normals" overlay): each vertex normal from its vertex, or
    for flat shading each face normal from its triangle's centroid."""
    geometry = world_meshes(scene.objects)
    if scene.shading.frequency is Frequency.FLAT and scene.shading.flat_normal is FlatNormal.FACE:
        start = geometry.corners.mean(axis=1)
        direction = geometry.face_normals
    else:
        start, direction = geometry.positions, geometry.normals
    return np.stack([start, start + length * direction], axis=1)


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
    reference: RGB  # at P: reference.render(scene, width, height).color[y, x] for `probe`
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


# ---------------------------------------------------------------- probing


def probe(scene: Scene, width: int, height: int, x: float, y: float) -> Probe | None:
    """Probe pixel (x, y) of a width x height view of `scene`: row 0 at the top,
    a fractional mouse position taken as the pixel it falls in. None where the
    pixel shows the background or lies outside the view."""
    px, py = math.floor(x), math.floor(y)
    if not (0 <= px < width and 0 <= py < height) or not scene.objects:
        return None
    geometry = world_meshes(scene.objects)
    hit = cast_pixel(geometry.corners, scene.camera, width, height, px, py)
    if hit is None:
        return None
    return probe_surface(scene, width, height, (px, py), hit.triangle, hit.bary,
                         hit.front_facing)


def probe_surface(scene: Scene, width: int, height: int, pixel: tuple[int, int], tri: int,
                  bary: FloatArray, front: bool) -> Probe:
    """The probe at a point of a surface: world_meshes' triangle `tri` at
    barycentrics `bary`, seen from its front or its back, shown in `pixel` of a
    width x height view (app.teaching.surface_point's held point; `probe` for
    the point a pixel's centre sees)."""
    geometry = world_meshes(scene.objects)
    px, py = pixel
    obj_index = int(geometry.triangle_object[tri])
    material = scene.objects[obj_index].material
    corners = geometry.triangles[tri]
    # The reference's hit -> surface step, for this one hit.
    here = surface_at(scene, geometry, np.array([tri]), bary[None])
    point, normal = here.point[0], here.normal[0]
    frequency = scene.shading.frequency
    at_pixel = shade_point(scene, material, point, normal, front)

    vertices: tuple[ShadedPoint, ...]
    weights: tuple[float, ...]
    if frequency is Frequency.FLAT:
        # OpenGL's provoking vertex is the triangle's last; `normal` is flat's.
        vertices = (shade_point(scene, material, geometry.positions[corners[2]], normal, front),)
        weights = (1.0,)
        unclamped = np.asarray(vertices[0].total)
        value = np.asarray(vertices[0].clamped)
    elif frequency is Frequency.GOURAUD:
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
    v = view_vector(scene, p)
    shaded = shade(scene, material, p, n, v, front_facing, per_light=True)
    whole = shaded.terms
    switch = scene.shading.terms
    ia = np.asarray(scene.ambient_intensity(), dtype=np.float64)
    ambient_global = ambient(material.ka, ia) if switch.ambient else np.zeros(3)
    lights = tuple(_probe_light(scene, material, part, v) for part in shaded.lights)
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


def _probe_light(scene: Scene, material: Material, part: LightTerms, v: FloatArray) -> LightProbe:
    """One light's record: the vectors and terms the sum itself used."""
    light = scene.lights[part.index]
    vec = part.geometry
    model = scene.shading.specular
    base = vec.n_dot_h if model is SpecularModel.BLINN else vec.r_dot_v
    distance = float(vec.distance)
    spot_cos = float(vec.spot_cos)
    return LightProbe(
        index=part.index,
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
        diffuse_factor=float(diffuse(vec.N, vec.L)),
        specular_base=max(float(base), 0.0),
        specular_factor=float(specular(model, vec.N, vec.L, v, material.shininess)),
        la=light.ambient_rgb(),
        ld=light.diffuse_rgb(),
        ls=light.specular_rgb(),
        ambient=_rgb(part.ambient),
        diffuse=_rgb(part.diffuse),
        specular=_rgb(part.specular),
    )


# ---------------------------------------------------------------- helpers


def _blend(bary: FloatArray, colours: list[RGB]) -> FloatArray:
    """Σₖ bary[k] · colours[k], in the reference's einsum form (same rounding)."""
    out: FloatArray = interpolate(np.asarray(colours, dtype=np.float64)[None], bary[None])[0]
    return out


def _rgb(v: npt.ArrayLike) -> RGB:
    a = np.asarray(v, dtype=np.float64).reshape(3)
    return (float(a[0]), float(a[1]), float(a[2]))


def _flags(v: npt.ArrayLike) -> Flags:
    a = np.asarray(v, dtype=bool).reshape(3)
    return (bool(a[0]), bool(a[1]), bool(a[2]))
