"""Triangle meshes in object space, with normals a lighting model can trust.

Every mesh is y up and counter-clockwise seen from outside (OpenGL's default
front face), so the geometric normal ``cross(b - a, c - a)`` of each triangle
points out of the surface, and each vertex normal is the exact normal of the
smooth surface the mesh approximates (flat faces for the cube and the plane).

The surfaces are built from a parametrisation P(u, v) sampled on a grid whose
axis 1 is u and axis 0 is v. ``_grid_triangles`` splits each grid cell so that
the winding follows dP/du x dP/dv; each builder picks u and v so that this
cross product points outwards, which the tests check through the signed volume.
"""

from __future__ import annotations

import functools
import operator
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from app import glu_sphere, teapot_data

if TYPE_CHECKING:
    from app.scene import SceneObject

if TYPE_CHECKING:
    from app.scene import SceneObject

MESH_KINDS: tuple[str, ...] = ("sphere", "cube", "torus", "plane", "teapot")
DEFAULT_RESOLUTION: dict[str, int] = {
    "sphere": 64,
    "cube": 1,
    "torus": 48,
    "plane": 16,
    "teapot": 10,
}
# A sphere or torus needs 3 segments around to enclose any volume at all.
MIN_RESOLUTION: dict[str, int] = {"sphere": 3, "cube": 1, "torus": 3, "plane": 1, "teapot": 1}
# The largest resolution of any kind (slider ends), and of each kind: past
# about a million triangles a mesh only costs memory (the teapot at 1024 would
# be 32 * 1025^2, some 34 million, vertices).
MAX_RESOLUTION = 1024
MAX_RESOLUTION_OF: dict[str, int] = {
    "sphere": 1024, "cube": 256, "torus": 1024, "plane": 1024, "teapot": 128,
}

TORUS_MAJOR_RADIUS = 1.0
TORUS_MINOR_RADIUS = 0.35

# A triangle whose area is below this fraction of the squared bounding-box side
# is a collapsed one (two corners on the same point), never a real sliver: the
# smallest real triangle, at resolution 1024 next to a pole, is about 1e-9.
_DEGENERATE_AREA = 1e-12
# How far (in parameter units) to step into a Bezier patch for the normal
# where its partial derivatives are parallel or zero.
_NORMAL_NUDGE = 1e-3


@dataclass(frozen=True, eq=False)
class MeshData:
    """An indexed triangle mesh. ``eq=False``: identity, since arrays do not compare."""

    positions: np.ndarray  # (V, 3) float64, object space
    normals: np.ndarray  # (V, 3) float64, unit length: the smooth (vertex) normals
    triangles: np.ndarray  # (T, 3) int64, counter-clockwise seen from outside

    def __post_init__(self) -> None:
        positions = np.ascontiguousarray(self.positions, dtype=np.float64)
        normals = np.ascontiguousarray(self.normals, dtype=np.float64)
        triangles = np.ascontiguousarray(self.triangles, dtype=np.int64)
        _check_shapes(positions, normals, triangles)
        # The dataclass is frozen to keep meshes immutable once built; only
        # normalising the inputs' dtypes may bypass that.
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "normals", normals)
        object.__setattr__(self, "triangles", triangles)

    def face_normals(self) -> np.ndarray:
        """(T, 3) unit geometric normals, from each triangle's winding."""
        a, b, c = (self.positions[self.triangles[:, k]] for k in range(3))
        return _unit(np.cross(b - a, c - a))

    def unwelded(self) -> MeshData:
        """Three vertices of its own per triangle, each with the face normal: flat shading."""
        corners = self.positions[self.triangles].reshape(-1, 3)
        normals = np.repeat(self.face_normals(), 3, axis=0)
        triangles = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        return MeshData(corners, normals, triangles)


def _check_shapes(positions: np.ndarray, normals: np.ndarray, triangles: np.ndarray) -> None:
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions must have shape (V, 3), got {positions.shape}")
    if normals.shape != positions.shape:
        raise ValueError(f"normals must have shape {positions.shape}, got {normals.shape}")
    if triangles.ndim != 2 or triangles.shape[1] != 3:
        raise ValueError(f"triangles must have shape (T, 3), got {triangles.shape}")
    if triangles.size and (triangles.min() < 0 or triangles.max() >= len(positions)):
        raise ValueError(f"triangle indices must lie in [0, {len(positions)})")


# --------------------------------------------------------------------------
# Mesh input: repaired, or rejected


class MeshInputWarning(UserWarning):
    """Mesh input that needed repair: the message says what was changed."""


# A stored normal whose length is this far from 1 was not meant to be unit:
# float64 generators land within 1e-15 of 1, a float32 round trip within 1e-7.
_UNIT_SLACK = 1e-6


def repair(mesh: MeshData, name: str = "mesh") -> tuple[MeshData, tuple[str, ...]]:
    """Mesh input made safe to light, and what was done to it (one line each).

    Non-finite positions are rejected (ValueError): nothing sensible can be
    drawn there. Degenerate triangles (zero area) are dropped: they cover no
    pixel, and their face normal is 0/0. A zero-length or NaN vertex normal is
    replaced by the area-weighted mean of the face normals around the vertex
    (the usual smooth normal); a non-unit one is rescaled to unit length. The
    generated meshes pass unchanged; the lighting code guards against what
    might still get through (safe_normalize), but repaired input is what makes
    a frame right rather than merely free of NaN."""
    positions = np.array(mesh.positions)
    if not np.isfinite(positions).all():
        bad = int((~np.isfinite(positions)).any(axis=1).sum())
        raise ValueError(f"{name}: {bad} vertex positions are not finite numbers")
    notes: list[str] = []
    a, b, c = (positions[mesh.triangles[:, k]] for k in range(3))
    doubled = np.cross(b - a, c - a)
    area = np.linalg.norm(doubled, axis=1)
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) else 0.0
    keep = area > 2.0 * _DEGENERATE_AREA * extent**2
    triangles = mesh.triangles[keep]
    if not keep.all():
        notes.append(f"{name}: dropped {int((~keep).sum())} degenerate (zero-area) triangles")

    normals = np.array(mesh.normals)
    length = np.linalg.norm(normals, axis=1)
    broken = ~np.isfinite(length) | (length == 0.0)
    off_unit = ~broken & (np.abs(length - 1.0) > _UNIT_SLACK)
    if off_unit.any():
        normals[off_unit] /= length[off_unit, None]
        notes.append(f"{name}: rescaled {int(off_unit.sum())} non-unit normals to unit length")
    if broken.any():
        # Each kept triangle adds its doubled-area normal to its three corners.
        smooth = np.zeros_like(positions)
        for k in range(3):
            np.add.at(smooth, triangles[:, k], doubled[keep])
        norm = np.linalg.norm(smooth, axis=1)
        fixable = broken & (norm > 0.0)
        normals[fixable] = smooth[fixable] / norm[fixable, None]
        # A vertex no triangle uses is never drawn: any unit normal will do.
        normals[broken & ~fixable] = (0.0, 1.0, 0.0)
        notes.append(
            f"{name}: replaced {int(broken.sum())} zero-length or NaN normals "
            "by the mean of the faces around them"
        )
    if not notes:
        return mesh, ()
    return MeshData(positions, normals, triangles), tuple(notes)


def repaired(mesh: MeshData, name: str = "mesh") -> MeshData:
    """`repair`, each change reported as a MeshInputWarning."""
    fixed, notes = repair(mesh, name)
    for note in notes:
        warnings.warn(note, MeshInputWarning, stacklevel=2)
    return fixed


# --------------------------------------------------------------------------
# Entry point


def build_mesh(kind: str, resolution: int) -> MeshData:
    """The mesh of ``kind`` at ``resolution``, shared: its arrays are read-only."""
    if kind not in _BUILDERS:
        raise ValueError(f"unknown mesh kind {kind!r}; expected one of {', '.join(MESH_KINDS)}")
    # Checked before the cache, which would take True for 1 and 2.0 for 2.
    return _cached_mesh(kind, _check_resolution(kind, resolution))


@functools.lru_cache(maxsize=32)
def _cached_mesh(kind: str, resolution: int) -> MeshData:
    mesh = _BUILDERS[kind](resolution)
    # Cached meshes are shared by every caller, so nobody may edit them in place.
    for array in (mesh.positions, mesh.normals, mesh.triangles):
        array.flags.writeable = False
    return mesh


def _check_resolution(kind: str, resolution: int) -> int:
    if isinstance(resolution, bool):
        raise TypeError(f"{kind} resolution must be an integer, got {resolution!r}")
    value = operator.index(resolution)  # any integer type; floats raise TypeError
    low = MIN_RESOLUTION[kind]
    high = MAX_RESOLUTION_OF[kind]
    if not low <= value <= high:
        raise ValueError(f"{kind} resolution must be in [{low}, {high}], got {resolution}")
    return value


def glu_sphere_mesh(slices: int, stacks: int) -> MeshData:
    """GLU's unit sphere (z through the poles), as gluSphere(q, 1.0, slices, stacks)
    draws it (app.glu_sphere); shared and read-only like every built mesh."""
    problem = glu_sphere.check_counts(slices, stacks)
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
    a file's (app.mesh_files), else its kind at its resolution (the one place
    every consumer asks)."""
    if obj.mesh == "file":
        from app import mesh_files

        return mesh_files.mesh_of(obj)
    if is_glu_sphere(obj):
        return glu_sphere_mesh(obj.slices, obj.stacks)
    return build_mesh(obj.mesh, obj.resolution or DEFAULT_RESOLUTION[obj.mesh])


def mesh_key(obj: SceneObject) -> tuple[str, int, int, int]:
    """What decides an object's mesh: equal keys, the same `object_mesh`."""
    if obj.mesh == "file":
        from app import mesh_files

        return (mesh_files.identity(obj), 0, 0, 0)
    if is_glu_sphere(obj):
        return ("glu-sphere", 0, obj.slices, obj.stacks)
    return (obj.mesh, obj.resolution or DEFAULT_RESOLUTION[obj.mesh], 0, 0)


# --------------------------------------------------------------------------
# Shared helpers


def _unit(vectors: np.ndarray) -> np.ndarray:
    unit: np.ndarray = vectors / np.linalg.norm(vectors, axis=-1, keepdims=True)
    return unit


def _grid_triangles(ids: np.ndarray) -> np.ndarray:
    """Two triangles per cell of a (rows, cols) grid of vertex ids, u along axis 1.

    (p[i, j], p[i, j+1], p[i+1, j]) and (p[i, j+1], p[i+1, j+1], p[i+1, j]) both
    wind around dP/du x dP/dv, so a parametrisation whose cross product points
    outwards gives counter-clockwise triangles seen from outside.
    """
    a, b = ids[:-1, :-1], ids[:-1, 1:]
    c, d = ids[1:, :-1], ids[1:, 1:]
    cells = np.stack([np.stack([a, b, c], axis=-1), np.stack([b, d, c], axis=-1)], axis=-2)
    return cells.reshape(-1, 3).astype(np.int64)


def _wrapped_ids(rows: int, cols: int, start: int = 0) -> np.ndarray:
    """Ids of a rows x cols grid with the first column repeated after the last (a closed loop)."""
    ids = start + np.arange(rows * cols, dtype=np.int64).reshape(rows, cols)
    return np.concatenate([ids, ids[:, :1]], axis=1)


def _concat(parts: Sequence[MeshData]) -> MeshData:
    offsets = np.cumsum([0] + [len(p.positions) for p in parts[:-1]])
    return MeshData(
        np.concatenate([p.positions for p in parts]),
        np.concatenate([p.normals for p in parts]),
        np.concatenate([p.triangles + off for p, off in zip(parts, offsets, strict=True)]),
    )


def _without_degenerate(mesh: MeshData) -> MeshData:
    """Drop zero-area triangles (collapsed grid cells) and the vertices only they used."""
    a, b, c = (mesh.positions[mesh.triangles[:, k]] for k in range(3))
    doubled_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    extent = np.ptp(mesh.positions, axis=0).max()
    triangles = mesh.triangles[doubled_area > 2.0 * _DEGENERATE_AREA * extent**2]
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
    segments = _check_resolution("sphere", segments)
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
    ids[1:-1] = _wrapped_ids(rings - 1, segments, start=1)
    ids[-1] = len(positions) - 1
    triangles = _grid_triangles(ids)
    fan = (triangles[:, 0] != triangles[:, 1]) & (triangles[:, 1] != triangles[:, 2])
    fan &= triangles[:, 2] != triangles[:, 0]
    positions = _unit(positions)
    return MeshData(positions, positions.copy(), triangles[fan])


def torus(segments: int) -> MeshData:
    """A torus in the xz plane round the y axis: major radius 1.0, minor radius 0.35.

    ``segments`` round the y axis and max(3, segments // 2) round the tube.
    """
    segments = _check_resolution("torus", segments)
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
    ids = _wrapped_ids(tube, segments)
    ids = np.concatenate([ids, ids[:1]], axis=0)  # the tube closes too
    return MeshData(positions, normals, _grid_triangles(ids))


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
    return MeshData(positions, normals, _grid_triangles(ids))


# (normal, u, v) with u x v = normal, so every face winds counter-clockwise seen from outside.
_X, _Y, _Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
_NX, _NY, _NZ = (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)
_CUBE_FACES = (
    (_X, _Y, _Z), (_NX, _Z, _Y), (_Y, _Z, _X), (_NY, _X, _Z), (_Z, _X, _Y), (_NZ, _Y, _X)
)


def cube(subdivisions: int) -> MeshData:
    """The cube [-1, 1]^3, each face its own vertices (flat normals) and n x n quads."""
    n = _check_resolution("cube", subdivisions)
    return _concat([_square(normal, u, v, n) for normal, u, v in _CUBE_FACES])


def plane(subdivisions: int) -> MeshData:
    """The square [-1, 1] in x and z at y = 0, facing +y, in n x n quads.

    The subdivision matters: per-vertex lighting by a point light needs vertices
    near the highlight, not just the four corners.
    """
    n = _check_resolution("plane", subdivisions)
    square = _square(_Y, _Z, _X, n)
    return MeshData(square.positions - np.asarray(_Y), square.normals, square.triangles)


# --------------------------------------------------------------------------
# The Utah teapot


def teapot(resolution: int) -> MeshData:
    """Newell's 32 Bezier patches, each tessellated resolution x resolution; box side 2 at 0."""
    n = _check_resolution("teapot", resolution)
    # Patches stay separate (seams are duplicated vertices): the patches meet
    # with matching normals anyway, and welding would gain nothing for lighting.
    mesh = _concat([_tessellate_patch(grid, n) for grid in _teapot_grids()])
    low, high = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    # A uniform scale changes no normal's direction.
    positions = (mesh.positions - (low + high) / 2.0) * (2.0 / (high - low).max())
    return _without_degenerate(MeshData(positions, mesh.normals, mesh.triangles))


@functools.cache
def _teapot_grids() -> np.ndarray:
    """(32, 4, 4, 3) control grids, y up, each patch oriented so dS/du x dS/dv points out."""
    points = np.asarray(teapot_data.CONTROL_POINTS, dtype=np.float64)
    # Newell's frame is z up. (x, y, z) -> (x, z, -y) is a rotation (determinant
    # +1) about x that takes +z to +y: handedness and winding survive it.
    points = np.stack([points[:, 0], points[:, 2], -points[:, 1]], axis=1)
    indices = np.asarray(teapot_data.PATCHES, dtype=np.int64) - teapot_data.PATCH_INDEX_BASE
    grids = points[indices].reshape(-1, 4, 4, 3)
    # Copies of the data set disagree on some patches' orientation, so check each
    # rather than trust this one; reversing u flips a patch's normals and winding.
    inward = ~_patches_face_outwards(grids)
    grids[inward] = grids[inward][:, :, ::-1]
    grids.flags.writeable = False  # cached: shared by every teapot built
    return grids


def _bernstein(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cubic Bernstein basis at t, and its derivative: two (len(t), 4) arrays."""
    t = np.asarray(t, dtype=np.float64)[:, None]
    s = 1.0 - t
    basis = np.hstack([s**3, 3.0 * t * s**2, 3.0 * t**2 * s, t**3])
    derivative = np.hstack(
        [-3.0 * s**2, 3.0 * s**2 - 6.0 * t * s, 6.0 * t * s - 3.0 * t**2, 3.0 * t**2]
    )
    return basis, derivative


def _evaluate_patch(
    grid: np.ndarray, u: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Points S(u, v) and (unnormalised) normals dS/du x dS/dv; grid rows run along v."""
    bu, du = _bernstein(u)
    bv, dv = _bernstein(v)
    # Contract over the rows first: the control points of the u-curve at each v.
    curve = np.einsum("mi,ijk->mjk", bv, grid)
    curve_dv = np.einsum("mi,ijk->mjk", dv, grid)
    points = np.einsum("mj,mjk->mk", bu, curve)
    along_u = np.einsum("mj,mjk->mk", du, curve)
    along_v = np.einsum("mj,mjk->mk", bu, curve_dv)
    return points, np.cross(along_u, along_v)


def _patch_normals(grid: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unit normals; where the cross product vanishes, the normal from just inside."""
    _, normals = _evaluate_patch(grid, u, v)
    length = np.linalg.norm(normals, axis=1)
    # Collapsed edges (the lid's knob top, the bottom's centre) have a zero
    # derivative along the edge. The normal just inside tends to the right limit
    # (the axis there), so take it from a point pulled slightly to the centre.
    flat = length <= 1e-9 * length.max()
    if flat.any():
        pull = 1.0 - 2.0 * _NORMAL_NUDGE
        u_in, v_in = 0.5 + (u[flat] - 0.5) * pull, 0.5 + (v[flat] - 0.5) * pull
        _, inside = _evaluate_patch(grid, u_in, v_in)
        normals[flat] = inside
    unit = _unit(normals)
    if not np.isfinite(unit).all():
        raise RuntimeError("a teapot patch has no normal even just inside its edge")
    return unit


def _tessellate_patch(grid: np.ndarray, n: int) -> MeshData:
    t = np.linspace(0.0, 1.0, n + 1)
    v, u = (a.ravel() for a in np.meshgrid(t, t, indexing="ij"))
    points, _ = _evaluate_patch(grid, u, v)
    ids = np.arange((n + 1) ** 2, dtype=np.int64).reshape(n + 1, n + 1)
    return MeshData(points, _patch_normals(grid, u, v), _grid_triangles(ids))


# Where the teapot is looked at from, far away: the 6 axes and the 8 diagonals.
_VIEW_DIRECTIONS = _unit(
    np.array(
        [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
        + [(x, y, z) for x in (1, -1) for y in (1, -1) for z in (1, -1)],
        dtype=np.float64,
    )
)


def _patches_face_outwards(grids: np.ndarray) -> np.ndarray:
    """Per patch: does dS/du x dS/dv point out of the teapot? By what is seen from outside.

    A point that is seen from far away in direction d (the ray from it towards d
    crosses nothing) is seen from outside, so an outward normal there faces d.
    Whether a point is seen does not depend on any patch's orientation, so each
    (point, direction) pair casts an honest vote. The teapot is not watertight
    (the gap round the lid, the open spout), so a few rays see a patch's back;
    they are far outnumbered.
    """
    # The points are vertices of the mesh the rays are tested against, so no
    # chord of the curved surface can sit in front of a point and hide it.
    coarse = _concat([_tessellate_patch(grid, 4) for grid in grids])
    corners = coarse.positions[coarse.triangles]
    samples = np.array([0.25, 0.5, 0.75])
    v, u = (a.ravel() for a in np.meshgrid(samples, samples, indexing="ij"))
    evaluated = [_evaluate_patch(grid, u, v) for grid in grids]
    points = np.concatenate([p for p, _ in evaluated])
    normals = _unit(np.concatenate([n for _, n in evaluated]))
    votes = np.zeros(len(grids))
    for direction in _VIEW_DIRECTIONS:
        facing = normals @ direction
        seen = _crossings(points + 1e-6 * direction, direction, corners) == 0
        counted = seen & (np.abs(facing) > 0.1)  # a grazing view decides nothing
        votes += (np.sign(facing) * counted).reshape(len(grids), -1).sum(axis=1)
    return votes > 0


def _crossings(origins: np.ndarray, direction: np.ndarray, corners: np.ndarray) -> np.ndarray:
    """How many of the triangles ``corners`` (T, 3, 3) each ray crosses (Moller-Trumbore).

    Every ray shares ``direction``, so each of Moller and Trumbore's scalar
    triple products w . (x) with w = origin - v0 is one matrix product.
    """
    v0, e1, e2 = corners[:, 0], corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
    p = np.cross(direction, e2)
    det = np.einsum("tk,tk->t", p, e1)
    usable = np.abs(det) > 1e-15  # a ray parallel to a triangle never crosses it
    inv = np.where(usable, 1.0 / np.where(usable, det, 1.0), 0.0)

    def along(x: np.ndarray) -> np.ndarray:  # (origin - v0) . x, per ray and triangle
        product: np.ndarray = (origins @ x.T - np.einsum("tk,tk->t", v0, x)) * inv
        return product

    a = along(p)
    b = along(np.cross(e1, direction))
    distance = along(np.cross(e1, e2))
    hit = usable & (a >= 0.0) & (b >= 0.0) & (a + b <= 1.0) & (distance > 1e-9)
    counts: np.ndarray = hit.sum(axis=1)
    return counts


_BUILDERS: dict[str, Callable[[int], MeshData]] = {
    "sphere": sphere,
    "cube": cube,
    "torus": torus,
    "plane": plane,
    "teapot": teapot,
}
