"""Tests for app.geometry.meshes: geometry, normals and winding of every mesh kind, no GL needed."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from app.geometry import meshes, teapot, teapot_data
from app.geometry.meshes import MeshData, build_mesh
from tests.helpers import signed_volume

# (kind, resolution) pairs exercised by the invariants every mesh must hold:
# the coarsest allowed and something finer.
CASES = [
    ("sphere", 3),
    ("sphere", 8),
    ("sphere", 64),
    ("cube", 1),
    ("cube", 3),
    ("torus", 3),
    ("torus", 16),
    ("plane", 1),
    ("plane", 16),
    ("teapot", 1),
    ("teapot", 6),
    ("teapot", 10),
]
CLOSED = [("sphere", 8), ("sphere", 64), ("cube", 1), ("cube", 3), ("torus", 3), ("torus", 48)]


def corners(mesh: MeshData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = mesh.triangles
    return mesh.positions[t[:, 0]], mesh.positions[t[:, 1]], mesh.positions[t[:, 2]]


def triangle_areas(mesh: MeshData) -> np.ndarray:
    a, b, c = corners(mesh)
    areas: np.ndarray = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    return areas


def corner_agreement(mesh: MeshData) -> np.ndarray:
    """(T, 3): each corner's vertex normal dotted with its triangle's face normal."""
    dots: np.ndarray = np.einsum("tk,tck->tc", mesh.face_normals(), mesh.normals[mesh.triangles])
    return dots


def welded_edges(mesh: MeshData) -> list[tuple[bytes, bytes]]:
    """Directed edges, with vertices identified by position (the cube's faces do not share ids)."""
    keys = [np.round(p, 9).tobytes() for p in mesh.positions]
    edges = []
    for tri in mesh.triangles:
        ids = [keys[i] for i in tri]
        edges += [(ids[0], ids[1]), (ids[1], ids[2]), (ids[2], ids[0])]
    return edges


def crossings(origins: np.ndarray, direction: np.ndarray, mesh: MeshData) -> np.ndarray:
    """How many triangles of ``mesh`` each ray from ``origins`` along ``direction`` crosses.

    Where the ray meets each triangle's plane, then whether that point is inside
    all three edges; written as matrix products so that it is quick.
    """
    a, b, c = corners(mesh)
    n = np.cross(b - a, c - a)
    towards = n @ direction
    ok = np.abs(towards) > 1e-15
    t = (np.einsum("ij,ij->i", n, a) - origins @ n.T) / np.where(ok, towards, 1.0)
    inside = ok & (t > 1e-9)
    for p, q in ((a, b), (b, c), (c, a)):
        into = np.cross(n, q - p)  # points into the triangle from its edge pq
        inside &= origins @ into.T + t * (into @ direction) >= np.einsum("ij,ij->i", p, into)
    counts: np.ndarray = inside.sum(axis=1)
    return counts

# --------------------------------------------------------------------------
# Invariants of every mesh


@pytest.mark.parametrize(("kind", "resolution"), CASES)
def test_arrays_have_the_promised_shapes_and_types(kind: str, resolution: int) -> None:
    mesh = build_mesh(kind, resolution)
    assert mesh.positions.dtype == np.float64 and mesh.positions.shape[1] == 3
    assert mesh.normals.dtype == np.float64 and mesh.normals.shape == mesh.positions.shape
    assert mesh.triangles.dtype == np.int64 and mesh.triangles.shape[1] == 3
    assert len(mesh.triangles) > 0
    assert np.isfinite(mesh.positions).all()


@pytest.mark.parametrize(("kind", "resolution"), CASES)
def test_normals_are_finite_unit_vectors(kind: str, resolution: int) -> None:
    normals = build_mesh(kind, resolution).normals
    assert np.isfinite(normals).all()
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-12)


@pytest.mark.parametrize(("kind", "resolution"), CASES)
def test_indices_are_in_range_and_every_vertex_is_used(kind: str, resolution: int) -> None:
    mesh = build_mesh(kind, resolution)
    assert mesh.triangles.min() >= 0
    assert mesh.triangles.max() < len(mesh.positions)
    assert len(np.unique(mesh.triangles)) == len(mesh.positions)


@pytest.mark.parametrize(("kind", "resolution"), CASES)
def test_no_triangle_has_zero_area(kind: str, resolution: int) -> None:
    mesh = build_mesh(kind, resolution)
    assert triangle_areas(mesh).min() > 1e-8
    # A repeated corner is a zero-area triangle whatever the positions.
    t = mesh.triangles
    assert not ((t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 2] == t[:, 0])).any()


@pytest.mark.parametrize(
    ("kind", "resolution"),
    [case for case in CASES if case != ("teapot", 1)],
)
def test_vertex_normals_agree_with_the_winding_at_every_corner(kind: str, resolution: int) -> None:
    """Front faces (counter-clockwise) and smooth normals must face the same side.

    Even next to the teapot's collapsed patch edges (knob top, bottom centre) no
    corner is excused. Only a one-quad-per-patch teapot is left out: there a
    single flat quad stands for the whole curved lip of the spout, and its
    corners' true normals do point away from it.
    """
    assert corner_agreement(build_mesh(kind, resolution)).min() > 0.0


@pytest.mark.parametrize(("kind", "resolution"), CLOSED)
def test_closed_meshes_are_watertight_and_consistently_wound(kind: str, resolution: int) -> None:
    # Every edge used once in each direction: no holes, no flipped triangle.
    edges = welded_edges(build_mesh(kind, resolution))
    assert len(set(edges)) == len(edges)
    assert set(edges) == {(b, a) for a, b in edges}


# --------------------------------------------------------------------------
# Volumes: the divergence theorem checks the winding of the closed meshes


def test_cube_volume_is_exactly_8() -> None:
    for n in (1, 2, 5):
        assert signed_volume(meshes.cube(n)) == pytest.approx(8.0, abs=1e-12)


@pytest.mark.parametrize(
    ("kind", "exact"),
    [
        ("sphere", 4.0 / 3.0 * math.pi),
        ("torus", 2.0 * math.pi**2 * meshes.TORUS_MAJOR_RADIUS * meshes.TORUS_MINOR_RADIUS**2),
    ],
)
def test_curved_volume_is_positive_and_converges_to_the_analytic_one(
    kind: str, exact: float
) -> None:
    errors = []
    for n in (8, 16, 64):
        volume = signed_volume(build_mesh(kind, n))
        assert volume > 0.0  # wound outwards
        assert volume < exact  # an inscribed polyhedron
        errors.append((exact - volume) / exact)
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.01


# --------------------------------------------------------------------------
# Each shape's own geometry


@pytest.mark.parametrize("segments", [3, 7, 32])
def test_sphere_is_the_unit_sphere_with_normal_equal_to_position(segments: int) -> None:
    mesh = meshes.sphere(segments)
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), 1.0, atol=1e-12)
    np.testing.assert_array_equal(mesh.normals, mesh.positions)
    rings = max(2, segments // 2)
    assert len(mesh.positions) == 2 + (rings - 1) * segments
    # Fans at the poles: 2 * segments triangles there, 2 per quad elsewhere.
    assert len(mesh.triangles) == 2 * segments * (rings - 1)
    assert np.isclose(mesh.positions[:, 1], 1.0).sum() == 1
    assert np.isclose(mesh.positions[:, 1], -1.0).sum() == 1


def test_cube_faces_are_flat_with_their_own_vertices() -> None:
    n = 3
    mesh = meshes.cube(n)
    assert len(mesh.positions) == 6 * (n + 1) ** 2
    assert len(mesh.triangles) == 6 * 2 * n * n
    # Every normal is an axis, and every vertex lies on the face it faces.
    assert (np.abs(mesh.normals).sum(axis=1) == 1.0).all()
    np.testing.assert_allclose(np.einsum("ij,ij->i", mesh.positions, mesh.normals), 1.0)
    np.testing.assert_allclose(np.abs(mesh.positions).max(axis=1), 1.0)
    np.testing.assert_allclose(mesh.face_normals(), mesh.normals[mesh.triangles[:, 0]], atol=1e-12)
    assert triangle_areas(mesh).sum() == pytest.approx(24.0)


def test_torus_lies_on_its_tube_with_analytic_normals() -> None:
    segments = 12
    mesh = meshes.torus(segments)
    assert len(mesh.positions) == segments * max(3, segments // 2)
    p = mesh.positions
    ring = np.hypot(p[:, 0], p[:, 2])
    # The tube's centre circle: radius R in the xz plane.
    centre = p * np.array([1.0, 0.0, 1.0]) * (meshes.TORUS_MAJOR_RADIUS / ring)[:, None]
    np.testing.assert_allclose(np.linalg.norm(p - centre, axis=1), meshes.TORUS_MINOR_RADIUS)
    np.testing.assert_allclose(mesh.normals, (p - centre) / meshes.TORUS_MINOR_RADIUS, atol=1e-12)


@pytest.mark.parametrize("n", [1, 16])
def test_plane_is_the_subdivided_square_facing_up(n: int) -> None:
    mesh = meshes.plane(n)
    assert len(mesh.positions) == (n + 1) ** 2
    assert len(mesh.triangles) == 2 * n * n
    np.testing.assert_array_equal(mesh.positions[:, 1], 0.0)
    np.testing.assert_array_equal(mesh.normals, np.tile([0.0, 1.0, 0.0], (len(mesh.normals), 1)))
    faces = mesh.face_normals()
    np.testing.assert_allclose(faces, np.broadcast_to([0.0, 1.0, 0.0], faces.shape), atol=1e-12)
    np.testing.assert_allclose(mesh.positions[:, [0, 2]].min(axis=0), -1.0)
    np.testing.assert_allclose(mesh.positions[:, [0, 2]].max(axis=0), 1.0)
    assert triangle_areas(mesh).sum() == pytest.approx(4.0)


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
# MeshData


def test_face_normals_follow_the_winding() -> None:
    positions = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]])
    normals = np.tile([0.0, 0.0, 1.0], (3, 1))
    ccw = MeshData(positions, normals, np.array([[0, 1, 2]]))
    cw = MeshData(positions, normals, np.array([[0, 2, 1]]))
    np.testing.assert_allclose(ccw.face_normals(), [[0.0, 0.0, 1.0]])
    np.testing.assert_allclose(cw.face_normals(), [[0.0, 0.0, -1.0]])


def test_sphere_face_normals_point_outwards() -> None:
    mesh = build_mesh("sphere", 16)
    a, b, c = corners(mesh)
    centroid_direction = (a + b + c) / np.linalg.norm(a + b + c, axis=1, keepdims=True)
    assert (np.einsum("ij,ij->i", mesh.face_normals(), centroid_direction) > 0.95).all()


@pytest.mark.parametrize(("kind", "resolution"), [("sphere", 8), ("cube", 2), ("teapot", 3)])
def test_unwelded_gives_each_triangle_its_own_flat_vertices(kind: str, resolution: int) -> None:
    mesh = build_mesh(kind, resolution)
    flat = mesh.unwelded()
    t = len(mesh.triangles)
    assert flat.positions.shape == (3 * t, 3) and flat.normals.shape == (3 * t, 3)
    np.testing.assert_array_equal(flat.triangles, np.arange(3 * t).reshape(t, 3))
    np.testing.assert_array_equal(flat.positions.reshape(t, 3, 3), mesh.positions[mesh.triangles])
    np.testing.assert_allclose(flat.face_normals(), mesh.face_normals(), atol=1e-12)
    per_corner = np.repeat(flat.face_normals()[:, None, :], 3, axis=1)
    np.testing.assert_allclose(flat.normals.reshape(t, 3, 3), per_corner)


def test_mesh_data_rejects_mismatched_arrays() -> None:
    good = build_mesh("plane", 1)
    with pytest.raises(ValueError, match="normals"):
        MeshData(good.positions, good.normals[:2], good.triangles)
    with pytest.raises(ValueError, match="triangle indices"):
        MeshData(good.positions, good.normals, np.array([[0, 1, 4]]))
    with pytest.raises(ValueError, match="positions"):
        MeshData(good.positions[:, :2], good.normals[:, :2], good.triangles)


# --------------------------------------------------------------------------
# build_mesh: the cache, the defaults and the errors


def test_build_mesh_caches_and_freezes() -> None:
    mesh = build_mesh("sphere", 12)
    assert build_mesh("sphere", 12) is mesh
    assert build_mesh("sphere", 13) is not mesh
    for array in (mesh.positions, mesh.normals, mesh.triangles):
        assert not array.flags.writeable
        with pytest.raises(ValueError):
            array[0] = 0
    with pytest.raises(AttributeError):
        mesh.positions = np.zeros((1, 3))  # type: ignore[misc]


def test_every_kind_has_a_valid_default_resolution() -> None:
    assert set(meshes.DEFAULT_RESOLUTION) == set(meshes.MESH_KINDS) == set(meshes.MIN_RESOLUTION)
    assert meshes.DEFAULT_RESOLUTION == {
        "sphere": 64, "cube": 1, "torus": 48, "plane": 16, "teapot": 10
    }
    for kind, resolution in meshes.DEFAULT_RESOLUTION.items():
        assert meshes.MIN_RESOLUTION[kind] <= resolution <= meshes.MAX_RESOLUTION
        assert len(build_mesh(kind, resolution).triangles) > 0


def test_unknown_kind_names_itself_and_the_valid_ones() -> None:
    with pytest.raises(ValueError, match="dodecahedron") as caught:
        build_mesh("dodecahedron", 4)
    for kind in meshes.MESH_KINDS:
        assert kind in str(caught.value)


@pytest.mark.parametrize(
    ("kind", "resolution"),
    [
        ("sphere", 2),
        ("torus", 2),
        ("cube", 0),
        ("plane", 0),
        ("teapot", 0),
        ("teapot", -3),
        ("sphere", 1025),
        ("plane", 4096),
    ],
)
def test_resolution_out_of_range_names_the_value(kind: str, resolution: int) -> None:
    with pytest.raises(ValueError, match=rf"got {resolution}\b"):
        build_mesh(kind, resolution)
    with pytest.raises(ValueError, match=rf"got {resolution}\b"):
        getattr(meshes, kind)(resolution)


def test_resolution_bounds_themselves_are_allowed() -> None:
    for kind in ("sphere", "torus", "cube", "plane", "teapot"):
        assert len(build_mesh(kind, meshes.MIN_RESOLUTION[kind]).triangles) > 0
    assert len(meshes.plane(meshes.MAX_RESOLUTION).triangles) == 2 * 1024**2


def test_resolution_must_be_an_integer() -> None:
    with pytest.raises(TypeError):
        build_mesh("sphere", 16.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        build_mesh("cube", True)
    # Any integer type will do (a slider may hand over a numpy integer).
    assert build_mesh("cube", np.int64(2)).triangles.shape == (48, 3)  # type: ignore[arg-type]


# --------------------------------------------------------------------------
# GLU's sphere against what Mesa's libGLU emits (GL_FEEDBACK mode)

# Odd counts, the light.c sphere, stacks above slices (quad.c reads a slice
# cache at index `stacks` for the -z pole's normal) and counts past GLU's cap.
GLU_COUNTS = [(2, 2), (5, 4), (20, 16), (7, 30), (256, 300)]


@pytest.fixture(scope="module")
def glu_feedback_triangles() -> list[np.ndarray]:
    from tests.fixed_function import glu_feedback

    return glu_feedback(GLU_COUNTS)


@pytest.mark.parametrize("index", range(len(GLU_COUNTS)), ids=[f"{a}x{b}" for a, b in GLU_COUNTS])
def test_glu_sphere_is_the_one_mesas_glu_emits(
    index: int, glu_feedback_triangles: list[np.ndarray]
) -> None:
    """Triangle for triangle, corner for corner: the count (GLU caps at 239),
    the split of each quad and the fans, the winding and the vertex order
    (the last vertex provokes GL_FLAT: tests/test_fixed_function.py checks
    that on pixels), the positions and the smooth normals, the poles included."""
    slices, stacks = GLU_COUNTS[index]
    emitted = glu_feedback_triangles[index]
    mesh = meshes.glu_sphere_mesh(min(slices, 239), min(stacks, 239))
    assert emitted.shape == (len(mesh.triangles), 3, 6)
    corners = mesh.triangles
    # Feedback's window coordinates are float32 arithmetic on the positions: one ulp at 2.
    np.testing.assert_allclose(emitted[:, :, :3], mesh.positions[corners], rtol=0, atol=5e-7)
    # The normals pass through no arithmetic (identity modelview): bit for bit,
    # but for the -z pole's when stacks > slices: quad.c multiplies sin(pi)
    # by sinCache2a[stacks], a slice-cache entry it never filled, so its x and
    # y are whatever the C stack held (1e-9 in one run, 7e20 in another); the
    # lab takes 0 for that entry, and only the z component is defined.
    exact = np.ones(corners.shape, dtype=bool)
    if min(stacks, 239) > min(slices, 239):
        exact = corners != 1
    got, want = emitted[:, :, 3:], mesh.normals[corners].astype(np.float32)
    np.testing.assert_array_equal(got[exact], want[exact])
    np.testing.assert_array_equal(got[~exact][:, 2], want[~exact][:, 2])
    # And this mesh is a sphere with its axis on z, poles at +-z, normals out.
    assert np.abs(np.linalg.norm(mesh.positions, axis=1) - 1.0).max() < 1e-6
    assert (mesh.positions[0] == (0.0, 0.0, 1.0)).all() and (mesh.positions[1] == (0, 0, -1)).all()
    if slices >= 3:  # two slices make a flat lens, its two sides wound both ways
        faces = mesh.face_normals()
        centres = mesh.positions[corners].mean(axis=1)
        assert (np.einsum("tk,tk->t", faces, centres) > 0).all()  # counter-clockwise outside


def test_glu_sphere_counts_are_glus() -> None:
    assert meshes.glu_sphere_mesh(20, 16).triangles.shape == (2 * 20 + 2 * 20 * 14, 3)
    for slices, stacks in [(1, 4), (4, 1), (240, 4), (4, 0)]:
        with pytest.raises(ValueError):
            meshes.glu_sphere_mesh(slices, stacks)
    # Without slices and stacks a sphere is the lab's own, y through the poles.
    from app.model.scene import SceneObject

    assert meshes.object_mesh(SceneObject(resolution=20)) is build_mesh("sphere", 20)
    glu = meshes.object_mesh(SceneObject(slices=20, stacks=16))
    assert glu is meshes.glu_sphere_mesh(20, 16)
    assert meshes.mesh_key(SceneObject(slices=20, stacks=16)) != meshes.mesh_key(
        SceneObject(resolution=20))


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


@pytest.mark.parametrize(("objects", "key", "words"), [
    ('mesh = "sphere"\nslices = 20', "objects[0].stacks", "together"),
    ('mesh = "sphere"\nslices = 256\nstacks = 16', "objects[0].slices", "239"),
    ('mesh = "sphere"\nslices = 20\nstacks = 1', "objects[0].stacks", "one stack draws nothing"),
    ('mesh = "torus"\nslices = 20\nstacks = 16', "objects[0].slices", "a sphere only"),
])
def test_a_preset_with_bad_glu_counts_is_refused_in_one_line(objects: str, key: str,
                                                             words: str) -> None:
    from app.scenefiles import presets

    with pytest.raises(presets.PresetError) as error:
        presets.loads(f"[[objects]]\n{objects}\n", "test.toml")
    message = str(error.value)
    assert "\n" not in message and f"test.toml: {key}:" in message and words in message


def test_a_preset_round_trips_its_glu_counts() -> None:
    from app.scenefiles import presets

    scene = presets.loads('[[objects]]\nmesh = "sphere"\nslices = 20\nstacks = 16\n')
    assert (scene.objects[0].slices, scene.objects[0].stacks) == (20, 16)
    assert presets.loads(presets.dumps(scene)) == scene
