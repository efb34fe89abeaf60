"""The shipped presets: each has a title and a description, renders as the
float64 reference says and round-trips through `show`; course-init is the
course's code and an empty file is OpenGL's defaults. (What the loader says to
a bad value, in a file or a `--set`, is tests/test_preset_values.py's.)"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.model.scene import Frequency, LightType, Scene, SpecularModel
from app.reference import render as reference
from app.render.renderer import Renderer
from app.scenefiles import presets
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


def _outline_seen(renderer: Renderer, scene: Scene) -> float:
    """The fraction of the objects' outline pixels (object pixels beside the
    background) that differ from the background by at least 8/255: what the
    class sees of an object's shape. Where the object is comes from its
    silhouette: the same object glowing white (emission only) on black."""
    import dataclasses

    from app.model.scene import Material

    size = 128
    drawn = renderer.render_image(scene, size, size).astype(int)
    glowing = dataclasses.replace(scene, background=(0.0, 0.0, 0.0), objects=tuple(
        dataclasses.replace(o, material=Material(ka=(0.0,) * 3, kd=(0.0,) * 3, ks=(0.0,) * 3,
                                                 emission=(1.0,) * 3)) for o in scene.objects))
    background = renderer.render_image(glowing, size, size).max(axis=-1) == 0
    beside = np.zeros_like(background)
    beside[1:-1, 1:-1] = (background[:-2, 1:-1] | background[2:, 1:-1]
                          | background[1:-1, :-2] | background[1:-1, 2:])
    outline = ~background & beside
    assert outline.sum() > 20, "the object is in the picture"
    own = np.round(np.asarray(scene.background) * 255.0)
    return float((np.abs(drawn[outline] - own).max(axis=-1) >= 8).mean())


@pytest.mark.parametrize("path", sorted(PRESETS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_objects_outline_shows_against_the_background(renderer: Renderer,
                                                            path: Path) -> None:
    """diffuse-lambert on black showed the class a half-moon: an unlit side as
    dark as the background has no outline. Each object but a floor (a plane
    may fade out where no light reaches, as a spot's floor does) and a glass
    (it shows what lies behind it: on black, black) is drawn
    alone, with the preset's lights (the lab's lighting has no shadows, so it
    is lit the same), and at least 95 % of its outline must show."""
    import dataclasses

    scene = presets.load(path)
    for i, obj in enumerate(scene.objects):
        if obj.mesh == "plane" or max(obj.material.transmission) > 0.0:
            continue
        alone = dataclasses.replace(scene, objects=(obj,))
        seen = _outline_seen(renderer, alone)
        assert seen >= 0.95, f"{path.stem}: object {i}: {seen:.0%} of its outline shows"


def test_the_outline_check_sees_a_half_moon(renderer: Renderer) -> None:
    """The control: diffuse-lambert drawn on black, as it was, fails the check."""
    import dataclasses

    scene = presets.load(PRESETS / "diffuse-lambert.toml")
    assert _outline_seen(renderer, dataclasses.replace(scene, background=(0.0, 0.0, 0.0))) < 0.8


def test_the_lab_opens_on_a_scene_without_an_energy_warning() -> None:
    """The Material panel warns in orange where kd + ks > 1; the default scene,
    the first thing a class sees, must not start with a warning to explain."""
    from app.cli import DEFAULT_PRESET
    from app.model.materials import energy_excess

    scene = presets.load(PRESETS / f"{DEFAULT_PRESET}.toml")
    for obj in scene.objects:
        kd, ks = np.asarray(obj.material.kd), np.asarray(obj.material.ks)
        assert (kd + ks <= 1.0).all() and energy_excess(obj.material) == ()


# ---------------------------------------------------------------- issue 27


def test_far_equal_to_near_is_refused_as_far() -> None:
    with pytest.raises(presets.PresetError, match=r"camera\.far: expected more than near"):
        presets.loads("[camera]\nnear = 2.0\nfar = 2.0\n[[objects]]\nmesh = 'sphere'\n")


def test_a_single_number_is_a_grey_for_a_colour_only() -> None:
    scene = presets.loads("[[objects]]\nmesh = 'sphere'\nmaterial = { kd = 0.5 }\n")
    assert scene.objects[0].material.kd == (0.5, 0.5, 0.5)
    with pytest.raises(presets.PresetError, match=r"position: expected \[x, y, z\], got 2"):
        presets.loads("[[lights]]\ntype = 'point'\nposition = 2.0\n"
                      "[[objects]]\nmesh = 'sphere'\n")


def test_an_index_one_past_the_list_is_one_line() -> None:
    scene = presets.loads("[[objects]]\nmesh = 'sphere'\n")
    with pytest.raises(presets.PresetError, match=r"scale\[3\]: list index out of range"):
        presets.apply_override(scene, "objects[0].transform.scale[3]=2.0")
    changed = presets.apply_override(scene, "objects[0].transform.scale[2]=2.0")
    assert changed.objects[0].transform.scale == (1.0, 1.0, 2.0)
