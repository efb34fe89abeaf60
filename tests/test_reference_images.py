"""The float64 reference's images: exact against mesh geometry, the shading
frequencies, clipping, coverage and rounding, and relations only the whole
picture shows (terms sum to the total, a red light raises only red). The
equation's terms by hand are tests/test_reference.py. Pure numpy: no GL."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.geometry.meshes import build_mesh
from app.model.scene import (
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Projection,
    Scene,
    SceneObject,
    Sides,
    Transform,
)
from app.model.transforms import model_matrix, pixel_rays
from app.reference import raycast
from app.reference.render import (
    ReferenceImage,
    TermImages,
    render,
    safe_normalize,
)
from tests.reference_scenes import (
    HEAD_ON_EXPECTED,
    MATTE_SHINY,
    scene,
    sphere,
)

# ---------------------------------------------------------------- render


def centre(img: ReferenceImage) -> np.ndarray:
    h, w = img.object_id.shape
    return img.color[h // 2, w // 2]


@pytest.mark.parametrize(
    ("geometry", "frequency", "tol"),
    [("exact", Frequency.PHONG, 1e-12), ("same", Frequency.PHONG, 1e-9),
     ("same", Frequency.GOURAUD, 1e-9)],
)
def test_a_sphere_lit_head_on(geometry: str, frequency: Frequency, tol: float) -> None:
    # 65 x 65: the centre pixel's ray is the view axis and meets the sphere at
    # (0, 0, 1), a vertex of the 64-segment mesh, where N = L = V = H.
    img = render(scene(frequency=frequency), 65, 65, geometry=geometry)  # type: ignore[arg-type]
    np.testing.assert_allclose(centre(img), HEAD_ON_EXPECTED, atol=tol)


@pytest.mark.parametrize("mesh", ["cube", "plane"])
def test_other_exact_shapes_head_on(mesh: str) -> None:
    # The plane turned to face +z; the cube's +z face is already there.
    rotation = (90.0, 0.0, 0.0) if mesh == "plane" else (0.0, 0.0, 0.0)
    obj = SceneObject(mesh, 0, Transform(rotation=rotation), MATTE_SHINY)
    for geometry in ("exact", "same"):
        img = render(scene(obj, frequency=Frequency.PHONG), 65, 65, geometry=geometry)  # type: ignore[arg-type]
        np.testing.assert_allclose(centre(img), HEAD_ON_EXPECTED, atol=1e-9)


def max_error(a: ReferenceImage, b: ReferenceImage) -> float:
    both = a.interior(2) & b.interior(2) & (a.object_id == b.object_id)
    assert both.sum() > 1000
    return float(np.abs(a.color - b.color)[both].max())


def test_mesh_converges_to_the_exact_sphere() -> None:
    lights = (Light(direction=(1.0, 1.0, -1.0)),
              Light(type=LightType.POINT, position=(-1.5, 1.0, 2.0), color=(0.5, 0.5, 1.0)))
    material = Material(ks=(0.5, 0.5, 0.5), shininess=30.0)

    def err(resolution: int) -> float:
        sc = scene(sphere(resolution, material), lights=lights, frequency=Frequency.PHONG)
        return max_error(render(sc, 96, 96), render(sc, 96, 96, geometry="exact"))

    coarse, fine = err(16), err(128)
    assert fine < 0.25 * coarse
    assert fine < 0.01


def test_a_plane_mesh_is_the_exact_plane() -> None:
    # Planar triangles: interpolated position and normal are exact, so only
    # rounding separates the two, even with a point light and a local viewer.
    obj = SceneObject("plane", 4, Transform(rotation=(60.0, 20.0, 0.0), scale=(1.3, 1.0, 0.8)))
    bulb = Light(type=LightType.POINT, position=(0.3, 0.8, 1.0), attenuation=(1.0, 0.3, 0.2))
    sc = scene(obj, lights=(bulb,), frequency=Frequency.PHONG, local_viewer=True)
    same, exact = render(sc, 80, 80), render(sc, 80, 80, geometry="exact")
    np.testing.assert_array_equal(same.object_id, exact.object_id)
    both = same.interior() & exact.interior()
    assert both.sum() > 500
    np.testing.assert_allclose(same.color[both], exact.color[both], atol=1e-9)


def test_normals_through_the_inverse_transpose() -> None:
    # A rotated ellipsoid, N.L read back as the diffuse term (kd = Ld = 1),
    # against the gradient of |A p|^2 with A the inverse model matrix.
    t = Transform(rotation=(0.0, 0.0, 30.0), scale=(1.6, 0.7, 1.0))
    obj = SceneObject("sphere", 256, t, Material(ka=(0, 0, 0), kd=(1, 1, 1)))
    light_l = safe_normalize([1.0, 2.0, 3.0])
    sc = scene(obj, lights=(Light(direction=tuple(-light_l)),), frequency=Frequency.PHONG)
    origins, dirs = pixel_rays(sc.camera, 48, 48)
    a = np.linalg.inv(model_matrix(t)[:3, :3])
    o, d = origins @ a.T, dirs @ a.T
    qa, qb, qc = (d * d).sum(-1), (o * d).sum(-1), (o * o).sum(-1) - 1.0
    hit = qb * qb - qa * qc > 0
    tt = (-qb - np.sqrt(np.maximum(qb * qb - qa * qc, 0.0))) / qa
    p = origins + tt[..., None] * dirs
    normal = safe_normalize(p @ (a.T @ a).T)
    expected = np.maximum(normal @ light_l, 0.0)
    for geometry, tol in (("exact", 1e-9), ("same", 2e-3)):
        img = render(sc, 48, 48, geometry=geometry)  # type: ignore[arg-type]
        mask = img.interior(2) & hit
        assert mask.sum() > 300
        np.testing.assert_allclose(img.terms.diffuse[..., 0][mask], expected[mask], atol=tol)


def test_flat_is_one_colour_per_triangle_from_the_last_vertex() -> None:
    # A plane facing the camera, a point light close by: each vertex sees the
    # light differently, so the vertex the colour comes from matters.
    obj = SceneObject("plane", 6, Transform(rotation=(90.0, 0.0, 0.0)), Material(ka=(0, 0, 0)))
    bulb = Light(type=LightType.POINT, position=(0.2, -0.3, 0.5))
    img = render(scene(obj, lights=(bulb,), frequency=Frequency.FLAT), 96, 96)
    covered = img.object_id >= 0
    ids, colours = img.triangle_id[covered], img.color[covered]
    unique, first, inverse = np.unique(ids, return_index=True, return_inverse=True)
    assert len(unique) > 50
    np.testing.assert_array_equal(colours, colours[first][inverse])
    # By hand: kd · max(N.L, 0) at each triangle's vertex 2, N = +z.
    mesh = build_mesh("plane", 6)
    world = mesh.positions @ model_matrix(obj.transform)[:3, :3].T

    def lit_at(corner: int) -> np.ndarray:
        to_light = np.array(bulb.position) - world[mesh.triangles[unique, corner]]
        return 0.8 * to_light[:, 2] / np.linalg.norm(to_light, axis=1)

    np.testing.assert_allclose(colours[first][:, 0], lit_at(2), atol=1e-12)
    assert np.abs(lit_at(0) - lit_at(2)).max() > 0.01


def test_gouraud_varies_within_a_triangle() -> None:
    # The flat test above could not tell if every frequency were constant.
    bulb = Light(type=LightType.POINT, position=(0.2, -0.3, 1.5))
    img = render(scene(sphere(8), lights=(bulb,), frequency=Frequency.GOURAUD), 64, 64)
    covered = img.object_id >= 0
    ids, colours = img.triangle_id[covered], img.color[covered]
    _, first, inverse = np.unique(ids, return_index=True, return_inverse=True)
    assert np.abs(colours - colours[first][inverse]).max() > 0.01


def test_a_red_light_raises_only_red() -> None:
    lights = (Light(direction=(0.3, -0.2, -1.0), color=(0.4, 0.4, 0.4)),)
    red = Light(type=LightType.POINT, position=(1.0, 1.0, 2.0), color=(0.5, 0.0, 0.0))
    material = Material(ks=(0.2, 0.2, 0.2), shininess=10.0)
    for frequency in Frequency:
        base = render(scene(sphere(32, material), lights=lights, frequency=frequency), 48, 48)
        sc = scene(sphere(32, material), lights=(*lights, red), frequency=frequency)
        more = render(sc, 48, 48)
        np.testing.assert_array_equal(more.color[..., 1:], base.color[..., 1:])
        assert (more.color[..., 0] - base.color[..., 0]).max() > 0.1
        assert (more.color[..., 0] >= base.color[..., 0]).all()


@pytest.mark.parametrize("frequency", list(Frequency))
@pytest.mark.parametrize("geometry", ["same", "exact"])
def test_terms_sum_to_the_total_unclamped(frequency: Frequency, geometry: str) -> None:
    bright = (Light(direction=(0.0, 0.0, -1.0), intensity=2.0),)
    material = Material(ks=(0.6, 0.6, 0.6), shininess=5.0, emission=(0.1, 0.0, 0.05))
    sc = scene(sphere(24, material), lights=bright, frequency=frequency)
    raw = render(sc, 40, 40, geometry=geometry, clamp=False)  # type: ignore[arg-type]
    covered = raw.object_id >= 0
    np.testing.assert_allclose(raw.terms.total()[covered], raw.color[covered], atol=1e-12)
    assert raw.color.max() > 1.5
    clamped = render(sc, 40, 40, geometry=geometry)  # type: ignore[arg-type]
    assert clamped.color.max() <= 1.0
    np.testing.assert_allclose(clamped.terms.total(), raw.terms.total(), atol=1e-12)


def test_gouraud_clamps_per_vertex_before_interpolating() -> None:
    # min(x, 1) is concave, so interpolating clamped vertex colours gives at
    # most the clamped interpolation, and less wherever a triangle straddles 1.
    bright = (Light(direction=(0.0, 0.0, -1.0), intensity=1.6),)
    sc = scene(sphere(12, Material(ka=(0, 0, 0))), lights=bright, frequency=Frequency.GOURAUD)
    img = render(sc, 64, 64)
    covered = img.object_id >= 0
    per_pixel = np.clip(img.terms.total(), 0.0, 1.0)[covered]
    assert (img.color[covered] <= per_pixel + 1e-12).all()
    assert (per_pixel - img.color[covered]).max() > 0.02


def test_background_where_nothing_is_hit() -> None:
    img = render(scene(sphere(16, position=(0.0, 0.0, 0.0), scale=(0.5, 0.5, 0.5))), 32, 32)
    empty = img.object_id < 0
    assert empty[0, 0] and empty[-1, -1] and not empty[16, 16]
    np.testing.assert_array_equal(img.color[empty], np.tile([0.1, 0.2, 0.3], (empty.sum(), 1)))
    assert (img.triangle_id[empty] == -1).all()
    assert np.isinf(img.edge_distance[empty]).all()
    assert np.isfinite(img.edge_distance[~empty]).all()
    np.testing.assert_array_equal(img.terms.total()[empty], 0.0)
    nothing = Scene(background=(0.1, 0.2, 0.3), objects=())
    for geometry in ("same", "exact"):
        blank = render(nothing, 8, 6, geometry=geometry)  # type: ignore[arg-type]
        assert blank.color.shape == (6, 8, 3)
        assert (blank.object_id == -1).all()


@pytest.mark.parametrize(
    ("geometry", "frequency"),
    [("same", Frequency.PHONG), ("same", Frequency.GOURAUD), ("exact", Frequency.PHONG)],
)
def test_near_and_far_discard(geometry: str, frequency: Frequency) -> None:
    # The sphere spans depths 2.5 ... 4.5 along the view axis. A near plane at
    # 3 cuts its front off and shows the inside of its back, a back face
    # whose outward normal points away from the light.
    cut = Camera(near=3.0)
    unlit = render(scene(camera=cut, frequency=frequency), 65, 65, geometry=geometry)  # type: ignore[arg-type]
    assert unlit.object_id[32, 32] == 0
    np.testing.assert_allclose(centre(unlit), 0.1 * 0.2, atol=1e-9)
    two = render(scene(camera=cut, frequency=frequency, sides=Sides.TWO), 65, 65, geometry=geometry)  # type: ignore[arg-type]
    np.testing.assert_allclose(centre(two), HEAD_ON_EXPECTED, atol=1e-9)
    gone = render(scene(camera=Camera(far=2.0)), 33, 33, geometry=geometry)  # type: ignore[arg-type]
    assert (gone.object_id == -1).all()


@pytest.mark.parametrize("sides", [Sides.ONE, Sides.TWO])
@pytest.mark.parametrize("mesh", ["sphere", "cube"])
def test_a_near_plane_through_the_object_shows_its_inside(mesh: str, sides: Sides) -> None:
    # Turned so that the near plane (depth 3.2) cuts faces at an angle: mesh
    # and exact agree on what is clipped and on the inside faces then seen
    # (back faces: unlit under `one`, lit with the flipped normal under `two`).
    obj = SceneObject(mesh, 48, Transform(rotation=(25.0, 35.0, 0.0)), MATTE_SHINY)
    light = Light(direction=(0.2, 0.4, -1.0))
    sc = scene(obj, lights=(light,), camera=Camera(near=3.2), frequency=Frequency.PHONG,
               sides=sides)
    same, exact = render(sc, 64, 64), render(sc, 64, 64, geometry="exact")
    both = same.interior(2) & exact.interior(2)
    assert both.sum() > 800
    tol = 1e-9 if mesh == "cube" else 0.02
    np.testing.assert_allclose(same.color[both], exact.color[both], atol=tol)
    mismatch = (same.object_id != exact.object_id).sum()
    assert mismatch <= 40
    front_only = render(replace(sc, camera=Camera()), 64, 64, geometry="exact")
    assert np.abs(front_only.color - exact.color)[both].max() > 0.1  # the cut shows


def test_batches_of_pairs_do_not_change_the_result(monkeypatch: pytest.MonkeyPatch) -> None:
    # The nearest hit must survive across batches as well as within one.
    floor = SceneObject("plane", 3, Transform(position=(0.0, -0.5, 0.0), scale=(2.0, 1.0, 2.0)))
    sc = scene(sphere(16), floor, camera=Camera(eye=(0.5, 1.5, 3.0)))
    whole = render(sc, 48, 40)
    monkeypatch.setattr(raycast, "PAIR_CHUNK", 997)
    batched = render(sc, 48, 40)
    np.testing.assert_array_equal(batched.triangle_id, whole.triangle_id)
    np.testing.assert_array_equal(batched.object_id, whole.object_id)
    np.testing.assert_array_equal(batched.color, whole.color)


def test_exact_geometry_names_what_it_cannot_do() -> None:
    sc = scene(sphere(), SceneObject("torus"))
    with pytest.raises(ValueError, match=r"objects\[1\].*torus"):
        render(sc, 8, 8, geometry="exact")
    with pytest.raises(ValueError, match="geometry"):
        render(scene(), 8, 8, geometry="approximate")  # type: ignore[arg-type]
    img = render(scene(), 16, 16, geometry="exact")
    assert (img.triangle_id == -1).all()
    assert np.isinf(img.edge_distance).all()


def test_interior_excludes_silhouettes_and_contours() -> None:
    front = sphere(32, position=(0.4, 0.0, 0.5), scale=(0.5, 0.5, 0.5))
    img = render(scene(sphere(32), front), 64, 64)
    ids = img.object_id
    covered = ids >= 0
    assert img.interior(0).sum() == covered.sum()
    inside = img.interior(1)
    assert 0 < inside.sum() < covered.sum()
    assert not (inside & ~covered).any()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            shifted = np.roll(ids, (dy, dx), axis=(0, 1))
            assert (shifted[1:-1, 1:-1] == ids[1:-1, 1:-1])[inside[1:-1, 1:-1]].all()
    contour = (ids == 1) & (np.roll(ids, 1, axis=1) == 0)
    assert contour.any() and not (inside & contour).any()
    assert img.interior(3).sum() < inside.sum()


def test_coverage_and_edge_distance_in_pixels() -> None:
    # Orthographic, 4 units tall over 64 pixels: the square [-1, 1]^2 covers
    # pixel centres 16 ... 47; its border runs through pixel coordinate 15.5 and 47.5.
    cam = Camera(projection=Projection.ORTHOGRAPHIC, ortho_height=4.0)
    obj = SceneObject("plane", 1, Transform(rotation=(90.0, 0.0, 0.0)))
    img = render(scene(obj, camera=cam), 64, 64)
    expected = np.zeros((64, 64), dtype=bool)
    expected[16:48, 16:48] = True
    np.testing.assert_array_equal(img.object_id >= 0, expected)
    assert set(np.unique(img.triangle_id[expected])) == {0, 1}
    assert img.edge_distance[32, 16] == pytest.approx(0.5)
    assert img.edge_distance[20, 47] == pytest.approx(0.5)
    y, x = np.mgrid[0:64, 0:64]
    border = np.minimum.reduce([x - 15.5, 47.5 - x, y - 15.5, 47.5 - y])
    assert (img.edge_distance[expected] <= border[expected] + 1e-9).all()


def test_triangles_reaching_behind_the_camera() -> None:
    # A ground plane far larger than the view, corners behind the eye (w < 0).
    huge = Transform(position=(0.0, -1.0, 0.0), scale=(100.0, 1.0, 100.0))
    ground = SceneObject("plane", 1, huge)
    bulb = Light(type=LightType.POINT, position=(0.0, 1.0, 1.0))
    cam = Camera(eye=(0.0, 0.5, 3.0), target=(0.0, 0.0, 0.0))
    sc = scene(ground, lights=(bulb,), camera=cam, frequency=Frequency.PHONG)
    same, exact = render(sc, 64, 48), render(sc, 64, 48, geometry="exact")
    np.testing.assert_array_equal(same.object_id[40:], 0)  # the bottom rows are ground
    both = same.interior() & exact.interior()
    assert both.sum() > 600
    np.testing.assert_allclose(same.color[both], exact.color[both], atol=1e-9)
    assert np.abs((same.object_id >= 0).astype(int) - (exact.object_id >= 0)).sum() <= 64


def test_to_u8_rounds_like_opengl() -> None:
    colour = np.array([[[0.0, 0.5, 1.0], [-0.2, 1.7, 100.0 / 255.0]]])
    img = ReferenceImage(
        color=colour,
        terms=TermImages(*(np.zeros_like(colour) for _ in range(4))),
        object_id=np.zeros((1, 2), dtype=np.int64),
        triangle_id=np.zeros((1, 2), dtype=np.int64),
        edge_distance=np.full((1, 2), np.inf),
    )
    u8 = img.to_u8()
    assert u8.dtype == np.uint8
    np.testing.assert_array_equal(u8, [[[0, 128, 255], [0, 255, 100]]])


def test_four_lights_add_up() -> None:
    """Superposition: unclamped, the picture under four lights (one of each
    kind) is the sum of the four pictures each light gives alone, for every
    frequency and the exact geometry. (This replaces a 512x512 timing that
    asserted nothing: speed is `lightlab bench`'s.)"""
    lights = (
        Light(direction=(-1.0, -1.0, -1.0)),
        Light(type=LightType.POINT, position=(2.0, 2.0, 2.0), attenuation=(1.0, 0.1, 0.01)),
        Light(type=LightType.SPOT, position=(0.0, 3.0, 0.0), direction=(0.0, -1.0, 0.0),
              spot_cutoff=30.0, spot_exponent=5.0),
        Light(direction=(1.0, 0.0, -1.0), color=(0.3, 0.2, 0.1)),
    )
    floor = SceneObject("plane", 0, Transform(position=(0.0, -1.0, 0.0), scale=(3.0, 1.0, 3.0)))
    sc = scene(sphere(16, Material(ks=(0.5, 0.5, 0.5), shininess=30.0)), floor,
               lights=lights, camera=Camera(eye=(0.0, 1.0, 3.5)),
               global_ambient=(0.0, 0.0, 0.0))
    cases = [*((f, "same") for f in Frequency), (Frequency.PHONG, "exact")]
    for frequency, geometry in cases:
        sc_f = replace(sc, shading=replace(sc.shading, frequency=frequency))
        both = render(sc_f, 40, 40, clamp=False, geometry=geometry)  # type: ignore[arg-type]
        alone = [render(replace(sc_f, lights=(light,)), 40, 40, clamp=False,
                        geometry=geometry).color for light in lights]  # type: ignore[arg-type]
        hit = both.object_id >= 0
        assert hit.mean() > 0.3
        assert np.allclose(both.color[hit], sum(alone)[hit], rtol=0, atol=1e-12), frequency
        for single in alone:  # each light shows: none is dropped from the sum
            assert single[hit].max() > 0.05
