"""The real lab in a real window, driven as a user would (tests/gui/driver.py).

One window runs every step (loading a preset, dragging the shininess slider,
switching a light's type, F12, reopening the screenshot, Save As over an
existing file, presentation mode); these tests check what each step saw, and
compare the screenshot with `lightlab render` of the same scene.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from tests.gui.runner import ROOT, step

# lab_run (tests/gui/conftest.py) is driver.py's one run of the lab; the teaching
# instruments' checks (test_gui_instruments.py) read the same run.


def test_the_run_ended_cleanly(lab_run: dict[str, Any]) -> None:
    assert lab_run["_engine"]["error"] is None, lab_run["_engine"]["error"]


def test_load_preset_from_the_picker(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "load_preset")
    assert data["loaded"] == "specular-falloff" and data["equal_to_file"]
    assert data["back"] == "phong-full" and data["back_equal"]


def test_shininess_drag_shrinks_the_highlight(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "shininess")
    assert data["shininess_after"] > data["shininess_before"]
    assert data["highlight_before"] > 50, "no highlight to start with"
    assert data["highlight_after"] < data["highlight_before"] * 0.7
    assert data["after_undo"] == data["shininess_before"], "Ctrl+Z undoes the whole drag"


def test_light_type_shows_only_its_controls(lab_run: dict[str, Any]) -> None:
    seen = step(lab_run, "light_type")["controls"]
    assert seen["point"]["Position"] and seen["point"]["kc"]
    assert not seen["point"]["Cutoff"] and not seen["point"]["Direction"]
    assert seen["spot"]["type_now"] == "spot"
    assert seen["spot"]["Cutoff"] and seen["spot"]["Warn exponent p"] and seen["spot"]["Axis"]
    assert seen["directional"]["Direction"]
    assert not seen["directional"]["Position"] and not seen["directional"]["kc"]
    assert not seen["directional"]["Cutoff"]
    assert seen["ambient"]["Intensity"] and not seen["ambient"]["Direction"]
    assert lab_run["light_type"]["after_undo"] == "point"


def test_screenshot_equals_lightlab_render(lab_run: dict[str, Any], tmp_path: Path) -> None:
    data = step(lab_run, "screenshot")
    assert data["path"], data["status"]
    shot = Path(data["path"])
    assert shot.parent.name == "screenshots" and shot.name.startswith("lightlab-")
    assert str(shot) in data["status"]
    pixels = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    height, width = pixels.shape[:2]
    reference = tmp_path / "reference.png"
    subprocess.run([sys.executable, "-m", "app", "render", data["scene"], "-o", str(reference),
                    "--size", f"{width}x{height}"], cwd=ROOT, check=True, timeout=60,
                   env={**os.environ, "PYTHONPATH": str(ROOT)})
    expected = np.asarray(Image.open(reference).convert("RGB")).astype(int)
    assert np.abs(pixels - expected).max() <= 1
    # The view on screen showed the light's glyph; the screenshot must not.
    view = np.load(data["view"]).astype(int)
    differs = (np.abs(view - pixels).max(axis=-1) > 1).mean()
    assert 0.0 < differs < 0.05, f"{differs:.3%} of pixels differ between view and screenshot"


def test_screenshot_button_at_full_hd(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "screenshot")
    assert data["full_hd_path"], "the button wrote no new file"
    big = Path(data["full_hd_path"])
    assert Image.open(big).size == (1920, 1080)
    assert sorted([Path(data["path"]).name, big.name])[-1] == big.name, "names sort by time"


def test_unwritable_screenshot_folder_is_reported(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "screenshot")
    assert data["unwritable_status"].startswith("Screenshot not saved:")
    assert data["unwritable_kept_scene"]


def test_screenshot_reopens_to_the_same_scene(lab_run: dict[str, Any]) -> None:
    """The scene comes back; an edited preset's picture is titled as the edit
    (as Save As titles it), never with the preset's own claims."""
    import dataclasses

    taken = step(lab_run, "screenshot")
    shot = Path(taken["path"])
    scene = presets.load(taken["scene"])
    carried = load_scene_from_png(shot)
    assert dataclasses.replace(carried, title=scene.title,
                               description=scene.description) == scene
    assert taken["preset"] and carried.title == f"{shot.stem}: edited from the " \
        f"{taken['preset']} preset"
    data = step(lab_run, "reopen")
    assert data["restored"], data["status"]
    assert data["title"] == carried.title
    assert taken["preset_title"] not in data["picker"], data["picker"]
    assert data["bad_kept_scene"] and data["bad_status"].startswith("Not opened:")


def test_save_as_never_overwrites_silently(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "save_as_asks")
    assert data["asked"] and data["kept"]


def test_tab_hides_the_panels(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "presentation")
    assert data["presenting"] and data["back"]
    assert data["view_width_presenting"] > data["view_width_with_panels"]


def test_f11_toggles_full_screen(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "presentation")
    assert data["full_screen"] and data["windowed_again"]
    assert data["display_full"][0] > data["display_after"][0]


def test_mouse_orbits_zooms_and_picks_in_the_view(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "mouse_in_view")
    assert data["eye_moved"] and data["distance_kept"]
    assert data["selection_after_drag"] == 0, "an orbit drag must not change the selection"
    assert data["undo_restored"]
    assert data["click_picked"] == 1, "clicking the floor selects the plane"
    assert data["zoomed_closer"]
    assert data["light_dragged"] and data["camera_kept_while_dragging_light"]


def test_closing_with_unsaved_edits_asks(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "exit_asks")
    assert not data["exit_allowed_at_once"] and data["asked"] and data["still_running"]
    assert data["saved_then_quit"], "Save As... in the question saves, then quits"


def test_dropping_a_lab_png_opens_it(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "drop")
    assert data["registered"], "no glfw drop callback"
    assert data["restored"], data["status"]


def test_orbit_animation_moves_the_light_and_stops_idling(lab_run: dict[str, Any]) -> None:
    data = step(lab_run, "animation")
    assert data["moved"] and data["radius_kept"] and data["height_kept"]
    assert data["idling_while_animating"] is False and data["idling_after"] is True


def test_motion_resolution_and_the_still_frame(lab_run: dict[str, Any], renderer: Renderer) -> None:
    """While the light orbits the view may draw smaller (it does when the frame
    is over budget, as on this software rasteriser); once still, it is the full
    frame again: equal to lightlab render of the same scene."""
    motion = step(lab_run, "animation")["motion"]
    if motion["reduced"]:
        assert motion["shown_size"][0] < motion["view_size"][0]
        assert 0.29 < motion["scale"] < 1.0
    assert motion["reduced_after"] is False
    data = step(lab_run, "animation")
    view = np.load(data["still_view"]).astype(int)
    scene = presets.load(data["still_scene"])
    expected = renderer.render_image(scene, view.shape[1], view.shape[0]).astype(int)
    assert np.abs(view - expected).max() <= 1


def test_measure_gives_the_frames_error_against_the_reference(
    lab_run: dict[str, Any], renderer: Renderer
) -> None:
    """The Stats panel's numbers equal frame_error of the same scene's frame,
    computed here from a separate render, and the heat map matches."""
    from app.reference.compare import frame_error

    data = step(lab_run, "measure")
    assert data["shown_heatmap"] and data["status"].startswith("Measured:")
    scene = presets.load(data["scene"])
    w, h = data["size"]
    expected = frame_error(scene, renderer.render_image(scene, w, h, dtype="f32"), w, h)
    assert data["pixels"] == expected.pixels > 1000
    assert abs(data["max_abs"] - expected.max_abs) <= 1e-6
    assert abs(data["rmse"] - expected.rmse) <= 1e-7
    assert data["max_abs"] > 0.0 and 0.0 <= data["share"] <= 1.0
    assert np.array_equal(np.load(data["heatmap"]), expected.heatmap_rgb_u8)
