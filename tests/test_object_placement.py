"""Where a new object goes (app.geometry.object_placement): beside the
scene's objects, overlapping none, and inside the view the camera then has."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import trimesh

from app.geometry import mesh_files
from app.geometry.light_placement import in_view, object_bounds
from app.geometry.object_placement import place_new
from app.scenefiles import presets
from tests.conftest import PRESETS


@pytest.fixture(scope="module")
def torus(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("mesh") / "torus.obj"
    trimesh.creation.torus(1.0, 0.35).export(path)
    return path


def _boxes_overlap(a: object, b: object) -> bool:
    return bool((a.low < b.high).all() and (b.low < a.high).all())  # type: ignore[attr-defined]


@pytest.mark.parametrize("path", sorted(PRESETS.glob("*.toml")), ids=lambda p: p.stem)
@pytest.mark.parametrize("aspect", [1.0, 16 / 9, 0.6])
def test_a_new_mesh_overlaps_nothing_and_is_in_view(path: Path, aspect: float,
                                                    torus: Path) -> None:
    scene = presets.load(path)
    fitted = mesh_files.file_object(torus)
    obj, camera = place_new(scene, fitted, aspect)
    after = dataclasses.replace(scene, objects=(*scene.objects, obj), camera=camera)
    bounds = object_bounds(after)
    new = bounds[-1]
    assert not any(_boxes_overlap(new, b) for b in bounds[:-1]), path.stem
    corners = [np.array([x, y, z]) for x in (new.low[0], new.high[0])
               for y in (new.low[1], new.high[1]) for z in (new.low[2], new.high[2])]
    assert all(in_view(camera, aspect, c, 1.0) for c in corners), "the whole object is in view"
    # What the class saw whole before is still whole in view.
    for b in object_bounds(scene):
        before = [np.array([x, y, z]) for x in (b.low[0], b.high[0])
                  for y in (b.low[1], b.high[1]) for z in (b.low[2], b.high[2])]
        if all(in_view(scene.camera, aspect, c, 0.9) for c in before):
            assert all(in_view(camera, aspect, c, 1.0) for c in before), path.stem
    presets.check(after, "placed")


def test_a_scene_with_room_keeps_its_camera(torus: Path) -> None:
    """A view with room beside the sphere keeps the camera the teacher set."""
    scene = presets.load(PRESETS / "course-init.toml")
    wide = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera,
                                                                 ortho_height=12.0))
    obj, camera = place_new(wide, mesh_files.file_object(torus), 1.0)
    assert camera == wide.camera
    assert obj.transform.position[0] > 1.0, "to the sphere's right on screen"
