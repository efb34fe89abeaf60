"""Direct probes: the student's function evaluated on chosen inputs, held
against the float64 reference's function of the same name (app.reference.terms).

A rendered scene shows a term only where the scene's geometry puts its inputs;
some mistakes live where no picture can reach: N·L = 0 exactly, R·V < 0 under
a max that hides pow's undefined result, a light exactly behind. Each case
below is one such input, named by the condition it tests, and a failure says
the call, what came back and what was expected.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from app.grading.catalogue import Exercise
from app.model.scene import SpecularModel
from app.reference import terms

Vec = tuple[float, float, float]
TOLERANCE = 2e-4  # float32 against float64, on values of order 1: a few ulps, far below 1/255
RELATIVE = 2e-4


def _deg(angle: float) -> Vec:
    """The unit vector `angle` degrees from +z towards +x."""
    a = math.radians(angle)
    return (math.sin(a), 0.0, math.cos(a))


Z: Vec = (0.0, 0.0, 1.0)
L45 = _deg(45.0)
R45: Vec = (-L45[0], 0.0, L45[2])  # L45 mirrored about +z


@dataclass(frozen=True)
class Case:
    condition: str  # what the case tests, as the failure says it
    args: tuple[Any, ...]  # floats and 3-vectors, in the function's order


@dataclass(frozen=True)
class Probe:
    code: int  # shaders/probe.frag's PROBE
    outputs: int  # 1: a float, 3: a vec3, 4: a vec3 and the out float
    reference: Callable[..., np.ndarray]  # float64, same arguments
    cases: tuple[Case, ...]


def _specular_cases() -> tuple[Case, ...]:
    off = _deg(64.0)  # R45 . off < 0: the viewer beyond 90 degrees from the mirror direction
    return (
        Case("the mirror direction (R·V = 1)", (Z, L45, R45, 20.0)),
        Case("the viewer on the normal", (Z, L45, Z, 20.0)),
        Case("R·V < 0 (pow of a negative is undefined: clamp before pow)", (Z, L45, off, 2.5)),
        Case("R·V < 0 with a whole n", (Z, L45, off, 4.0)),
        Case("N·L = 0 exactly (the light in the surface's plane)", (Z, (1.0, 0.0, 0.0), Z, 8.0)),
        Case("a light behind the surface", (Z, (0.6, 0.0, -0.8), (-0.6, 0.0, 0.8), 8.0)),
        Case("n = 1", (Z, L45, _deg(-30.0), 1.0)),
        Case("a sharp highlight (n = 500) just off the mirror", (Z, L45, _deg(-43.0), 500.0)),
    )


def _phong(n: Any, l: Any, v: Any, s: Any) -> np.ndarray:  # noqa: E741
    return np.atleast_1d(terms.specular_phong(n, l, v, s))


def _blinn(n: Any, l: Any, v: Any, s: Any) -> np.ndarray:  # noqa: E741
    return np.atleast_1d(terms.specular_blinn(n, l, v, s))


PROBES: dict[str, Probe] = {
    "diffuse": Probe(1, 1, lambda n, to: np.atleast_1d(terms.diffuse(n, to)), (
        Case("the light head-on", (Z, Z)),
        Case("60 degrees", (Z, _deg(60.0))),
        Case("grazing light (89.5 degrees)", (Z, _deg(89.5))),
        Case("N·L = 0 exactly (the light in the surface's plane)", (Z, (1.0, 0.0, 0.0))),
        Case("a light behind the surface", (Z, (0.6, 0.0, -0.8))),
        Case("the light straight behind", (Z, (0.0, 0.0, -1.0))),
    )),
    "specular_phong": Probe(2, 1, _phong, _specular_cases()),
    "specular_blinn": Probe(3, 1, _blinn, (*_specular_cases(), Case(
        "N·H < 0 (pow of a negative is undefined: clamp before pow)",
        (Z, _deg(64.0), (-0.2, 0.0, -0.9798), 4.0)))),
    "attenuation": Probe(4, 1, lambda k, d: np.atleast_1d(terms.attenuation(k, d)), (
        Case("no attenuation (kc = 1)", ((1.0, 0.0, 0.0), 5.0)),
        Case("kc, kl and kq together", ((1.0, 0.5, 0.25), 2.0)),
        Case("kq alone, nearer than 1", ((0.0, 0.0, 1.0), 0.5)),
        Case("kl alone", ((0.0, 0.8, 0.0), 3.0)),
    )),
    "spot_warn": Probe(5, 1, lambda a, to, c, p: np.atleast_1d(terms.spot_warn(a, to, c, p)), (
        Case("on the spot's axis", ((0.0, 0.0, -1.0), Z, math.cos(math.radians(30)), 2.0)),
        Case("inside the cone", ((0.0, 0.0, -1.0), _deg(20.0), math.cos(math.radians(30)), 8.0)),
        Case("outside the cutoff", ((0.0, 0.0, -1.0), _deg(40.0), math.cos(math.radians(30)),
                                    8.0)),
        Case("p = 0 inside the cone", ((0.0, 0.0, -1.0), _deg(10.0), math.cos(math.radians(30)),
                                       0.0)),
    )),
    "to_light": Probe(6, 4, lambda q, p, n: _to_light(q, p, n), (
        Case("a light above the point", ((0.0, 3.0, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0))),
        Case("a light to the side", ((2.0, 1.0, 2.0), (0.5, 0.0, 0.0), Z)),
    )),
}


def _to_light(q: Any, p: Any, n: Any) -> np.ndarray:
    towards, d = terms.to_light(q, p, n)
    return np.concatenate([np.ravel(towards), np.ravel(d)])


def light_terms_probe(model: SpecularModel, shininess: float) -> Probe:
    """light_terms, with the scene's specular model and exponent (it calls specular())."""

    def reference(n: Any, l: Any, v: Any, la: Any, ld: Any, ls: Any) -> np.ndarray:  # noqa: E741
        parts = terms.light_terms(n, l, v, la, ld, ls, shininess, model)
        return np.asarray(sum(parts), dtype=np.float64)

    grey, bright = (0.2, 0.2, 0.2), (2.0, 1.5, 1.0)
    return Probe(7, 3, reference, (
        Case("a light in front", (Z, L45, R45, grey, (0.5, 0.5, 0.5), (0.3, 0.3, 0.3))),
        Case("a light behind the surface (only its ambient part)",
             (Z, (0.6, 0.0, -0.8), Z, grey, (0.5, 0.5, 0.5), (0.3, 0.3, 0.3))),
        Case("a light just behind the surface, the viewer near its mirror direction",
             (Z, (0.999, 0.0, -0.0447), (-0.95, 0.0, 0.3122), grey, (0.5, 0.5, 0.5),
              (0.8, 0.8, 0.8))),
        Case("a share above 1 (no clamping in one light's share)",
             (Z, Z, Z, bright, bright, bright)),
        Case("the viewer off the normal", (Z, L45, _deg(-60.0), grey, (0.5, 0.5, 0.5),
                                           (0.8, 0.8, 0.8))),
    ))


def probes_for(exercise: Exercise) -> dict[str, Probe]:
    """The probes of the exercise's own functions."""
    out = {name: PROBES[name] for name in sorted(exercise.names) if name in PROBES}
    if "light_terms" in exercise.names:
        material = exercise.scene.objects[0].material
        out["light_terms"] = light_terms_probe(exercise.scene.shading.specular,
                                               material.shininess)
    return out


def pack(cases: tuple[Case, ...]) -> np.ndarray:
    """(rows, cases, 4) float32: argument r of case i at [r, i]."""
    rows = max(len(c.args) for c in cases)
    out = np.zeros((rows, len(cases), 4), np.float32)
    for i, case in enumerate(cases):
        for r, value in enumerate(case.args):
            out[r, i, :3] = value if isinstance(value, tuple) else (value, 0.0, 0.0)
    return out


@dataclass(frozen=True)
class Miss:
    function: str
    case: Case
    got: list[float]
    expected: list[float]

    def text(self) -> str:
        args = ", ".join(_arg(a) for a in self.case.args)
        return (f"{self.function}({args}) gave {_arg(tuple(self.got))}, expected "
                f"{_arg(tuple(self.expected))}: {self.case.condition}")


def compare(function: str, probe: Probe, got: np.ndarray) -> list[Miss]:
    """Each case where the GPU's value of the student's function is not the reference's."""
    misses = []
    for case, row in zip(probe.cases, got, strict=True):
        with np.errstate(all="ignore"):
            expected = np.asarray(probe.reference(*case.args), dtype=np.float64).ravel()
        value = row[:probe.outputs].astype(np.float64)
        bad = ~np.isfinite(value) | (np.abs(value - expected) > TOLERANCE + RELATIVE
                                     * np.abs(expected))
        if bad.any():
            misses.append(Miss(function, case, [float(v) for v in value],
                               [float(v) for v in expected]))
    return misses


def _arg(value: Any) -> str:
    if isinstance(value, tuple):
        return "(" + ", ".join(_num(v) for v in value) + ")" if len(value) > 1 else _num(value[0])
    return _num(value)


def _num(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    if abs(x) >= 1e6:
        return f"{x:.3g}"
    return f"{x:.4g}"
