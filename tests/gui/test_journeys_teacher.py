"""Issue 12's journeys, asserted on the pixels the class sees (tests/gui/journeys_driver.py).

The window's 3D view is held against renders of the same scene by the headless
renderer, without glyphs: where the two agree the view shows the scene, where
they differ at a light's projected position its glyph is on screen.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.model.scene import LightType, Material, Scene
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.state import picking
from tests.gui.runner import engine_run
from tests.helpers import lit_share

ROOT = Path(__file__).resolve().parents[2]
DRIVER = Path(__file__).with_name("journeys_driver.py")
POINTER_DRIVER = Path(__file__).with_name("pointer_driver.py")
RUN_TIMEOUT_S = 150
GLYPH_RADIUS_PX = 6
GLYPH_CONTRAST = 60  # levels a glyph's pixel differs from the scene behind it


@pytest.fixture(scope="module")
def run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    results = engine_run(display, DRIVER, tmp_path_factory.mktemp("journeys"), RUN_TIMEOUT_S)
    for name in ("lights", "press", "zoom"):
        assert name in results and "exception" not in results[name], results.get(name)
        assert not results[name]["engine_error"], results["_log"]
    return results


def _view(run: dict[str, Any], step: str) -> tuple[np.ndarray, Scene]:
    out = Path(run["_out"])
    return np.load(out / f"{step}.npy").astype(int), presets.load(out / f"{step}.toml")


def _object_mask(renderer: Renderer, scene: Scene, w: int, h: int) -> np.ndarray:
    black = Material(ka=(0, 0, 0), kd=(0, 0, 0), ks=(0, 0, 0))
    objects = tuple(replace(o, material=replace(black, emission=(1.0, 1.0, 1.0)) if i == 0
                            else black) for i, o in enumerate(scene.objects))
    glow = replace(scene, background=(0, 0, 0), objects=objects)
    return renderer.render_image(glow, w, h).max(axis=-1) > 128


def _lit_share(renderer: Renderer, view: np.ndarray, scene: Scene) -> float:
    """The share of object 0's pixels in the window's view above the ambient picture."""
    h, w = view.shape[:2]
    mask = _object_mask(renderer, scene, w, h)
    dark = replace(scene, lights=tuple(replace(light, enabled=False) for light in scene.lights))
    return lit_share(view, renderer.render_image(dark, w, h), mask)


def _agreement(renderer: Renderer, view: np.ndarray, scene: Scene) -> float:
    """The share of object 0's pixels where the view is the headless render."""
    h, w = view.shape[:2]
    mask = _object_mask(renderer, scene, w, h)
    plain = renderer.render_image(scene, w, h).astype(int)
    return float(((np.abs(view - plain).max(axis=-1) <= 2) & mask).sum() / mask.sum())


def _glyph_on_screen(renderer: Renderer, view: np.ndarray, scene: Scene, index: int) -> bool:
    h, w = view.shape[:2]
    at = picking.screen_position(scene, w, h, scene.lights[index].position)
    if at is None or not (0 <= at[0] < w and 0 <= at[1] < h):
        return False
    plain = renderer.render_image(scene, w, h).astype(int)
    x, y = int(at[0]), int(at[1])
    r = GLYPH_RADIUS_PX
    box = np.abs(view[max(y - r, 0):y + r, max(x - r, 0):x + r]
                 - plain[max(y - r, 0):y + r, max(x - r, 0):x + r]).max(axis=-1)
    return int((box > GLYPH_CONTRAST).sum()) >= 5


def test_course_init_point_spot_and_a_second_light_keep_the_sphere_lit(
        run: dict[str, Any], renderer: Renderer) -> None:
    steps = run["lights"]
    assert [steps[s]["lights"] for s in ("course_init", "point", "spot", "added")] == [
        ["directional"], ["point"], ["spot"], ["spot", "point"]]
    shares = {}
    for step in ("course_init", "point", "spot", "added"):
        view, scene = _view(run, step)
        assert _agreement(renderer, view, scene) > 0.9, f"{step}: the view is not the scene"
        shares[step] = _lit_share(renderer, view, scene)
    # The sun lights most of the sphere; the point light, from where the sun's
    # rays came, most of that; the spot a disc whose edge is on the sphere;
    # the second light more again. Before issue 12 the point went black.
    assert shares["course_init"] > 0.6, shares
    assert shares["point"] > 0.4, shares
    assert 0.1 < shares["spot"] < shares["point"], shares
    assert shares["added"] > shares["spot"] + 0.1, shares


def test_the_glyphs_are_in_the_view(run: dict[str, Any], renderer: Renderer) -> None:
    for step, indices in (("point", [0]), ("spot", [0]), ("added", [0, 1])):
        view, scene = _view(run, step)
        for index in indices:
            assert scene.lights[index].type in (LightType.POINT, LightType.SPOT)
            assert _glyph_on_screen(renderer, view, scene, index), (step, index)


def test_the_status_line_says_what_happened(run: dict[str, Any]) -> None:
    steps = run["lights"]
    assert "point light" in steps["point"]["status"]
    assert "spot" in steps["spot"]["status"] and "aimed" in steps["spot"]["status"]
    assert "added" in steps["added"]["status"]
    assert steps["point"]["label"] == "edited from course-init"


def test_a_press_coming_from_the_panel_selects_and_does_not_move_the_camera(
        run: dict[str, Any]) -> None:
    before, after = run["press"]["before"], run["press"]["after"]
    assert after["camera"] == before["camera"]
    assert after["undo_steps"] == before["undo_steps"]
    assert before["selected_object"] == 1 and after["selected_object"] == 0
    view_before, _ = _view(run, "press_before")
    view_after, _ = _view(run, "press_after")
    assert np.array_equal(view_before, view_after), "the picture moved"


def test_ten_notches_zoom_the_orthographic_view_and_one_undo_restores_it(
        run: dict[str, Any]) -> None:
    z = run["zoom"]
    before, zoomed, undone = z["before"], z["zoomed"], z["undone"]
    assert zoomed["camera"][2] == pytest.approx(before["camera"][2] * 0.9 ** 10)
    assert zoomed["undo_steps"] == before["undo_steps"] + 1
    view_before, _ = _view(run, "zoom_before")
    view_zoomed, _ = _view(run, "zoomed")
    view_undone, _ = _view(run, "undone")
    # The unit sphere spans 2 / 3 of the view's height before; at a height of
    # 3 * 0.9^10 = 1.05 it overfills the whole view.
    height, width = view_before.shape[:2]
    # Down the middle column (the sun's arrow glyph is off to the upper right).
    rows = [int((v[:, width // 2].max(axis=-1) > 4).sum()) for v in (view_before, view_zoomed)]
    assert rows[0] == pytest.approx(height * 2 / 3, abs=4), rows
    assert (view_zoomed.max(axis=-1) > 4).mean() > 0.97
    assert undone["camera"] == before["camera"]
    assert np.array_equal(view_undone, view_before)
    assert not zoomed["quit_asks"] and not undone["quit_asks"] and not undone["asked"]
    assert not zoomed["unsaved_work"]
    # Issue 17: Reset restores the orthographic height zoom changed.
    assert z["reset"]["camera"] == before["camera"]
    view_reset, _ = _view(run, "reset")
    assert np.array_equal(view_reset, view_before)


def test_a_real_pointer_from_the_panel_pressing_in_the_view_does_not_jump(
        display: str, tmp_path: Path) -> None:
    """X events through glfw, as a hand makes them: resting on the panel, then
    the move into the view and the press between two frames."""
    if shutil.which("xdotool") is None:
        pytest.skip("xdotool is not installed (apt-get install xdotool)")
    env = {**os.environ, "DISPLAY": display, "PYTHONPATH": str(ROOT)}
    lab = subprocess.Popen([sys.executable, str(POINTER_DRIVER), str(tmp_path)], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (tmp_path / "ready").exists():
            assert lab.poll() is None and time.monotonic() < deadline, "the lab did not start"
            time.sleep(0.2)
        w, h = json.loads((tmp_path / "ready").read_text())

        def xdo(*args: str) -> str:
            return subprocess.run(["xdotool", *args], env=env, capture_output=True, text=True,
                                  check=True, timeout=10).stdout
        window = xdo("search", "--name", "Lighting Lab").split()[0]
        xdo("mousemove", "--window", window, str(w + 200), str(h // 2))  # on the panel
        time.sleep(0.5)
        # The sphere, at the view's middle, a little above the target.
        xdo("mousemove", "--window", window, str(w // 2), str(int(h * 0.45)),
            "mousedown", "1")
        time.sleep(0.3)
        xdo("mouseup", "1")
        time.sleep(0.5)
        (tmp_path / "done").write_text("")
        lab.wait(timeout=30)
    finally:
        if lab.poll() is None:
            lab.kill()
    result = json.loads((tmp_path / "state.json").read_text())
    assert result["camera_kept"] and result["undo_steps"] == 0, result
    assert result["selected_object"] == 0, "a press without a drag selects the sphere"
    assert np.array_equal(np.load(tmp_path / "before.npy"), np.load(tmp_path / "after.npy"))
