"""From a ray's hit to the surface there: the point P, the normal N the
lighting uses, by barycentric interpolation of the world meshes (the weights
the ray cast gives are the perspective-correct ones a GPU uses). One copy for
the reference render, the pixel probe and the term views.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.arrays import FloatArray, IntArray
from app.model.scene import FlatNormal, Frequency, Scene
from app.reference.terms import safe_normalize
from app.reference.world_meshes import WorldMeshes


@dataclass(frozen=True)
class SurfaceSamples:
    point: FloatArray  # (n, 3) P, interpolated
    normal: FloatArray  # (n, 3) N as the lighting takes it, before any side flip
    object_of: IntArray  # (n,) index into scene.objects


def interpolate(values: FloatArray, bary: FloatArray) -> FloatArray:
    """Σₖ bary[:, k] · values[:, k]: values (n, 3 corners, 3), bary (n, 3)."""
    out: FloatArray = np.einsum("nk,nkc->nc", bary, values)
    return out


def flat_normals(scene: Scene, vertex_normals: FloatArray, triangles: IntArray,
                 face_normals: FloatArray) -> FloatArray:
    """(T, 3): the normal flat shading lights each triangle with (world space)."""
    if scene.shading.flat_normal is FlatNormal.VERTEX:
        return vertex_normals[triangles[:, 2]]  # OpenGL's provoking vertex is the last
    return face_normals


def surface_at(scene: Scene, world: WorldMeshes, triangle: IntArray,
               bary: FloatArray) -> SurfaceSamples:
    """P and N at hits (triangle (n,) into world.triangles, bary (n, 3)): the
    interpolated normal renormalised, or flat shading's normal for `flat`."""
    corners = world.triangles[triangle]
    point = interpolate(world.positions[corners], bary)
    if scene.shading.frequency is Frequency.FLAT:
        normal = flat_normals(scene, world.normals, corners, world.face_normals[triangle])
    else:
        normal = safe_normalize(interpolate(world.normals[corners], bary))
    return SurfaceSamples(point, normal, world.triangle_object[triangle])
