"""The mesh catalogue: triangle meshes with normals a lighting model can trust.

Every mesh is y up and counter-clockwise seen from outside (OpenGL's default
front face), so the geometric normal ``cross(b - a, c - a)`` of each triangle
points out of the surface, and each vertex normal is the exact normal of the
smooth surface the mesh approximates (flat faces for the cube and the plane).

The surfaces are built from a parametrisation P(u, v) sampled on a grid whose
axis 1 is u and axis 0 is v. ``app.geometry.primitives.grid_triangles`` splits each
grid cell so that the winding follows dP/du x dP/dv; each builder picks u and v so that this
cross product points outwards, which the tests check through the signed volume.

The builders live in app.geometry.primitives (sphere, torus, cube, plane), app.geometry.teapot
and app.geometry.glu_sphere; MeshData and repair in app.geometry.mesh_data; the kinds and
resolution limits in app.model.limits. Their names stay importable from here.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING

from app.geometry import glu_sphere
from app.geometry.mesh_data import MeshData, MeshInputWarning, repair, repaired
from app.geometry.primitives import (
    TORUS_MAJOR_RADIUS,
    TORUS_MINOR_RADIUS,
    cube,
    plane,
    sphere,
    torus,
)
from app.geometry.teapot import teapot
from app.model.limits import (
    DEFAULT_RESOLUTION,
    MAX_RESOLUTION,
    MAX_RESOLUTION_OF,
    MESH_KINDS,
    MIN_RESOLUTION,
    check_glu_counts,
    check_resolution,
)

if TYPE_CHECKING:
    from app.model.scene import SceneObject

__all__ = [
    "DEFAULT_RESOLUTION", "MAX_RESOLUTION", "MAX_RESOLUTION_OF", "MESH_KINDS", "MIN_RESOLUTION",
    "TORUS_MAJOR_RADIUS", "TORUS_MINOR_RADIUS", "MeshData", "MeshInputWarning", "build_mesh",
    "cube", "glu_sphere_mesh", "is_glu_sphere", "mesh_key", "object_mesh", "plane", "repair",
    "repaired", "sphere", "teapot", "torus",
]


# --------------------------------------------------------------------------
# Entry point


def build_mesh(kind: str, resolution: int) -> MeshData:
    """The mesh of ``kind`` at ``resolution``, shared: its arrays are read-only."""
    if kind not in _BUILDERS:
        raise ValueError(f"unknown mesh kind {kind!r}; expected one of {', '.join(MESH_KINDS)}")
    # Checked before the cache, which would take True for 1 and 2.0 for 2.
    return _cached_mesh(kind, check_resolution(kind, resolution))


@functools.lru_cache(maxsize=32)
def _cached_mesh(kind: str, resolution: int) -> MeshData:
    mesh = _BUILDERS[kind](resolution)
    # Cached meshes are shared by every caller, so nobody may edit them in place.
    for array in (mesh.positions, mesh.normals, mesh.triangles):
        array.flags.writeable = False
    return mesh


def glu_sphere_mesh(slices: int, stacks: int) -> MeshData:
    """GLU's unit sphere (z through the poles), as gluSphere(q, 1.0, slices, stacks)
    draws it (app.geometry.glu_sphere); shared and read-only like every built mesh."""
    problem = check_glu_counts(slices, stacks)
    if problem is not None or slices == 0:
        field, why = problem or ("slices", "expected slices and stacks")
        raise ValueError(f"GLU sphere {field}: {why}")
    return _cached_glu_sphere(slices, stacks)


@functools.lru_cache(maxsize=16)
def _cached_glu_sphere(slices: int, stacks: int) -> MeshData:
    positions, normals, triangles = glu_sphere.glu_sphere_arrays(slices, stacks)
    mesh = MeshData(positions, normals, triangles)
    for array in (mesh.positions, mesh.normals, mesh.triangles):
        array.flags.writeable = False
    return mesh


def is_glu_sphere(obj: SceneObject) -> bool:
    """The object is a sphere that names gluSphere's slices and stacks."""
    return obj.mesh == "sphere" and obj.slices > 0 and obj.stacks > 0


def object_mesh(obj: SceneObject) -> MeshData:
    """The mesh an object draws: GLU's sphere when it gives slices and stacks,
    a file's (app.geometry.mesh_files), else its kind at its resolution (the one place
    every consumer asks)."""
    if obj.mesh == "file":
        from app.geometry import mesh_files

        return mesh_files.mesh_of(obj)
    if is_glu_sphere(obj):
        return glu_sphere_mesh(obj.slices, obj.stacks)
    return build_mesh(obj.mesh, obj.resolution or DEFAULT_RESOLUTION[obj.mesh])


def mesh_key(obj: SceneObject) -> tuple[str, int, int, int]:
    """What decides an object's mesh: equal keys, the same `object_mesh`."""
    if obj.mesh == "file":
        from app.geometry import mesh_files

        return (mesh_files.identity(obj), 0, 0, 0)
    if is_glu_sphere(obj):
        return ("glu-sphere", 0, obj.slices, obj.stacks)
    return (obj.mesh, obj.resolution or DEFAULT_RESOLUTION[obj.mesh], 0, 0)



_BUILDERS: dict[str, Callable[[int], MeshData]] = {
    "sphere": sphere,
    "cube": cube,
    "torus": torus,
    "plane": plane,
    "teapot": teapot,
}
