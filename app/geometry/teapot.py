"""The Utah teapot: Newell's 32 Bezier patches, oriented and tessellated."""

from __future__ import annotations

import functools

import numpy as np

from app.arrays import unit_rows
from app.geometry import teapot_data
from app.geometry.mesh_data import MeshData
from app.geometry.primitives import concat, grid_triangles, without_degenerate
from app.model.limits import check_resolution

# How far (in parameter units) to step into a Bezier patch for the normal
# where its partial derivatives are parallel or zero.
_NORMAL_NUDGE = 1e-3


# --------------------------------------------------------------------------
# The Utah teapot


def teapot(resolution: int) -> MeshData:
    """Newell's 32 Bezier patches, each tessellated resolution x resolution; box side 2 at 0."""
    n = check_resolution("teapot", resolution)
    # Patches stay separate (seams are duplicated vertices): the patches meet
    # with matching normals anyway, and welding would gain nothing for lighting.
    mesh = concat([tessellate_patch(grid, n) for grid in teapot_patches()])
    low, high = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    # A uniform scale changes no normal's direction.
    positions = (mesh.positions - (low + high) / 2.0) * (2.0 / (high - low).max())
    return without_degenerate(MeshData(positions, mesh.normals, mesh.triangles))


@functools.cache
def teapot_patches() -> np.ndarray:
    """(32, 4, 4, 3) control grids, y up, each patch oriented so dS/du x dS/dv points out."""
    points = np.asarray(teapot_data.CONTROL_POINTS, dtype=np.float64)
    # Newell's frame is z up. (x, y, z) -> (x, z, -y) is a rotation (determinant
    # +1) about x that takes +z to +y: handedness and winding survive it.
    points = np.stack([points[:, 0], points[:, 2], -points[:, 1]], axis=1)
    indices = np.asarray(teapot_data.PATCHES, dtype=np.int64) - teapot_data.PATCH_INDEX_BASE
    grids = points[indices].reshape(-1, 4, 4, 3)
    # Copies of the data set disagree on some patches' orientation, so check each
    # rather than trust this one; reversing u flips a patch's normals and winding.
    inward = ~patches_face_outwards(grids)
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


def patch_normals(grid: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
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
    unit = unit_rows(normals)
    if not np.isfinite(unit).all():
        raise RuntimeError("a teapot patch has no normal even just inside its edge")
    return unit


def tessellate_patch(grid: np.ndarray, n: int) -> MeshData:
    t = np.linspace(0.0, 1.0, n + 1)
    v, u = (a.ravel() for a in np.meshgrid(t, t, indexing="ij"))
    points, _ = _evaluate_patch(grid, u, v)
    ids = np.arange((n + 1) ** 2, dtype=np.int64).reshape(n + 1, n + 1)
    return MeshData(points, patch_normals(grid, u, v), grid_triangles(ids))


# Where the teapot is looked at from, far away: the 6 axes and the 8 diagonals.
_VIEW_DIRECTIONS = unit_rows(
    np.array(
        [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
        + [(x, y, z) for x in (1, -1) for y in (1, -1) for z in (1, -1)],
        dtype=np.float64,
    )
)


def patches_face_outwards(grids: np.ndarray) -> np.ndarray:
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
    coarse = concat([tessellate_patch(grid, 4) for grid in grids])
    corners = coarse.positions[coarse.triangles]
    samples = np.array([0.25, 0.5, 0.75])
    v, u = (a.ravel() for a in np.meshgrid(samples, samples, indexing="ij"))
    evaluated = [_evaluate_patch(grid, u, v) for grid in grids]
    points = np.concatenate([p for p, _ in evaluated])
    normals = unit_rows(np.concatenate([n for _, n in evaluated]))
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
