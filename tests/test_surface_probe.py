"""The pixel probe holds a point on a surface (app.teaching.surface_point,
AppState.follow_probe), without a window: through an orbit, a zoom, a pan and a
resized view it stays on that point and its pixel is where the point projects;
an edited material or a moved object keeps it; another preset, a removed
object or another mesh is "not on this scene"."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from app.model.scene import Camera, Scene, SceneObject
from app.state import camera_control, documents
from app.state.state import AppState, load_preset
from app.teaching import probe as probing
from app.teaching import surface_point
from app.teaching.surface_point import Where
from tests.helpers import camera_pixel

W, H = 160, 120
PIXEL = (W // 2 + 12, H // 2 - 6)  # on phong-full's red sphere, off its centre


def _probed(name: str = "phong-full", pixel: tuple[int, int] = PIXEL) -> AppState:
    state = AppState.from_scene(load_preset(name), preset_name=name)
    state.probe_pixel = pixel
    state.follow_probe(W, H)
    return state


def _camera(state: AppState, camera: Camera) -> None:
    state.edit(replace(state.scene, camera=camera))
    state.follow_probe(W, H)


def test_the_probe_stays_on_its_surface_point_through_an_orbit_and_a_zoom() -> None:
    state = _probed()
    first = state.probe
    assert first is not None and first.object_index == 0, "the pixel is on the sphere"
    assert state.probe_pixel == PIXEL and state.current_probe() is first
    p0 = np.asarray(first.at_pixel.point)
    n0 = np.asarray(first.at_pixel.normal)
    v0 = np.asarray(first.at_pixel.view)
    # 20 degrees around the target, then two notches closer.
    cam = camera_control.orbit(state.scene.camera, 20.0 / camera_control.ORBIT_DEGREES_PER_PIXEL,
                               0.0)
    _camera(state, camera_control.zoom(cam, 2.0))
    cam = state.scene.camera
    assert math.dist(cam.eye, cam.target) < math.dist(load_preset("phong-full").camera.eye,
                                                      cam.target), "zoomed in"
    moved = state.probe
    assert moved is not None and state.probe_place is not None
    assert state.probe_place.where is Where.SHOWN
    assert np.abs(np.asarray(moved.at_pixel.point) - p0).max() <= 1e-6, "the same world point"
    assert np.abs(np.asarray(moved.at_pixel.normal) - n0).max() <= 1e-9, "with its normal"
    assert np.abs(np.asarray(moved.at_pixel.view) - v0).max() > 0.05, "seen from elsewhere"
    # Its pixel is where that point projects through the new camera.
    sx, sy = camera_pixel(cam, W, H, p0)
    assert state.probe_place.screen is not None
    assert np.allclose(state.probe_place.screen, (sx, sy), rtol=0, atol=1e-6)
    assert state.probe_pixel == (math.floor(sx), math.floor(sy)) == (moved.x, moved.y)
    assert state.probe_pixel != PIXEL, "the point moved on the screen: the pixel followed it"
    assert state.current_probe() is moved
    # Control: a probe of that pixel sees the same surface within its footprint.
    again = probing.probe(state.scene, W, H, *state.probe_pixel)
    assert again is not None and again.object_index == 0
    assert np.linalg.norm(np.asarray(again.at_pixel.point) - p0) < 0.03
    # A pan moves it on the screen too, the point the same.
    _camera(state, camera_control.pan(cam, 15.0, -10.0, H))
    assert state.probe is not None
    assert np.abs(np.asarray(state.probe.at_pixel.point) - p0).max() <= 1e-6
    sx, sy = camera_pixel(state.scene.camera, W, H, p0)
    assert state.probe_pixel == (math.floor(sx), math.floor(sy))


def test_a_resized_view_keeps_the_point() -> None:
    state = _probed()
    assert state.probe is not None
    p0 = np.asarray(state.probe.at_pixel.point)
    state.follow_probe(2 * W, H)
    assert state.probe is not None and (state.probe.width, state.probe.height) == (2 * W, H)
    assert np.abs(np.asarray(state.probe.at_pixel.point) - p0).max() <= 1e-12
    sx, sy = camera_pixel(state.scene.camera, 2 * W, H, p0)
    assert state.probe_pixel == (math.floor(sx), math.floor(sy))


def test_a_preset_loaded_is_not_on_this_scene() -> None:
    state = _probed()
    assert state.probe is not None
    assert documents.open_preset(state, "specular-falloff")
    state.follow_probe(W, H)
    assert state.probe_place is not None and state.probe_place.where is Where.GONE
    assert state.probe_place.where.value == "not on this scene"
    assert state.probe is None and state.current_probe() is None and state.probe_pixel is None
    assert state.probe_point is not None, "the point is held, the panel says where it went"
    # Control: what the old pixel shows now is a surface, which the probe did not probe.
    assert probing.probe(state.scene, W, H, *PIXEL) is not None
    # The same meshes opened again are another document: no stranger either.
    state = _probed()
    assert documents.open_preset(state, "phong-full")
    state.follow_probe(W, H)
    assert state.probe_place is not None and state.probe_place.where is Where.GONE


def test_removing_the_object_or_changing_its_mesh_is_not_on_this_scene() -> None:
    for change in (lambda s: replace(s, objects=s.objects[:1]),
                   lambda s: replace(s, objects=(replace(s.objects[0], resolution=12),
                                                 *s.objects[1:])),
                   lambda s: replace(s, objects=(replace(s.objects[0], mesh="cube"),
                                                 *s.objects[1:]))):
        state = _probed()
        assert state.probe_point is not None
        scene: Scene = change(state.scene)
        assert not surface_point.on_scene(scene, state.probe_point)
        state.edit(scene)
        state.follow_probe(W, H)
        assert state.probe_place is not None and state.probe_place.where is Where.GONE
        assert state.probe is None


def test_an_object_added_keeps_the_point() -> None:
    """A mesh opened beside the scene (issue 28) is added at the end: the
    probe's object and its point are still there."""
    state = _probed()
    assert state.probe_point is not None
    before = surface_point.world_point(state.scene, state.probe_point)
    state.edit(replace(state.scene, objects=(*state.scene.objects, SceneObject(mesh="cube"))))
    state.follow_probe(W, H)
    assert state.probe_place is not None and state.probe_place.where is not Where.GONE
    after = surface_point.world_point(state.scene, state.probe_point)
    assert before is not None and after is not None and np.allclose(before, after)


def test_editing_the_material_keeps_the_point_and_updates_its_numbers() -> None:
    state = _probed()
    before = state.probe
    assert before is not None
    obj = state.scene.objects[0]
    kd = tuple(0.5 * c for c in obj.material.kd)
    state.edit(replace(state.scene, objects=(replace(obj, material=replace(obj.material, kd=kd)),
                                             *state.scene.objects[1:])))
    state.follow_probe(W, H)
    after = state.probe
    assert after is not None and after is not before
    assert after.at_pixel.point == before.at_pixel.point and state.probe_pixel == PIXEL
    # The diffuse term is kd times the rest: half the kd, half the term.
    assert np.allclose(after.at_pixel.diffuse, 0.5 * np.asarray(before.at_pixel.diffuse),
                       rtol=0, atol=1e-12)
    assert max(before.at_pixel.diffuse) > 0.05
    assert after.at_pixel.specular == before.at_pixel.specular


def test_moving_the_object_carries_the_point() -> None:
    state = _probed()
    assert state.probe is not None
    p0 = np.asarray(state.probe.at_pixel.point)
    obj = state.scene.objects[0]
    shift = np.array([0.25, 0.1, 0.0])
    moved = replace(obj, transform=replace(obj.transform, position=tuple(
        np.asarray(obj.transform.position) + shift)))
    state.edit(replace(state.scene, objects=(moved, *state.scene.objects[1:])))
    state.follow_probe(W, H)
    assert state.probe is not None and state.probe_point is not None
    assert np.abs(np.asarray(state.probe.at_pixel.point) - (p0 + shift)).max() <= 1e-9
    world = surface_point.world_point(state.scene, state.probe_point)
    assert world is not None and np.abs(world - (p0 + shift)).max() <= 1e-9
    sx, sy = camera_pixel(state.scene.camera, W, H, p0 + shift)
    assert state.probe_pixel == (math.floor(sx), math.floor(sy))


def test_a_point_behind_the_sphere_or_out_of_view_is_said_so() -> None:
    state = _probed()
    assert state.probe is not None
    cam = state.scene.camera
    # Half way round: the point is on the sphere's far side.
    _camera(state, camera_control.orbit(cam, 180.0 / camera_control.ORBIT_DEGREES_PER_PIXEL, 0))
    assert state.probe_place is not None and state.probe_place.where is Where.HIDDEN
    assert state.probe is None and state.current_probe() is None
    assert state.probe_pixel is not None, "it lies in a pixel, behind the surface there"
    # Control: that pixel shows the sphere's near side, nearer the camera.
    seen = probing.probe(state.scene, W, H, *state.probe_pixel)
    assert seen is not None and seen.object_index == 0
    eye = np.asarray(state.scene.camera.eye)
    p0 = surface_point.world_point(state.scene, state.probe_point)  # type: ignore[arg-type]
    assert p0 is not None
    assert np.linalg.norm(np.asarray(seen.at_pixel.point) - eye) < np.linalg.norm(p0 - eye) - 0.5
    # Looking away: out of view.
    _camera(state, replace(cam, target=(cam.eye[0] + 5.0, cam.eye[1], cam.eye[2])))
    assert state.probe_place is not None and state.probe_place.where is Where.OUT_OF_VIEW
    assert state.probe is None and state.probe_pixel is None
    # Back to where it was: the probe is there again, on its point.
    _camera(state, cam)
    assert state.probe is not None and state.probe_pixel == PIXEL


def test_a_background_probe_probes_no_surface_later() -> None:
    state = _probed(pixel=(1, 1))
    assert probing.probe(state.scene, W, H, 1, 1) is None, "the corner is background"
    assert state.probe_place is not None and state.probe_place.where is Where.BACKGROUND
    _camera(state, camera_control.zoom(state.scene.camera, -25.0))
    assert state.probe is None and state.probe_place.where is Where.BACKGROUND
    assert state.probe_pixel == (1, 1)


def test_a_new_pixel_replaces_the_point_and_clear_forgets_it() -> None:
    state = _probed()
    first = state.probe_point
    state.probe_pixel = (PIXEL[0] - 10, PIXEL[1] + 5)
    assert state.probe_point is None, "the point at the new pixel is taken on the next follow"
    state.follow_probe(W, H)
    assert state.probe_point is not None and state.probe_point != first
    assert state.probe is not None and (state.probe.x, state.probe.y) == state.probe_pixel
    state.clear_probe()
    state.follow_probe(W, H)
    assert state.probe is None and state.probe_point is None and state.probe_pixel is None
