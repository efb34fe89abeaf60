"""The code view's C: it compiles, and run through Mesa it draws the lab's image."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from app.model.scene import FlatNormal, Frequency, Sides, SpecularModel
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.teaching.codegen import fixed_function_c
from tests.c_compile import compile_c, needs_cc
from tests.conftest import PRESETS
from tests.fixed_function import render_fixed_function_many
from tests.scenes import with_shading


@needs_cc
@pytest.mark.parametrize("path", sorted(PRESETS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_preset_compiles_as_c(tmp_path: Path, path: Path) -> None:
    compile_c(fixed_function_c(presets.load(path)), tmp_path, path.stem, shared=False)


def _fixed_function_version(scene: presets.Scene) -> presets.Scene:
    """What fixed function can draw: Gouraud or flat, Blinn, OpenGL's two sides,
    exponents within 128 (the code says so where it had to change these)."""
    s = scene.shading
    shading = dataclasses.replace(
        s, specular=SpecularModel.BLINN,
        frequency=Frequency.FLAT if s.frequency is Frequency.FLAT else Frequency.GOURAUD,
        sides=Sides.TWO if s.sides is not Sides.ONE else Sides.ONE,
    )
    objects = tuple(dataclasses.replace(o, resolution=min(o.resolution or 24, 24),
                                        material=dataclasses.replace(
                                            o.material, shininess=min(o.material.shininess,
                                                                      128.0)))
                    for o in scene.objects)
    return dataclasses.replace(scene, shading=shading, objects=objects)


@needs_cc
def test_the_generated_code_draws_the_labs_image(tmp_path: Path, renderer: Renderer) -> None:
    names = ["course-init", "bulb-point", "warn-spotlight", "rgb-lights", "sides-two",
             "flat-faceted"]
    w, h = 128, 96
    course = presets.load(PRESETS / "course-init.toml")
    extra = {  # light.c under GL_FLAT, either flat normal
        "course-init-gl-flat": with_shading(course, frequency=Frequency.FLAT,
                                            flat_normal=FlatNormal.VERTEX),
        "course-init-face-flat": with_shading(course, frequency=Frequency.FLAT,
                                              flat_normal=FlatNormal.FACE),
    }
    names += list(extra)
    scenes, jobs = [], []
    for name in names:
        scene = extra.get(name) or _fixed_function_version(presets.load(PRESETS / f"{name}.toml"))
        library = compile_c(fixed_function_c(scene), tmp_path, name.replace("-", "_"), True)
        scenes.append(scene)
        jobs.append((scene, w, h, str(library)))
    images = render_fixed_function_many(jobs)
    for name, scene, ff in zip(names, scenes, images, strict=True):
        lab = renderer.render_image(scene, w, h).astype(int)
        # Interior: pixels whose 3x3 neighbourhood is all covered in the lab image.
        covered = (lab != np.array(scene.background) * 255).any(axis=-1)
        interior = covered.copy()
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                interior &= np.roll(np.roll(covered, dy, 0), dx, 1)
        assert interior.mean() > 0.05, name
        diff = np.abs(lab - ff.astype(int)).max(axis=-1)[interior]
        assert diff.max() <= 1, f"{name}: {np.mean(diff > 1):.2%} differ by > 1/255"


def _function(source: str, name: str) -> str:
    """The text of C function ``name``, whitespace and comments aside."""
    start = source.index(f"void {name}")
    body = source[start:source.index("\n}", start) + 2]
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    return " ".join(body.split())


def test_course_init_is_light_c() -> None:
    """The code view's C for course-init is light.c's init(), display() and
    reshape(): the same calls in the same order with the same numbers, glOrtho's
    near and far included (a teacher holds the book's listing beside it)."""
    ours = fixed_function_c(presets.load(PRESETS / "course-init.toml"))
    light_c = (Path(__file__).parent / "light_c.c").read_text()
    assert _function(ours, "init") == _function(light_c, "init")
    assert _function(ours, "display") == _function(light_c, "display")
    assert _function(ours, "reshape") == _function(light_c, "reshape")
