"""Term views (app.teaching.termviews): colour maps, term and dot-product images, and
the overexposure mask, against the reference and the probe, on the CPU. The
GPU's term views held against these are tests/test_instruments.py's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from app.model.scene import FlatNormal, Frequency, Light
from app.reference import render as reference
from app.teaching import probe as pr
from app.teaching import termviews
from tests import scenes

W, H = 40, 30


def test_false_colour_maps_the_range_onto_the_table() -> None:
    values = np.array([[-0.5, 0.0, 0.5, 1.0, 2.0, np.nan]])
    rgb = termviews.false_colour(values, background=(0.1, 0.2, 0.3))
    v = termviews.VIRIDIS
    np.testing.assert_allclose(rgb[0, :5], [v[0], v[0], v[8], v[-1], v[-1]], atol=1e-15)
    np.testing.assert_allclose(rgb[0, 5], (0.1, 0.2, 0.3), atol=0)
    # Between anchors: linear.
    half_step = termviews.false_colour(1.0 / 32.0)
    np.testing.assert_allclose(half_step, (v[0] + v[1]) / 2.0, atol=1e-15)
    with pytest.raises(ValueError):
        termviews.false_colour(values, lo=1.0, hi=1.0)


def test_signed_false_colour_puts_the_terminator_at_the_grey_middle() -> None:
    rgb = termviews.signed_false_colour(np.array([-1.0, 0.0, 1.0]))
    c = termviews.COOLWARM
    np.testing.assert_allclose(rgb, [c[0], c[4], c[-1]], atol=1e-15)
    assert rgb[0, 2] > rgb[0, 0] and rgb[2, 0] > rgb[2, 2]  # blue below, red above


def test_term_values_are_the_reference_terms_on_covered_pixels() -> None:
    scene = scenes.spot_and_sun()
    image = reference.render(scene, W, H)
    covered = image.object_id >= 0
    diffuse = termviews.term_values(image, "diffuse")
    np.testing.assert_allclose(diffuse[covered], image.terms.diffuse[covered].mean(axis=-1))
    assert np.isnan(diffuse[~covered]).all() and (~covered).any()
    red_total = termviews.term_values(image, "total", channel=0)
    np.testing.assert_allclose(red_total[covered], image.terms.total()[covered][:, 0])


def test_overexposure_mask_marks_the_sums_above_one() -> None:
    bright = scenes.with_shading(
        scenes.point_on_sphere_and_floor(), frequency=Frequency.PHONG
    )
    bright = dataclasses.replace(
        bright, lights=(Light(direction=(-0.5, -1.0, -0.6), color=(1.6, 1.6, 1.6)),)
    )
    image = reference.render(bright, W, H)
    unclamped = reference.render(bright, W, H, clamp=False)
    mask = termviews.overexposure_mask(image)
    assert mask.any() and not mask.all()
    expected = (image.object_id >= 0) & (unclamped.color > 1.0).any(axis=-1)
    np.testing.assert_array_equal(mask, expected)
    np.testing.assert_array_equal(termviews.overexposure_mask(unclamped.color), expected)
    # Every marked pixel was clamped to 1 in some channel.
    assert (image.color[mask].max(axis=-1) == 1.0).all()
    marked = termviews.mark(image.color, mask)
    np.testing.assert_array_equal(marked[mask], np.tile(termviews.OVEREXPOSED_COLOUR,
                                                        (int(mask.sum()), 1)))
    np.testing.assert_array_equal(marked[~mask], image.color[~mask])


@pytest.mark.parametrize("frequency", list(Frequency))
def test_dot_images_equal_the_probes_at_each_pixel(frequency: Frequency) -> None:
    scene = scenes.with_shading(scenes.spot_and_sun(), frequency=frequency)
    image = reference.render(scene, W, H)
    for index in (0, 1):
        dots = termviews.dot_images(scene, W, H, index)
        np.testing.assert_array_equal(dots.object_id, image.object_id)
        assert np.isnan(dots.n_dot_l[image.object_id < 0]).all()
        checked = 0
        for y in range(0, H, 3):
            for x in range(0, W, 3):
                p = pr.probe(scene, W, H, x, y)
                if p is None:
                    continue
                (light,) = [li for li in p.at_pixel.lights if li.index == index]
                assert dots.n_dot_l[y, x] == pytest.approx(light.n_dot_l, abs=1e-12)
                assert dots.r_dot_v[y, x] == pytest.approx(light.r_dot_v, abs=1e-12)
                assert dots.n_dot_h[y, x] == pytest.approx(light.n_dot_h, abs=1e-12)
                checked += 1
        assert checked > 20


def test_amplified_difference() -> None:
    a = np.zeros((2, 2, 3), dtype=np.uint8)
    b = a.copy()
    b[0, 0] = (10, 0, 255)
    diff = termviews.amplified_difference(a, b, gain=8.0)
    np.testing.assert_allclose(diff[0, 0], (80.0 / 255.0, 0.0, 1.0), atol=1e-15)
    assert not diff[1:].any() and not diff[0, 1].any()


def test_gl_flat_dot_images_use_the_provoking_vertexs_normal() -> None:
    """Under GL_FLAT a pixel's N is its triangle's last vertex's own normal."""
    scene = scenes.with_shading(scenes.spot_and_sun(), frequency=Frequency.FLAT,
                                flat_normal=FlatNormal.VERTEX)
    dots = termviews.dot_images(scene, W, H, 0)
    face = termviews.dot_images(dataclasses.replace(scene, shading=dataclasses.replace(
        scene.shading, flat_normal=FlatNormal.FACE)), W, H, 0)
    checked = 0
    for y in range(0, H, 3):
        for x in range(0, W, 3):
            p = pr.probe(scene, W, H, x, y)
            if p is None:
                continue
            (light,) = [li for li in p.at_pixel.lights if li.index == 0]
            assert dots.n_dot_l[y, x] == pytest.approx(light.n_dot_l, abs=1e-12)
            checked += 1
    assert checked > 20
    covered = ~np.isnan(dots.n_dot_l)
    assert np.abs(dots.n_dot_l - face.n_dot_l)[covered].max() > 0.01
