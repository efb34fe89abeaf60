"""The Utah teapot (app.geometry.teapot, built by app.geometry.meshes):
Newell's data, its box and pose, normals at the collapsed edges and against
the Bezier surfaces themselves, faces outwards from every side, a converging
area, unwelded patches. The invariants every mesh kind holds, the teapot's
among them, are tests/test_meshes.py's."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from app.geometry import meshes, teapot, teapot_data
from app.geometry.meshes import build_mesh
from tests.helpers import corners, crossings, triangle_areas

# --------------------------------------------------------------------------
# The teapot


def test_teapot_data_is_newells_and_survived_transcription() -> None:
    points = np.asarray(teapot_data.CONTROL_POINTS)
    patches = np.asarray(teapot_data.PATCHES) - teapot_data.PATCH_INDEX_BASE
    assert points.shape == (306, 3) and patches.shape == (32, 16)
    assert patches.min() == 0 and patches.max() == 305
    assert len(teapot_data.PATCH_PARTS) == 32
    grids = points[patches].reshape(32, 4, 4, 3)
    parts = np.asarray(teapot_data.PATCH_PARTS)
    # A typo in any number breaks a symmetry. The round parts are rings of four
    # quarters, each the one before turned a quarter about z (the bottom's the
    # other way round) ...
    clockwise = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # p @ it
    turns = {"rim": clockwise, "body": clockwise, "lid": clockwise, "bottom": clockwise.T}
    for part, turn in turns.items():
        for ring in grids[parts == part].reshape(-1, 4, 4, 4, 3):
            for one, following in itertools.pairwise(ring):
                np.testing.assert_allclose(following, one @ turn)
    # ... and the handle and the spout are pairs of halves mirrored in y, which
    # meet smoothly: the point next to the seam is straight across from it.
    for part in ("handle", "spout"):
        halves = grids[parts == part]
        for left, right in zip(halves[0::2], halves[1::2], strict=True):
            np.testing.assert_allclose(right, (left * [1.0, -1.0, 1.0])[:, ::-1])
        np.testing.assert_allclose(halves[:, :, 0, 1], 0.0)
        np.testing.assert_allclose(halves[:, :, 0, [0, 2]], halves[:, :, 1, [0, 2]])
        np.testing.assert_allclose(halves[:, :, 3, [0, 2]], halves[:, :, 2, [0, 2]])


@pytest.mark.parametrize("resolution", [1, 10])
def test_teapot_box_is_centred_with_largest_side_2(resolution: int) -> None:
    p = build_mesh("teapot", resolution).positions
    low, high = p.min(axis=0), p.max(axis=0)
    np.testing.assert_allclose((low + high) / 2.0, 0.0, atol=1e-12)
    assert (high - low).max() == pytest.approx(2.0, abs=1e-12)
    # Spout to handle is the longest side, and it lies along x.
    assert np.argmax(high - low) == 0


def test_teapot_stands_upright_knob_up_spout_to_plus_x() -> None:
    mesh = build_mesh("teapot", 10)
    p, n = mesh.positions, mesh.normals
    top = np.argmax(p[:, 1])
    # The knob is on the body's axis, which is off the box centre only in x
    # (the spout reaches further than the handle).
    assert abs(p[top, 0]) < 0.1 and abs(p[top, 2]) < 1e-9
    assert n[top, 1] > 0.999
    bottom = np.argmin(p[:, 1])
    assert abs(p[bottom, 0]) < 0.1 and abs(p[bottom, 2]) < 1e-9
    assert n[bottom, 1] < -0.999
    # The spout tip is the +x end and is higher than the handle, the -x end.
    assert p[np.argmax(p[:, 0]), 1] > p[np.argmin(p[:, 0]), 1] > p[bottom, 1]
    # Mirror symmetric in z, as Newell's teapot is in y.
    np.testing.assert_allclose(p[:, 2].max(), -p[:, 2].min(), atol=1e-12)


def test_teapot_normals_at_the_collapsed_edges_are_the_axis() -> None:
    mesh = build_mesh("teapot", 10)
    p, n = mesh.positions, mesh.normals
    # Every copy of the knob's apex and of the bottom's centre, one per patch
    # column meeting there: the cross product of the partials is zero there.
    apex = np.linalg.norm(p - p[np.argmax(p[:, 1])], axis=1) < 1e-9
    centre = np.linalg.norm(p - p[np.argmin(p[:, 1])], axis=1) < 1e-9
    assert apex.sum() >= 4 and centre.sum() >= 4
    assert (n[apex, 1] > 0.999).all()
    assert (n[centre, 1] < -0.999).all()


def test_teapot_faces_outwards_wherever_it_is_seen_from_outside() -> None:
    """A triangle seen from far away along d (nothing in the way) must face d.

    That is what "counter-clockwise from outside" means on a surface that is not
    closed. Each triangle is looked at from 20 directions; it must face most of
    those it is seen from. The gap round the lid and the open spout let one
    triangle or so show its back more often than its front; a single flipped
    patch would show about 20 to 30.
    """
    mesh = build_mesh("teapot", 4)
    a, b, c = corners(mesh)
    centroids = (a + b + c) / 3.0
    faces = mesh.face_normals()
    directions = np.random.default_rng(7).normal(size=(20, 3))
    front = np.zeros(len(faces), dtype=np.int64)
    back = np.zeros(len(faces), dtype=np.int64)
    for d in directions / np.linalg.norm(directions, axis=1, keepdims=True):
        cos = faces @ d
        seen = (crossings(centroids + 1e-7 * d, d, mesh) == 0) & (np.abs(cos) > 0.1)
        front += seen & (cos > 0)
        back += seen & (cos < 0)
    assert np.count_nonzero(front + back) > 0.9 * len(faces)
    assert np.count_nonzero(back > front) <= 3


def test_teapot_orientation_check_catches_flipped_patches() -> None:
    grids = teapot.teapot_patches()
    assert teapot.patches_face_outwards(grids).all()
    flipped = np.array(grids)
    flipped[::3] = flipped[::3, :, ::-1]  # reverse u: normals and winding turn inwards
    expected = np.ones(len(grids), dtype=bool)
    expected[::3] = False
    np.testing.assert_array_equal(teapot.patches_face_outwards(flipped), expected)


def test_teapot_surface_area_converges() -> None:
    areas = [triangle_areas(meshes.teapot(n)).sum() for n in (4, 8, 16, 32)]
    steps = np.abs(np.diff(areas))
    assert steps[0] > steps[1] > steps[2]
    assert steps[2] / areas[-1] < 0.005
    # Inscribed triangles: the area grows towards the smooth surface's.
    assert areas[0] < areas[1] < areas[2] < areas[3]


def test_teapot_patches_are_not_welded() -> None:
    mesh = build_mesh("teapot", 4)
    # 32 patches of 5 x 5 vertices, less one unused vertex per collapsed edge.
    assert len(mesh.positions) == 32 * 25 - 8


# --------------------------------------------------------------------------
# Teapot normals against the surface itself


def _bezier_points(grid: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """S(u, v) of a bicubic patch from the binomial form, independent of app.geometry.meshes'."""
    def basis(t: np.ndarray) -> np.ndarray:
        return np.stack([math.comb(3, k) * t**k * (1 - t) ** (3 - k) for k in range(4)], axis=1)

    points: np.ndarray = np.einsum("ni,nj,ijk->nk", basis(v), basis(u), grid)
    return points


def test_teapot_normals_are_the_bezier_surfaces_by_finite_differences() -> None:
    """Each patch's normal (as the teapot's vertices get them, orientation
    fixed) against the cross product of central differences of the patch's
    points S(u, v), evaluated here from the binomial form; away from the
    collapsed edges, where the cross product vanishes."""
    grids = teapot.teapot_patches()
    t = np.linspace(0.05, 0.95, 7)
    v, u = (a.ravel() for a in np.meshgrid(t, t, indexing="ij"))
    h = 1e-5
    worst = 0.0
    for grid in grids:
        du = (_bezier_points(grid, u + h, v) - _bezier_points(grid, u - h, v)) / (2 * h)
        dv = (_bezier_points(grid, u, v + h) - _bezier_points(grid, u, v - h)) / (2 * h)
        expected = np.cross(du, dv)
        length = np.linalg.norm(expected, axis=1)
        ok = length > 1e-3 * length.max()
        expected = expected[ok] / length[ok, None]
        got = teapot.patch_normals(grid, u, v)[ok]
        worst = max(worst, float(np.degrees(np.arccos(np.clip(
            np.einsum("nk,nk->n", got, expected), -1.0, 1.0))).max()))
    assert worst < 0.01, f"a teapot normal is {worst:.4f} degrees off the surface's"


def test_teapot_vertices_lie_on_the_bezier_surfaces() -> None:
    """The tessellated points are S(u, v) too (up to the teapot's uniform scale)."""
    grid = teapot.teapot_patches()[5]
    part = teapot.tessellate_patch(grid, 4)
    t = np.linspace(0.0, 1.0, 5)
    v, u = (a.ravel() for a in np.meshgrid(t, t, indexing="ij"))
    np.testing.assert_allclose(part.positions, _bezier_points(grid, u, v), atol=1e-12)
