"""The command line as a user meets it: real processes, real files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.images import load_scene_from_png
from tests.conftest import PRESETS, ROOT
from tests.helpers import lightlab


def test_render_one_preset_is_the_renderers_image(tmp_path: Path, renderer: Renderer) -> None:
    out = tmp_path / "course.png"
    run = lightlab("render", "course-init", "-o", str(out), "--size", "200x150")
    assert run.returncode == 0, run.stderr
    pixels = np.asarray(Image.open(out).convert("RGB"))
    assert pixels.shape == (150, 200, 3)
    scene = presets.load(PRESETS / "course-init.toml")
    assert np.array_equal(pixels, renderer.render_image(scene, 200, 150))
    assert load_scene_from_png(out) == scene, "the PNG carries its scene"


def test_render_folder_of_presets(tmp_path: Path) -> None:
    run = lightlab("render", str(PRESETS), "-o", str(tmp_path / "shots"), "--size", "64x48")
    assert run.returncode == 0, run.stderr
    written = sorted(p.stem for p in (tmp_path / "shots").glob("*.png"))
    assert written == sorted(p.stem for p in PRESETS.glob("*.toml"))
    assert "render [" in run.stderr, "a batch shows its progress"


def test_works_from_any_directory(tmp_path: Path) -> None:
    run = lightlab("render", "phong-full", "-o", "x.png", "--size", "32x32", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "x.png").exists()


def test_override_changes_the_image(tmp_path: Path) -> None:
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert lightlab("render", "phong-full", "-o", str(a), "--size", "96x96").returncode == 0
    run = lightlab("render", "phong-full", "-o", str(b), "--size", "96x96",
                   "--set", "material.shininess=5")
    assert run.returncode == 0, run.stderr
    assert load_scene_from_png(b).objects[0].material.shininess == 5.0
    assert not np.array_equal(np.asarray(Image.open(a)), np.asarray(Image.open(b)))


@pytest.mark.parametrize(("args", "message"), [
    (["render", "no-such-preset", "-o", "OUT"], "no-such-preset.toml: no such file"),
    (["render", "phong-full", "-o", "OUT", "--set", "material.kd=[2, 0, 0]"],
     "--set: objects[0].material.kd[0]: expected a number in [0, 1], got 2"),
    (["render", "BAD", "-o", "OUT"], "lights[0].direction: expected a non-zero vector"),
    (["render", "phong-full", "BAD", "-o", "OUT"], "lights[0].direction"),
    (["show", "BAD"], "lights[0].direction: expected a non-zero vector, got [0, 0, 0]"),
])
def test_user_errors_are_one_line_exit_2_and_write_nothing(
    tmp_path: Path, args: list[str], message: str
) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text('[[lights]]\ndirection = [0, 0, 0]\n')
    out = tmp_path / "out.png"
    run = lightlab(*[str(bad) if a == "BAD" else str(out) if a == "OUT" else a for a in args])
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("lightlab: error: "), run.stderr
    assert message in lines[0]
    assert "Traceback" not in run.stderr
    assert not out.exists()


def test_never_replaces_a_file_the_lab_did_not_write(tmp_path: Path) -> None:
    precious = tmp_path / "holiday.png"
    Image.new("RGB", (4, 4), (1, 2, 3)).save(precious)
    before = precious.read_bytes()
    run = lightlab("render", "phong-full", "-o", str(precious), "--size", "16x16")
    assert run.returncode == 2 and "was not written by the lab" in run.stderr
    assert precious.read_bytes() == before
    assert lightlab("render", "phong-full", "-o", str(precious), "--size", "16x16",
                    "--force").returncode == 0
    # A render the lab wrote itself may be rendered again.
    assert lightlab("render", "bulb-point", "-o", str(precious), "--size", "16x16").returncode == 0
    assert load_scene_from_png(precious).title.startswith("Point light")


def test_show_prints_toml_that_loads_back() -> None:
    run = lightlab("show", "warn-spotlight", "--set", "lights[0].spot_exponent=40")
    assert run.returncode == 0, run.stderr
    scene = presets.loads(run.stdout)
    expected = presets.apply_override(presets.load(PRESETS / "warn-spotlight.toml"),
                                      "lights[0].spot_exponent=40")
    assert scene == expected
    assert "global_ambient" in run.stdout, "defaults are filled in"


def test_bad_size_is_a_usage_error(tmp_path: Path) -> None:
    run = lightlab("render", "phong-full", "-o", str(tmp_path / "x.png"), "--size", "big")
    assert run.returncode == 2 and "expected WxH" in run.stderr


def test_open_without_a_display_says_so_in_one_line() -> None:
    import os

    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run([sys.executable, "-m", "app", "open", "teapot-brass"], env=env,
                         cwd=ROOT, capture_output=True, text=True, timeout=60)
    lines = run.stderr.strip().splitlines()
    assert run.returncode == 1 and len(lines) == 1, run.stderr
    assert "DISPLAY" in lines[0] and "xvfb" in lines[0]


def test_open_a_missing_preset_is_a_user_error() -> None:
    run = lightlab("open", "no-such-preset")
    assert run.returncode == 2 and "no-such-preset.toml: no such file" in run.stderr


def test_an_output_named_like_a_file_is_not_made_a_folder(tmp_path: Path) -> None:
    # Before: `-o picture.jpg` rendered into a new folder called picture.jpg.
    from tests.files_support import run_cli

    for name, what in (("picture.jpg", "a JPEG image"), ("scene.toml", "a preset")):
        code, _, err = run_cli("render", "phong-full", "-o", str(tmp_path / name),
                               "--size", "8x8")
        assert code == 2 and f"{name}: -o is a .png file or a folder, not {what}" in err, err
    assert not list(tmp_path.iterdir())
    # A folder that exists is a folder, whatever its name.
    (tmp_path / "v1.obj").mkdir()
    code, _, err = run_cli("render", "phong-full", "-o", str(tmp_path / "v1.obj"),
                             "--size", "8x8")
    assert code == 0 and (tmp_path / "v1.obj" / "phong-full.png").is_file(), err


def test_show_writes_each_vector_on_one_line() -> None:
    run = lightlab("show", "course-init")
    assert run.returncode == 0, run.stderr
    text = run.stdout
    assert "eye = [0.0, 0.0, 10.5]" in text and "background = [0.0, 0.0, 0.0]" in text
    lines = text.splitlines()
    assert not [ln for ln in lines if ln.strip() in {"[", "]"} or ln.endswith("= [")], \
        "no array of numbers is spread over several lines"
    assert presets.loads(text) == presets.load(PRESETS / "course-init.toml")


def test_version_is_pyprojects() -> None:
    import tomllib

    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    run = lightlab("--version")
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == f"lightlab {declared}"


def test_presets_lists_every_preset_with_the_title_its_file_holds(tmp_path: Path) -> None:
    import os
    import tomllib

    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "my-sun.toml").write_text('title = "My own sun"\n')
    (mine / "broken.toml").write_text("title = \n")
    env = {**os.environ, "LIGHTLAB_USER_PRESETS": str(mine)}
    run = subprocess.run([sys.executable, "-m", "app", "presets"], capture_output=True,
                         text=True, cwd=ROOT, env=env, timeout=120)
    assert run.returncode == 0, run.stderr
    listed = {ln.split()[0]: ln for ln in run.stdout.splitlines()}
    teaching = sorted(PRESETS.glob("*.toml"))
    for path in teaching:
        title = tomllib.loads(path.read_text())["title"]
        assert listed[path.stem].split(None, 1)[1] == title, path.stem
    assert "My own sun" in listed["my-sun"] and str(mine / "my-sun.toml") in listed["my-sun"]
    assert "cannot be read" in listed["broken"], "a bad file is named, the others still listed"
    names = [ln.split()[0] for ln in run.stdout.splitlines()]
    assert names == [p.stem for p in teaching] + ["broken", "my-sun"], "the lab's first, sorted"
