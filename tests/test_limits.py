"""The GUI's controls take their ends from app.model.limits: every end must load."""

from __future__ import annotations

import dataclasses

import pytest

from app.model.limits import RANGES, clamp, control_range, range_of
from app.model.scene import Scene, SceneObject, Transform
from app.scenefiles import presets


@pytest.mark.parametrize(("owner", "name"), sorted(RANGES), ids=lambda k: str(k))
def test_control_ends_are_valid_values(owner: str, name: str) -> None:
    low, high = control_range(owner, name)
    assert range_of(owner, name).contains(low) and range_of(owner, name).contains(high)
    assert clamp(owner, name, -1e30) == low and clamp(owner, name, 1e30) == high


def test_the_smallest_scale_a_control_gives_loads() -> None:
    low, _ = control_range("Transform", "scale")
    scene = Scene(objects=(SceneObject(transform=Transform(scale=(low, 1.0, 1.0))),))
    assert presets.from_dict(presets.to_dict(scene)) == scene
    zero = dataclasses.replace(scene, objects=(SceneObject(transform=Transform(
        scale=(clamp("Transform", "scale", 0.0), 1.0, 1.0))),))
    assert presets.from_dict(presets.to_dict(zero)).objects[0].transform.scale[0] > 0


def test_slices_without_stacks_says_they_go_together() -> None:
    from app.model.limits import check_glu_counts

    assert check_glu_counts(0, 0) is None
    together = "expected slices and stacks together (gluSphere's two counts), or neither"
    assert check_glu_counts(0, 8) == ("slices", together)
    assert check_glu_counts(16, 0) == ("stacks", together)
