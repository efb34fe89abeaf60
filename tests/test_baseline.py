"""The all-features baseline against the specialised variants: the same
image, one program per frequency, and only the used features in a variant."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import moderngl
import numpy as np
import pytest

from app.model.scene import (
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    Sides,
)
from app.model.variants import Variant, variant_for
from app.render.renderer import Renderer
from app.scenefiles import presets
from tests.conftest import PRESETS
from tests.scenes import ALL, spot_and_sun, with_shading

W, H = 128, 96
PRESET_FILES = sorted(PRESETS.glob("*.toml"))


@pytest.fixture(scope="module")
def baseline(gl_context: moderngl.Context) -> Iterator[Renderer]:
    r = Renderer(gl_context, specialise=False)
    yield r
    r.release()


def max_difference(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a.astype(np.float64) - b.astype(np.float64)).max())


@pytest.mark.parametrize("path", PRESET_FILES, ids=lambda p: p.stem)
def test_every_preset_looks_the_same_with_the_baseline(
        renderer: Renderer, baseline: Renderer, path: object) -> None:
    scene = presets.load(path)  # type: ignore[arg-type]
    specialised = renderer.render_image(scene, W, H)
    everything = baseline.render_image(scene, W, H)
    assert max_difference(specialised, everything) <= 1.0  # within 1/255
    assert specialised.mean() > 1.0, "a black frame would match trivially"


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
@pytest.mark.parametrize("name", sorted(ALL))
def test_unclamped_terms_agree(renderer: Renderer, baseline: Renderer, name: str,
                               frequency: Frequency) -> None:
    scene = with_shading(ALL[name](), frequency=frequency)
    a = renderer.render_image(scene, W, H, dtype="f32", clamp=False)
    b = baseline.render_image(scene, W, H, dtype="f32", clamp=False)
    assert max_difference(a, b) <= 1e-5


def test_one_baseline_program_per_frequency(gl_context: moderngl.Context) -> None:
    r = Renderer(gl_context, specialise=False)
    try:
        for name in sorted(ALL):
            stats = r.draw(ALL[name](), r.offscreen(W, H).framebuffer)
            assert stats.variant == Variant.baseline(stats.variant.frequency)
        frequencies = {ALL[name]().shading.frequency for name in ALL}
        assert len(r.programs) == len(frequencies)
    finally:
        r.release()


def test_the_baseline_reads_every_option_from_a_uniform(baseline: Renderer) -> None:
    for frequency in Frequency:
        prog = baseline.programs.get(Variant.baseline(frequency)).program
        options = variant_for(Scene()).runtime_options()
        missing = [n for n in options if f"u_{n.lower()}" not in set(prog)]
        assert not missing, f"{frequency.value}: no uniform for {missing}"


def test_a_rich_scene_drawn_first_leaves_nothing_behind(
        renderer: Renderer, baseline: Renderer) -> None:
    """Uniforms the baseline keeps from an earlier scene must not leak into a
    simpler one: every stale value sits behind a run-time switch now off."""
    rich = spot_and_sun()  # a spot, attenuation, a light's own ambient ...
    glow = dataclasses.replace(rich.objects[0].material, emission=(0.3, 0.1, 0.0))
    rich = dataclasses.replace(  # ... and emission, two-sided
        rich, objects=(dataclasses.replace(rich.objects[0], material=glow), *rich.objects[1:]),
        shading=dataclasses.replace(rich.shading, sides=Sides.TWO, local_viewer=True))
    plain = Scene(shading=Shading(frequency=Frequency.PHONG),
                  lights=(Light(direction=(0.0, -1.0, -1.0)),),
                  objects=(SceneObject(material=Material(ks=(0.5, 0.5, 0.5), shininess=20.0)),))
    baseline.render_image(with_shading(rich, frequency=Frequency.PHONG), W, H)
    assert max_difference(renderer.render_image(plain, W, H),
                          baseline.render_image(plain, W, H)) <= 1.0


def _spotless() -> Scene:
    return Scene(shading=Shading(frequency=Frequency.PHONG),
                 lights=(Light(), Light(type=LightType.POINT, position=(1.0, 1.0, 2.0))),
                 objects=(SceneObject(),))


def test_a_variant_keeps_only_the_uniforms_its_scene_uses(renderer: Renderer) -> None:
    scene = _spotless()
    stats = renderer.draw(scene, renderer.offscreen(W, H).framebuffer)
    names = set(renderer.programs.get(stats.variant).program)
    assert not [n for n in names if n.startswith("u_spot_")]
    assert "u_point_attenuation" not in names and "u_eye" not in names
    assert "u_point_position" in names and "u_dir_L" in names


def test_a_slider_move_reuses_the_program(renderer: Renderer) -> None:
    scene = _spotless()
    fbo = renderer.offscreen(W, H).framebuffer
    first = renderer.draw(scene, fbo).variant
    count = len(renderer.programs)
    moved = dataclasses.replace(scene, lights=(
        dataclasses.replace(scene.lights[0], color=(0.2, 0.4, 1.0), intensity=1.7),
        dataclasses.replace(scene.lights[1], position=(-2.0, 0.5, 1.0))))
    assert renderer.draw(moved, fbo).variant == first
    assert len(renderer.programs) == count


def test_no_uniform_is_formed_for_an_unused_feature(
        renderer: Renderer, monkeypatch: pytest.MonkeyPatch) -> None:
    """Per-frame CPU work follows the scene: a matte scene with no emission,
    no spot and no attenuation forms none of their values."""
    from app.render.uniforms import UniformWriter

    written: list[str] = []
    real = UniformWriter.write

    def spy(self: UniformWriter, name: str, value: object) -> None:
        written.append(name)
        real(self, name, value)

    monkeypatch.setattr(UniformWriter, "write", spy)
    matte = Scene(shading=Shading(frequency=Frequency.PHONG),
                  lights=(Light(), Light(type=LightType.POINT, position=(1.0, 1.0, 2.0))),
                  objects=(SceneObject(material=Material(ks=(0.0, 0.0, 0.0))),))
    renderer.draw(matte, renderer.offscreen(W, H).framebuffer)
    assert "u_dir_kd_Ld" in written and "u_point_position" in written
    unused = [n for n in written if n.endswith(("ks_Ls", "ka_La", "attenuation"))
              or n.startswith("u_spot_") or n in ("u_ke", "u_shininess", "u_eye")]
    assert not unused


@pytest.mark.parametrize("emptied", [LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT],
                         ids=lambda t: t.value)
def test_a_group_left_empty_by_the_scene_before_draws_nothing(
        gl_context: moderngl.Context, renderer: Renderer, emptied: LightType) -> None:
    """The all-features program keeps its uniforms from one draw to the next:
    after a scene with a light of every type, a scene without one type leaves
    that group's slots as they were. A loop that ran one past a group's count
    would light the second scene with the stale light (docs/verification.md,
    mutants #70, #72, #77)."""
    base = spot_and_sun()
    bulb = Light(type=LightType.POINT, position=(-0.8, 0.6, 2.0), color=(0.9, 0.8, 0.6))
    every = dataclasses.replace(base, lights=(*base.lights, bulb))
    assert {light.type for light in every.lights} >= {LightType.DIRECTIONAL, LightType.POINT,
                                                       LightType.SPOT}
    fewer = dataclasses.replace(every, lights=tuple(light for light in every.lights
                                                    if light.type is not emptied))
    r = Renderer(gl_context, specialise=False)
    try:
        r.render_image(every, W, H, dtype="f32", clamp=False)  # every group's uniforms set
        after = r.render_image(fewer, W, H, dtype="f32", clamp=False)
    finally:
        r.release()
    alone = renderer.render_image(fewer, W, H, dtype="f32", clamp=False)
    assert max_difference(after, alone) <= 1e-5
    assert float(alone.max()) > 0.05, "the other lights light something"
