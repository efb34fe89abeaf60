"""The stability catalogue: stiff and extreme scenes the lab must draw right.

Each Case is a small scene and the largest error its float32 GPU frame may
show against the float64 reference, with the reason for that number
(docs/lighting-model.md, "Tolerances"). A Sweep is a run of cases along one
parameter, with the behaviour the picture must show along it (the highlight
shrinks as n grows; the brightness never jumps at the terminator; a far point
light becomes the directional light). `lightlab check` (app.measure.check) and
tests/test_stability.py both run this catalogue.

Tolerances are derived, not fitted: u = 2^-24 is float32's unit roundoff, and
every figure below is a budget of u's (or of pow's exponent times them), argued
in the doc. Nothing here knows GL.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt

from app import floors
from app.meshes import MeshData, build_mesh, repair
from app.scene import (
    MAX_LIGHTS,
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Transform,
)

U32 = 2.0**-24  # float32's unit roundoff
# The float32 frame against the float64 reference for ordinary scenes: 2e-4,
# about 3400 u. The equation is some 30 float32 operations deep, each adding
# at most ~1 u relative to a value of order 1 (~2e-6 in all), but
# interpolation dominates: llvmpipe snaps vertices to 1/256 pixel, moving a
# pixel's barycentrics by (1/256) / (triangle width in pixels), ~4e-4 for a
# 10-pixel triangle, and a normal turning 0.1 rad across it then moves N·L by
# ~4e-5. 2e-4 is 1/20 of one 8-bit level.
BASE_TOLERANCE = 2e-4
# pow(x, n) = exp2(n log2 x): GLSL 3.3 allows log2 an absolute error of 2^-21
# near 1, and x itself (a dot of renormalised float32 vectors) carries a few u.
# Both are multiplied by n, so |Δ(x^n)| <= x^n · n · POW_PER_EXPONENT with
# POW_PER_EXPONENT = 2^-20 (the spec's 2^-21 log2 error plus 8 u in x, rounded
# up), and never more than the term itself.
POW_PER_EXPONENT = 2.0**-20
# Speckle: a pixel this far from the median of its 3x3 neighbourhood and from
# the reference (or twice the case's tolerance, if that is larger): four 8-bit
# levels, well above any legitimate float32 difference.
SPECKLE_LEVEL = 4.0 / 255.0
# Along the point -> directional sweep the difference must fall by this factor
# per decade of distance until it reaches the float32 floor: the directions
# to a light D away differ from the sun's by at most r / D (r: the lit point's
# distance from the origin), one decade per decade.
CONVERGENCE_FACTOR = 5.0
# The floor: each frame's L carries ~5 u of float32 error (D = Pl - P rounded,
# its length, the division; at 1e6 the position quantum is 1/16, 6e-8 rad), and
# the highlight multiplies it by n; two frames are compared.
CONVERGENCE_ERROR_U = 5.0

DEFAULT_SIZE = (96, 96)


def pow_error(exponent: float) -> float:
    """The bound on |Δ(x^n)| for x^n <= 1 (see POW_PER_EXPONENT), at most 1."""
    return min(1.0, exponent * POW_PER_EXPONENT)


# Per light, the float32 error of the geometric factors (N·L, att, spot) that
# multiply its colours: N and L are renormalised float32 vectors, so N·L is off
# by a few u absolutely (not relatively: near the terminator that is all of it).
FACTOR_ERROR_U = 16.0
# Pixels where float32 and float64 may fall on different sides of a true
# discontinuity of the equation (the spot cone's edge at p = 0, specular's
# switch at N·L = 0, the abs sides' flip): the band is ~1e-6 rad wide, so a
# frame of a few thousand compared pixels expects none; these many are allowed.
DISCONTINUITY_PIXELS = 4


def scene_tolerance(scene: Scene, min_distance: float) -> float:
    """The largest |GPU - reference| a scene may show at a pixel, from float32
    arithmetic: BASE_TOLERANCE, plus each light's largest unclamped share
    (colour x the largest attenuation at `min_distance`, the least distance
    from a positional light to the geometry) times FACTOR_ERROR_U u, plus its
    highlight and spot terms times pow's error at their exponents."""
    tol = BASE_TOLERANCE
    for light in scene.active_lights():
        if light.type is LightType.AMBIENT:
            # ka·Ia, rounded a few times: inside BASE_TOLERANCE for a lesson's
            # light, but relative to Ia for a bright one (1e6 gives ~0.1).
            tol += max(max(o.material.ka) for o in scene.objects) \
                * max(light.ambient_rgb()) * FACTOR_ERROR_U * U32 if scene.objects else 0.0
            continue
        att = 1.0
        if light.type is not LightType.DIRECTIONAL:
            kc, kl, kq = light.attenuation
            att = 1.0 / max(kc + min_distance * (kl + min_distance * kq),
                            floors.ATTENUATION_MIN_DENOMINATOR)
        worst = 0.0  # over the objects: a pixel shows one of them
        for obj in scene.objects:
            m = obj.material
            ld = max(m.kd) * max(light.diffuse_rgb())
            ls = max(m.ks) * max(light.specular_rgb())
            la = max(m.ka) * max(light.ambient_rgb())
            share = att * (ld + ls + la)
            extra = share * FACTOR_ERROR_U * U32 + att * ls * pow_error(m.shininess)
            if light.type is LightType.SPOT:
                extra += share * pow_error(light.spot_exponent)
            worst = max(worst, extra)
        tol += worst
    return tol


@dataclass(frozen=True)
class Case:
    name: str
    scene: Scene
    tolerance: float  # max |GPU float32 - reference| over the compared pixels
    why: str  # where the tolerance comes from, one line
    size: tuple[int, int] = DEFAULT_SIZE
    # Drawn for every object in place of its generated mesh (mesh input).
    mesh: MeshData | None = None
    clamp: bool = True  # False: the unclamped float32 frame, errors relative to max(1, ref)
    min_coverage: float = 0.05  # the compared pixels must be at least this share of the frame


class FrameLike(Protocol):
    """What a sweep measures on: check.Frame (kept apart so that this module
    needs no GL)."""

    gpu: npt.NDArray[np.float32]  # (H, W, 3)
    mask: npt.NDArray[np.bool_]  # (H, W) the compared pixels


@dataclass(frozen=True)
class Sweep:
    """Cases along one parameter and what must hold along them."""

    name: str
    parameter: str
    values: tuple[float, ...]
    cases: tuple[Case, ...]
    quantity: str  # what `measure` returns, for the table
    measure: Callable[[Sequence[FrameLike]], list[float]]  # the quantity per case
    # (values, quantities) -> None if the behaviour holds, else why not.
    expect: Callable[[Sequence[float], Sequence[float]], str | None]
    expectation: str  # the behaviour in words, for the table


@dataclass(frozen=True)
class Catalogue:
    cases: tuple[Case, ...]
    sweeps: tuple[Sweep, ...] = field(default=())

    def all_cases(self) -> tuple[Case, ...]:
        """Every case once: the single ones, then each sweep's."""
        return self.cases + tuple(c for s in self.sweeps for c in s.cases)


# ---------------------------------------------------------------- building blocks

PHONG = Shading(frequency=Frequency.PHONG)
FLOOR = SceneObject(mesh="plane", resolution=16, material=Material(kd=(0.7, 0.6, 0.5)))
OVERHEAD = Camera(eye=(0.0, 3.0, 0.0), target=(0.0, 0.0, 0.0), up=(0.0, 0.0, -1.0),
                  fov_y=40.0)
SHINY = Material(ka=(0.2, 0.15, 0.1), kd=(0.6, 0.4, 0.2), ks=(0.7, 0.7, 0.7), shininess=30.0)


def _case(name: str, scene: Scene, why: str, extra: float = 0.0, *,
          size: tuple[int, int] = DEFAULT_SIZE, mesh: MeshData | None = None,
          clamp: bool = True) -> Case:
    """A case whose tolerance is the base plus `extra`."""
    return Case(name, scene, BASE_TOLERANCE + extra, why, size=size, mesh=mesh, clamp=clamp)


def _sphere(material: Material = SHINY, resolution: int = 48,
            transform: Transform | None = None) -> SceneObject:
    return SceneObject(mesh="sphere", resolution=resolution, material=material,
                       transform=transform or Transform())


def _unit(v: Sequence[float]) -> tuple[float, float, float]:
    n = math.sqrt(sum(x * x for x in v))
    return (v[0] / n, v[1] / n, v[2] / n)


# ---------------------------------------------------------------- sweeps


def _specular_only(shininess: float) -> Scene:
    """A zoomed-in sphere (2 degrees of view: ~1e-3 rad of normal per pixel)
    lit from the viewer, showing only its highlight: at n = 1e5 the half-height
    radius sqrt(2 ln2 / n) is ~4 pixels."""
    black = Material(ka=(0, 0, 0), kd=(0, 0, 0), ks=(1, 1, 1), shininess=shininess)
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.5), fov_y=2.0),
        shading=dataclasses.replace(PHONG, global_ambient=(0.0, 0.0, 0.0)),
        lights=(Light(direction=(0.0, 0.0, -1.0)),),
        objects=(_sphere(black, resolution=256),),
    )


SHININESS = (0.0, 1e-6, 0.5, 1.0, 128.0, 1e3, 1e4, 1e5)


def _highlight_area(frames: Sequence[FrameLike]) -> list[float]:
    """Pixels brighter than half the peak of ks·Ls = 1."""
    return [float((f.gpu.max(axis=-1)[f.mask] > 0.5).sum()) for f in frames]


def _shrinks(values: Sequence[float], areas: Sequence[float]) -> str | None:
    for (n0, a0), (n1, a1) in itertools.pairwise(zip(values, areas, strict=True)):
        if a1 > a0:
            return f"area grows from {a0:g} to {a1:g} px between n = {n0:g} and {n1:g}"
    # The stiff end must still resolve, and keep shrinking: a highlight that
    # vanished or stopped changing would pass the test above trivially.
    tail = [a for n, a in zip(values, areas, strict=True) if n >= 1e3]
    if not all(b < a for a, b in itertools.pairwise(tail)):
        return f"area does not shrink strictly for n >= 1e3: {tail}"
    if areas[-1] <= 0:
        return "the n = 1e5 highlight vanished"
    return None


def shininess_sweep() -> Sweep:
    cases = tuple(
        Case(f"shininess {n:g}", _specular_only(n), BASE_TOLERANCE + pow_error(n),
             f"2e-4 + n·2^-20 (pow's error grows with n) = {BASE_TOLERANCE + pow_error(n):.2g}")
        for n in SHININESS
    )
    return Sweep("highlight vs shininess", "n", SHININESS, cases, "highlight area (px)",
                 _highlight_area, _shrinks, "shrinks as n grows, still > 0 at 1e5")


TERMINATOR = (-1e-3, -1e-5, -1e-7, 0.0, 1e-7, 1e-5, 1e-3)
TERMINATOR_INTENSITY = 1e6  # makes the terminator stiff: N·L = 1e-7 gives 0.1


def _grazing(n_dot_l: float) -> Scene:
    """The floor lit by a sun at N·L = s exactly (N = +y on the unrotated plane,
    so N·L is L's y component, rounded only once), at an intensity that makes
    1e-7 of N·L a visible 0.1."""
    towards = (math.sqrt(1.0 - n_dot_l * n_dot_l), n_dot_l, 0.0)
    return Scene(
        camera=OVERHEAD,
        shading=dataclasses.replace(PHONG, global_ambient=(0.05, 0.05, 0.05)),
        lights=(Light(direction=(-towards[0], -towards[1], -towards[2]),
                      intensity=TERMINATOR_INTENSITY),),
        objects=(dataclasses.replace(FLOOR, material=Material(kd=(1.0, 1.0, 1.0))),),
    )


def _mean_brightness(frames: Sequence[FrameLike]) -> list[float]:
    return [float(f.gpu[f.mask].mean()) for f in frames]


def _continuous_rising(values: Sequence[float], means: Sequence[float]) -> str | None:
    # Lipschitz: the diffuse term moves by at most kd·Ld·|Δ(N·L)|, plus the
    # float32 tolerance at each end; anything more is a jump.
    slope = TERMINATOR_INTENSITY
    for (s0, m0), (s1, m1) in itertools.pairwise(zip(values, means, strict=True)):
        if m1 < m0 - 2 * BASE_TOLERANCE:
            return f"brightness falls from {m0:.4g} to {m1:.4g} as N·L goes {s0:g} -> {s1:g}"
        if m1 - m0 > slope * (s1 - s0) + 2 * BASE_TOLERANCE:
            return f"brightness jumps by {m1 - m0:.4g} between N·L = {s0:g} and {s1:g}"
    return None


def terminator_sweep() -> Sweep:
    cases = tuple(
        _case(f"terminator N·L={s:+.0e}" if s else "terminator N·L=0", _grazing(s),
              "N exact on the plane, N·L rounded once: 2e-4")
        for s in TERMINATOR
    )
    return Sweep("terminator", "N·L", TERMINATOR, cases, "mean brightness", _mean_brightness,
                 _continuous_rising, "rises, never jumps (Lipschitz kd·Ld)")


DISTANCES = (1e1, 1e2, 1e3, 1e4, 1e5, 1e6)
_SUN_WAY = _unit((0.4, 0.7, 0.6))  # from the scene towards the light


def _lit_from(light: Light) -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 0.5, 3.5)),
        shading=PHONG,
        lights=(light,),
        objects=(_sphere(),),
    )


def _sun() -> Scene:
    return _lit_from(Light(direction=(-_SUN_WAY[0], -_SUN_WAY[1], -_SUN_WAY[2])))


def _far_point(distance: float) -> Scene:
    return _lit_from(Light(type=LightType.POINT,
                           position=(distance * _SUN_WAY[0], distance * _SUN_WAY[1],
                                     distance * _SUN_WAY[2])))


def _difference_from_sun(frames: Sequence[FrameLike]) -> list[float]:
    """max |point - sun| over the frames' own pixels; the last frame is the sun."""
    *points, sun = frames
    return [float(np.abs(f.gpu - sun.gpu)[f.mask & sun.mask].max()) for f in points]


def _slope_and_floor(m: Material) -> tuple[float, float]:
    """How much one radian of L moves the colour (kd·N·L plus ks·x^n: n·ks), and
    the float32 floor of the difference of two frames (CONVERGENCE_ERROR_U)."""
    slope = max(m.kd) + m.shininess * max(m.ks)
    return slope, 2.0 * slope * CONVERGENCE_ERROR_U * U32


def _converges(values: Sequence[float], diffs: Sequence[float]) -> str | None:
    slope, floor = _slope_and_floor(SHINY)
    for (d0, e0), (d1, e1) in itertools.pairwise(zip(values, diffs, strict=True)):
        if e1 > max(e0 / CONVERGENCE_FACTOR, floor):
            return (f"difference {e0:.2e} at {d0:g} -> {e1:.2e} at {d1:g}: falls by less "
                    f"than {CONVERGENCE_FACTOR:g}x above the float32 floor {floor:.2e}")
    # The unit sphere: r <= 1, so the true difference at D is at most slope / D.
    bound = slope / values[-1] + floor
    if diffs[-1] > bound:
        return f"still {diffs[-1]:.2e} from the directional light at {values[-1]:g} (> {bound:.2e})"
    return None


def convergence_sweep() -> Sweep:
    cases = tuple(_case(f"point light at {d:g}", _far_point(d),
                        "float32 position quantum at 1e6 is 1/16: 6e-8 rad; 2e-4")
                  for d in DISTANCES)
    sun = _case("directional (the limit)", _sun(), "the ordinary scene: 2e-4")
    return Sweep("point -> directional", "distance", DISTANCES, (*cases, sun),
                 "max |point - directional|", _difference_from_sun, _converges,
                 f"falls >= {CONVERGENCE_FACTOR:g}x per decade to the float32 floor")


HEIGHTS = (1e-1, 1e-2, 1e-4, 1e-6, 0.0)


def _bulb_above_floor(height: float) -> Scene:
    """An inverse-square bulb (kc = 0) `height` above the floor: d -> 0 under it."""
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=(Light(type=LightType.POINT, position=(0.013, height, 0.007),
                      attenuation=(0.0, 0.0, 1.0), intensity=0.2),),
        objects=(FLOOR,),
    )


def _lit_area(frames: Sequence[FrameLike]) -> list[float]:
    """Pixels clearly above the ambient floor (0.2 · ka · Ia ~ 0.04)."""
    return [float((f.gpu.max(axis=-1)[f.mask] > 0.1).sum()) for f in frames]


def _shrinks_to_nothing(values: Sequence[float], areas: Sequence[float]) -> str | None:
    # N·L·att = h / (h² + r²)^1.5 holds the energy but not the clamped area,
    # ~π h^(2/3): the lit spot must shrink as the bulb sinks, and vanish on it.
    for (h0, a0), (h1, a1) in itertools.pairwise(zip(values, areas, strict=True)):
        if a1 > a0:
            return f"lit area grows from {a0:g} to {a1:g} px as the bulb sinks {h0:g} -> {h1:g}"
    if areas[-1] != 0:
        return f"a bulb on the surface lights {areas[-1]:g} px (N·L = 0 everywhere)"
    return None


def bulb_sweep() -> Sweep:
    cases = tuple(_case(f"bulb at height {h:g}", _bulb_above_floor(h),
                        "1/d² with kc = 0: relative errors of a few u; 2e-4")
                  for h in HEIGHTS)
    return Sweep("light onto the surface", "height", HEIGHTS, cases, "lit area (px)",
                 _lit_area, _shrinks_to_nothing, "shrinks, nothing lit at d = 0")


# ---------------------------------------------------------------- single cases


def _light_on_vertex() -> Scene:
    """kc = 0 and the bulb exactly on a vertex, lit per vertex: d = 0 there, and
    1/0 = inf times the zero blue of kd is NaN unless attenuation is guarded."""
    return Scene(
        camera=OVERHEAD,
        shading=Shading(frequency=Frequency.GOURAUD),
        lights=(Light(type=LightType.POINT, position=(0.0, 0.0, 0.0),
                      attenuation=(0.0, 0.0, 1.0)),),
        objects=(dataclasses.replace(FLOOR, material=Material(kd=(1.0, 0.5, 0.0))),),
    )


def _light_inside() -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 0.5, 3.5)),
        shading=PHONG,
        lights=(Light(type=LightType.POINT, position=(0.1, 0.0, 0.0),
                      attenuation=(0.0, 0.0, 1.0)),),
        objects=(_sphere(),),
    )


def _point_over_floor(attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0),
                      intensity: float = 1.0) -> Scene:
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=(Light(type=LightType.POINT, position=(0.3, 1.0, 0.2), attenuation=attenuation,
                      intensity=intensity),),
        objects=(dataclasses.replace(FLOOR, material=SHINY),),
    )


def _broken_normals() -> MeshData:
    """A sphere whose normals are zero, NaN or five times too long in places."""
    good = build_mesh("sphere", 32)
    normals = np.array(good.normals)
    normals[::5] *= 5.0
    normals[::7] = 0.0
    normals[3::11] = np.nan
    return MeshData(good.positions, normals, good.triangles)


def _with_degenerate_triangles() -> MeshData:
    """A sphere with zero-area triangles added: repeated and collinear corners."""
    good = build_mesh("sphere", 32)
    t = good.triangles
    mids = (good.positions[t[:40, 0]] + good.positions[t[:40, 1]]) / 2.0
    base = len(good.positions)
    repeated = np.stack([t[:40, 0], t[:40, 0], t[:40, 1]], axis=1)
    collinear = np.stack([t[:40, 0], base + np.arange(40), t[:40, 1]], axis=1)
    positions = np.concatenate([good.positions, mids])
    normals = np.concatenate([good.normals, mids / np.linalg.norm(mids, axis=1, keepdims=True)])
    return MeshData(positions, normals, np.concatenate([t, repeated, collinear]))


def _spot(cutoff: float, exponent: float) -> Scene:
    """A spot straight above the floor's centre, pointing down; the image has
    an odd size so that its middle pixel's ray runs exactly along the axis."""
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=(Light(type=LightType.SPOT, position=(0.0, 1.5, 0.0), direction=(0.0, -1.0, 0.0),
                      spot_cutoff=cutoff, spot_exponent=exponent),),
        objects=(FLOOR,),
    )


def _mirror_viewer() -> Scene:
    """A tilted plane, the sun and the (infinite) viewer both along its normal:
    R = V exactly in real numbers, R·V = 1 ± a few u in float32, and at
    n = 1e5 a cosine rounded above 1 would be raised to 1.01."""
    tilt = 30.0
    normal = (0.0, math.cos(math.radians(tilt)), math.sin(math.radians(tilt)))
    return Scene(
        camera=Camera(eye=(3 * normal[0], 3 * normal[1], 3 * normal[2]), up=(0.0, 0.0, -1.0),
                      fov_y=30.0),
        shading=dataclasses.replace(PHONG, specular=SpecularModel.PHONG),
        lights=(Light(direction=(-normal[0], -normal[1], -normal[2])),),
        objects=(SceneObject(mesh="plane", resolution=4, transform=Transform(rotation=(tilt, 0, 0)),
                             material=Material(kd=(0.3, 0.3, 0.3), ks=(0.5, 0.5, 0.5),
                                               shininess=1e5)),),
    )


def _eight_lights(intensity: float) -> Scene:
    ring = [(1.2 * math.cos(k * math.pi / 4), 1.0, 1.2 * math.sin(k * math.pi / 4))
            for k in range(MAX_LIGHTS)]
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=tuple(Light(type=LightType.POINT, position=p, intensity=intensity,
                           color=(1.0, 0.9, 0.8)) for p in ring),
        objects=(dataclasses.replace(FLOOR, material=SHINY),),
    )


def _scaled(scale: tuple[float, float, float], rotation: tuple[float, float, float]) -> Scene:
    """A sphere squashed 1000:1 into a lens (the normal matrix stretches its
    normals 1000:1 back), turned so that its lit face is seen."""
    return Scene(
        camera=Camera(eye=(0.5, 2.0, 3.0)),
        shading=PHONG,
        lights=(Light(direction=(-0.3, -1.0, -0.4), intensity=0.5),
                Light(type=LightType.POINT, position=(1.0, 1.0, 1.5), color=(0.4, 0.5, 0.9),
                      intensity=0.5)),
        objects=(_sphere(resolution=64, transform=Transform(scale=scale, rotation=rotation)),),
    )


def _deep_depth() -> Scene:
    """near 1e-4, far 1e6: the 24-bit depth resolves Δz = z²/(near·2^24) ~
    1e-2 at z = 4 (docs); the sphere floats 0.4 above the floor, far more."""
    return Scene(
        camera=Camera(eye=(0.3, 1.2, 4.0), target=(0.0, -0.2, 0.0), near=1e-4, far=1e6),
        shading=PHONG,
        lights=(Light(direction=(-0.3, -1.0, -0.5)),),
        objects=(_sphere(resolution=48),
                 dataclasses.replace(FLOOR, transform=Transform(position=(0.0, -1.4, 0.0),
                                                                scale=(3.0, 1.0, 3.0)))),
    )


def _camera_on_sphere() -> Scene:
    """The eye exactly on the unit sphere, looking in: the near plane cuts the
    front away and the inside of the far side shows (lit from both sides)."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 1.0), target=(0.0, 0.0, 0.0), fov_y=60.0),
        shading=dataclasses.replace(PHONG, sides=Sides.TWO),
        lights=(Light(type=LightType.POINT, position=(0.2, 0.3, 0.0)),),
        objects=(_sphere(),),
    )


def _camera_on_floor() -> Scene:
    """The eye exactly in the floor's plane: the floor is seen edge-on (no
    pixels in either code) and the sphere above it is drawn as usual."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.5), target=(0.0, 0.8, 0.0)),
        shading=PHONG,
        lights=(Light(direction=(-0.3, -1.0, -0.5)),),
        objects=(_sphere(transform=Transform(position=(0.0, 1.2, 0.0))),
                 dataclasses.replace(FLOOR, transform=Transform(scale=(3.0, 1.0, 3.0)))),
    )


def single_cases() -> tuple[Case, ...]:
    base = "2e-4 (ordinary float32 depth)"
    warn = 1e3
    return (
        _case("light on a vertex (d = 0, kc = 0)", _light_on_vertex(),
              "the guarded 1/d²: 2e-4"),
        _case("light inside the sphere", _light_inside(), "N·L < 0 everywhere: ambient only"),
        _case("attenuation inverse-square", _point_over_floor(attenuation=(0.0, 0.0, 1.0)), base),
        _case("attenuation huge (1e6)", _point_over_floor(attenuation=(1e6, 1e6, 1e6)),
              "a light of 1e-7: 2e-4 (absolute)"),
        _case("intensity 1e6 x attenuation 1e6",
              _point_over_floor(attenuation=(0.0, 0.0, 1e6), intensity=1e6),
              "1e6 / (1e6 d²): relative error of a few u; 2e-4"),
        _case("intensity 1e-8", _point_over_floor(intensity=1e-8), "ambient only: 2e-4"),
        _case("intensity 1e6", _point_over_floor(intensity=1e6),
              "N·L > 0.3 everywhere: saturated, 2e-4"),
        _case("intensity 1e6 unclamped", _point_over_floor(intensity=1e6),
              "relative to max(1, I): a few u each factor; 2e-4", clamp=False),
        _case("normals zero/NaN/non-unit, raw", Scene(shading=PHONG, objects=(_sphere(),)),
              "safe_normalize on both sides: 2e-4", mesh=_broken_normals()),
        _case("normals zero/NaN/non-unit, repaired", Scene(shading=PHONG, objects=(_sphere(),)),
              "a clean mesh after repair: 2e-4", mesh=_repaired(_broken_normals())),
        _case("degenerate triangles (flat)",
              Scene(shading=Shading(frequency=Frequency.FLAT), objects=(_sphere(),)),
              "zero-area triangles cover no pixel: 2e-4", mesh=_with_degenerate_triangles()),
        _case("non-uniform scale 1000:1", _scaled((1.5, 1.5e-3, 1.5), (20.0, 30.0, 0.0)),
              "M⁻ᵀ formed in float64, rounded once: 2e-4"),
        _case("non-uniform scale 1:1000", _scaled((1.2, 1.2, 1.2e-3), (-30.0, 15.0, 0.0)),
              "M⁻ᵀ formed in float64, rounded once: 2e-4"),
        _case("near 1e-4, far 1e6", _deep_depth(), "Δz ~ 1e-2 << 0.4 gap: 2e-4"),
        _case("camera on the sphere", _camera_on_sphere(), base),
        _case("camera in the floor's plane", _camera_on_floor(), base),
        _case("spot cutoff 0", _spot(0.0, 0.0), "a cone of no width lights nothing: 2e-4",
              size=(95, 95)),
        _case("spot cutoff 0.01 deg", _spot(0.01, 0.0),
              "float32 cos(0.01 deg) = 1: lights nothing in both codes; 2e-4", size=(95, 95)),
        _case("spot cutoff 1 deg", _spot(1.0, 0.0),
              "a 3-pixel disc, edge off the pixel centres; 2e-4", size=(95, 95)),
        _case("spot cutoff 90", _spot(90.0, 2.0), "2e-4 + p·2^-20", pow_error(2.0)),
        _case("Warn exponent 1e3", _spot(90.0, warn), "2e-4 + p·2^-20 (pow)", pow_error(warn)),
        _case("viewer in the mirror direction", _mirror_viewer(),
              "R·V = 1: x^n at x = 1 is exact once x <= 1; 2e-4 + n·2^-20 for the rest",
              0.5 * pow_error(1e5)),
        _case("every light off",
              dataclasses.replace(_point_over_floor(), lights=(
                  Light(enabled=False), Light(type=LightType.POINT, enabled=False))),
              "ambient only: 2e-4"),
        _case("8 lights at full intensity", _eight_lights(1e6), "clamped: 2e-4"),
        _case("8 lights unclamped", _eight_lights(1e6), "relative to max(1, I): 2e-4",
              clamp=False),
        _case("kd + ks > 1", Scene(
            camera=Camera(eye=(0.0, 0.5, 3.5)), shading=PHONG,
            lights=(Light(direction=(-0.3, -0.5, -1.0)),),
            objects=(_sphere(Material(ka=(1, 1, 1), kd=(1, 1, 1), ks=(1, 1, 1),
                                      shininess=20.0)),)), "clamped: 2e-4"),
    )


def _repaired(mesh: MeshData) -> MeshData:
    return repair(mesh, "catalogue sphere")[0]


def catalogue() -> Catalogue:
    return Catalogue(
        cases=single_cases(),
        sweeps=(shininess_sweep(), terminator_sweep(), convergence_sweep(), bulb_sweep()),
    )
