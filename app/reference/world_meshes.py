"""Every object's mesh in world space, concatenated: the one builder behind the
reference render, the pixel probe, the term views and the report, so that all
of them see the very triangles the GPU draws.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from app.arrays import FloatArray, IntArray
from app.geometry.meshes import MeshData, mesh_key, object_mesh
from app.model.scene import SceneObject
from app.model.transforms import model_matrix, normal_matrix
from app.reference.terms import safe_normalize


@dataclass(frozen=True, eq=False)
class WorldMeshes:
    """Triangles index the concatenated vertices."""

    positions: FloatArray  # (V, 3)
    normals: FloatArray  # (V, 3) unit, through the normal matrix
    vertex_object: IntArray  # (V,) index into scene.objects
    triangles: IntArray  # (T, 3) into positions
    face_normals: FloatArray  # (T, 3) unit, from the winding, through the normal matrix
    triangle_object: IntArray  # (T,) index into scene.objects
    triangle_local: IntArray  # (T,) index within that object's mesh

    @property
    def corners(self) -> FloatArray:
        """(T, 3, 3): corner k of triangle i."""
        return self.positions[self.triangles]


def world_meshes(objects: tuple[SceneObject, ...], mesh: MeshData | None = None) -> WorldMeshes:
    """The objects' meshes in world space; `mesh` is drawn for every object in
    place of its own (the check's broken meshes). Without `mesh` the result is
    cached on the (frozen, hashable) objects and read-only: hovering re-probes
    every frame while only the lights or the camera change, and a fine mesh
    costs more to transform than to cast."""
    if mesh is not None:
        return _build(objects, mesh)
    # The mesh keys too: a mesh file rewritten on disk is a new mesh.
    return _cached(objects, tuple(mesh_key(o) for o in objects))


@functools.lru_cache(maxsize=4)
def _cached(objects: tuple[SceneObject, ...], keys: tuple[object, ...]) -> WorldMeshes:
    del keys  # part of the cache key only
    world = _build(objects, None)
    # Shared through the cache: nobody may edit it in place.
    for name in ("positions", "normals", "vertex_object", "triangles", "face_normals",
                 "triangle_object", "triangle_local"):
        getattr(world, name).flags.writeable = False
    return world


def _build(objects: tuple[SceneObject, ...], given: MeshData | None) -> WorldMeshes:
    if not objects:
        empty = np.zeros((0, 3))
        none = np.zeros(0, dtype=np.int64)
        return WorldMeshes(empty, empty.copy(), none, np.zeros((0, 3), dtype=np.int64),
                           empty.copy(), none.copy(), none.copy())
    parts = [_object_in_world(i, obj, given) for i, obj in enumerate(objects)]
    offsets = np.cumsum([0] + [len(m.positions) for m in parts[:-1]])

    def join(name: str) -> np.ndarray:
        return np.concatenate([getattr(m, name) for m in parts])

    return WorldMeshes(
        positions=join("positions"),
        normals=join("normals"),
        vertex_object=join("vertex_object"),
        triangles=np.concatenate([m.triangles + o for m, o in zip(parts, offsets, strict=True)]),
        face_normals=join("face_normals"),
        triangle_object=join("triangle_object"),
        triangle_local=join("triangle_local"),
    )


def _object_in_world(index: int, obj: SceneObject, given: MeshData | None) -> WorldMeshes:
    # Meshes are cached: a fine sphere or the teapot costs more than casting it.
    mesh = given if given is not None else object_mesh(obj)
    model = model_matrix(obj.transform)
    # Row vectors: p_world = M p_obj becomes p @ M.T; normals go through M⁻ᵀ.
    to_world = normal_matrix(model).T
    n_vertices, n_triangles = len(mesh.positions), len(mesh.triangles)
    # A degenerate triangle's face normal is 0/0: NaN, which safe_normalize
    # turns into the zero vector (and no ray hits it anyway); say nothing.
    with np.errstate(invalid="ignore", divide="ignore"):
        faces = mesh.face_normals()
    return WorldMeshes(
        positions=mesh.positions @ model[:3, :3].T + model[:3, 3],
        normals=safe_normalize(mesh.normals @ to_world),
        vertex_object=np.full(n_vertices, index, dtype=np.int64),
        triangles=np.asarray(mesh.triangles, dtype=np.int64),
        face_normals=safe_normalize(faces @ to_world),
        triangle_object=np.full(n_triangles, index, dtype=np.int64),
        triangle_local=np.arange(n_triangles, dtype=np.int64),
    )
