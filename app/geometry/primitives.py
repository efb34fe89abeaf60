"""The analytic meshes (sphere, torus, cube, plane) and the grid helpers the
teapot shares. Conventions: app.geometry.meshes' docstring."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from app.arrays import unit_rows
from app.geometry.mesh_data import DEGENERATE_AREA, MeshData
from app.model.limits import check_resolution

TORUS_MAJOR_RADIUS = 1.0
TORUS_MINOR_RADIUS = 0.35


# --------------------------------------------------------------------------
# Shared helpers


def grid_triangles(ids: np.ndarray) -> np.ndarray:
    """Two triangles per cell of a (rows, cols) grid of vertex ids, u along axis 1.

    (p[i, j], p[i, j+1], p[i+1, j]) and (p[i, j+1], p[i+1, j+1], p[i+1, j]) both
    wind around dP/du x dP/dv, so a parametrisation whose cross product points
    outwards gives counter-clockwise triangles seen from outside.
    """
    a, b = ids[:-1, :-1], ids[:-1, 1:]
    c, d = ids[1:, :-1], ids[1:, 1:]
    cells = np.stack([np.stack([a, b, c], axis=-1), np.stack([b, d, c], axis=-1)], axis=-2)
    return cells.reshape(-1, 3).astype(np.int64)


def wrapped_ids(rows: int, cols: int, start: int = 0) -> np.ndarray:
    """Ids of a rows x cols grid with the first column repeated after the last (a closed loop)."""
    ids = start + np.arange(rows * cols, dtype=np.int64).reshape(rows, cols)
    return np.concatenate([ids, ids[:, :1]], axis=1)


def concat(parts: Sequence[MeshData]) -> MeshData:
    offsets = np.cumsum([0] + [len(p.positions) for p in parts[:-1]])
    return MeshData(
        np.concatenate([p.positions for p in parts]),
        np.concatenate([p.normals for p in parts]),
        np.concatenate([p.triangles + off for p, off in zip(parts, offsets, strict=True)]),
    )


def without_degenerate(mesh: MeshData) -> MeshData:
    """Drop zero-area triangles (collapsed grid cells) and the vertices only they used."""
    a, b, c = (mesh.positions[mesh.triangles[:, k]] for k in range(3))
    doubled_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    extent = np.ptp(mesh.positions, axis=0).max()
    triangles = mesh.triangles[doubled_area > 2.0 * DEGENERATE_AREA * extent**2]
    used, remapped = np.unique(triangles, return_inverse=True)
    return MeshData(mesh.positions[used], mesh.normals[used], remapped.reshape(-1, 3))


# --------------------------------------------------------------------------
# Analytic shapes


def sphere(segments: int) -> MeshData:
    """The unit sphere, normal = position, y through the poles.

    ``segments`` round the equator and segments // 2 (at least 2) bands from
    pole to pole, so the quads are about square; the bands at the poles are
    triangle fans round a single pole vertex, with no zero-area triangles.
    """
    segments = check_resolution("sphere", segments)
    rings = max(2, segments // 2)
    # v runs south to north and u eastwards (x = cos, z = -sin): dP/du x dP/dv points out.
    latitude = np.linspace(-np.pi / 2, np.pi / 2, rings + 1)[1:-1, None]
    longitude = np.arange(segments) * (2.0 * np.pi / segments)
    ring_points = np.stack(
        np.broadcast_arrays(
            np.cos(latitude) * np.cos(longitude),
            np.sin(latitude),
            -np.cos(latitude) * np.sin(longitude),
        ),
        axis=-1,
    ).reshape(-1, 3)
    # One vertex per pole: the cells touching it collapse to triangle fans once
    # the triangles with a repeated corner are dropped.
    positions = np.concatenate([[[0.0, -1.0, 0.0]], ring_points, [[0.0, 1.0, 0.0]]])
    ids = np.empty((rings + 1, segments + 1), dtype=np.int64)
    ids[0] = 0
    ids[1:-1] = wrapped_ids(rings - 1, segments, start=1)
    ids[-1] = len(positions) - 1
    triangles = grid_triangles(ids)
    fan = (triangles[:, 0] != triangles[:, 1]) & (triangles[:, 1] != triangles[:, 2])
    fan &= triangles[:, 2] != triangles[:, 0]
    positions = unit_rows(positions)
    return MeshData(positions, positions.copy(), triangles[fan])


def torus(segments: int) -> MeshData:
    """A torus in the xz plane round the y axis: major radius 1.0, minor radius 0.35.

    ``segments`` round the y axis and max(3, segments // 2) round the tube.
    """
    segments = check_resolution("torus", segments)
    tube = max(3, segments // 2)
    phi = np.arange(segments) * (2.0 * np.pi / segments)  # u: round the y axis
    theta = np.arange(tube)[:, None] * (2.0 * np.pi / tube)  # v: round the tube
    # The tube's outward normal; the point is the tube's centre plus r times it.
    normals = np.stack(
        np.broadcast_arrays(
            np.cos(theta) * np.cos(phi), np.sin(theta), -np.cos(theta) * np.sin(phi)
        ),
        axis=-1,
    ).reshape(-1, 3)
    centres = np.stack(
        np.broadcast_arrays(np.cos(phi), np.zeros_like(theta), -np.sin(phi)), axis=-1
    ).reshape(-1, 3)
    positions = TORUS_MAJOR_RADIUS * centres + TORUS_MINOR_RADIUS * normals
    ids = wrapped_ids(tube, segments)
    ids = np.concatenate([ids, ids[:1]], axis=0)  # the tube closes too
    return MeshData(positions, normals, grid_triangles(ids))


def _square(normal: Sequence[float], u: Sequence[float], v: Sequence[float], n: int) -> MeshData:
    """The square [-1, 1]^2 spanned by u and v at distance 1 along ``normal`` = u x v."""
    s = np.linspace(-1.0, 1.0, n + 1)
    positions = (
        np.asarray(normal, dtype=np.float64)
        + s[None, :, None] * np.asarray(u, dtype=np.float64)
        + s[:, None, None] * np.asarray(v, dtype=np.float64)
    ).reshape(-1, 3)
    normals = np.broadcast_to(np.asarray(normal, dtype=np.float64), positions.shape)
    ids = np.arange((n + 1) ** 2, dtype=np.int64).reshape(n + 1, n + 1)
    return MeshData(positions, normals, grid_triangles(ids))


# (normal, u, v) with u x v = normal, so every face winds counter-clockwise seen from outside.
_X, _Y, _Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
_NX, _NY, _NZ = (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)
_CUBE_FACES = (
    (_X, _Y, _Z), (_NX, _Z, _Y), (_Y, _Z, _X), (_NY, _X, _Z), (_Z, _X, _Y), (_NZ, _Y, _X)
)


def cube(subdivisions: int) -> MeshData:
    """The cube [-1, 1]^3, each face its own vertices (flat normals) and n x n quads."""
    n = check_resolution("cube", subdivisions)
    return concat([_square(normal, u, v, n) for normal, u, v in _CUBE_FACES])


def plane(subdivisions: int) -> MeshData:
    """The square [-1, 1] in x and z at y = 0, facing +y, in n x n quads.

    The subdivision matters: per-vertex lighting by a point light needs vertices
    near the highlight, not just the four corners.
    """
    n = check_resolution("plane", subdivisions)
    square = _square(_Y, _Z, _X, n)
    return MeshData(square.positions - np.asarray(_Y), square.normals, square.triangles)
