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


def case(name: str, scene: Scene, why: str, extra: float = 0.0, *,
          size: tuple[int, int] = DEFAULT_SIZE, mesh: MeshData | None = None,
          clamp: bool = True) -> Case:
    """A case whose tolerance is the base plus `extra`."""
    return Case(name, scene, BASE_TOLERANCE + extra, why, size=size, mesh=mesh, clamp=clamp)


def sphere(material: Material = SHINY, resolution: int = 48,
            transform: Transform | None = None) -> SceneObject:
    return SceneObject(mesh="sphere", resolution=resolution, material=material,
                       transform=transform or Transform())


