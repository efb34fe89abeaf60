"""Issue 25: fair scenes by construction. Each exercise names the conditions
its contract speaks of (`conditions` in exercises/NAME.toml); here each one is
found, independently of the grader, in at least one of the exercise's scenes
(from the float64 reference's pictures and the scenes' own numbers) or one of
its direct probes (app.grading.probes). A condition nobody covers is a
mistake no submission could be caught making."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from app.grading import catalogue, probes
from app.grading.catalogue import Exercise
from app.model.scene import LightType, Scene
from app.model.transforms import view_direction
from app.reference import render as reference
from app.teaching import termviews

SIZE = 32


def _lit(scene: Scene) -> list[int]:
    return [i for i, light in enumerate(scene.lights)
            if light.enabled and light.intensity > 0 and light.type is not LightType.AMBIENT]


def _n_dot_l(scene: Scene) -> list[np.ndarray]:
    out = []
    for i in _lit(scene):
        dots = termviews.dot_images(scene, SIZE, SIZE, i)
        out.append(dots.n_dot_l[(dots.object_id >= 0) & np.isfinite(dots.n_dot_l)])
    return out


def _probe_says(ex: Exercise, words: str) -> bool:
    return any(words in case.condition for probe in probes.probes_for(ex).values()
               for case in probe.cases)


def _scenes(ex: Exercise) -> list[Scene]:
    return [scene for _, scene in ex.scenes()]


def _spot_edge(ex: Exercise) -> bool:
    for scene in _scenes(ex):
        for check in ex.checks:
            if check.lights != "spot":
                continue
            img = reference.render(ex.check_scene(scene, check), SIZE, SIZE, clamp=False)
            lit = img.color.max(axis=-1)[img.object_id >= 0]
            if (lit > 0.02).any() and (lit <= 1e-6).any():
                return True
    return False


def _share_above_1(ex: Exercise) -> bool:
    if _probe_says(ex, "share above 1"):
        return True
    return any(reference.render(ex.check_scene(s, c), SIZE, SIZE, clamp=False).color.max() > 1.0
               for s in _scenes(ex) for c in ex.checks)


COVERED: dict[str, Callable[[Exercise], bool]] = {
    "light behind": lambda ex: _probe_says(ex, "behind") or any(
        (d < 0).any() for s in _scenes(ex) for d in _n_dot_l(s)),
    "grazing": lambda ex: _probe_says(ex, "grazing") or any(
        ((d > 0) & (d < 0.1)).any() for s in _scenes(ex) for d in _n_dot_l(s)),
    "N·L = 0": lambda ex: _probe_says(ex, "N·L = 0"),
    "R·V < 0": lambda ex: _probe_says(ex, "R·V < 0"),
    "pow of a negative": lambda ex: _probe_says(ex, "pow of a negative"),
    "viewer off the axis": lambda ex: any(
        float(view_direction(s.camera) @ np.array([0.0, 0.0, 1.0])) < 0.95 for s in _scenes(ex)),
    "local viewer": lambda ex: any(s.shading.local_viewer for s in _scenes(ex)),
    "several lights": lambda ex: any(len(_lit(s)) >= 2 for s in _scenes(ex)),
    "attenuation": lambda ex: any(
        light.attenuation[1] > 0 or light.attenuation[2] > 0 for s in _scenes(ex)
        for light in s.lights if light.type in (LightType.POINT, LightType.SPOT)),
    "share above 1": _share_above_1,
    "spot edge": _spot_edge,
}


def test_every_condition_has_a_check_of_its_own() -> None:
    assert set(COVERED) == set(catalogue.CONDITIONS)


@pytest.mark.parametrize("name", [e.name for e in catalogue.all_exercises()])
def test_each_exercise_covers_the_conditions_it_names(name: str) -> None:
    ex = catalogue.load(name)
    assert ex.conditions, f"{name} names no conditions"
    missing = [c for c in ex.conditions if not COVERED[c](ex)]
    assert missing == [], f"{name}: no scene or probe has {missing}"


def test_a_condition_no_scene_has_is_found_missing() -> None:
    # The negative control: the diffuse exercise's scenes have no second light.
    assert not COVERED["several lights"](catalogue.load("diffuse"))
    assert not COVERED["local viewer"](catalogue.load("diffuse"))
