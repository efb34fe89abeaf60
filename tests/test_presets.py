"""Presets: every shipped one loads and renders; bad ones fail with one clear line."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from app.model.scene import Frequency, LightType, Scene, SpecularModel
from app.reference import render as reference
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.scenefiles.presets import PresetError
from tests.conftest import PRESETS

ALL_PRESETS = sorted(PRESETS.glob("*.toml"))


def test_there_are_enough_teaching_presets() -> None:
    assert len(ALL_PRESETS) >= 10


@pytest.mark.parametrize("path", ALL_PRESETS, ids=lambda p: p.stem)
def test_preset_has_title_and_description(path: Path) -> None:
    scene = presets.load(path)
    assert scene.title and scene.title != "Untitled"
    assert len(scene.description) > 40


@pytest.mark.parametrize("path", ALL_PRESETS, ids=lambda p: p.stem)
def test_preset_renders_as_the_reference_says(renderer: Renderer, path: Path) -> None:
    scene = presets.load(path)
    w, h = 128, 96
    gpu = renderer.render_image(scene, w, h).astype(int)
    ref = reference.render(scene, w, h)
    mask = ref.interior()
    if scene.shading.frequency is Frequency.FLAT:
        mask &= ref.edge_distance > 1e-2
    assert mask.sum() > 500, "the preset should show something"
    off = np.abs(gpu - ref.to_u8().astype(int)).max(axis=-1)[mask]
    assert np.mean(off <= 1) >= 0.999
    assert gpu[mask].mean() > 5, "a black frame is no lesson"


@pytest.mark.parametrize("path", ALL_PRESETS, ids=lambda p: p.stem)
def test_show_round_trips(path: Path) -> None:
    scene = presets.load(path)
    assert presets.loads(presets.dumps(scene)) == scene


def test_course_init_is_the_course_code() -> None:
    scene = presets.load(PRESETS / "course-init.toml")
    (light,) = scene.lights
    assert light.type is LightType.DIRECTIONAL
    assert light.direction == (-1.0, -1.0, -1.0)  # GL_POSITION (1, 1, 1, 0)
    assert light.diffuse_rgb() == light.specular_rgb() == (1.0, 1.0, 1.0)  # GL_LIGHT0
    assert light.ambient_rgb() == (0.0, 0.0, 0.0)
    (obj,) = scene.objects
    assert obj.material.ks == (1.0, 1.0, 1.0) and obj.material.shininess == 50.0
    assert obj.material.ka == (0.2, 0.2, 0.2) and obj.material.kd == (0.8, 0.8, 0.8)
    s = scene.shading
    assert s.frequency is Frequency.GOURAUD and s.specular is SpecularModel.BLINN
    assert not s.local_viewer and s.global_ambient == (0.2, 0.2, 0.2)


def test_defaults_are_opengls() -> None:
    scene = presets.loads("")
    assert scene == Scene()
    assert scene.lights[0].direction == (0.0, 0.0, -1.0)  # GL_POSITION (0, 0, 1, 0)


BAD = [
    ("title = 3", "title: expected a string, got 3"),
    ("colour = 1", "colour: unknown key"),
    ("[shading]\nfrequency = 'smooth'",
     "shading.frequency: expected one of 'flat', 'gouraud', 'phong', got 'smooth'"),
    ("[[lights]]\ndirection = [0, 0, 0]",
     "lights[0].direction: expected a non-zero vector, got [0, 0, 0]"),
    ("[[lights]]\ncolor = [1, 1]", "lights[0].color: expected an RGB colour [r, g, b] or a number"),
    ("[[lights]]\nspot_cutoff = 120",
     "lights[0].spot_cutoff: expected a number in [0, 90], got 120"),
    ("[[lights]]\nintensity = nan", "lights[0].intensity: expected a finite number, got nan"),
    ("[[lights]]\nenabled = 1", "lights[0].enabled: expected true or false, got 1"),
    ("[[lights]]\ntype = 'point'\nattenuation = [0, 0, 0]",
     "lights[0].attenuation: expected at least one of kc, kl, kq to be positive"),
    ("[[objects]]\nmaterial = { kd = -0.5 }",
     "objects[0].material.kd[0]: expected a number in [0, 1], got -0.5"),
    ("[[objects]]\nmaterial = { shininess = inf }",
     "objects[0].material.shininess: expected a finite number, got inf"),
    ("[[objects]]\nmesh = 'cone'", "objects[0].mesh: expected one of sphere, cube, torus"),
    ("[[objects]]\nresolution = 2", "objects[0].resolution: expected 0 (the default) or 3"),
    ("[[objects]]\ntransform = { scale = [1, 0, 1] }",
     "objects[0].transform.scale[1]: expected a number in (0, 1e+06], got 0"),
    ("objects = []", "objects: expected at least one object"),
    ("[camera]\neye = [0, 0, 0]", "camera.target: expected a point other than camera.eye"),
    ("[camera]\nup = [0, 0, 1]", "camera.up: expected a direction not parallel to the view"),
    ("[camera]\nnear = 2.0\nfar = 1.0", "camera.far: expected more than near (2)"),
    ("lights = 3", "lights: expected a list of tables, got 3"),
    ("[shading\n", "is not valid TOML"),
    ("\n".join(["[[lights]]"] * 9), "lights: at most 8 lights, got 9"),
]


def assert_one_line_error(tmp_path: Path, text: str, message: str) -> None:
    """Loading `text` as a preset file fails with one line: the file, then `message`."""
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(PresetError) as err:
        presets.load(path)
    line = str(err.value)
    assert line.startswith(f"{path}: "), line
    assert message in line, line
    assert "\n" not in line


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m.split(":")[0] for _, m in BAD])
def test_bad_preset_names_file_key_and_expectation(
    tmp_path: Path, text: str, message: str
) -> None:
    assert_one_line_error(tmp_path, text, message)


def test_missing_file_and_non_utf8(tmp_path: Path) -> None:
    with pytest.raises(PresetError, match="no such file"):
        presets.load(tmp_path / "nope.toml")
    raw = tmp_path / "latin1.toml"
    raw.write_bytes(b'title = "caf\xe9"')
    with pytest.raises(PresetError, match="not UTF-8"):
        presets.load(raw)


def test_overrides() -> None:
    scene = presets.load(PRESETS / "phong-full.toml")
    changed = presets.apply_override(scene, "material.shininess=200")
    assert changed.objects[0].material.shininess == 200.0
    assert changed.objects[1] == scene.objects[1]
    assert presets.apply_override(scene, "shading.frequency=gouraud").shading.frequency \
        is Frequency.GOURAUD
    assert presets.apply_override(scene, "lights[0].color=[1, 0, 0]").lights[0].color \
        == (1.0, 0.0, 0.0)
    assert dataclasses.replace(scene, title="x") == presets.apply_override(scene, "title=x")


@pytest.mark.parametrize(("assignment", "message"), [
    ("material.shininess=-1",
     "--set: objects[0].material.shininess: expected a number in [0, 100000]"),
    ("material.shine=3", "objects[0].material.shine: unknown key"),
    ("lights[5].intensity=2", "lights[5].intensity: no such key"),
    ("shininess", "expected key.path=value"),
])
def test_bad_overrides(assignment: str, message: str) -> None:
    scene = presets.load(PRESETS / "phong-full.toml")
    with pytest.raises(PresetError, match=message.replace("[", r"\[").replace("+", r"\+")):
        presets.apply_override(scene, assignment)
