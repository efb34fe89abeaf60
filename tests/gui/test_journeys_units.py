"""The window-free halves of issue 12's journeys: camera gestures, undo of
bursts, what quitting asks, titles, status expiry, the user's presets folder,
files that are not scenes, and the warm-up covering every structural click."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from app.disk.file_kinds import not_a_scene
from app.geometry import light_placement
from app.model.scene import Frequency, LightType, Projection
from app.model.variants import variant_for
from app.scenefiles.user_presets import ENV, folder, listing
from app.state import camera_control, warmup
from app.state.documents import open_path, save_to
from app.state.history import History
from app.state.state import STATUS_SECONDS, load_preset
from tests.gui.conftest import StateFactory


def test_the_press_frame_and_the_threshold_move_nothing() -> None:
    # Pressed this frame: the delta is the way from the panel, not a drag.
    assert camera_control.drag_delta(True, False, (300, 300), (300, 300), (-400, 5)) == (0, 0)
    # Within the threshold of the press: still a click.
    assert camera_control.drag_delta(False, False, (300, 300), (302, 300), (2, 0)) == (0, 0)
    assert camera_control.drag_delta(False, False, (300, 300), (310, 300), (8, 0)) == (8, 0)
    assert camera_control.drag_delta(False, True, (300, 300), (301, 300), (1, 0)) == (1, 0)


def test_orthographic_zoom_changes_the_height_and_perspective_the_distance() -> None:
    cam = load_preset("course-init").camera
    assert cam.projection is Projection.ORTHOGRAPHIC
    zoomed = camera_control.zoom(cam, 3)
    assert zoomed.ortho_height == pytest.approx(cam.ortho_height * 0.9 ** 3)
    assert zoomed.eye == cam.eye  # the eye's distance changes nothing in an orthographic view
    far = camera_control.zoom(cam, -200)
    assert far.ortho_height == camera_control.MAX_ORTHO_HEIGHT
    persp = load_preset("phong-full").camera
    assert camera_control.zoom(persp, 1).ortho_height == persp.ortho_height


def test_a_burst_of_notches_is_one_undo_step_and_quitting_does_not_ask(
        new_state: StateFactory) -> None:
    state = new_state("course-init")
    start = state.scene
    t = 100.0
    for _ in range(10):
        cam = camera_control.zoom(state.scene.camera, 1)
        state.history.record(state.scene, "view-zoom", burst_s=0.6, now=t)
        state.scene = replace(state.scene, camera=cam)
        state.history.close()  # the frame loop closes gestures every frame
        t += 0.1
    assert len(state.history.undo_stack) == 1
    assert state.dirty and not state.unsaved_work
    state.undo()
    assert state.scene == start
    # A pause longer than the burst starts a new step.
    h = History()
    h.record(start, "view-zoom", burst_s=0.6, now=0.0)
    h.close()
    h.record(start, "view-zoom", burst_s=0.6, now=5.0)
    assert len(h.undo_stack) == 2


def test_titles_say_edited_from_the_preset_until_saved_under_a_name(
        new_state: StateFactory, tmp_path: Path) -> None:
    state = new_state("course-init")
    assert state.document_label() == f"course-init: {state.scene.title}"
    state.edit(replace(state.scene, background=(0.1, 0.1, 0.1)))
    assert state.document_label() == "edited from course-init"
    assert save_to(state, tmp_path / "lecture.toml")
    assert state.document_label() == "lecture.toml"
    # A restored autosave is an edit of the scene the lab opened on.
    state = new_state("phong-full")
    state.edit(load_preset("teapot-brass"))
    state.mark_restored("'The Utah teapot in brass' from 2026-12-15 04:00")
    assert state.document_label() == (
        "restored autosave of 'The Utah teapot in brass' from 2026-12-15 04:00")
    assert "phong-full" not in state.document_label()
    state.undo()  # back to the scene the lab opened on: the label says so again
    assert state.document_label().startswith("phong-full: ")


def test_status_lines_expire(new_state: StateFactory) -> None:
    state = new_state("course-init")
    state.status = "Saved /tmp/x.toml"
    assert state.status_line() == "Saved /tmp/x.toml"
    assert state.status_line(state.status_at + STATUS_SECONDS + 0.1) == state.document_label(
        long=True)


def test_the_user_presets_folder(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(ENV, raising=False)
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "data"))
    assert folder() == tmp_path / "data" / "lightlab" / "presets"
    monkeypatch.delenv("XDG_DATA_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert folder() == tmp_path / "home" / ".local" / "share" / "lightlab" / "presets"
    monkeypatch.setenv(ENV, str(tmp_path / "mine"))
    assert listing() == []
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "b.toml").write_text("")
    (tmp_path / "mine" / "a.toml").write_text("")
    (tmp_path / "mine" / "notes.txt").write_text("")
    assert [p.name for p in listing()] == ["a.toml", "b.toml"]


def test_a_file_that_is_no_scene_says_what_it_is(new_state: StateFactory, tmp_path: Path) -> None:
    jpeg = tmp_path / "photo.dat"
    jpeg.write_bytes(b"\xff\xd8\xff\xe0" + bytes(20))
    state = new_state("course-init")
    before = state.scene
    assert not open_path(state, jpeg)
    assert state.scene == before
    assert "JPEG image" in state.status and ".toml" in state.status
    assert "TOML" not in state.status
    assert "Wavefront OBJ mesh" in (not_a_scene(tmp_path / "bunny.obj") or "")
    assert not_a_scene(tmp_path / "scene.toml") is None


def test_every_structural_click_is_warmed_up() -> None:
    """The scene each click makes has its variant among the warm-up's neighbours."""
    for name in ("course-init", "phong-full", "teapot-brass"):
        scene = load_preset(name)
        warmed = {variant_for(s) for s in warmup.neighbours(scene, 0, 0, 16 / 9)}
        clicks = [replace(scene, shading=replace(scene.shading, frequency=f)) for f in Frequency]
        for kind in (LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT, LightType.AMBIENT):
            lights = list(scene.lights)
            lights[0] = light_placement.change_type(scene, 0, kind, 0, 16 / 9)
            clicks.append(replace(scene, lights=tuple(lights)))
        added, _ = light_placement.new_light(scene, 0, 16 / 9)
        clicks.append(replace(scene, lights=(*scene.lights, added)))
        for click in clicks:
            assert variant_for(click) in warmed | {variant_for(scene)}, name


def test_save_as_of_an_edited_preset_stops_claiming_its_title(
        new_state: StateFactory, tmp_path: Path) -> None:
    from app.scenefiles import presets

    state = new_state("course-init")
    preset_title = state.scene.title
    material = replace(state.scene.objects[0].material, shininess=475.0)
    state.edit(replace(state.scene, objects=(replace(state.scene.objects[0],
                                                     material=material),)))
    assert save_to(state, tmp_path / "lecture2")
    saved = presets.load(tmp_path / "lecture2.toml")
    assert saved.title == "lecture2: edited from the course-init preset"
    assert preset_title in saved.description and "Made by editing" in saved.description
    assert saved.objects[0].material.shininess == 475.0
    # Reset now means the file as saved, so Reset-then-Save cannot overwrite
    # lecture2 with the preset.
    state.edit(replace(state.scene, background=(0.5, 0.5, 0.5)))
    state.reset_to_origin()
    assert state.scene == saved


def test_save_as_keeps_a_title_the_user_gave_and_an_unedited_preset_s(
        new_state: StateFactory, tmp_path: Path) -> None:
    from app.scenefiles import presets

    state = new_state("course-init")
    assert save_to(state, tmp_path / "same")
    assert presets.load(tmp_path / "same.toml").title == state.scene.title
    state = new_state("course-init")
    state.edit(replace(state.scene, title="Lecture 2: the highlight"))
    assert save_to(state, tmp_path / "mine")
    assert presets.load(tmp_path / "mine.toml").title == "Lecture 2: the highlight"
