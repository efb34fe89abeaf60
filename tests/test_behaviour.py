"""Physical invariants of the GPU image, independent of any reference image."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from app.model.scene import Camera, Frequency, Light, LightType, Material, Scene, SceneObject, Terms
from app.reference import render as reference
from app.render.renderer import Renderer
from tests.scenes import point_on_sphere_and_floor, with_shading

W, H = 160, 120


def _terms(scene: Scene, **on: bool) -> Scene:
    names = ("ambient", "diffuse", "specular", "emission")
    return with_shading(scene, terms=Terms(**{n: on.get(n, False) for n in names}))


def test_red_light_raises_only_red(renderer: Renderer) -> None:
    scene = point_on_sphere_and_floor()
    dark = renderer.render_image(scene, W, H, dtype="f32")
    red = Light(type=LightType.POINT, color=(1.0, 0.0, 0.0), position=(-2.0, 1.0, 2.0))
    lit = renderer.render_image(
        dataclasses.replace(scene, lights=(*scene.lights, red)), W, H, dtype="f32"
    )
    delta = (lit - dark)[reference.render(scene, W, H).interior()]
    assert delta[..., 0].max() > 0.2, "the red light should show"
    assert np.abs(delta[..., 1:]).max() <= 1e-6, "green and blue must not change"
    # Two programs (one light, two lights) round the first light's share
    # differently, within the float32 tolerance of the reference tests.
    assert delta[..., 0].min() >= -2e-4, "adding light never darkens"


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
def test_terms_alone_sum_to_the_whole(renderer: Renderer, frequency: Frequency) -> None:
    scene = with_shading(point_on_sphere_and_floor(), frequency=frequency)
    objects = tuple(
        dataclasses.replace(o, material=dataclasses.replace(o.material, emission=(0.1, 0.0, 0.05)))
        for o in scene.objects
    )
    scene = dataclasses.replace(scene, objects=objects)
    whole = renderer.render_image(scene, W, H, dtype="f32", clamp=False)
    parts = [
        renderer.render_image(_terms(scene, **{t: True}), W, H, dtype="f32", clamp=False)
        for t in ("ambient", "diffuse", "specular", "emission")
    ]
    for part in parts:
        assert part.max() > 0.03, "each term should contribute somewhere"
    mask = reference.render(scene, W, H).interior()
    assert np.abs(sum(parts) - whole)[mask].max() <= 1e-5


def test_specular_switch_off_is_ambient_plus_diffuse(renderer: Renderer) -> None:
    scene = with_shading(point_on_sphere_and_floor(), frequency=Frequency.PHONG)
    no_spec = with_shading(scene, terms=Terms(specular=False))
    a = renderer.render_image(_terms(scene, ambient=True), W, H, dtype="f32", clamp=False)
    d = renderer.render_image(_terms(scene, diffuse=True), W, H, dtype="f32", clamp=False)
    off = renderer.render_image(no_spec, W, H, dtype="f32", clamp=False)
    full = renderer.render_image(scene, W, H, dtype="f32", clamp=False)
    mask = reference.render(scene, W, H).interior()
    assert np.abs(off - (a + d))[mask].max() <= 1e-5
    assert (full - off)[mask].max() > 0.2, "the highlight is what the switch removes"


def test_mirroring_the_light_mirrors_the_image(renderer: Renderer) -> None:
    # Per pixel: Gouraud's colours depend on which way each quad's diagonal
    # runs, and the diagonals do not mirror, so only Phong shading is symmetric.
    frequency = Frequency.PHONG

    def scene_with_light_at(x: float) -> Scene:
        return Scene(
            camera=Camera(eye=(0.0, 0.5, 3.5)),
            lights=(Light(type=LightType.POINT, position=(x, 1.0, 2.0)),),
            objects=(SceneObject(resolution=128, material=Material(ks=(0.7, 0.7, 0.7),
                                                                   shininess=30.0)),),
        )

    left = renderer.render_image(with_shading(scene_with_light_at(-1.3), frequency=frequency),
                                 W, H, dtype="f32")
    right = renderer.render_image(with_shading(scene_with_light_at(1.3), frequency=frequency),
                                  W, H, dtype="f32")
    mask = reference.render(scene_with_light_at(1.3), W, H).interior(margin=2)
    assert np.abs(left - right)[mask].max() > 0.3, "the light's side must show"
    # The normals interpolated across unmirrored diagonals differ far below
    # one 8-bit level at 128 segments.
    assert np.abs(left[:, ::-1] - right)[mask].max() < 2e-3


def test_more_shininess_shrinks_the_highlight(renderer: Renderer) -> None:
    def highlight_area(n: float) -> int:
        scene = Scene(lights=(Light(type=LightType.POINT, position=(1.0, 1.0, 3.0)),),
                      objects=(SceneObject(material=Material(ks=(1.0, 1.0, 1.0), shininess=n)),))
        img = renderer.render_image(
            _terms(with_shading(scene, frequency=Frequency.PHONG), specular=True), W, H,
            dtype="f32")
        return int((img[..., 0] > 0.5).sum())

    areas = [highlight_area(n) for n in (5.0, 20.0, 80.0, 320.0)]
    assert all(b < a for a, b in itertools.pairwise(areas)), areas
    assert areas[-1] > 0, areas


def test_background_where_nothing_is_drawn(renderer: Renderer) -> None:
    scene = Scene(background=(0.2, 0.4, 0.6),
                  objects=(SceneObject(transform=dataclasses.replace(
                      SceneObject().transform, scale=(0.3, 0.3, 0.3))),))
    img = renderer.render_image(scene, W, H)
    assert tuple(img[0, 0]) == (51, 102, 153)
