"""The lab's logic without a window: edits and undo, files, names, camera, materials."""

from __future__ import annotations

import datetime as dt
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.gui.bench import with_lights
from app.gui.panel_lights import ATTENUATION_TABLE
from app.model.limits import range_of
from app.model.materials import BY_NAME, LIBRARY, energy_excess
from app.model.scene import Camera, Light, LightType, Material
from app.scenefiles import presets
from app.state import camera_control, documents, picking, screenshots
from app.state.state import load_preset, preset_names
from tests.gui.conftest import StateFactory
from tests.scenes import with_material


def test_one_drag_is_one_undo_step(new_state: StateFactory) -> None:
    state = new_state()
    start = state.scene
    for n in (70.0, 80.0, 90.0):
        state.edit(with_material(state.scene, shininess=n), key="shininess")
    state.history.close()
    state.edit(with_material(state.scene, shininess=5.0), key="shininess")
    assert state.dirty
    state.undo()
    assert state.scene.objects[0].material.shininess == 90.0
    state.undo()
    assert state.scene == start and not state.dirty
    state.redo()
    assert state.scene.objects[0].material.shininess == 90.0


def test_opening_a_preset_is_undoable(new_state: StateFactory) -> None:
    state = new_state()
    edited = with_material(state.scene, shininess=3.0)
    state.edit(edited)
    assert documents.open_preset(state, "sides-two")
    assert state.preset_name == "sides-two" and not state.dirty
    state.undo()
    assert state.scene == edited


def test_a_bad_file_keeps_the_scene(new_state: StateFactory, tmp_path: Path) -> None:
    state = new_state()
    before = state.scene
    bad = tmp_path / "bad.toml"
    bad.write_text("[shading]\nfrequency = 'sometimes'\n")
    assert not documents.open_path(state, bad)
    assert state.scene == before and state.status.startswith("Not opened:")
    foreign = tmp_path / "photo.png"
    from PIL import Image

    Image.new("RGB", (4, 4)).save(foreign)
    assert not documents.open_path(state, foreign)
    assert state.scene == before


def test_save_round_trips_and_clears_dirty(new_state: StateFactory, tmp_path: Path) -> None:
    state = new_state()
    state.edit(with_material(state.scene, shininess=123.0))
    target = tmp_path / "mine.toml"
    assert documents.save_to(state, target)
    assert not state.dirty and state.path == target
    assert presets.load(target) == state.scene
    assert documents.can_save_in_place(state)


def test_built_in_presets_are_never_saved_over(new_state: StateFactory) -> None:
    state = new_state()
    state.path = presets.find("phong-full")
    assert not documents.can_save_in_place(state)


def test_unwritable_folder_is_a_status_not_a_crash(new_state: StateFactory, tmp_path: Path) -> None:
    state = new_state()
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert not documents.save_to(state, blocker / "sub" / "x.toml")
    assert state.status.startswith("Not saved:")


def test_screenshot_names_are_unique_and_sortable(tmp_path: Path) -> None:
    now = dt.datetime(2026, 12, 13, 3, 15, 0)
    first = screenshots.next_path(tmp_path, now)
    first.write_bytes(b"")
    second = screenshots.next_path(tmp_path, now)
    assert first.name == "lightlab-20261213-031500-001.png"
    assert second.name == "lightlab-20261213-031500-002.png"
    later = screenshots.next_path(tmp_path, now + dt.timedelta(seconds=1))
    assert sorted([later.name, second.name, first.name]) == [first.name, second.name, later.name]


def test_orbit_keeps_the_distance_and_zoom_clamps() -> None:
    cam = Camera(eye=(0.0, 1.0, 4.0))
    turned = camera_control.orbit(cam, 100.0, 30.0)
    d0 = math.dist(cam.eye, cam.target)
    assert math.isclose(math.dist(turned.eye, turned.target), d0, rel_tol=1e-9)
    # Straight up never reaches the pole, where `up` would be parallel to the view.
    top = camera_control.orbit(cam, 0.0, 10_000.0)
    assert top.eye[1] < math.dist(top.eye, top.target)
    near = camera_control.zoom(cam, 1000.0)
    assert math.dist(near.eye, near.target) >= camera_control.MIN_DISTANCE - 1e-12
    panned = camera_control.pan(cam, 10.0, 0.0, 500)
    assert np.allclose(np.subtract(panned.eye, panned.target), np.subtract(cam.eye, cam.target))


def test_orbit_light_turns_about_the_target() -> None:
    light = Light(type=LightType.POINT, position=(2.0, 1.0, 0.0))
    turned = camera_control.orbit_light(light, (0.0, 0.0, 0.0), 90.0)
    assert np.allclose(turned.position, (0.0, 1.0, -2.0))


def test_clicking_the_middle_of_the_view_picks_the_sphere() -> None:
    scene = load_preset("phong-full")
    w, h = 400, 300
    # The sphere at the origin is where the camera's target projects, near the centre.
    assert picking.pick_object(scene, w, h, w / 2, h / 2) == 0
    assert picking.pick_object(scene, w, h, 2, 2) is None


def test_material_library_is_valid_and_complete() -> None:
    wanted = {"brass", "bronze", "chrome", "copper", "gold", "silver", "jade", "obsidian",
              "pearl", "ruby", "emerald", "turquoise", "red plastic", "black rubber"}
    assert wanted <= set(BY_NAME)
    for entry in LIBRARY:
        m = entry.material()
        for name in ("ka", "kd", "ks"):
            assert all(range_of("Material", name).contains(x) for x in getattr(m, name))
        assert 0.0 < m.shininess <= 128.0
    assert BY_NAME["brass"].material().shininess == pytest.approx(27.8974, abs=1e-3)
    assert energy_excess(BY_NAME["chrome"].material()) == ("R", "G", "B")
    assert energy_excess(Material()) == ()


def test_attenuation_table_spans_7_to_3250() -> None:
    ranges = [r for r, *_ in ATTENUATION_TABLE]
    assert ranges[0] == 7 and ranges[-1] == 3250 and ranges == sorted(ranges)


def test_every_preset_loads_for_the_picker() -> None:
    names = preset_names()
    assert "phong-full" in names
    for name in names:
        assert load_preset(name).title


def test_bench_scene_has_the_asked_light_count() -> None:
    scene = with_lights(load_preset("phong-full"), 4)
    assert len(scene.lights) == 4
    presets.check(scene, "bench")


def test_dragging_handles_moves_and_turns_lights() -> None:
    scene = load_preset("phong-full")
    sun = Light(type=LightType.DIRECTIONAL, direction=(0.0, 0.0, -1.0))
    spot = Light(type=LightType.SPOT, position=(0.0, 2.0, 0.0), direction=(0.0, -1.0, 0.0))
    scene = replace(scene, lights=(sun, spot))
    w, h = 640, 480
    kinds = {(hd.light, hd.kind) for hd in picking.handles(scene)}
    assert kinds == {(0, "direction"), (1, "position"), (1, "direction")}
    for handle in picking.handles(scene):
        at = picking.screen_position(scene, w, h, handle.point)
        assert at is not None
        assert picking.pick_handle(scene, w, h, *at) == handle
        moved = picking.drag_handle(scene, handle, w, h, at[0] + 30, at[1] - 20)
        before = scene.lights[handle.light]
        if handle.kind == "position":
            assert moved.position != before.position and moved.direction == before.direction
        else:
            assert moved.direction != before.direction and moved.position == before.position
            assert math.isclose(float(np.linalg.norm(moved.direction)), 1.0)


def test_undo_and_redo_replace_the_news_of_the_change(new_state: StateFactory) -> None:
    """After Ctrl+Z the status line said "Light 0 is now directional" over a
    point light again: undo and redo now say what they put back."""
    from app.gui.panel_lights import change_light_type

    state = new_state("phong-full")
    change_light_type(state, 0, LightType.DIRECTIONAL)
    assert state.status_line().startswith("Light 0 is now directional")
    state.history.close()
    state.undo()
    assert state.scene.lights[0].type is LightType.POINT
    assert state.status_line() == "Undone: the lights"
    state.redo()
    assert state.status_line() == "Redone: the lights"
    state.edit(replace(state.scene, camera=replace(state.scene.camera, fov_y=30.0)))
    state.edit(with_material(state.scene, shininess=9.0))
    state.history.close()
    state.undo()
    assert state.status_line() == "Undone: the objects"
    state.replace_document(load_preset("teapot-brass"), preset_name="teapot-brass", path=None,
                           status="Preset teapot-brass")
    state.undo()  # opening is undone too: back to the scene before it
    assert state.status_line() == "Undone: back to Full Phong: ambient + diffuse + specular"
