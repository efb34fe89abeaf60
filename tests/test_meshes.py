"""Tests for app.geometry.meshes: geometry, normals and winding of every mesh kind, no GL needed.
(The teapot's own shape, pose and normals: tests/test_teapot.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.geometry import meshes
from app.geometry.meshes import MeshData, build_mesh
from tests.helpers import corners, signed_volume, triangle_areas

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
