"""The stability catalogue's sweeps: cases along one parameter, each with the
behaviour the picture must show along it (the judges are public: the tests
hold them to hand-made series)."""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence

import numpy as np

from app.arrays import unit3
from app.measure.catalogue_base import (
    BASE_TOLERANCE,
    CONVERGENCE_ERROR_U,
    CONVERGENCE_FACTOR,
    FLOOR,
    OVERHEAD,
    PHONG,
    SHINY,
    U32,
    Case,
    FrameLike,
    Highlight,
    Sweep,
    case,
    pow_error,
    sphere,
)
from app.model.scene import (
    Camera,
    Light,
    LightType,
    Material,
    Scene,
)


def _specular_only(shininess: float) -> Scene:
    """A zoomed-in sphere (2 degrees of view: ~1e-3 rad of normal per pixel)
    lit from the viewer, showing only its highlight: at n = 1e5 the half-height
    radius sqrt(2 ln2 / n) is ~4 pixels."""
    black = Material(ka=(0, 0, 0), kd=(0, 0, 0), ks=(1, 1, 1), shininess=shininess)
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.5), fov_y=2.0),
        shading=dataclasses.replace(PHONG, global_ambient=(0.0, 0.0, 0.0)),
        lights=(Light(direction=(0.0, 0.0, -1.0)),),
        objects=(sphere(black, resolution=256),),
    )


SHININESS = (0.0, 1e-6, 0.5, 1.0, 128.0, 1e3, 1e4, 1e5)


def _highlight_area(frames: Sequence[FrameLike]) -> list[float]:
    """Pixels brighter than half the peak of ks·Ls = 1."""
    return [float((f.gpu.max(axis=-1)[f.mask] > 0.5).sum()) for f in frames]


def shrinks(values: Sequence[float], areas: Sequence[float]) -> str | None:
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


# The normal's turn per pixel in _specular_only: 2 degrees over 96 pixels
# seen 2.5 from a unit sphere's front is 9e-4 rad; twice that.
SPECULAR_ONLY_NORMAL_STEP = 2e-3


def shininess_sweep() -> Sweep:
    cases = tuple(
        Case(f"shininess {n:g}", _specular_only(n), BASE_TOLERANCE + pow_error(n),
             f"2e-4 + n·(ln2·2^-21 + 8u) + ~1e-6 = {BASE_TOLERANCE + pow_error(n):.2g}; "
             "per pixel y·(n·(ln2·2^-21 + (8u + snap)/x) + 13u·|ln y|)",
             highlight=Highlight(n, SPECULAR_ONLY_NORMAL_STEP))
        for n in SHININESS
    )
    return Sweep("highlight vs shininess", "n", SHININESS, cases, "highlight area (px)",
                 _highlight_area, shrinks, "shrinks as n grows, still > 0 at 1e5")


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


def continuous_rising(values: Sequence[float], means: Sequence[float]) -> str | None:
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
        case(f"terminator N·L={s:+.0e}" if s else "terminator N·L=0", _grazing(s),
              "N exact on the plane, N·L rounded once: 2e-4")
        for s in TERMINATOR
    )
    return Sweep("terminator", "N·L", TERMINATOR, cases, "mean brightness", _mean_brightness,
                 continuous_rising, "rises, never jumps (Lipschitz kd·Ld)")


DISTANCES = (1e1, 1e2, 1e3, 1e4, 1e5, 1e6)
_SUN_WAY = unit3((0.4, 0.7, 0.6))  # from the scene towards the light


def _lit_from(light: Light) -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 0.5, 3.5)),
        shading=PHONG,
        lights=(light,),
        objects=(sphere(),),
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


def converges(values: Sequence[float], diffs: Sequence[float]) -> str | None:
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
    cases = tuple(case(f"point light at {d:g}", _far_point(d),
                        "float32 position quantum at 1e6 is 1/16: 6e-8 rad; 2e-4")
                  for d in DISTANCES)
    sun = case("directional (the limit)", _sun(), "the ordinary scene: 2e-4")
    return Sweep("point -> directional", "distance", DISTANCES, (*cases, sun),
                 "max |point - directional|", _difference_from_sun, converges,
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


def shrinks_to_nothing(values: Sequence[float], areas: Sequence[float]) -> str | None:
    # N·L·att = h / (h² + r²)^1.5 holds the energy but not the clamped area,
    # ~π h^(2/3): the lit spot must shrink as the bulb sinks, and vanish on it.
    for (h0, a0), (h1, a1) in itertools.pairwise(zip(values, areas, strict=True)):
        if a1 > a0:
            return f"lit area grows from {a0:g} to {a1:g} px as the bulb sinks {h0:g} -> {h1:g}"
    if areas[-1] != 0:
        return f"a bulb on the surface lights {areas[-1]:g} px (N·L = 0 everywhere)"
    return None


def bulb_sweep() -> Sweep:
    cases = tuple(case(f"bulb at height {h:g}", _bulb_above_floor(h),
                        "1/d² with kc = 0: relative errors of a few u; 2e-4")
                  for h in HEIGHTS)
    return Sweep("light onto the surface", "height", HEIGHTS, cases, "lit area (px)",
                 _lit_area, shrinks_to_nothing, "shrinks, nothing lit at d = 0")
