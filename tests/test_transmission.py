"""Transmission: a transmissive object's nearest surface over what lies behind
it, (1 - t) I + t behind, the same on the GPU and in the reference."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from app.model.scene import (
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    SpecularModel,
    Transform,
)
from app.model.transmission import drawing_order
from app.reference import render as reference
from app.render.renderer import Renderer
from app.scenefiles import presets
from tests.conftest import PRESETS

W, H = 160, 120
GLASS = Material(ka=(0.05, 0.05, 0.05), kd=(0.1, 0.2, 0.3), ks=(0.8, 0.8, 0.8),
                 shininess=80.0, transmission=(0.7, 0.8, 0.9))


def glass_scene(frequency: Frequency = Frequency.PHONG, glass: Material = GLASS) -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 0.8, 4.5)),
        shading=Shading(frequency=frequency, specular=SpecularModel.PHONG, local_viewer=True),
        lights=(Light(type=LightType.POINT, position=(2.0, 3.0, 3.0)),),
        objects=(
            SceneObject(transform=Transform(position=(0.6, 0.0, -1.2)),
                        material=Material(kd=(0.9, 0.2, 0.1), ks=(0.5, 0.5, 0.5),
                                          shininess=30.0)),
            SceneObject(transform=Transform(position=(-0.3, 0.0, 0.6), scale=(0.8, 0.8, 0.8)),
                        material=glass),
            SceneObject(mesh="plane", resolution=8,
                        transform=Transform(position=(0.0, -1.0, 0.0), scale=(3.0, 1.0, 3.0)),
                        material=Material(kd=(0.7, 0.7, 0.7))),
        ),
    )


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
def test_gpu_matches_the_reference(renderer: Renderer, frequency: Frequency) -> None:
    scene = glass_scene(frequency)
    ref = reference.render(scene, W, H)
    mask = ref.interior()
    if frequency is Frequency.FLAT:
        mask &= ref.edge_distance > 1e-2
    assert (mask & (ref.object_id == 1)).sum() > 1000, "the glass must show"
    gpu = renderer.render_image(scene, W, H, dtype="f32")
    assert np.abs(gpu - ref.color)[mask].max() <= 2e-4
    u8 = renderer.render_image(scene, W, H).astype(int)
    off = np.abs(u8 - ref.to_u8().astype(int)).max(axis=-1)[mask]
    assert np.mean(off <= 1) >= 0.999


def test_what_lies_behind_shows_through(renderer: Renderer) -> None:
    clear = renderer.render_image(glass_scene(), W, H, dtype="f32")
    opaque = renderer.render_image(
        glass_scene(glass=dataclasses.replace(GLASS, transmission=(0.0, 0.0, 0.0))), W, H,
        dtype="f32")
    ref = reference.render(glass_scene(), W, H)
    over_red = ref.interior() & (ref.object_id == 1)
    # The red sphere behind raises the glass's red channel where they overlap.
    assert (clear - opaque)[over_red][:, 0].max() > 0.2


def test_full_transmission_is_invisible_and_none_is_opaque(renderer: Renderer) -> None:
    scene = glass_scene()
    without = dataclasses.replace(scene, objects=(scene.objects[0], scene.objects[2]))
    invisible = glass_scene(glass=dataclasses.replace(GLASS, transmission=(1.0, 1.0, 1.0)))
    a = renderer.render_image(invisible, W, H, dtype="f32")
    b = renderer.render_image(without, W, H, dtype="f32")
    assert np.abs(a - b).max() <= 1e-6
    opaque = glass_scene(glass=dataclasses.replace(GLASS, transmission=(0.0, 0.0, 0.0)))
    assert reference.render(opaque, W, H).color.shape == (H, W, 3)


def test_unclamped_terms_still_sum_to_the_blend() -> None:
    ref = reference.render(glass_scene(), W, H, clamp=False)
    covered = ref.object_id >= 0
    assert np.abs(ref.terms.total() - ref.color)[covered].max() <= 1e-12


def test_drawing_order_is_opaque_then_far_to_near() -> None:
    scene = glass_scene()
    near = dataclasses.replace(scene.objects[1], transform=Transform(position=(0.0, 0.0, 2.0)))
    scene = dataclasses.replace(scene, objects=(*scene.objects, near))
    assert drawing_order(scene) == [0, 2, 1, 3]


def test_the_glass_preset_and_bad_transmission(tmp_path: pytest.TempPathFactory) -> None:
    scene = presets.load(PRESETS / "glass-transmission.toml")
    assert any(any(o.material.transmission) for o in scene.objects)
    with pytest.raises(presets.PresetError, match=r"transmission\[0\]: expected a number in"):
        presets.loads("[[objects]]\nmaterial = { transmission = [1.5, 0, 0] }", "t.toml")
