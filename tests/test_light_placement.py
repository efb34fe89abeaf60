"""A light keeps its meaning when its type changes (app/geometry/light_placement.py).

The placement math is checked against geometry worked out by hand; then every
light of every preset goes through every type change (directional, point and
spot, each to each) and is rendered alone: the selected object's share of
pixels the light lifts above the ambient picture must stay lit.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from app.geometry.light_placement import (
    IN_VIEW_NDC,
    SPOT_CONE_SHARE,
    Bounds,
    change_type,
    duplicate,
    exit_distance,
    in_view,
    new_light,
    object_bounds,
    place_along,
    target_of,
    towards_light,
)
from app.model.scene import Camera, Light, LightType, Material, Scene
from app.render.renderer import Renderer
from app.scenefiles import presets
from tests.helpers import lit_share

SIZE = 48
ASPECT = 16 / 9
# Every ordered pair of the three placed types, as one walk: D P S D S P D.
WALK = (LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT, LightType.DIRECTIONAL,
        LightType.SPOT, LightType.POINT, LightType.DIRECTIONAL)
# The share of the object's pixels lit after a change, at least (or, for a
# light that lit less of it to begin with, at least this part of what it lit).
# A spot's cone is narrower than the object on purpose (its edge must show).
MIN_SHARE = {LightType.DIRECTIONAL: 0.3, LightType.POINT: 0.3, LightType.SPOT: 0.1}
MIN_KEPT = 0.5
# Below this the light did not light the visible side to begin with (a light
# behind a one-sided plane, a preset with the diffuse and specular terms off).
NOT_LIT = 0.05


def _preset(name: str) -> Scene:
    return presets.load(presets.find(name))


def test_exit_distance_leaves_the_box_along_the_ray() -> None:
    scene = _preset("course-init")  # the unit sphere: its box is [-1, 1]^3
    bounds = object_bounds(scene)
    d = np.array([1.0, 1.0, 1.0]) / math.sqrt(3.0)
    assert exit_distance(np.zeros(3), d, bounds, 0.0) == pytest.approx(math.sqrt(3.0), rel=1e-3)
    assert exit_distance(np.zeros(3), np.array([0.0, 0.0, 1.0]), bounds, 0.5) == \
        pytest.approx(1.5, rel=1e-3)
    # A ray starting outside and pointing away never meets the box.
    assert exit_distance(np.array([0.0, 0.0, 5.0]), np.array([0.0, 0.0, 1.0]), bounds, 0.0) == 0


def test_course_init_point_lands_where_its_rays_came_from_and_in_view() -> None:
    scene = _preset("course-init")
    light = change_type(scene, 0, LightType.POINT, 0, ASPECT)
    p = np.asarray(light.position)
    # Along GL_POSITION (1, 1, 1): the old direction reversed.
    assert np.allclose(p / np.linalg.norm(p), np.ones(3) / math.sqrt(3.0), atol=1e-9)
    assert np.all(np.abs(p) > 1.0), "inside the sphere's bounds"
    assert in_view(scene.camera, ASPECT, p)
    assert light.intensity == 1.0  # no attenuation: nothing to compensate


def test_spot_is_aimed_at_the_target_with_a_cone_on_it() -> None:
    scene = _preset("course-init")
    point = change_type(scene, 0, LightType.POINT, 0, ASPECT)
    spot = change_type(replace(scene, lights=(point,)), 0, LightType.SPOT, 0, ASPECT)
    p = np.asarray(spot.position)
    assert np.allclose(spot.position, point.position)
    assert np.allclose(spot.direction, -p / np.linalg.norm(p))
    angular = math.degrees(math.asin(1.0 / np.linalg.norm(p)))  # the unit sphere seen from p
    assert spot.spot_cutoff == pytest.approx(SPOT_CONE_SHARE * angular)
    assert spot.spot_cutoff < angular  # the cone's edge falls on the sphere
    back = change_type(replace(scene, lights=(spot,)), 0, LightType.DIRECTIONAL, 0, ASPECT)
    assert np.allclose(back.direction, np.asarray(scene.lights[0].direction) / math.sqrt(3.0))


def test_attenuation_is_compensated_in_the_intensity() -> None:
    scene = _preset("phong-full")  # a point light attenuated 1 / (1 + 0.02 d + 0.01 d^2)
    light = scene.lights[0]
    target, radius = target_of(scene, 0)
    # At the sphere's near side: the centre's distance less its radius.
    d = float(np.linalg.norm(np.asarray(light.position) - target)) - radius
    sun = change_type(scene, 0, LightType.DIRECTIONAL, 0, ASPECT)
    assert sun.intensity == pytest.approx(1.0 / (1.0 + 0.02 * d + 0.01 * d * d))
    again = change_type(replace(scene, lights=(sun,)), 0, LightType.POINT, 0, ASPECT)
    d2 = float(np.linalg.norm(np.asarray(again.position) - target)) - radius
    kept = again.intensity / (1.0 + 0.02 * d2 + 0.01 * d2 * d2)
    assert kept == pytest.approx(sun.intensity)


def test_a_round_trip_through_directional_gives_the_same_light_back() -> None:
    """Point -> directional -> point, and spot -> directional -> spot, as a
    teacher flips the type to show the difference: the light returns where it
    stood, as bright, a spot with its own cone (it used to move further out
    and grow brighter on the first trip, lighting the floor near it far more)."""
    for name, kind in (("phong-full", LightType.POINT), ("rgb-lights", LightType.POINT),
                       ("warn-spotlight", LightType.SPOT)):
        scene = _preset(name)
        original = scene.lights[0]
        sun = change_type(scene, 0, LightType.DIRECTIONAL, 0, ASPECT)
        back = change_type(replace(scene, lights=(sun,)), 0, kind, 0, ASPECT)
        assert back.position == original.position, name
        assert back.intensity == pytest.approx(original.intensity, rel=1e-12), name
        if kind is LightType.SPOT:
            # Its cone kept; its axis (a sun keeps no axis) aimed at the object.
            assert (back.spot_cutoff, back.spot_exponent) == \
                (original.spot_cutoff, original.spot_exponent), name
            target, _ = target_of(scene, 0)
            aim = target - np.asarray(original.position)
            assert np.allclose(back.direction, aim / np.linalg.norm(aim), atol=1e-9), name
    # An edited direction means a new place: along the new ray, not the old spot.
    scene = _preset("phong-full")
    sun = replace(change_type(scene, 0, LightType.DIRECTIONAL, 0, ASPECT),
                  direction=(0.0, -1.0, 0.0))
    moved = change_type(replace(scene, lights=(sun,)), 0, LightType.POINT, 0, ASPECT)
    target, _ = target_of(scene, 0)
    up = np.asarray(moved.position) - target
    assert np.allclose(up / np.linalg.norm(up), (0.0, 1.0, 0.0), atol=1e-9)


def test_a_new_light_is_free_in_view_and_on_the_cameras_side() -> None:
    for name in ("course-init", "phong-full", "teapot-brass"):
        scene = _preset(name)
        light, where = new_light(scene, 0, ASPECT)
        assert where
        target, _ = target_of(scene, 0)
        assert in_view(scene.camera, ASPECT, np.asarray(light.position)), name
        to_eye = np.asarray(scene.camera.eye) - target
        d = towards_light(light, target)
        assert d is not None and float(d @ to_eye) > 0.0, name
        for other in scene.lights:
            t = towards_light(other, target)
            if t is not None:
                assert math.degrees(math.acos(float(np.clip(d @ t, -1, 1)))) > 30.0, name


def test_a_duplicate_keeps_everything_but_where_it_is() -> None:
    scene = _preset("warn-spotlight")  # a spot with its own cutoff and exponent
    copy, _ = duplicate(scene, 0, 0, ASPECT)
    original = scene.lights[0]
    assert replace(copy, position=original.position, direction=original.direction) == original
    assert math.dist(copy.position, original.position) > 0.5  # not hidden in the original
    target, _ = target_of(scene, 0)
    aim = target - np.asarray(copy.position)
    assert np.allclose(copy.direction, aim / np.linalg.norm(aim))


def _looking_down_z(scene: Scene, edge: float, axis: int = 0) -> Scene:
    """A perspective camera on +z (on +x for axis 1) 5 from the origin, its
    field of view set so that the view's in-view edge (IN_VIEW_NDC) falls
    `edge` from the origin (along x, or along y for axis 1), at aspect 1."""
    eye = (0.0, 0.0, 5.0) if axis == 0 else (5.0, 0.0, 0.0)
    fov = 2.0 * math.degrees(math.atan(edge / (IN_VIEW_NDC * 5.0)))
    return replace(scene, camera=Camera(eye=eye, fov_y=fov, far=50.0))


def _beyond_box(point: np.ndarray, bounds: list[Bounds]) -> float:
    """How far `point` is outside the nearest box (Chebyshev: the margin is a
    box grown by the same amount on every side)."""
    return min(float(np.max(np.maximum(b.low - point, point - b.high))) for b in bounds)


def test_a_light_never_lands_in_the_margin_where_the_view_ends_inside_it() -> None:
    """The unit sphere's box is [-1, 1]^3 and the margin a quarter radius. With
    the view's edge at x = 1.15, inside the margin, no point along +x both
    clears the margin and is in view: the light goes to the preferred
    distance (out of view, as where nothing is in view), not to the view's
    edge within the margin."""
    scene = _looking_down_z(_preset("course-init"), 1.15)
    cam = scene.camera
    assert in_view(cam, 1.0, np.array([1.1, 0.0, 0.0]))
    assert not in_view(cam, 1.0, np.array([1.2, 0.0, 0.0]))
    p = place_along(scene, np.array([1.0, 0.0, 0.0]), np.zeros(3), 1.0, 1.0)
    assert np.allclose(p, (4.0, 0.0, 0.0)), p
    # Where the view's edge is beyond the margin, the light stops at that edge.
    scene = _looking_down_z(_preset("course-init"), 2.0)
    p = place_along(scene, np.array([1.0, 0.0, 0.0]), np.zeros(3), 1.0, 1.0)
    assert 1.25 < p[0] < 2.0 and in_view(scene.camera, 1.0, p)
    assert _beyond_box(p, object_bounds(scene)) >= 0.25


def test_a_light_above_a_flat_object_keeps_outside_its_bounding_sphere() -> None:
    """A plane's box is flat, so along its normal the box ends at once: the
    light still keeps (1 + margin) radii from the centre (the plane's radius
    is its half diagonal), even where the view's edge comes sooner."""
    floor = replace(_preset("course-init"), objects=(
        replace(_preset("course-init").objects[0], mesh="plane", resolution=4),))
    target, radius = target_of(floor, 0)
    assert radius == pytest.approx(math.sqrt(2.0))  # the 2 x 2 plane's half diagonal
    scene = _looking_down_z(floor, 1.0, axis=1)  # from +x: the view's edge 1.0 above
    p = place_along(scene, np.array([0.0, 1.0, 0.0]), target, radius, 1.0)
    assert float(np.linalg.norm(p - target)) >= 1.25 * radius - 1e-9, p


def test_exit_distance_is_the_farthest_exit_whatever_the_order_of_the_boxes() -> None:
    small = Bounds(np.full(3, -0.5), np.full(3, 0.5), 0.87)
    long = Bounds(np.array([-0.5, -0.5, -0.5]), np.array([3.0, 0.5, 0.5]), 1.9)
    d = np.array([1.0, 0.0, 0.0])
    for order in ([small, long], [long, small]):
        assert exit_distance(np.zeros(3), d, order, 0.0) == pytest.approx(3.0), order


# ------------------------------------------------------------ rendered


def _mask_scene(scene: Scene, index: int) -> Scene:
    """Object `index` glowing white, everything else black: its visible pixels."""
    black = Material(ka=(0, 0, 0), kd=(0, 0, 0), ks=(0, 0, 0), emission=(0, 0, 0))
    objects = tuple(replace(o, material=replace(black, emission=(1.0, 1.0, 1.0))
                            if i == index else black) for i, o in enumerate(scene.objects))
    return replace(scene, background=(0, 0, 0), objects=objects)


def _lit_share(renderer: Renderer, scene: Scene, mask: np.ndarray, ambient: np.ndarray) -> float:
    return lit_share(renderer.render_image(scene, SIZE, SIZE), ambient, mask)


def _alone(scene: Scene, index: int, light: Light) -> Scene:
    lights = tuple(light if i == index else replace(other, enabled=False)
                   for i, other in enumerate(scene.lights))
    return replace(scene, lights=lights)


PLACED = (LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT)
# Lights that light the *other* side of a sheet on purpose: sides-one's warm
# light is on our side of a sheet seen from behind (one-sided lighting gives
# it nothing) and sides-two's blue light is behind the sheet (two-sided
# lighting turns the normal towards us). For these the case is the mirror
# of the others: the light stays on its side through every change, so what
# was dark stays dark (a placement that moved it through the sheet would
# light it). They were skipped before, as "not lit to begin with".
BEHIND_THE_SHEET = {("sides-one", 0), ("sides-two", 1)}


def _lesson_scene(name: str) -> Scene:
    """The preset, with its diffuse term on if it turns off every term a light
    brings: ambient-only's light lifts no pixel whatever its type, so its case
    measured nothing (it was skipped). Turned on, its light and objects are
    the preset's, as the lesson's next step shows them."""
    scene = _preset(name)
    terms = scene.shading.terms
    if not (terms.diffuse or terms.specular):
        scene = replace(scene, shading=replace(scene.shading,
                                               terms=replace(terms, diffuse=True)))
    return scene


CASES = [(name, i) for name in sorted(p.stem for p in presets.preset_dir().glob("*.toml"))
         for i, light in enumerate(_preset(name).lights) if light.type in PLACED]


def test_every_preset_with_a_placed_light_has_an_object() -> None:
    """The type-change cases light object 0: every preset they use has one."""
    assert CASES
    for name, _ in CASES:
        assert _preset(name).objects, name


@pytest.mark.parametrize(("name", "index"), CASES)
def test_every_type_change_keeps_the_selected_object_lit(renderer: Renderer, name: str,
                                                         index: int) -> None:
    scene = _lesson_scene(name)
    mask = renderer.render_image(_mask_scene(scene, 0), SIZE, SIZE).max(axis=-1) > 128
    assert mask.sum() > 20, "the selected object is hardly in view"
    ambient = renderer.render_image(replace(scene, lights=tuple(
        replace(light, enabled=False) for light in scene.lights)), SIZE, SIZE).astype(int)
    current = scene.lights[index]
    before = _lit_share(renderer, _alone(scene, index, current), mask, ambient)
    behind = (name, index) in BEHIND_THE_SHEET
    if behind:
        assert before < NOT_LIT, f"light {index} lights the side it is meant not to"
    else:
        assert before >= NOT_LIT, f"light {index} does not light object 0 to begin with"
    start = WALK.index(current.type)
    walk = WALK[start:-1] + WALK[:start + 1]
    seen = []
    for kind in walk[1:]:
        current = change_type(_alone(scene, index, current), index, kind, 0, 1.0)
        assert current.type is kind
        share = _lit_share(renderer, _alone(scene, index, current), mask, ambient)
        seen.append((kind.value, round(share, 3)))
        if behind:
            assert share < NOT_LIT, (name, index, before, seen)
        else:
            assert share >= min(MIN_SHARE[kind], MIN_KEPT * before), (name, index, before, seen)
