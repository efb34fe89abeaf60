"""A user's own content in the real window (tests/gui/content_driver.py): a
70,000-triangle mesh file dropped on the lab, the Sweep... dialog, Record."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import imageio.v2 as imageio
import numpy as np
import pytest
from PIL import Image

from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from tests.gui.runner import run_driver, step

ROOT = Path(__file__).resolve().parents[2]
DRIVER = Path(__file__).with_name("content_driver.py")


@pytest.fixture(scope="module")
def run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("content-gui")
    return run_driver(display, DRIVER, out, results=out / "results.json", timeout_s=240)


def test_a_dropped_mesh_file_is_added_and_drawn_as_render_draws_it(
    run: dict[str, Any], renderer: Renderer
) -> None:
    data = step(run, "drop_mesh")
    assert data["added"] == 1 and data["mesh"] == "file"
    assert "Added bunny.obj: 70,000 triangles" in data["status"]
    out = Path(run["_out"])
    view = np.load(out / "mesh-view.npy")
    scene = presets.loads((out / "mesh-scene.toml").read_text())
    expected = renderer.render_image(scene, view.shape[1], view.shape[0])
    off = np.abs(view.astype(int) - expected.astype(int)).max(axis=-1)
    assert (expected.max(axis=-1) > 40).mean() > 0.1, "the mesh fills a good part of the view"
    assert (off > 2).mean() < 0.002, "the window shows what lightlab render draws"


def test_a_dropped_mesh_lands_beside_the_scene_in_view(run: dict[str, Any],
                                                      renderer: Renderer) -> None:
    """Every mesh is fitted into the unit sphere at the origin, where the
    preset's sphere is: it must be put beside it, where the class sees it, and
    the file joins the recent files."""
    import dataclasses

    data = step(run, "drop_mesh")
    out = Path(run["_out"])
    scene = presets.loads((out / "dropped-scene.toml").read_text())
    view = np.load(out / "dropped-view.npy").astype(int)
    h, w = view.shape[:2]
    # The view as drawn equals the scene, and the mesh alone covers a good part
    # of it where the rest of the scene does not: beside the sphere, not in it.
    assert np.abs(view - renderer.render_image(scene, w, h).astype(int)).max() <= 2
    without = dataclasses.replace(scene, objects=scene.objects[:-1])
    only = dataclasses.replace(scene, objects=scene.objects[-1:], background=(0.0, 0.0, 0.0))
    mesh_px = renderer.render_image(only, w, h).max(axis=-1) > 10
    rest_px = (renderer.render_image(dataclasses.replace(without, background=(1.0, 0.0, 1.0)),
                                     w, h).astype(int) != [255, 0, 255]).any(axis=-1)
    free = mesh_px & ~rest_px
    assert free.mean() > 0.03, f"only {free.mean():.1%} of the view shows the mesh"
    assert (mesh_px & rest_px).sum() < 0.1 * mesh_px.sum(), "it hides behind nothing"
    assert data["recent"] and data["recent"][0].endswith("bunny.obj")


def test_the_sweep_dialog_writes_a_sheet_of_the_current_scene(run: dict[str, Any]) -> None:
    data = step(run, "sweep_dialog")
    assert len(data["sheets"]) == 1 and "Sweep sheet of 7 tiles" in data["status"]
    sheet = Path(data["sheets"][0])
    width, _ = Image.open(sheet).size
    assert width > 7 * 64
    assert load_scene_from_png(sheet).objects[0].mesh == "file"


def test_record_saves_what_the_view_shows(run: dict[str, Any]) -> None:
    data = step(run, "record")
    assert data["finished"] and len(data["clips"]) == 1, data["status"]
    frames = imageio.mimread(data["clips"][0], memtest=False)
    w, h = data["size"]
    assert len(frames) == 25 and frames[0].shape == (h, w, 3)
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).mean() > 1.0, \
        "the orbiting light moves in the clip"
