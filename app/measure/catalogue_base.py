"""The stability catalogue's vocabulary: its tolerances, Case, Sweep and
Catalogue, and the building blocks its scenes share (the catalogue itself:
app.measure.catalogue).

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

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt

from app.geometry.meshes import MeshData
from app.model import floors
from app.model.scene import (
    Camera,
    Frequency,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    Transform,
)

U32 = 2.0**-24  # float32's unit roundoff
LN2 = math.log(2.0)
# The float32 frame against the float64 reference for ordinary scenes: 2e-4,
# about 3400 u. The equation is some 30 float32 operations deep, each adding
# at most ~1 u relative to a value of order 1 (~2e-6 in all), but
# interpolation dominates: llvmpipe snaps vertices to 1/256 pixel, moving a
# pixel's barycentrics by (1/256) / (triangle width in pixels), ~4e-4 for a
# 10-pixel triangle, and a normal turning 0.1 rad across it then moves N·L by
# ~4e-5. 2e-4 is 1/20 of one 8-bit level.
BASE_TOLERANCE = 2e-4
# pow(x, n) = exp2(t), t = n·log2 x, in float32 (GLSL). Its error is best
# said as a relative error of y = x^n at y itself (ln y = t·ln 2), in three
# parts, each a number of float32's u or of the GLSL specification's bounds:
# - log2's error near x = 1 is *absolute*: GLSL allows 2^-21 on [0.5, 2] (3
#   ulp outside); llvmpipe measures 3.1 u, with log2(1) = 0 exactly (issue 27:
#   every float32 in [0.5, 1]). A relative bound on log2 does not hold: for x
#   one ulp below 1 llvmpipe's log2 is 73 % off. t carries n times that
#   absolute error, so y carries n·ln2·2^-21 relative *whatever its value*:
#   1.27 % measured for exact float32 inputs at n = 1e5, 2.1 u per unit of n.
# - x itself, a dot of renormalised float32 vectors, carries COSINE_ERROR_U u
#   (absolute), and d(ln y) = n·dx/x: n times again.
# - the rest grows with |t| (n·log2 x rounds by |t|·u, log2's 3 ulp outside
#   [0.5, 2] are 6u·|t|, exp2 is within (3 + 2|t|) ulp, an ulp at most 2u
#   relative) and is a few u: |ln y| times about 13 u, far below the 1 % of
#   |ln y| by which a 1 % change of n moves ln y.
LOG2_ABS_ERROR = 2.0**-21
COSINE_ERROR_U = 8.0
# t's rounding (1 u) plus log2's 3 ulp relative outside [0.5, 2] (6 u), per |t|.
T_ERROR_U = 7.0
EXP2_ULPS = 3.0  # exp2: (EXP2_ULPS + 2|t|) ulp of its result
ULP_U = 2.0  # an ulp of a float32 is at most 2 u of its value
# The products around pow (ks·Ls·att, the sum): a few roundings of the result.
PRODUCTS_U = 4.0
# The smallest normal float32: llvmpipe flushes anything below it to 0.
FLOAT32_MIN_NORMAL = 2.0**-126
# llvmpipe snaps vertices to 1/256 pixel: an interpolated normal is off by
# this much of a pixel's worth of normal turn.
VERTEX_SNAP_PX = 1.0 / 256.0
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


def pow_relative_error(exponent: float, ln_y: npt.ArrayLike,
                       x_error: npt.ArrayLike = COSINE_ERROR_U * U32) -> npt.NDArray[np.float64]:
    """The bound on |Δy| / y for y = x^n (n = `exponent` > 0) computed in
    float32 as exp2(n·log2 x), at each value's own ln y <= 0, x carrying
    `x_error` (absolute; default: COSINE_ERROR_U u)."""
    ln_y = np.minimum(np.asarray(ln_y, dtype=np.float64), 0.0)
    t = -ln_y / LN2  # |t|, t = n·log2 x
    x = np.exp(ln_y / exponent)
    with np.errstate(divide="ignore"):
        from_x = exponent * (LN2 * LOG2_ABS_ERROR + np.asarray(x_error) / x)
    from_t = LN2 * t * T_ERROR_U * U32 + (EXP2_ULPS + 2.0 * t) * ULP_U * U32
    out: npt.NDArray[np.float64] = from_x + from_t + PRODUCTS_U * U32
    return out


def pow_error(exponent: float) -> float:
    """The bound on |Δ(x^n)| over x in [0, 1] (pow_relative_error times y, at
    its largest), at most 1: n·(ln2·2^-21 + 8u) + (7 + 4/ln2)·u/e + 10u,
    since y·|ln y| <= 1/e. 0 for n = 0 (pow_guarded answers 1 exactly). For
    n < 1 the pixels with x within a few u of 0, where x^n jumps from 0 to
    nearly 1, are discontinuity pixels (DISCONTINUITY_PIXELS), not this."""
    if exponent == 0.0:
        return 0.0
    n_part = exponent * (LN2 * LOG2_ABS_ERROR + COSINE_ERROR_U * U32)
    t_part = (T_ERROR_U + 2.0 * ULP_U / LN2) * U32 / math.e
    return min(1.0, n_part + t_part + (EXP2_ULPS * ULP_U + PRODUCTS_U) * U32)


@dataclass(frozen=True)
class Highlight:
    """A case whose picture is x^n alone (ks·Ls = 1, no other term): each pixel
    is held to pow's float32 bound at its own value (highlight_bound), which a
    scalar tolerance, set by the brightest pixel, cannot do: at n = 1e5 float32
    leaves the peak 8 % uncertain, while a 1 % change of n moves the tail
    (|ln y| > 10) by more than that."""

    exponent: float
    # The most the normal turns from one pixel to the next (rad), for the
    # error of vertex snapping in x.
    normal_step: float


def highlight_bound(h: Highlight, truth: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """|GPU - reference| allowed at each pixel of a Highlight case, `truth`
    the reference's values: y · pow_relative_error at y, x's error being
    COSINE_ERROR_U u plus vertex snapping (a normal off by VERTEX_SNAP_PX of
    `normal_step` turns Phong's R by twice that: dx <= 2·dθ·sqrt(1 - x²)),
    plus FLOAT32_MIN_NORMAL (a value below it is flushed to 0)."""
    y = np.clip(np.asarray(truth, dtype=np.float64), 0.0, 1.0)
    if h.exponent == 0.0:  # pow_guarded's 1, exactly; the products round it
        return y * PRODUCTS_U * U32 + FLOAT32_MIN_NORMAL
    with np.errstate(divide="ignore"):
        ln_y = np.where(y > 0.0, np.log(np.maximum(y, np.finfo(np.float64).tiny)), 0.0)
    x = np.exp(ln_y / h.exponent)
    snap = 2.0 * VERTEX_SNAP_PX * h.normal_step * np.sqrt(np.maximum(0.0, 1.0 - x * x))
    rel = pow_relative_error(h.exponent, ln_y, COSINE_ERROR_U * U32 + snap)
    return y * rel + FLOAT32_MIN_NORMAL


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
    # The picture is x^n alone: each pixel is also held to pow's bound at its value.
    highlight: Highlight | None = None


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


def case(name: str, scene: Scene, why: str, extra: float = 0.0, *,
          size: tuple[int, int] = DEFAULT_SIZE, mesh: MeshData | None = None,
          clamp: bool = True) -> Case:
    """A case whose tolerance is the base plus `extra`."""
    return Case(name, scene, BASE_TOLERANCE + extra, why, size=size, mesh=mesh, clamp=clamp)


def sphere(material: Material = SHINY, resolution: int = 48,
            transform: Transform | None = None) -> SceneObject:
    return SceneObject(mesh="sphere", resolution=resolution, material=material,
                       transform=transform or Transform())


