"""The Python API (app/api.py) and its documented example."""

from __future__ import annotations

import io
import subprocess
import sys
import tomllib
from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pytest
from PIL import Image

from app import api
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from tests.conftest import ROOT


@pytest.fixture(autouse=True)
def _one_context(session_renderer: Renderer) -> None:
    # The suite's one EGL context: the API draws with it rather than make a
    # second one, which would leave the session's not current.
    api.use_renderer(session_renderer)


def test_the_example_script_runs(tmp_path: Path) -> None:
    run = subprocess.run([sys.executable, str(ROOT / "docs/examples/api_tour.py"),
                          str(tmp_path)], capture_output=True, text=True, cwd=ROOT, timeout=180)
    assert run.returncode == 0, run.stderr
    made = {p.name for p in tmp_path.iterdir()}
    assert {"teapot.png", "capsule.png", "shininess.png", "orbit.gif"} <= made
    assert load_scene_from_png(tmp_path / "teapot.png").objects[0].material.shininess == 120
    assert len(imageio.mimread(tmp_path / "orbit.gif", memtest=False)) == 8
    error = float(run.stdout.split("float64 reference")[1].split()[0])
    assert error <= 2e-4, "a mesh from a file holds against the reference"


def test_set_is_the_command_lines_set(renderer: Renderer) -> None:
    base = presets.load(presets.find("course-init"))
    changed = api.load("course-init").set("material.kd", (0.9, 0.1, 0.1)) \
        .set("shading.frequency", "phong").set("light.intensity", 0.5)
    expected = base
    for assignment in ("material.kd=[0.9, 0.1, 0.1]", "shading.frequency=phong",
                       "light.intensity=0.5"):
        expected = presets.apply_override(expected, assignment)
    assert changed.model == expected
    pixels = changed.render(80, 60)
    assert np.array_equal(pixels, renderer.render_image(expected, 80, 60))
    assert pixels[..., 0].mean() > 2 * pixels[..., 1].mean(), "a red diffuse colour"


def test_mistakes_are_the_usual_one_line_errors() -> None:
    with pytest.raises(presets.PresetError, match=r"material.shininess: expected"):
        api.load("course-init").set("material.shininess", -5)
    with pytest.raises(presets.PresetError, match="unknown key"):
        api.load("course-init").set("material.gloss", 1)


def test_a_scene_built_in_code_shows_itself_in_jupyter() -> None:
    scene = api.build(api.SceneObject(mesh="torus", material=api.Material(kd=(0.1, 0.8, 0.1))),
                      lights=[api.Light(direction=(0.0, -1.0, -1.0))])
    png = Image.open(io.BytesIO(scene._repr_png_()))
    assert png.size == api.PREVIEW_SIZE
    assert np.array_equal(np.asarray(png.convert("RGB")), scene.render(*api.PREVIEW_SIZE))
    green = np.asarray(png.convert("RGB")).astype(int)
    assert (green[..., 1] > green[..., 0] + 40).mean() > 0.05, "the green torus is there"


def test_sweep_and_frames() -> None:
    scene = api.load("course-init")
    result = scene.sweep("material.shininess=2:32:3:log", size=(48, 48))
    assert [s.model.objects[0].material.shininess for s in result.scenes] == \
        pytest.approx([2.0, 8.0, 32.0])
    assert all(np.array_equal(img, s.render(48, 48))
               for img, s in zip(result.images, result.scenes, strict=True))
    frames = list(scene.frames(seconds=0.4, fps=10, orbit_light=0, size=(32, 24), samples=0))
    assert len(frames) == 4 and frames[0].shape == (24, 32, 3)
    assert np.array_equal(frames[0], scene.render(32, 24)), "frame 0 is the scene itself"


def test_import_lightlab_is_the_api_from_any_folder(tmp_path: Path) -> None:
    """`import lightlab` is the public name (docs/api.md): the same objects as
    app.api, from a folder that holds no lab, so it is the installed package."""
    import subprocess
    import sys

    script = ("import lightlab, app.api as api\n"
              "assert sorted(set(lightlab.__all__) - {'__version__'}) == sorted(api.__all__)\n"
              "assert all(getattr(lightlab, n) is getattr(api, n) for n in api.__all__)\n"
              "print(lightlab.__version__, lightlab.load('course-init').render(16, 12).shape)\n")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         cwd=tmp_path, timeout=120)
    assert run.returncode == 0, run.stderr
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert run.stdout.split() == [version, "(12,", "16,", "3)"]
