"""The teaching instruments without a window: the GPU term views against
app.teaching.termviews' CPU ones, the split view's scenes, the plots' marks, the
OUTPUT shader option (docs/instruments.md). The CPU term views themselves,
against the reference and the probe, are tests/test_termviews.py's; the
instruments in the real window, tests/gui/test_gui_instruments.py's."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from app.model.scene import Frequency, LightType, Sides, SpecularModel
from app.model.variants import Output, variant_for
from app.reference import render as reference
from app.render.renderer import Renderer, TermView
from app.state import instruments
from app.state.instruments import SplitMode, TermMode
from app.state.state import load_preset
from app.teaching import curves as teaching
from app.teaching import probe as probing
from app.teaching import termviews
from tests.helpers import face_ids, interior

W, H = 120, 90


@pytest.mark.parametrize("name", ["phong-full", "warn-spotlight", "rgb-lights", "sides-abs",
                                  "sides-two", "gouraud-coarse", "flat-faceted",
                                  "sun-directional"])
def test_gpu_dot_views_match_termviews(renderer: Renderer, name: str) -> None:
    scene = load_preset(name)
    lit = instruments.lit_lights(scene)
    assert lit, name
    index = lit[-1]
    dots = termviews.dot_images(scene, W, H, index)
    inner = interior(dots.object_id)
    if scene.shading.frequency is Frequency.FLAT:
        # Face by face: on an edge between two faces GPU and reference may
        # give the pixel to different triangles, legitimately.
        image = reference.render(scene, W, H)
        inner &= interior(face_ids(image))
    for output, values in ((Output.N_DOT_L, dots.n_dot_l), (Output.R_DOT_V, dots.r_dot_v),
                           (Output.N_DOT_H, dots.n_dot_h)):
        gpu = renderer.render_image(scene, W, H, dtype="f32",
                                    term=TermView(output, scene.lights[index]))
        cpu = termviews.signed_false_colour(values)
        err = np.abs(gpu - cpu).max(axis=-1)[inner]
        assert err.max() < 1e-3, f"{name} {output.name}: {err.max()}"


@pytest.mark.parametrize("name", ["phong-full", "gouraud-coarse", "flat-faceted",
                                  "rgb-lights", "sides-two"])
def test_gpu_overexposure_marks_the_references_clipped_pixels(renderer: Renderer,
                                                              name: str) -> None:
    scene = load_preset(name)
    # Brighter lights, so that every scene has pixels that clip.
    scene = replace(scene, lights=tuple(replace(light, intensity=light.intensity * 2.5)
                                        for light in scene.lights))
    marker = (1.0, 0.0, 1.0)
    image = reference.render(scene, W, H)
    mask = termviews.overexposure_mask(image)
    gpu = renderer.render_image(scene, W, H, term=TermView(Output.OVEREXPOSURE, None, marker))
    marked = (gpu.astype(int) == (255, 0, 255)).all(axis=-1)
    inner = interior(image.object_id)
    assert mask[inner].sum() > 10, name
    assert (marked == mask)[inner].mean() > 0.995, name
    lit = renderer.render_image(scene, W, H).astype(int)
    keep = ~marked
    assert np.abs(gpu.astype(int)[keep] - lit[keep]).max() <= 1


def test_the_output_option_is_compile_time_and_total_by_default() -> None:
    scene = load_preset("phong-full")
    v = variant_for(scene)
    assert v.output is Output.TOTAL and v.defines()["OUTPUT"] == 0
    assert "OUTPUT" not in v.runtime_options(), "compile-time even in the baseline"
    view = replace(v, output=Output.N_DOT_L)
    assert view != v and view.defines()["OUTPUT"] == 1 and "n_dot_l" in view.label()


def test_split_scenes_change_one_setting() -> None:
    scene = load_preset("phong-full")
    a, b = instruments.split_scenes(scene, SplitMode.GOURAUD_PHONG, "phong-full")
    assert (a.shading.frequency, b.shading.frequency) == (Frequency.GOURAUD, Frequency.PHONG)
    assert replace(a, shading=scene.shading) == replace(b, shading=scene.shading) == scene
    a, b = instruments.split_scenes(scene, SplitMode.PHONG_BLINN, "phong-full")
    assert (a.shading.specular, b.shading.specular) == (SpecularModel.PHONG,
                                                        SpecularModel.BLINN)
    a, b = instruments.split_scenes(scene, SplitMode.ONE_TWO, "phong-full")
    assert (a.shading.sides, b.shading.sides) == (Sides.ONE, Sides.TWO)
    a, b = instruments.split_scenes(scene, SplitMode.SCENE_PRESET, "teapot-brass")
    assert a == scene and b.camera == scene.camera
    assert b.objects == load_preset("teapot-brass").objects


def test_term_view_needs_a_light_with_an_l() -> None:
    scene = load_preset("phong-full")
    assert instruments.term_view(scene, TermMode.OFF, 0, (1, 0, 1)) is None
    view = instruments.term_view(scene, TermMode.R_DOT_V, 0, (1, 0, 1))
    assert view is not None and view.output is Output.R_DOT_V
    ambient = replace(scene, lights=(replace(scene.lights[0], type=LightType.AMBIENT),))
    assert instruments.term_view(ambient, TermMode.N_DOT_L, 0, (1, 0, 1)) is None
    over = instruments.term_view(ambient, TermMode.OVEREXPOSURE, 0, (0, 1, 0))
    assert over is not None and over.marker == (0, 1, 0)


@pytest.mark.parametrize("name", ["warn-spotlight", "phong-full", "specular-falloff"])
def test_plot_marks_lie_on_their_curves(name: str) -> None:
    scene = load_preset(name)
    w, h = 160, 120
    hit = None
    for y in range(20, 100, 4):
        for x in range(20, 140, 4):
            p = probing.probe(scene, w, h, x, y)
            if p is not None and p.object_index == 0 and p.at_pixel.lights \
                    and p.at_pixel.lights[0].specular_factor > 0.01:
                hit = p
                break
        if hit:
            break
    assert hit is not None
    light = hit.at_pixel.lights[0].index
    plots = {p.title: p for p in instruments.plots(scene, scene.objects[0].material, light, hit)}
    for plot in plots.values():
        assert plot.mark is not None, plot.title
        x, y = plot.mark
        curve = plot.curves[0]
        assert math.isclose(float(np.interp(x, curve.x, curve.y)), y, abs_tol=0.02), plot.title
    m = scene.objects[0].material
    lp = hit.at_pixel.lights[0]
    x, y = plots["Specular lobe"].mark or (0.0, 0.0)
    model = scene.shading.specular
    exact = teaching.specular_lobe(m.shininess, [x], model, axis="mirror")[0]
    assert math.isclose(y, exact, abs_tol=1e-9) and y == lp.specular_factor
    if scene.lights[light].type is LightType.SPOT:
        assert plots["Warn spot"].mark == (lp.spot_angle, lp.spot)


def test_probe_vectors_are_unit_and_blinn_adds_h() -> None:
    scene = load_preset("phong-full")
    p = probing.probe(scene, 160, 120, 80, 50)
    assert p is not None
    names = [n for n, _, _ in instruments.probe_vectors(p, 0)]
    assert names == ["N", "L", "V", "R"]
    for _, d, _ in instruments.probe_vectors(p, 0):
        assert math.isclose(float(np.linalg.norm(d)), 1.0, rel_tol=1e-9)
    blinn = replace(scene, shading=replace(scene.shading, specular=SpecularModel.BLINN))
    pb = probing.probe(blinn, 160, 120, 80, 50)
    assert pb is not None
    assert [n for n, _, _ in instruments.probe_vectors(pb, 0)][-1] == "H"
    segments = instruments.arrow((0, 0, 0), (0, 0, 2), (0, 1, 0))
    assert segments.shape == (3, 2, 3)
    assert np.allclose(segments[0, 1], (0, 0, instruments.ARROW_LENGTH))
