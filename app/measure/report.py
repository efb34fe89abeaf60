"""`lightlab report`: what each shading choice buys in accuracy, and what it costs.

A sweep over shading frequency x mesh resolution x specular exponent x
specular model x image size x MSAA. At each point: the GPU time per frame
(timer queries, after warm-up) and the error of the frame against the float64
reference, per pixel, on the float32 target and on the 8-bit output, interior
and silhouette pixels apart (app.measure.frame_error says how they are split).

The reference is the exact geometry (the analytic sphere) lit per pixel: the
continuum limit every mesh and every shading frequency converges to, so the
error counts what the mesh and the frequency cost, not only float32 rounding.
The teapot and the torus have no analytic form in app.raycast; for them the
reference is the same-geometry reference on a much finer mesh, lit per pixel.
The reference itself is checked at sampled pixels against a long-double
evaluation written independently below; the report shows that its error lies
far below the smallest error it plots.

Outputs, in one folder: sweep.csv (every number), sweep.md (the same rows as
a Markdown table, with summaries) and error_vs_time.png (needs matplotlib,
the `report` extra; without it the CSV and the Markdown are still written).
"""

from __future__ import annotations

import csv
import datetime
import inspect
import io
import math
import statistics
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import moderngl
import numpy as np
import numpy.typing as npt

from app import files, reference
from app.arrays import BoolArray, FloatArray
from app.files import FileWriter
from app.measure.frame_error import (
    ONE_LEVEL,
    RegionError,
    as_unit_float,
    covered,
    dilate,
    erode,
    region_error,
    regions,
)
from app.meshes import build_mesh
from app.progress import progress
from app.raycast import SurfaceHits, cast_exact
from app.render.renderer import PixelType, Renderer
from app.scene import (
    Frequency,
    Light,
    LightType,
    Material,
    Projection,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Transform,
)
from app.transforms import model_matrix, normal_matrix

DEFAULT_OUTPUT = Path("docs/report")
QUICK_OUTPUT = Path("build/report-quick")  # never over the committed full report
CSV_NAME, MARKDOWN_NAME, PLOT_NAME = "sweep.csv", "sweep.md", "error_vs_time.png"

# The error the plot shows, and that the reference check is held against:
# the largest interior pixel error on the float32 target, shading and mesh
# error without the 8-bit rounding on top.
PLOTTED_METRIC = "f32_interior_max_abs"
# The reference must be this many times more accurate than anything plotted.
REFERENCE_MARGIN = 10.0
# A timer query's "no result" (all ones in 32 bits), seen on llvmpipe for the
# first query of a context; never a real frame time.
_BAD_QUERY_NS = 0xFFFFFFFF


# ---------------------------------------------------------------- the sweep


@dataclass(frozen=True)
class SweepConfig:
    name: str
    sizes: tuple[tuple[int, int], ...]
    frequencies: tuple[Frequency, ...]
    models: tuple[SpecularModel, ...]
    exponents: tuple[float, ...]
    msaa: tuple[int, ...]
    # mesh kind -> the resolutions swept; the sphere's against exact geometry,
    # the others against REFERENCE_LEVEL of the same kind (MSAA off only:
    # a same-geometry reference costs a full render per exponent and model).
    meshes: dict[str, tuple[int, ...]]
    reference_level: dict[str, int]
    warmup: int  # rounds drawn and timed before the N that count
    rounds: int  # N: interleaved rounds, one timed frame of every point in each
    check_pixels: int  # pixels per reference checked in long double
    baseline_resolution: int  # the sphere the all-features shader is timed on


QUICK = SweepConfig(
    name="quick",
    sizes=((512, 512),),
    frequencies=tuple(Frequency),
    models=(SpecularModel.PHONG, SpecularModel.BLINN),
    exponents=(10.0, 200.0),
    msaa=(0, 4),
    meshes={"sphere": (8, 16, 32, 64), "torus": (8, 16)},
    reference_level={"torus": 64},
    warmup=1,
    rounds=5,
    check_pixels=200,
    baseline_resolution=32,
)

FULL = SweepConfig(
    name="full",
    sizes=((512, 512), (1280, 720)),
    frequencies=tuple(Frequency),
    models=(SpecularModel.PHONG, SpecularModel.BLINN),
    exponents=(10.0, 200.0, 5000.0),
    msaa=(0, 4),
    meshes={
        "sphere": (8, 16, 32, 64, 128, 256, 512),
        "torus": (8, 16, 32, 64, 128),
        "teapot": (2, 4, 8, 16),
    },
    # At least 4x the finest level swept, so that the reference mesh's own
    # error is small beside the finest swept mesh's.
    reference_level={"torus": 512, "teapot": 64},
    warmup=1,
    rounds=11,
    check_pixels=1000,
    baseline_resolution=64,
)


@dataclass(frozen=True)
class Point:
    mesh: str
    resolution: int
    frequency: Frequency
    model: SpecularModel
    exponent: float
    width: int
    height: int
    msaa: int
    shader: str = "specialised"  # or "all-features"


# The sweep's transforms: the sphere as it is; the torus tipped towards the
# camera so its hole shows; the teapot turned so spout and handle both show.
_TRANSFORMS = {
    "sphere": Transform(),
    "torus": Transform(rotation=(55.0, 0.0, 0.0)),
    "teapot": Transform(rotation=(15.0, -30.0, 0.0)),
}


def sweep_scene(mesh: str, resolution: int, frequency: Frequency, model: SpecularModel,
                exponent: float) -> Scene:
    """One directional light from the upper right, an infinite viewer (as
    OpenGL's default), so the colour depends on the normal alone. The material
    keeps the highlight's peak below 1 (no clamping to hide errors) and its
    ambient above 0 (so that a covered pixel is never the background)."""
    material = Material(ka=(0.3, 0.3, 0.3), kd=(0.5, 0.35, 0.2), ks=(0.45, 0.45, 0.45),
                        shininess=exponent)
    return Scene(
        title=f"report: {mesh} {resolution}",
        shading=Shading(frequency=frequency, specular=model),
        lights=(Light(type=LightType.DIRECTIONAL, direction=(-1.0, -1.0, -1.0)),),
        objects=(SceneObject(mesh=mesh, resolution=resolution, transform=_TRANSFORMS[mesh],
                             material=material),),
    )


def point_scene(p: Point) -> Scene:
    return sweep_scene(p.mesh, p.resolution, p.frequency, p.model, p.exponent)


def sweep_points(config: SweepConfig, baseline: bool) -> list[Point]:
    """Every point, ordered so that each reference (size, mesh, model,
    exponent) is needed by one run of consecutive points."""
    points: list[Point] = []
    for width, height in config.sizes:
        for mesh, resolutions in config.meshes.items():
            msaa = config.msaa if mesh == "sphere" else (0,)
            for model in config.models:
                for exponent in config.exponents:
                    for frequency in config.frequencies:
                        for resolution in resolutions:
                            for samples in msaa:
                                points.append(Point(mesh, resolution, frequency, model,
                                                    exponent, width, height, samples))
                        if baseline and mesh == "sphere":
                            points.append(Point(mesh, config.baseline_resolution, frequency,
                                                model, exponent, width, height, 0,
                                                shader="all-features"))
    return points


# ---------------------------------------------------------------- the all-features baseline


def baseline_renderer(ctx: moderngl.Context) -> Renderer | None:
    """A Renderer that draws every scene with the all-features (unspecialised)
    program, or None where this Renderer has no such option.

    The option (`Renderer(ctx, specialise=False)`) was added beside this report;
    the check keeps the report running on a Renderer without it, where the
    sweep simply leaves the all-features points out and says so."""
    if "specialise" not in inspect.signature(Renderer).parameters:
        return None
    return Renderer(ctx, specialise=False)


# ---------------------------------------------------------------- references


@dataclass
class _Reference:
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


class _ExactGeometry:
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

    def shade(self, scene: Scene) -> _Reference:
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
        return _Reference(colour, hit, msaa, "exact geometry")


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


def same_geometry_reference(scene: Scene, level: int, width: int, height: int) -> _Reference:
    """The scene's mesh at `level`, ray-cast and lit per pixel in float64."""
    fine = replace(scene,
                   shading=replace(scene.shading, frequency=Frequency.PHONG),
                   objects=tuple(replace(o, resolution=level) for o in scene.objects))
    image = reference.render(fine, width, height, geometry="same")
    label = f"{scene.objects[0].mesh} at {level}, per pixel"
    return _Reference(image.color, image.object_id >= 0, None, label, image, fine,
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


# ---------------------------------------------------------------- the reference's own error


LD = np.longdouble
_PI = LD("3.14159265358979323846264338327950288")


@dataclass(frozen=True)
class ReferenceCheck:
    mesh: str
    width: int
    height: int
    model: str
    exponent: float
    reference: str
    pixels: int
    max_abs: float  # |float64 reference - long double| over the sampled pixels


def check_reference(scene: Scene, ref: _Reference, pixels: int, seed: int = 4) -> ReferenceCheck:
    """Re-evaluate the reference at sampled interior pixels in long double
    (x86's 80-bit format: 64-bit mantissa, eps 1.1e-19), from the camera's
    parameters through ray, intersection, normal and the whole sum, by code
    that shares nothing with the float64 path but the scene."""
    h, w = ref.covered.shape
    inner = np.flatnonzero(erode(ref.covered, 2))
    rng = np.random.default_rng(seed)
    count = min(pixels, len(inner))
    # Three quarters spread at random, a quarter at the brightest pixels:
    # the highlight is where a sharp exponent amplifies any rounding most.
    brightest = inner[np.argsort(ref.colour.reshape(-1, 3)[inner].sum(axis=-1))[::-1]]
    chosen = np.unique(np.concatenate([
        rng.choice(inner, size=count - count // 4, replace=False), brightest[: count // 4]
    ]))
    ys, xs = np.divmod(chosen, w)
    scene = ref.scene if ref.scene is not None else scene
    origins, dirs = _rays_ld(scene, w, h, xs, ys)
    obj = scene.objects[0]
    if ref.image is None:
        if obj.mesh != "sphere":
            raise ValueError(f"the long-double check knows the exact sphere, not {obj.mesh!r}")
        p, n = _sphere_hits_ld(obj.transform, origins, dirs)
    else:
        p, n = _triangle_hits_ld(obj, ref.image.triangle_id.reshape(-1)[chosen], origins, dirs)
    colour = _shade_ld(scene, obj.material, p, n)
    err = np.abs(ref.colour.reshape(-1, 3)[chosen].astype(LD) - colour)
    return ReferenceCheck(obj.mesh, w, h, scene.shading.specular.value,
                          obj.material.shininess, ref.label, len(chosen), float(err.max()))


def _ld(v: Iterable[float] | npt.ArrayLike) -> np.ndarray:
    return np.asarray(v, dtype=np.float64).astype(LD)


def _unit_ld(v: np.ndarray) -> np.ndarray:
    return v / np.sqrt(np.sum(v * v, axis=-1, keepdims=True))


def _dot_ld(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def _cross_ld(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def _rays_ld(scene: Scene, width: int, height: int, xs: np.ndarray,
             ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rays through pixel centres from the camera's own parameters (gluLookAt's
    basis, gluPerspective's tan(fov/2)), not by inverting matrices."""
    cam = scene.camera
    eye, target, up = _ld(cam.eye), _ld(cam.target), _ld(cam.up)
    f = _unit_ld(target - eye)
    s = _unit_ld(_cross_ld(f, up))
    u = _cross_ld(s, f)
    nx = ((xs.astype(LD) + LD(0.5)) / LD(width) * 2 - 1)[:, None]
    ny = (1 - (ys.astype(LD) + LD(0.5)) / LD(height) * 2)[:, None]
    aspect = LD(width) / LD(height)
    if cam.projection is Projection.ORTHOGRAPHIC:
        half = LD(cam.ortho_height) / 2
        origins = eye + nx * half * aspect * s + ny * half * u
        return origins, np.broadcast_to(f, origins.shape)
    t = np.tan(LD(cam.fov_y) * _PI / 360)
    dirs = _unit_ld(f + nx * t * aspect * s + ny * t * u)
    return np.broadcast_to(eye, dirs.shape), dirs


def _rotation_ld(t: Transform) -> np.ndarray:
    rx, ry, rz = (LD(a) * _PI / 180 for a in t.rotation)
    one, zero = LD(1), LD(0)
    mx = np.array([[one, zero, zero], [zero, np.cos(rx), -np.sin(rx)],
                   [zero, np.sin(rx), np.cos(rx)]], dtype=LD)
    my = np.array([[np.cos(ry), zero, np.sin(ry)], [zero, one, zero],
                   [-np.sin(ry), zero, np.cos(ry)]], dtype=LD)
    mz = np.array([[np.cos(rz), -np.sin(rz), zero], [np.sin(rz), np.cos(rz), zero],
                   [zero, zero, one]], dtype=LD)
    return mz @ my @ mx


def _sphere_hits_ld(t: Transform, o: np.ndarray,
                    d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearer root of |S⁻¹Rᵀ(o + t d - c)| = 1; normal R S⁻¹ n_obj."""
    rot, scale, centre = _rotation_ld(t), _ld(t.scale), _ld(t.position)
    oo = ((o - centre) @ rot) / scale  # rows: Rᵀ x is x @ R
    dd = (d @ rot) / scale
    a, b, c = _dot_ld(dd, dd), _dot_ld(oo, dd), _dot_ld(oo, oo) - 1
    root = np.sqrt(b * b - a * c)
    q = -(b + np.copysign(root, b))
    near = np.minimum(q / a, c / q)
    n_obj = oo + near[:, None] * dd
    return o + near[:, None] * d, _unit_ld((n_obj / scale) @ rot.T)


def _triangle_hits_ld(obj: SceneObject, triangles: np.ndarray, o: np.ndarray,
                      d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The float64 reference's triangle under each pixel, intersected again
    (Moller-Trumbore) and interpolated in long double."""
    mesh = build_mesh(obj.mesh, obj.resolution)
    rot, scale, centre = _rotation_ld(obj.transform), _ld(obj.transform.scale), _ld(
        obj.transform.position)
    corners = mesh.triangles[triangles]  # (k, 3)
    pos = (_ld(mesh.positions[corners]) * scale) @ rot.T + centre  # (k, 3, 3)
    nrm = _unit_ld((_ld(mesh.normals[corners]) / scale) @ rot.T)
    e1, e2 = pos[:, 1] - pos[:, 0], pos[:, 2] - pos[:, 0]
    pv = _cross_ld(d, e2)
    inv = 1 / _dot_ld(e1, pv)
    tv = o - pos[:, 0]
    u = _dot_ld(tv, pv) * inv
    qv = _cross_ld(tv, e1)
    v = _dot_ld(d, qv) * inv
    bary = np.stack([1 - u - v, u, v], axis=-1)[..., None]
    return np.sum(bary * pos, axis=1), _unit_ld(np.sum(bary * nrm, axis=1))


def _shade_ld(scene: Scene, m: Material, p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """The equation of docs/lighting-model.md, clamped, for the features the
    sweep uses: directional and point lights, one-sided, either viewer."""
    if scene.shading.sides is not Sides.ONE:
        raise ValueError("the long-double check is one-sided only")
    terms = scene.shading.terms
    cam = scene.camera
    if scene.shading.local_viewer:
        v = _unit_ld(_ld(cam.eye) - p)
    else:
        v = np.broadcast_to(_unit_ld(_ld(cam.eye) - _ld(cam.target)), p.shape)
    ka, kd, ks = _ld(m.ka), _ld(m.kd), _ld(m.ks)
    total = np.zeros(p.shape, dtype=LD)
    if terms.emission:
        total = total + _ld(m.emission)
    if terms.ambient:
        total = total + ka * _ld(scene.ambient_intensity())
    for light in scene.active_lights():
        if light.type is LightType.AMBIENT:
            continue
        if light.type is LightType.DIRECTIONAL:
            to_light = np.broadcast_to(_unit_ld(-_ld(light.direction)), p.shape)
            weight = np.ones(len(p), dtype=LD)
        elif light.type is LightType.POINT:
            to = _ld(light.position) - p
            dist = np.sqrt(_dot_ld(to, to))
            to_light = to / dist[:, None]
            kc, kl, kq = _ld(light.attenuation)
            weight = 1 / (kc + kl * dist + kq * dist * dist)
        else:
            raise ValueError("the long-double check has no spot lights")
        n_dot_l = _dot_ld(n, to_light)
        if scene.shading.specular is SpecularModel.BLINN:
            x = _dot_ld(n, _unit_ld(to_light + v))
        else:
            x = _dot_ld(2 * n_dot_l[:, None] * n - to_light, v)
        positive = x > 0
        powered = np.where(positive, np.power(np.where(positive, x, 1), LD(m.shininess)), 0)
        highlight = np.where(n_dot_l > 0, LD(1) if m.shininess == 0 else powered, 0)
        w = weight[:, None]
        if terms.ambient:
            total = total + w * ka * _ld(light.ambient_rgb())
        if terms.diffuse:
            total = total + w * kd * _ld(light.diffuse_rgb()) * np.maximum(n_dot_l, 0)[:, None]
        if terms.specular:
            total = total + w * ks * _ld(light.specular_rgb()) * highlight[:, None]
    return np.clip(total, 0, 1)


# ---------------------------------------------------------------- timing


TimingKey = tuple[str, int, Frequency, SpecularModel, int, int, int, str]


def timing_key(p: Point) -> TimingKey:
    """What a frame's cost depends on; not the exponent, which is a uniform:
    every n runs the same program, so each key is timed once, at its first n."""
    return (p.mesh, p.resolution, p.frequency, p.model, p.width, p.height, p.msaa, p.shader)


@dataclass(frozen=True)
class Timing:
    runs: int
    gpu_ms: tuple[float, ...]  # timer-query results of the N counted frames
    wall_ms: tuple[float, ...]  # the same frames by the CPU clock, waiting for the result

    @property
    def gpu_min(self) -> float:
        return min(self.gpu_ms) if self.gpu_ms else math.nan

    @property
    def gpu_median(self) -> float:
        return statistics.median(self.gpu_ms) if self.gpu_ms else math.nan

    @property
    def wall_min(self) -> float:
        return min(self.wall_ms)

    @property
    def wall_median(self) -> float:
        return statistics.median(self.wall_ms)


class _TimingTarget:
    """An RGBA8 colour + depth target (the on-screen format), multisampled if
    asked, with its resolve: the resolve is part of an MSAA frame's cost."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, samples: int) -> None:
        self.ctx = ctx
        self.resolve = ctx.framebuffer(
            color_attachments=[ctx.renderbuffer((width, height), 4)],
            depth_attachment=ctx.depth_renderbuffer((width, height)),
        )
        self.draw = self.resolve
        if samples > 1:
            self.draw = ctx.framebuffer(
                color_attachments=[ctx.renderbuffer((width, height), 4, samples=samples)],
                depth_attachment=ctx.depth_renderbuffer((width, height), samples=samples),
            )

    def frame(self, renderer: Renderer, scene: Scene) -> None:
        renderer.draw(scene, self.draw)
        if self.draw is not self.resolve:
            self.ctx.copy_framebuffer(self.resolve, self.draw)

    def release(self) -> None:
        for fbo in {id(self.draw): self.draw, id(self.resolve): self.resolve}.values():
            for attachment in (*fbo.color_attachments, fbo.depth_attachment):
                if attachment is not None:
                    attachment.release()
            fbo.release()


def time_interleaved(query: moderngl.Query, frames: dict[TimingKey, Callable[[], None]],
                     config: SweepConfig, label: str) -> dict[TimingKey, Timing]:
    """Each frame's GPU time by a GL_TIME_ELAPSED query around it, in
    `config.rounds` interleaved rounds of one frame of every point, after
    `config.warmup` uncounted rounds. Interleaving spreads a slow spell of this
    shared machine over all points instead of ruining the few that were
    running (app.measure.timing does the same for the bench). One query
    object serves the whole sweep: moderngl has no way to delete one."""
    for _ in range(config.warmup):
        for frame in frames.values():
            with query:
                frame()
            _ = query.elapsed  # waits: no warm-up frame overlaps a counted one
    gpu: dict[TimingKey, list[float]] = {k: [] for k in frames}
    wall: dict[TimingKey, list[float]] = {k: [] for k in frames}
    for _ in progress(range(config.rounds), config.rounds, label):
        for key, frame in frames.items():
            t0 = time.perf_counter()
            with query:
                frame()
            ns = query.elapsed  # blocks until the GPU has finished the frame
            wall[key].append((time.perf_counter() - t0) * 1e3)
            if ns != _BAD_QUERY_NS:
                gpu[key].append(ns / 1e6)
    return {k: Timing(len(wall[k]), tuple(gpu[k]), tuple(wall[k])) for k in frames}


# ---------------------------------------------------------------- rows


TARGETS: tuple[PixelType, ...] = ("f32", "u8")
REGIONS = ("interior", "silhouette")
STATS = ("max_abs", "rmse", "share_over_1_255")


@dataclass(frozen=True)
class Row:
    point: Point
    triangles: int
    reference: str
    timing: Timing
    timed_at_exponent: float
    errors: dict[str, RegionError] = field(default_factory=dict)  # "f32_interior" -> ...

    def record(self) -> dict[str, str | int | float]:
        p, t = self.point, self.timing
        out: dict[str, str | int | float] = {
            "mesh": p.mesh, "resolution": p.resolution, "triangles": self.triangles,
            "frequency": p.frequency.value, "model": p.model.value, "exponent": p.exponent,
            "width": p.width, "height": p.height, "msaa": p.msaa, "shader": p.shader,
            "reference": self.reference, "runs": t.runs,
            "timed_at_exponent": self.timed_at_exponent,
            "gpu_ms_min": t.gpu_min, "gpu_ms_median": t.gpu_median,
            "wall_ms_min": t.wall_min, "wall_ms_median": t.wall_median,
        }
        for target in TARGETS:
            for region in REGIONS:
                e = self.errors[f"{target}_{region}"]
                for stat in STATS:
                    out[f"{target}_{region}_{stat}"] = getattr(e, stat)
        out["interior_pixels"] = self.errors["f32_interior"].pixels
        out["silhouette_pixels"] = self.errors["f32_silhouette"].pixels
        return out


COLUMNS: tuple[str, ...] = (
    "mesh", "resolution", "triangles", "frequency", "model", "exponent", "width", "height",
    "msaa", "shader", "reference", "runs", "timed_at_exponent", "gpu_ms_min", "gpu_ms_median",
    "wall_ms_min", "wall_ms_median",
    *(f"{t}_{r}_{s}" for t in TARGETS for r in REGIONS for s in STATS),
    "interior_pixels", "silhouette_pixels",
)


def measure_errors(renderer: Renderer, p: Point,
                   ref: _Reference) -> tuple[str, dict[str, RegionError]]:
    """Render the point on the float32 and the 8-bit target and hold both
    against `ref`: (what the silhouettes were held against, the errors)."""
    scene = point_scene(p)
    errors: dict[str, RegionError] = {}
    msaa_ref = p.msaa > 1 and ref.msaa_colour is not None
    for target in TARGETS:
        frame = renderer.render_image(scene, p.width, p.height, dtype=target, samples=p.msaa)
        interior, silhouette = regions(ref.covered, covered(frame, scene.background),
                                       contours=ref.contours)
        gpu = as_unit_float(frame)
        errors[f"{target}_interior"] = region_error(np.abs(gpu - ref.colour), interior)
        along = ref.msaa_colour if msaa_ref and ref.msaa_colour is not None else ref.colour
        errors[f"{target}_silhouette"] = region_error(np.abs(gpu - along), silhouette)
    return ref.label + ("; silhouette: 2x2 sub-samples" if msaa_ref else ""), errors


# ---------------------------------------------------------------- the run


@dataclass
class Report:
    config: SweepConfig
    rows: list[Row]
    checks: list[ReferenceCheck]
    renderer: str
    seconds: float
    baseline: str  # what happened to the all-features point
    clock: str  # "gpu" (timer queries) or "wall": the time the plot and summaries use
    plot: str = ""  # the plot's file name, or why it was skipped

    @property
    def time_column(self) -> str:
        return "gpu_ms_min" if self.clock == "gpu" else "wall_ms_min"

    @property
    def time_label(self) -> str:
        return ("GPU time per frame (timer query), min of N, ms" if self.clock == "gpu"
                else "frame time to GPU finish (wall clock), min of N, ms")

    def plotted_rows(self) -> list[Row]:
        return [r for r in self.rows if is_plotted(r.record())]

    def smallest_plotted_error(self) -> float:
        return min(float(r.record()[PLOTTED_METRIC]) for r in self.plotted_rows())

    def reference_error(self) -> float:
        return max(c.max_abs for c in self.checks)


def is_plotted(rec: dict[str, str | int | float]) -> bool:
    """The plot shows the sphere (exact reference) without MSAA, specialised."""
    return (rec["mesh"] == "sphere" and int(rec["msaa"]) == 0
            and rec["shader"] == "specialised")


SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "lavapipe")


def choose_clock(clock: str, renderer_name: str) -> str:
    """"auto": timer queries on a GPU, the wall clock on a software rasteriser.

    llvmpipe bins a frame and rasterises it only when something forces it (a
    blit, a read, a flush), and writes a GL_TIME_ELAPSED query's timestamps
    from the tile commands themselves, each thread overwriting its own pair.
    Without MSAA nothing inside the query forces the rasterisation, and the
    query spans anything from a sliver of the work to most of it, depending on
    what else made llvmpipe rasterise (microseconds, for some frames of
    milliseconds).
    With MSAA the resolve blit does, and the query agrees with the wall clock
    within a few per cent. Waiting on the query's result per frame makes the
    wall clock the frame's whole cost there, vertex work and Python's draw
    call included. The CSV keeps both."""
    if clock != "auto":
        return clock
    software = any(name in renderer_name.lower() for name in SOFTWARE_RENDERERS)
    return "wall" if software else "gpu"


def report_plan(config: SweepConfig, output: Path, force: bool = False) -> files.Plan:
    """The report's three files as one batch (app.files.Plan)."""
    plan = files.Plan(force=force)
    plan.add(output / PLOT_NAME, "lightlab report")
    # The first lines the lab writes: an earlier run's files are known by them.
    plan.add(output / CSV_NAME, "lightlab report", ",".join(COLUMNS))
    plan.add(output / MARKDOWN_NAME, "lightlab report", MARKDOWN_MARK)
    return plan


def run_report(config: SweepConfig, output: Path, ctx: moderngl.Context | None = None,
               clock: str = "auto", force: bool = False) -> Report:
    """Run the sweep and write sweep.csv, sweep.md and (with matplotlib) the plot.
    The three targets are checked before the sweep starts (a file the lab did
    not write is replaced only with `force`) and renamed into place together."""
    from app.render.context import headless_context

    plan = report_plan(config, output, force)
    plan.check()
    start = time.perf_counter()
    ctx = headless_context() if ctx is None else ctx
    renderer = Renderer(ctx)
    all_features = baseline_renderer(ctx)
    points = sweep_points(config, baseline=all_features is not None)
    baseline = (f"`Renderer(ctx, specialise=False)`, on the sphere at "
                f"{config.baseline_resolution} segments, MSAA off: rows with shader "
                "`all-features`, beside the `specialised` rows of the same sphere"
                if all_features is not None else
                "not measured: this Renderer has no all-features option "
                "(app.measure.report.baseline_renderer is the hook)")
    measured: list[tuple[Point, str, dict[str, RegionError]]] = []
    checks: list[ReferenceCheck] = []
    geometry: dict[tuple[int, int], _ExactGeometry] = {}
    frames: dict[TimingKey, Callable[[], None]] = {}
    timed_at: dict[TimingKey, float] = {}
    targets: dict[tuple[int, int, int], _TimingTarget] = {}
    ref_key: tuple[object, ...] | None = None
    ref: _Reference | None = None
    query = ctx.query(time=True)
    try:
        # Errors first, one reference at a time (points come grouped by it) ...
        for p in progress(points, len(points), f"report ({config.name}): errors"):
            scene = point_scene(p)
            key = (p.width, p.height, p.mesh, p.model, p.exponent)
            if key != ref_key or ref is None:
                ref_key, ref = key, _reference_for(config, scene, p, geometry)
                checks.append(check_reference(scene, ref, config.check_pixels))
            drawer = all_features if p.shader == "all-features" and all_features else renderer
            label, errors = measure_errors(drawer, p, ref)
            measured.append((p, label, errors))
            tkey = timing_key(p)
            if tkey not in frames:
                target = targets.get((p.width, p.height, p.msaa))
                if target is None:
                    target = targets[(p.width, p.height, p.msaa)] = _TimingTarget(
                        ctx, p.width, p.height, p.msaa)
                frames[tkey] = lambda t=target, s=scene, d=drawer: t.frame(d, s)
                timed_at[tkey] = p.exponent
        # ... then every frame timed in interleaved rounds.
        timings = time_interleaved(query, frames, config, f"report ({config.name}): timing")
    finally:
        # Bind the default framebuffer before anything is released: moderngl
        # rebinds the framebuffer that was bound when it creates the next one,
        # and binding a deleted one is GL_INVALID_OPERATION in a core profile.
        ctx.detect_framebuffer(0).use()
        for target in targets.values():
            target.release()
        renderer.release()
        if all_features is not None:
            all_features.release()
        renderer_name = str(ctx.info["GL_RENDERER"])
    rows = [Row(p, len(build_mesh(p.mesh, p.resolution).triangles), label,
                timings[timing_key(p)], timed_at[timing_key(p)], errors)
            for p, label, errors in measured]
    report = Report(config, rows, checks, renderer_name, time.perf_counter() - start, baseline,
                    choose_clock(clock, renderer_name))
    with plan:
        report.plot = plot(report, output / PLOT_NAME, plan.write_file)
        write_csv(report, output / CSV_NAME, plan.write_file)
        write_markdown(report, output / MARKDOWN_NAME, plan.write_file)
    return report


def _reference_for(config: SweepConfig, scene: Scene, p: Point,
                   geometry: dict[tuple[int, int], _ExactGeometry]) -> _Reference:
    if p.mesh == "sphere":
        exact = geometry.get((p.width, p.height))
        if exact is None:
            exact = geometry[(p.width, p.height)] = _ExactGeometry(
                scene, p.width, p.height, supersample=any(s > 1 for s in config.msaa))
        return exact.shade(scene)
    return same_geometry_reference(scene, config.reference_level[p.mesh], p.width, p.height)


# ---------------------------------------------------------------- CSV and Markdown


def _number(value: str | int | float) -> str:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    return str(value)


def write_csv(report: Report, path: Path, write: FileWriter = files.write_file) -> None:
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(COLUMNS)
    for row in report.rows:
        rec = row.record()
        writer.writerow([_number(rec[c]) for c in COLUMNS])
    write(path, text.getvalue())


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


# The Markdown table's columns: (header, CSV column); numbers to 3 digits.
TABLE: tuple[tuple[str, str], ...] = (
    ("mesh", "mesh"), ("res", "resolution"), ("tris", "triangles"), ("freq", "frequency"),
    ("model", "model"), ("n", "exponent"), ("size", "size"), ("MSAA", "msaa"),
    ("shader", "shader"), ("N", "runs"), ("GPU min ms", "gpu_ms_min"),
    ("GPU med ms", "gpu_ms_median"), ("wall min ms", "wall_ms_min"),
    ("wall med ms", "wall_ms_median"),
    *((f"{t} {r[:3]} {s.replace('share_over_1_255', '>1/255').replace('_abs', '')}",
       f"{t}_{r}_{s}") for t in TARGETS for r in REGIONS for s in STATS),
)


def _cell(rec: dict[str, str | int | float], column: str) -> str:
    if column == "size":
        return f"{rec['width']}x{rec['height']}"
    value = rec[column]
    if isinstance(value, float):
        if column == "exponent":
            return f"{value:g}"
        return "nan" if math.isnan(value) else f"{value:.3g}"
    return str(value)


def markdown_table(records: Sequence[dict[str, str | int | float]],
                   columns: Sequence[tuple[str, str]]) -> list[str]:
    lines = ["| " + " | ".join(h for h, _ in columns) + " |",
             "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(_cell(rec, c) for _, c in columns) + " |" for rec in records]
    return lines


# The Markdown's first line: marks the file as the lab's (app.files), unseen when rendered.
MARKDOWN_MARK = files.lab_header("lightlab report", "<!--").rstrip("\n")


def write_markdown(report: Report, path: Path, write: FileWriter = files.write_file) -> None:
    records = [row.record() for row in report.rows]
    c = report.config
    runs = [r.timing.runs for r in report.rows]
    smallest, ref_err = report.smallest_plotted_error(), report.reference_error()
    lines = [
        MARKDOWN_MARK,
        f"# Error against run time: the `{c.name}` sweep",
        "",
        f"Written by `lightlab report{' --quick' if c.name == 'quick' else ''}` on "
        f"{datetime.date.today().isoformat()}, {report.renderer}, in {report.seconds:.0f} s. "
        "Every number below is in sweep.csv (to 6 digits; here to 3); what they teach "
        "is in [docs/report.md](../report.md).",
        "",
        "- **Scene:** one object, one white directional light from the upper right, "
        "infinite viewer; ka 0.3, kd (0.5, 0.35, 0.2), ks 0.45, so the highlight's "
        "peak stays below 1 and nothing is clamped away.",
        "- **Error:** abs(GPU - float64 reference) per pixel and channel; a pixel's error is "
        "its largest channel; RMSE over pixels and channels; `>1/255` is the share of "
        "pixels off by more than one 8-bit step. The 8-bit output counts as value/255 "
        "against the unrounded reference, so it carries up to 0.5/255 (RMSE about "
        "1/(255·√12) = 1.1e-3) of rounding on top of everything else.",
        "- **Reference:** the exact sphere lit per pixel (mesh and shading-frequency "
        "error both count). The torus and the teapot have no analytic form: their "
        "reference is the same-geometry reference on a finer mesh ("
        + ", ".join(f"{k} at {v}" for k, v in c.reference_level.items())
        + "), lit per pixel. MSAA shades once per pixel at its centre, so MSAA interiors "
        "are held against the pixel-centre reference; MSAA silhouettes against the "
        "average of the exact geometry's 2x2 sub-samples where they disagree on coverage.",
        "- **Interior / silhouette:** interior pixels are covered, with all 8 neighbours, "
        "in both the reference and the frame; silhouette pixels are all others within a "
        "pixel of anything covered. For the torus and the teapot, the reference's "
        "outlines over themselves and its creases (neighbouring pixels on triangles more "
        f"than {CONTOUR_JUMP:g} apart, as the handle over the body, or with normals more "
        "than 30° apart, as where the spout meets the body), widened by "
        f"{CONTOUR_MARGIN} pixels, count as silhouette too.",
        f"- **Time:** GPU time per frame by GL_TIME_ELAPSED queries: minimum and median of "
        f"N = {min(runs)} frames, one in each of N interleaved rounds over every point "
        f"(after {c.warmup} uncounted round), so that a slow spell of the machine is "
        "spread over all points. The plot and the summaries use the minimum, the least "
        "disturbed figure. MSAA frames include "
        "the resolve. The exponent is a uniform, so each (mesh, frequency, model, size, "
        "MSAA) is timed once, at the first exponent, and shared. `wall` is the same frames "
        "by the CPU clock, waiting for the query's result. "
        + ("The plot and the summaries use the timer queries." if report.clock == "gpu" else
           f"On this renderer ({report.renderer}) the plot and the summaries use the wall "
           "clock: llvmpipe rasterises a frame only when something forces it, and writes a "
           "time query's timestamps from its tile commands, so without MSAA (nothing "
           "inside the query forces the work) the query spans anything from a sliver of "
           "the frame to most of it; the "
           "resolve blit of an MSAA frame forces it, and there the query agrees with the "
           "wall clock. In this run the timer query's median was "
           f"{_clock_agreement(report, False)} of the wall clock's without MSAA and "
           f"{_clock_agreement(report, True)} with it (median over points). The wall clock "
           "includes the draw call's Python (some 0.3 ms)."),
        "- **Noise:** this machine's 2 cores are shared with other work and llvmpipe "
        "rasterises on those same cores, so single frames vary by 2x or more and a "
        "ratio of two minima can be off by tens of percent; read trends over several "
        "resolutions, not single cells.",
        f"- **All-features shader:** {report.baseline}.",
        f"- **Plot:** {report.plot}.",
        "",
        "## The reference's own error",
        "",
        f"The float64 reference was re-evaluated at sampled interior pixels in long double "
        f"(64-bit mantissa), ray to colour, by independent code. Largest difference: "
        f"**{ref_err:.2e}**; the smallest error plotted ({PLOTTED_METRIC}) is "
        f"**{smallest:.2e}**, {smallest / ref_err if ref_err > 0 else math.inf:.2g} times "
        f"larger (required: at least {REFERENCE_MARGIN:g}).",
        "",
        "| mesh | size | model | n | reference | pixels | max abs |",
        "|---|---|---|---|---|---|---|",
        *(f"| {k.mesh} | {k.width}x{k.height} | {k.model} | {k.exponent:g} | {k.reference} "
          f"| {k.pixels} | {k.max_abs:.2e} |" for k in report.checks),
        "",
        *_summaries(report),
        "## Every point",
        "",
        *markdown_table(records, TABLE),
        "",
    ]
    write(path, "\n".join(lines))


def _summaries(report: Report) -> list[str]:
    """Where Gouraud reaches one 8-bit step, and what per-pixel lighting costs."""
    sphere = [r.record() for r in report.rows if is_plotted(r.record())]
    out = [
        "## When does the sphere's error fall below 1/255?",
        "",
        "The coarsest sphere (segments round the equator) whose interior error on the "
        "float32 target is below 1/255, MSAA off; `-` if none in the sweep.",
        "",
        "| size | model | n | Gouraud (max) | Gouraud (RMSE) | Phong (max) | Phong (RMSE) "
        "| flat (max) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    sizes = sorted({(int(r["width"]), int(r["height"])) for r in sphere})
    models = [m.value for m in report.config.models]
    for w, h in sizes:
        for model in models:
            for n in report.config.exponents:
                def first(freq: str, metric: str, w: int = w, h: int = h, model: str = model,
                          n: float = n) -> str:
                    hits = sorted(int(r["resolution"]) for r in sphere
                                  if (int(r["width"]), int(r["height"])) == (w, h)
                                  and r["model"] == model and float(r["exponent"]) == n
                                  and r["frequency"] == freq
                                  and float(r[f"f32_interior_{metric}"]) < ONE_LEVEL)
                    return str(hits[0]) if hits else "-"
                out.append(f"| {w}x{h} | {model} | {n:g} | {first('gouraud', 'max_abs')} | "
                           f"{first('gouraud', 'rmse')} | {first('phong', 'max_abs')} | "
                           f"{first('phong', 'rmse')} | {first('flat', 'max_abs')} |")
    out += [
        "",
        "## What per-pixel Phong costs over Gouraud",
        "",
        f"Minimum {_clock_words(report)} of Phong shading over Gouraud's on the same "
        "sphere, same specular model, MSAA off (timings are shared by every n).",
        "",
        "| size | model | " + " | ".join(
            str(s) for s in report.config.meshes.get("sphere", ())) + " |",
        "|---|---|" + "---|" * len(report.config.meshes.get("sphere", ())),
    ]
    for w, h in sizes:
        for model in models:
            cells = []
            for res in report.config.meshes.get("sphere", ()):
                t = {r["frequency"]: float(r[report.time_column]) for r in sphere
                     if (int(r["width"]), int(r["height"])) == (w, h) and r["model"] == model
                     and int(r["resolution"]) == res
                     and float(r["exponent"]) == report.config.exponents[0]}
                ok = "phong" in t and "gouraud" in t and t["gouraud"] > 0
                cells.append(f"{t['phong'] / t['gouraud']:.2f}x" if ok else "-")
            out.append(f"| {w}x{h} | {model} | " + " | ".join(cells) + " |")
    out += [
        "",
        "## The cheapest point below 1/255",
        "",
        f"The cheapest sphere (minimum {_clock_words(report)}) whose interior max error "
        "on the float32 target is below 1/255, MSAA off.",
        "",
        "| size | model | n | Gouraud: res, ms | Phong: res, ms | Gouraud / Phong time |",
        "|---|---|---|---|---|---|",
    ]
    for w, h in sizes:
        for model in models:
            for n in report.config.exponents:
                best: dict[str, tuple[float, int]] = {}
                for freq in ("gouraud", "phong"):
                    ok = [(float(r[report.time_column]), int(r["resolution"])) for r in sphere
                          if (int(r["width"]), int(r["height"])) == (w, h)
                          and r["model"] == model and float(r["exponent"]) == n
                          and r["frequency"] == freq
                          and float(r["f32_interior_max_abs"]) < ONE_LEVEL]
                    if ok:
                        best[freq] = min(ok)
                g, p = best.get("gouraud"), best.get("phong")
                ratio = f"{g[0] / p[0]:.2f}" if g and p else "-"
                out.append(f"| {w}x{h} | {model} | {n:g} | "
                           + (f"{g[1]}, {g[0]:.3g}" if g else "none") + " | "
                           + (f"{p[1]}, {p[0]:.3g}" if p else "none") + f" | {ratio} |")
    out += _baseline_summary(report)
    out.append("")
    return out


def _baseline_summary(report: Report) -> list[str]:
    recs = [r.record() for r in report.rows if r.point.mesh == "sphere" and r.point.msaa == 0
            and r.point.resolution == report.config.baseline_resolution
            and r.point.exponent == report.config.exponents[0]]
    base = {(r["width"], r["height"], r["frequency"], r["model"]): r for r in recs
            if r["shader"] == "all-features"}
    if not base:
        return []
    out = [
        "",
        "## The specialised shader against the all-features one",
        "",
        f"The sphere at {report.config.baseline_resolution} segments, MSAA off; minimum "
        f"{_clock_words(report)}; the error columns show the two compute the same image.",
        "",
        "| size | freq | model | specialised ms | all-features ms | all-features / specialised "
        "| f32 int max, specialised | f32 int max, all-features |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in recs:
        if r["shader"] != "specialised":
            continue
        b = base.get((r["width"], r["height"], r["frequency"], r["model"]))
        if b is None:
            continue
        ts, tb = float(r[report.time_column]), float(b[report.time_column])
        out.append(f"| {r['width']}x{r['height']} | {r['frequency']} | {r['model']} | {ts:.3g} "
                   f"| {tb:.3g} | {tb / ts:.2f} | {float(r['f32_interior_max_abs']):.3g} "
                   f"| {float(b['f32_interior_max_abs']):.3g} |")
    return out


def _clock_agreement(report: Report, msaa: bool) -> str:
    """Median over the points of (timer query median / wall clock median)."""
    ratios = [r.timing.gpu_median / r.timing.wall_median for r in report.rows
              if (r.point.msaa > 1) == msaa and r.timing.gpu_ms and r.timing.wall_median > 0]
    return f"{statistics.median(ratios):.1%}" if ratios else "n/a"


def _clock_words(report: Report) -> str:
    return "GPU time (timer query)" if report.clock == "gpu" else "frame time (wall clock)"


# ---------------------------------------------------------------- the plot


_COLOURS = {"flat": "#7f7f7f", "gouraud": "#1f77b4", "phong": "#d62728"}
_STYLES = {"phong": "-", "blinn": "--"}


def plot(report: Report, path: Path, write: FileWriter = files.write_file) -> str:
    """Log-log error against GPU time: one panel per image size and exponent, one
    line per shading frequency and specular model (points: mesh resolutions),
    the Pareto front (no other point both faster and more accurate) ringed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib import ticker
    except ImportError:
        return ("skipped: matplotlib is not installed "
                "(it is one of the lab's dependencies: pip install matplotlib)")
    recs = [r.record() for r in report.plotted_rows()]
    sizes = sorted({(int(r["width"]), int(r["height"])) for r in recs})
    exps = list(report.config.exponents)
    fig, axes = plt.subplots(len(sizes), len(exps), figsize=(4.4 * len(exps), 3.8 * len(sizes)),
                             squeeze=False)
    for i, (w, h) in enumerate(sizes):
        for j, n in enumerate(exps):
            ax = axes[i][j]
            here = [r for r in recs if (int(r["width"]), int(r["height"])) == (w, h)
                    and float(r["exponent"]) == n]
            for freq in (f.value for f in report.config.frequencies):
                for model in (m.value for m in report.config.models):
                    line = sorted((r for r in here if r["frequency"] == freq
                                   and r["model"] == model), key=lambda r: int(r["resolution"]))
                    xs = [float(r[report.time_column]) for r in line]
                    ys = [float(r[PLOTTED_METRIC]) for r in line]
                    ax.plot(xs, ys, _STYLES[model], color=_COLOURS[freq], marker="o",
                            markersize=3.5, linewidth=1.2, label=f"{freq}, {model} specular")
                    if line:
                        for x, y, r in ((xs[0], ys[0], line[0]), (xs[-1], ys[-1], line[-1])):
                            ax.annotate(str(r["resolution"]), (x, y), fontsize=6,
                                        textcoords="offset points", xytext=(3, 2),
                                        color=_COLOURS[freq])
            front = pareto_front([(float(r[report.time_column]), float(r[PLOTTED_METRIC]))
                                  for r in here])
            if front:
                fx, fy = zip(*front, strict=True)
                ax.step(fx, fy, where="post", color="black", linewidth=0.8, alpha=0.6)
                ax.plot(fx, fy, "o", markersize=8, markerfacecolor="none",
                        markeredgecolor="black", label="Pareto front")
            ax.axhline(ONE_LEVEL, color="green", linestyle=":", linewidth=1.0)
            ax.text(0.99, ONE_LEVEL, "1/255", transform=ax.get_yaxis_transform(),
                    ha="right", va="bottom", fontsize=7, color="green")
            ax.set_xscale("log")
            ax.set_yscale("log")
            # Plain numbers on the time axis; minor-tick labels would overlap.
            ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
            ax.xaxis.set_minor_formatter(ticker.NullFormatter())
            ax.set_title(f"{w}x{h}, n = {n:g}", fontsize=9)
            ax.tick_params(labelsize=7)
            ax.grid(True, which="both", linewidth=0.3, alpha=0.5)
            if i == len(sizes) - 1:
                ax.set_xlabel(report.time_label, fontsize=8)
            if j == 0:
                ax.set_ylabel("max interior error, float32", fontsize=8)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(f"Sphere: error against the exact float64 reference vs time "
                 f"({report.renderer}; reference's own error {report.reference_error():.1e})",
                 fontsize=9)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 0.96))
    # Into memory, then through the one write path; the text chunk marks the
    # picture as the lab's, so the next run may replace it.
    picture = io.BytesIO()
    fig.savefig(picture, format="png", dpi=110, metadata={files.PNG_MARK: "lightlab report"})
    plt.close(fig)
    write(path, picture.getvalue())
    return f"{path.name}: sphere, MSAA off; numbers by the points are mesh resolutions"


def pareto_front(points: Iterable[tuple[float, float]]) -> list[tuple[float, float]]:
    """The points no other point beats in both time and error, fastest first."""
    front: list[tuple[float, float]] = []
    for x, y in sorted(p for p in points if p[0] > 0 and p[1] > 0):
        if not front or y < front[-1][1]:
            front.append((x, y))
    return front


# ---------------------------------------------------------------- the command


def run_command(quick: bool, output: Path | None, clock: str = "auto",
                force: bool = False) -> int:
    config = QUICK if quick else FULL
    out = output if output is not None else (QUICK_OUTPUT if quick else DEFAULT_OUTPUT)
    report = run_report(config, out, clock=clock, force=force)
    print(f"{len(report.rows)} points in {report.seconds:.0f} s: {out / CSV_NAME}, "
          f"{out / MARKDOWN_NAME}; plot {report.plot}")
    print(f"reference's own error {report.reference_error():.2e}, smallest plotted error "
          f"{report.smallest_plotted_error():.2e}")
    return 0


__all__ = [
    "FULL",
    "QUICK",
    "Point",
    "Report",
    "SweepConfig",
    "check_reference",
    "run_command",
    "run_report",
    "sweep_scene",
]
