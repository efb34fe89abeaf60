"""The pixel probe (app.teaching.probe): its numbers against hand computation, against
reference.render at the same pixel, and against its own parts."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from app.model.scene import (
    Camera,
    FlatNormal,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Terms,
    Transform,
)
from app.model.transforms import projection_matrix, view_direction, view_matrix
from app.reference import render as reference
from app.reference.light_geometry import light_geometry
from app.reference.world_meshes import world_meshes
from app.teaching import probe as pr
from app.teaching.equation import equation_text
from tests import scenes

W, H = 48, 36

# A square facing the camera: the plane (+y) turned 90 degrees about x faces
# +z, so N = (0, 0, 1) and P.z = 0 wherever the probe lands on it.
FACING = SceneObject(
    mesh="plane",
    resolution=2,
    transform=Transform(rotation=(90.0, 0.0, 0.0), scale=(1.5, 1.0, 1.5)),
    material=Material(ka=(0.2, 0.2, 0.2), kd=(0.8, 0.8, 0.8), ks=(0.5, 0.5, 0.5), shininess=10.0),
)


def _facing_scene(*lights: Light, **shading: object) -> Scene:
    options = {"frequency": Frequency.PHONG, "specular": SpecularModel.PHONG, **shading}
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.5)),
        shading=Shading(**options),  # type: ignore[arg-type]
        lights=lights,
        objects=(FACING,),
    )


def _unit(v: tuple[float, ...] | np.ndarray) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)


# ---------------------------------------------------------------- by hand


def test_directional_light_on_a_facing_square_matches_hand_computation() -> None:
    scene = _facing_scene(Light(direction=(-0.3, -0.4, -1.0)))
    p = pr.probe(scene, W, H, W // 2 + 3, H // 2 - 2)
    assert p is not None
    here = p.at_pixel
    assert abs(here.point[2]) < 1e-12
    np.testing.assert_allclose(here.normal, (0.0, 0.0, 1.0), atol=1e-12)
    np.testing.assert_allclose(here.view, (0.0, 0.0, 1.0), atol=1e-12)
    (light,) = here.lights
    cos = 1.0 / math.sqrt(0.09 + 0.16 + 1.0)  # N·L = L.z
    np.testing.assert_allclose(light.L, np.array([0.3, 0.4, 1.0]) * cos, atol=1e-12)
    np.testing.assert_allclose(light.R, np.array([-0.3, -0.4, 1.0]) * cos, atol=1e-12)
    assert light.n_dot_l == pytest.approx(cos, abs=1e-12)
    assert light.r_dot_v == pytest.approx(cos, abs=1e-12)
    assert light.angle_nl == pytest.approx(math.degrees(math.acos(cos)), abs=1e-9)
    assert light.distance is None and light.attenuation == 1.0 and light.spot == 1.0
    expected = 0.2 * 0.2 + 1.0 * 0.8 * cos + 1.0 * 0.5 * cos**10
    np.testing.assert_allclose(here.total, (expected,) * 3, atol=1e-12)
    np.testing.assert_allclose(p.reference, (expected,) * 3, atol=1e-12)
    assert equation_text(p) == (
        f"I = 0.20·0.20 + 1.00·0.80·{cos:.2f} + 1.00·0.50·{cos:.3f}^10 = {expected:.2f}"
    )


def test_attenuated_spot_light_matches_hand_computation() -> None:
    spot = Light(type=LightType.SPOT, position=(0.4, 0.3, 2.0), direction=(-0.1, 0.0, -1.0),
                 attenuation=(1.0, 0.2, 0.1), spot_exponent=4.0, spot_cutoff=35.0,
                 color=(1.0, 0.5, 0.25))
    scene = _facing_scene(spot, local_viewer=True, specular=SpecularModel.BLINN)
    p = pr.probe(scene, W, H, W // 2, H // 2 + 1)
    assert p is not None
    here = p.at_pixel
    point = np.asarray(here.point)
    to = np.asarray(spot.position) - point
    d = float(np.linalg.norm(to))
    light_dir = to / d
    v = _unit(np.asarray((0.0, 0.0, 3.5)) - point)
    h = _unit(light_dir + v)
    att = 1.0 / (1.0 + 0.2 * d + 0.1 * d * d)
    cos_gamma = float(-light_dir @ _unit(spot.direction))
    assert cos_gamma > math.cos(math.radians(35.0))  # inside the cone, off its edge
    spot_factor = cos_gamma**4
    n_dot_l, n_dot_h = light_dir[2], h[2]
    (light,) = here.lights
    assert light.distance == pytest.approx(d, abs=1e-12)
    assert light.attenuation == pytest.approx(att, abs=1e-12)
    assert light.spot == pytest.approx(spot_factor, abs=1e-12)
    assert light.spot_angle == pytest.approx(math.degrees(math.acos(cos_gamma)), abs=1e-9)
    np.testing.assert_allclose(light.H, h, atol=1e-12)
    np.testing.assert_allclose(here.view, v, atol=1e-12)
    colour = np.array([1.0, 0.5, 0.25])
    expected = 0.2 * 0.2 + att * spot_factor * colour * (0.8 * n_dot_l + 0.5 * n_dot_h**10)
    np.testing.assert_allclose(here.total, expected, atol=1e-12)
    np.testing.assert_allclose(p.reference, expected, atol=1e-12)
    # att·spot stands in front of the light's bracket; Blinn shows N·H's base.
    w = att * spot_factor
    assert equation_text(p, channel=1) == (
        f"G: I = 0.20·0.20 + {w:.2f}·(0.50·0.80·{n_dot_l:.2f} + 0.50·0.50·{n_dot_h:.3f}^10)"
        f" = {expected[1]:.2f}"
    )


def test_light_on_the_surface_point_is_taken_as_straight_above() -> None:
    # The doc's guard for d = 0: L is the side normal, attenuation at d = 0, no NaN.
    light = Light(type=LightType.POINT, position=(0.0, 0.0, 0.0), attenuation=(2.0, 1.0, 1.0))
    scene = _facing_scene(light, sides=Sides.TWO)
    vec = light_geometry(light, scene.shading.sides, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0),
                         (0.0, 0.0, 1.0), False)
    np.testing.assert_allclose(vec.L, (0.0, 0.0, -1.0), atol=0)  # the back face's normal
    assert float(vec.n_dot_l) == 1.0 and float(vec.distance) == 0.0
    assert float(vec.attenuation) == 0.5


# ---------------------------------------------------------------- against reference.render


CASES = [
    (name, frequency)
    for name in ("point-sphere-floor", "spot-and-sun", "coloured-two-sided", "abs-cube")
    for frequency in Frequency
]


@pytest.mark.parametrize(("name", "frequency"), CASES)
def test_probe_equals_reference_render_at_the_pixel(name: str, frequency: Frequency) -> None:
    scene = scenes.with_shading(scenes.ALL[name](), frequency=frequency)
    image = reference.render(scene, W, H)
    unclamped = reference.render(scene, W, H, clamp=False)
    covered = 0
    for y in range(0, H, 3):
        for x in range(0, W, 3):
            p = pr.probe(scene, W, H, x, y)
            if image.object_id[y, x] < 0:
                assert p is None, (x, y)
                continue
            assert p is not None, (x, y)
            covered += 1
            assert (p.object_index, p.triangle) == (image.object_id[y, x],
                                                    image.triangle_id[y, x]), (x, y)
            where = str((x, y))
            np.testing.assert_allclose(p.reference, image.color[y, x], atol=1e-12, err_msg=where)
            np.testing.assert_allclose(p.reference_unclamped, unclamped.color[y, x], atol=1e-12,
                                       err_msg=where)
    assert covered > 30  # the scene is on screen: the comparison compared something


def _rasteriser_barycentrics(scene: Scene, corners: np.ndarray, x: int, y: int) -> np.ndarray:
    """Perspective-correct barycentrics of pixel (x, y)'s centre in triangle
    `corners` (3, 3), as a rasteriser finds them: the corners projected to the
    window, 2D edge functions at the pixel centre, then divided by each
    corner's clip w. Shares nothing with the probe's ray cast (Moller-Trumbore
    on the world-space ray)."""
    clip = np.c_[corners, np.ones(3)] @ (projection_matrix(scene.camera, W / H)
                                        @ view_matrix(scene.camera)).T
    w = clip[:, 3]
    # Window coordinates with row 0 at the top, as the probe counts pixels.
    sx = (clip[:, 0] / w + 1.0) * 0.5 * W
    sy = (1.0 - clip[:, 1] / w) * 0.5 * H
    px, py = x + 0.5, y + 0.5

    def edge(i: int, j: int) -> float:  # twice the signed area of (i, j, pixel)
        return float((sx[j] - sx[i]) * (py - sy[i]) - (sy[j] - sy[i]) * (px - sx[i]))

    screen = np.array([edge(1, 2), edge(2, 0), edge(0, 1)])
    screen /= screen.sum()
    assert (screen >= 0.0).all(), "the pixel centre is inside the triangle"
    perspective = screen / w
    out: np.ndarray = perspective / perspective.sum()
    return out


def test_gouraud_pixel_blends_the_vertex_colours_with_its_barycentrics() -> None:
    scene = scenes.with_shading(scenes.point_on_sphere_and_floor(), frequency=Frequency.GOURAUD)
    p = pr.probe(scene, W, H, 20, 14)
    assert p is not None and len(p.vertices) == 3
    assert sum(p.weights) == pytest.approx(1.0, abs=1e-12)
    # The weights against barycentrics found another way (not p.barycentric,
    # which is the same value as the weights): the rasteriser's, from the
    # triangle's corners and the pixel centre.
    geometry = world_meshes(scene.objects)
    triangle = np.flatnonzero((geometry.triangle_object == p.object_index)
                              & (geometry.triangle_local == p.triangle))[0]
    corners = geometry.positions[geometry.triangles[triangle]]
    expected = _rasteriser_barycentrics(scene, corners, 20, 14)
    np.testing.assert_allclose(p.weights, expected, atol=1e-9)
    gaps = np.abs(expected[:, None] - expected[None, :])[np.triu_indices(3, 1)]
    assert gaps.min() > 0.05, "three different weights: corners in a wrong order would show"
    # The corners are the triangle's, in its order: each vertex is shaded at its corner.
    for vertex, corner in zip(p.vertices, corners, strict=True):
        np.testing.assert_allclose(vertex.point, corner, atol=0)
    blend = sum(w * np.asarray(v.clamped) for w, v in zip(p.weights, p.vertices, strict=True))
    np.testing.assert_allclose(p.reference, blend, atol=1e-12)
    # The per-pixel equation at P is a different number: what Gouraud misses.
    assert not np.allclose(p.at_pixel.clamped, p.reference, atol=1e-6)


def test_flat_pixel_is_its_provoking_vertex_with_the_face_normal() -> None:
    scene = scenes.with_shading(scenes.point_on_sphere_and_floor(), frequency=Frequency.FLAT)
    p = pr.probe(scene, W, H, 20, 14)
    assert p is not None and len(p.vertices) == 1 and p.weights == (1.0,)
    geometry = world_meshes(scene.objects)
    triangle = np.flatnonzero(
        (geometry.triangle_object == p.object_index) & (geometry.triangle_local == p.triangle)
    )[0]
    last = geometry.triangles[triangle][2]
    np.testing.assert_allclose(p.vertices[0].point, geometry.positions[last], atol=0)
    np.testing.assert_allclose(p.vertices[0].normal, geometry.face_normals[triangle], atol=0)
    np.testing.assert_allclose(p.at_pixel.normal, geometry.face_normals[triangle], atol=0)
    np.testing.assert_allclose(p.reference, p.vertices[0].clamped, atol=0)


# ---------------------------------------------------------------- the parts and the whole


def _probes(name: str, step: int = 5) -> list[pr.Probe]:
    scene = scenes.ALL[name]()
    found = [pr.probe(scene, W, H, x, y) for y in range(0, H, step) for x in range(0, W, step)]
    return [p for p in found if p is not None]


@pytest.mark.parametrize("name", list(scenes.ALL))
def test_terms_sum_to_the_total_and_each_light_explains_its_terms(name: str) -> None:
    probes = _probes(name)
    assert probes
    for p in probes:
        here, m = p.at_pixel, p.material
        lights = here.lights
        parts = np.asarray(here.emission) + np.asarray(here.ambient_global)
        parts = parts + sum((np.asarray(light.total) for light in lights), np.zeros(3))
        np.testing.assert_allclose(parts, here.total, atol=1e-12)
        terms = np.sum([here.emission, here.ambient, here.diffuse, here.specular], axis=0)
        np.testing.assert_allclose(terms, here.total, atol=1e-12)
        np.testing.assert_allclose(
            np.sum([light.diffuse for light in lights], axis=0) if lights else 0.0,
            here.diffuse, atol=1e-12)
        for light in lights:
            w = light.weight
            np.testing.assert_allclose(
                light.ambient, w * np.multiply(m.ka, light.la), atol=1e-12)
            np.testing.assert_allclose(
                light.diffuse, w * np.multiply(m.kd, light.ld) * light.diffuse_factor, atol=1e-12)
            np.testing.assert_allclose(
                light.specular, w * np.multiply(m.ks, light.ls) * light.specular_factor,
                atol=1e-12)
            assert light.diffuse_factor == pytest.approx(max(light.n_dot_l, 0.0), abs=0)
            power = light.specular_base**m.shininess if light.n_dot_l > 0.0 else 0.0
            assert light.specular_factor == pytest.approx(power, rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("name", list(scenes.ALL))
def test_vectors_are_unit_r_mirrors_l_and_angles_match_dots(name: str) -> None:
    for p in _probes(name):
        v = np.asarray(p.at_pixel.view)
        for light in p.at_pixel.lights:
            big_l, n, r, h = (np.asarray(x) for x in (light.L, light.N, light.R, light.H))
            for vec in (big_l, n, r, h, v):
                assert np.linalg.norm(vec) == pytest.approx(1.0, abs=1e-12)
            # Mirrored about N: same angle to N, and L + R lies along N.
            np.testing.assert_allclose(big_l + r, 2.0 * (n @ big_l) * n, atol=1e-12)
            np.testing.assert_allclose(h, _unit(big_l + v), atol=1e-12)
            for angle, dot in ((light.angle_nl, light.n_dot_l), (light.angle_rv, light.r_dot_v),
                               (light.angle_nh, light.n_dot_h)):
                assert math.cos(math.radians(angle)) == pytest.approx(dot, abs=1e-9)
            assert light.n_dot_l == pytest.approx(n @ big_l, abs=1e-12)
            assert light.r_dot_v == pytest.approx(r @ v, abs=1e-12)
            assert light.n_dot_h == pytest.approx(n @ h, abs=1e-12)


# ---------------------------------------------------------------- options


def test_sides_decide_the_normal_each_light_sees() -> None:
    base = scenes.coloured_lights_two_sided()  # two lights on opposite sides of a plane
    seen = set()
    for sides in Sides:
        scene = scenes.with_shading(base, sides=sides)
        for y in range(0, H, 3):
            for x in range(0, W, 3):
                p = pr.probe(scene, W, H, x, y)
                if p is None:
                    continue
                normal = np.asarray(p.at_pixel.normal)
                for light in p.at_pixel.lights:
                    n_i = np.asarray(light.N)
                    if sides is Sides.ONE:
                        expected = normal
                    elif sides is Sides.TWO:
                        expected = normal if p.at_pixel.front_facing else -normal
                    else:
                        expected = normal if normal @ np.asarray(light.L) >= 0.0 else -normal
                    np.testing.assert_allclose(n_i, expected, atol=0)
                    if sides is Sides.ABS:
                        assert light.n_dot_l >= 0.0
                    seen.add((sides, bool(n_i @ normal < 0.0)))
    # Each flip happened somewhere, so the checks above checked both branches.
    assert {(Sides.TWO, True), (Sides.ABS, True), (Sides.ONE, False)} <= seen


def test_local_and_infinite_viewer() -> None:
    scene = scenes.point_on_sphere_and_floor()  # local viewer
    p = pr.probe(scene, W, H, 24, 14)
    assert p is not None and p.local_viewer
    eye = np.asarray(scene.camera.eye)
    np.testing.assert_allclose(p.at_pixel.view, _unit(eye - np.asarray(p.at_pixel.point)),
                               atol=1e-12)
    far = scenes.with_shading(scene, local_viewer=False)
    q = pr.probe(far, W, H, 24, 14)
    assert q is not None
    np.testing.assert_allclose(q.at_pixel.view, view_direction(scene.camera), atol=1e-15)
    assert not np.allclose(p.at_pixel.view, q.at_pixel.view)


def test_switched_off_terms_are_zero_and_left_out_of_the_equation() -> None:
    scene = scenes.point_on_sphere_and_floor()
    off = scenes.with_shading(scene, terms=Terms(diffuse=False, ambient=False))
    p = pr.probe(off, W, H, 24, 14)
    assert p is not None
    assert p.at_pixel.diffuse == (0.0, 0.0, 0.0) and p.at_pixel.ambient == (0.0, 0.0, 0.0)
    assert all(light.diffuse == (0.0, 0.0, 0.0) for light in p.at_pixel.lights)
    assert max(p.at_pixel.specular) > 0.0
    text = equation_text(p)
    assert "(ambient, diffuse switched off)" in text
    # Only the specular part (and its att·spot) is left in the sum.
    kd = f"{p.material.kd[0]:.2f}"
    assert f"·{kd}·" not in text.splitlines()[0]


def test_clipping_is_flagged_per_channel_and_shown_in_the_equation() -> None:
    bright = Light(direction=(0.0, 0.0, -1.0), color=(3.0, 0.2, 0.2))
    scene = _facing_scene(bright)
    p = pr.probe(scene, W, H, W // 2, H // 2)
    assert p is not None
    assert p.clipped == (True, False, False)
    assert p.reference[0] == 1.0 and p.reference_unclamped[0] > 1.0
    red = equation_text(p, channel=0)
    assert red.startswith("R: I = ") and red.endswith("→ 1.00 (clipped)")
    assert "clipped" not in equation_text(p, channel=1)
    # Coloured light: one line per channel.
    assert [line[:3] for line in equation_text(p).splitlines()] == ["R: ", "G: ", "B: "]


def test_equation_text_for_gouraud_adds_the_blend_line() -> None:
    scene = scenes.with_shading(scenes.point_on_sphere_and_floor(), frequency=Frequency.GOURAUD)
    p = pr.probe(scene, W, H, 20, 14)
    assert p is not None
    text = equation_text(p, channel=1)
    blend = text.splitlines()[-1]
    weights = " + ".join(f"{w:.2f}·{v.clamped[1]:.2f}" for w, v in
                         zip(p.weights, p.vertices, strict=True))
    assert blend == f"G: I = {weights} = {p.reference[1]:.2f}"


# ---------------------------------------------------------------- edges of the view


def test_background_outside_and_empty_scene_give_none() -> None:
    scene = _facing_scene(Light())
    assert pr.probe(scene, W, H, 0, 0) is None  # the square leaves the corners empty
    assert pr.probe(scene, W, H, W, 5) is None
    assert pr.probe(scene, W, H, -1, 5) is None
    assert pr.probe(dataclasses.replace(scene, objects=()), W, H, W // 2, H // 2) is None
    assert pr.probe(scene, W, H, W // 2 + 0.9, H // 2 + 0.2) == pr.probe(scene, W, H, W // 2,
                                                                         H // 2)


def test_gpu_value_is_read_from_the_frame() -> None:
    scene = _facing_scene(Light())
    p = pr.probe(scene, W, H, 10, 12)
    assert p is not None and p.gpu is None and p.gpu_difference is None
    frame = np.zeros((H, W, 3), dtype=np.uint8)
    frame[12, 10] = p.reference_u8
    frame[10, 12] = (255, 0, 0)  # the transposed pixel: a swapped x and y would read it
    p.read_gpu(frame)
    assert p.gpu is not None
    np.testing.assert_allclose(p.gpu, p.reference, atol=0.5 / 255)
    assert p.gpu_difference is not None and max(map(abs, p.gpu_difference)) <= 0.5 / 255
    with pytest.raises(ValueError, match="not the probed"):
        p.read_gpu(np.zeros((W, H, 3), dtype=np.uint8))


def test_normal_segments_start_on_the_surface_along_the_lit_normals() -> None:
    scene = scenes.point_on_sphere_and_floor()
    geometry = world_meshes(scene.objects)
    smooth = pr.normal_segments(scene, length=0.25)
    assert smooth.shape == (len(geometry.positions), 2, 3)
    np.testing.assert_allclose(smooth[:, 0], geometry.positions, atol=0)
    np.testing.assert_allclose(smooth[:, 1] - smooth[:, 0], 0.25 * geometry.normals, atol=1e-15)
    flat = pr.normal_segments(scenes.with_shading(scene, frequency=Frequency.FLAT), length=0.25)
    assert flat.shape == (len(geometry.triangles), 2, 3)
    np.testing.assert_allclose(flat[:, 0], geometry.corners.mean(axis=1), atol=0)
    np.testing.assert_allclose(flat[:, 1] - flat[:, 0], 0.25 * geometry.face_normals,
                               atol=1e-15)


def _glu_gl_flat() -> Scene:
    """GL_FLAT (the provoking vertex's own normal) on GLU's sphere over the floor."""
    base = scenes.with_shading(scenes.point_on_sphere_and_floor(), frequency=Frequency.FLAT,
                               flat_normal=FlatNormal.VERTEX)
    glu = dataclasses.replace(base.objects[0], slices=12, stacks=9, resolution=0)
    return dataclasses.replace(base, objects=(glu, *base.objects[1:]))


def test_gl_flat_probe_equals_reference_and_lights_the_last_vertex_with_its_normal() -> None:
    scene = _glu_gl_flat()
    image = reference.render(scene, W, H)
    geometry = world_meshes(scene.objects)
    checked = 0
    for y in range(0, H, 4):
        for x in range(0, W, 4):
            p = pr.probe(scene, W, H, x, y)
            if p is None:
                continue
            np.testing.assert_allclose(p.reference, image.color[y, x], atol=1e-12)
            triangle = np.flatnonzero((geometry.triangle_object == p.object_index)
                                      & (geometry.triangle_local == p.triangle))[0]
            last = geometry.triangles[triangle][2]
            np.testing.assert_allclose(p.vertices[0].point, geometry.positions[last], atol=0)
            np.testing.assert_allclose(p.vertices[0].normal, geometry.normals[last], atol=0)
            checked += 1
    assert checked > 30
    # ... which is not the face normal (the textbook's): the option changes the pixel.
    face = dataclasses.replace(scene, shading=dataclasses.replace(scene.shading,
                                                                  flat_normal=FlatNormal.FACE))
    assert np.abs(reference.render(face, W, H).color - image.color).max() > 0.05
