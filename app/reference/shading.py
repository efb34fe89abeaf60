"""The equation's sum over lights at any number of points (GLSL's `shade`):
app.reference.terms for the terms, app.reference.light_geometry for each light's vectors and
factors. The reference render, the pixel probe and the report's exact-geometry
shading all call these, so they show the same numbers by construction.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from app.arrays import BoolArray, FloatArray, IntArray
from app.model.scene import LightType, Material, Scene
from app.reference.light_geometry import LightGeometry, light_geometry
from app.reference.terms import finish, light_terms, view_vector

ArrayLike = npt.ArrayLike


@dataclass(frozen=True)
class TermImages:
    """The equation's four terms, each (..., 3); the per-light ambient
    ka ∘ Laᵢ is part of `ambient`, as the term switch treats it. The terms
    are never clamped; `clamp` says whether their total is (finish)."""

    emission: FloatArray
    ambient: FloatArray
    diffuse: FloatArray
    specular: FloatArray
    clamp: bool = False

    def total(self) -> FloatArray:
        return finish(self.emission + self.ambient + self.diffuse + self.specular, self.clamp)

    def fields(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        return self.emission, self.ambient, self.diffuse, self.specular

    @classmethod
    def of(cls, parts: Iterable[FloatArray], clamp: bool = False) -> TermImages:
        """From the four terms in fields() order."""
        emission, amb, dif, spec = parts
        return cls(emission, amb, dif, spec, clamp=clamp)


@dataclass(frozen=True)
class LightTerms:
    """One enabled light's share at the points: att · spot · (ka ∘ La,
    kd ∘ Ld · diffuse, ks ∘ Ls · specular), each switched as the scene says."""

    index: int  # into scene.lights
    geometry: LightGeometry
    ambient: FloatArray
    diffuse: FloatArray
    specular: FloatArray


@dataclass(frozen=True)
class Shaded:
    terms: TermImages
    lights: tuple[LightTerms, ...]  # filled only when asked (per_light=True)


def ambient(ka: ArrayLike, ia: ArrayLike) -> FloatArray:
    """ka ∘ Ia: light that has bounced around the room, the same everywhere."""
    return np.asarray(ka, dtype=np.float64) * np.asarray(ia, dtype=np.float64)


def shade(
    scene: Scene,
    material: Material,
    P: ArrayLike,  # noqa: N803 (the doc's symbols)
    N: ArrayLike,  # noqa: N803
    V: ArrayLike,  # noqa: N803
    front_facing: ArrayLike,
    *,
    per_light: bool = False,
) -> Shaded:
    """The equation at points P with unit normals N (as the mesh gives them,
    before any side flip), view vectors V and facing, all broadcast together.
    A single point (arrays (3,), a bool) gives terms of shape (3,)."""
    p, n, v, front = _broadcast(P, N, V, front_facing)
    shading = scene.shading
    switch = shading.terms
    amb, dif, spec = np.zeros(p.shape), np.zeros(p.shape), np.zeros(p.shape)
    ka, kd, ks = (np.asarray(c, dtype=np.float64) for c in (material.ka, material.kd, material.ks))
    lights: list[LightTerms] = []
    for index, light in enumerate(scene.lights):
        if not light.enabled or light.type is LightType.AMBIENT:
            continue  # an ambient light counts only through Ia (scene.ambient_intensity)
        g = light_geometry(light, shading.sides, p, n, v, front)
        la, ld, ls = light_terms(g.N, g.L, v, ka * np.asarray(light.ambient_rgb()),
                                 kd * np.asarray(light.diffuse_rgb()),
                                 ks * np.asarray(light.specular_rgb()),
                                 material.shininess, shading.specular)
        w = g.weight[..., None]
        la, ld, ls = w * la, w * ld, w * ls
        amb += la
        dif += ld
        spec += ls
        if per_light:
            lights.append(LightTerms(index, g, _switched(switch.ambient, la),
                                     _switched(switch.diffuse, ld), _switched(switch.specular, ls)))
    emission = np.broadcast_to(np.asarray(material.emission, dtype=np.float64), p.shape)
    terms = TermImages(
        emission=_switched(switch.emission, emission.copy()),
        ambient=_switched(switch.ambient, ambient(material.ka, scene.ambient_intensity()) + amb),
        diffuse=_switched(switch.diffuse, dif),
        specular=_switched(switch.specular, spec),
    )
    return Shaded(terms, tuple(lights))


def shade_terms(
    scene: Scene,
    material: Material,
    P: ArrayLike,  # noqa: N803
    N: ArrayLike,  # noqa: N803
    V: ArrayLike,  # noqa: N803
    front_facing: ArrayLike,
) -> TermImages:
    """shade(...).terms: the four terms at the points."""
    return shade(scene, material, P, N, V, front_facing).terms


def shade_objects(
    scene: Scene,
    object_of: IntArray,
    P: FloatArray,  # noqa: N803
    N: FloatArray,  # noqa: N803
    front: BoolArray,
    *,
    clamp: bool = False,
) -> TermImages:
    """shade_terms at points (k, 3), each with the material of its object
    (object_of: index into scene.objects) and V from app.reference.terms.view_vector;
    clamp=True: total() is clamped to [0, 1], as the frame stores it."""
    out = [np.zeros(P.shape) for _ in range(4)]
    for index in np.unique(object_of):
        mine = object_of == index
        material = scene.objects[int(index)].material
        here = P[mine]
        lit = shade_terms(scene, material, here, N[mine], view_vector(scene, here), front[mine])
        for whole, part in zip(out, lit.fields(), strict=True):
            whole[mine] = part
    return TermImages.of(out, clamp=clamp)


def _switched(on: bool, term: FloatArray) -> FloatArray:
    """[term] of the equation: the term, or zeros of its shape when switched off."""
    return term if on else np.zeros(term.shape)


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
