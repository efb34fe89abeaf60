"""The GLSL equation held against the float64 reference on the same triangles."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from app.model.scene import (
    Camera,
    FlatNormal,
    Frequency,
    Light,
    Material,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Transform,
)
from app.model.variants import Output
from app.reference import render as reference
from app.render.renderer import Renderer, TermView
from app.teaching import termviews
from tests.helpers import face_ids, interior
from tests.scenes import ALL, point_on_sphere_and_floor, with_shading

W, H = 160, 120
FLOAT_TOLERANCE = 2e-4  # float32 arithmetic, n <= 128 (docs/lighting-model.md)


def _mask(ref: reference.ReferenceImage, frequency: Frequency) -> np.ndarray:
    mask = ref.interior(margin=1)
    if frequency is Frequency.FLAT:
        # One colour per triangle: rasterisers snap vertices to a sub-pixel grid
        # (llvmpipe: 1/256 pixel), so a pixel centre within a hundredth of a
        # pixel of an edge may go to the neighbouring triangle.
        mask &= ref.edge_distance > 1e-2
    return mask


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
@pytest.mark.parametrize("name", sorted(ALL))
def test_float32_matches_reference(renderer: Renderer, name: str, frequency: Frequency) -> None:
    scene = with_shading(ALL[name](), frequency=frequency)
    gpu = renderer.render_image(scene, W, H, dtype="f32")
    ref = reference.render(scene, W, H)
    mask = _mask(ref, frequency)
    assert mask.mean() > 0.1, "the scene should cover a good part of the frame"
    err = np.abs(gpu.astype(np.float64) - ref.color)[mask]
    assert err.max() <= FLOAT_TOLERANCE, f"max error {err.max():.2e}"
    assert ref.color[mask].mean() > 0.05, "a black frame would match trivially"


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
@pytest.mark.parametrize("name", sorted(ALL))
def test_u8_within_one_level(renderer: Renderer, name: str, frequency: Frequency) -> None:
    scene = with_shading(ALL[name](), frequency=frequency)
    gpu = renderer.render_image(scene, W, H, dtype="u8").astype(int)
    ref = reference.render(scene, W, H)
    mask = _mask(ref, frequency)
    off = np.abs(gpu - ref.to_u8().astype(int)).max(axis=-1)[mask]
    assert np.mean(off <= 1) >= 0.999, f"{np.mean(off > 1):.3%} of pixels off by more than 1/255"


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
def test_the_back_of_a_face_lit_from_straight_behind_has_no_highlight(
        renderer: Renderer, frequency: Frequency) -> None:
    """One-sided lighting lights the back of a face with its front normal. With
    the sun straight behind it and an infinite viewer, L = -V exactly: Blinn's
    half vector L + V is zero and has no direction, so the highlight is zero
    (safe_normalize's guard), not whatever a made-up direction would give."""
    # The floor's underside seen from below, the sun overhead: N = +y, L = +y,
    # V = -y. A made-up H (any direction with N·H > 0) would light it.
    scene = Scene(
        camera=Camera(eye=(0.0, -4.0, 0.0), up=(0.0, 0.0, 1.0)),
        shading=Shading(frequency=frequency, specular=SpecularModel.BLINN, sides=Sides.ONE,
                        local_viewer=False),
        lights=(Light(direction=(0.0, -1.0, 0.0)),),
        objects=(SceneObject(mesh="plane", resolution=4, transform=Transform(scale=(2.0, 1.0, 2.0)),
                             material=Material(ka=(0.0, 0.0, 0.0), kd=(0.5, 0.5, 0.5),
                                               ks=(1.0, 1.0, 1.0), shininess=1.0)),),
    )
    gpu = renderer.render_image(scene, W, H, dtype="f32").astype(np.float64)
    ref = reference.render(scene, W, H)
    mask = _mask(ref, frequency)
    assert mask.mean() > 0.3, "the plane should fill most of the frame"
    # kd·Ld·(N·L) with N·L = 1, and nothing from the specular term.
    assert np.allclose(ref.color[mask], 0.5, atol=1e-12)
    assert np.abs(gpu - ref.color)[mask].max() <= FLOAT_TOLERANCE


def test_unclamped_float_matches_reference(renderer: Renderer) -> None:
    scene = point_on_sphere_and_floor()
    bright = dataclasses.replace(scene, lights=tuple(
        dataclasses.replace(light, intensity=3.0) for light in scene.lights))
    gpu = renderer.render_image(bright, W, H, dtype="f32", clamp=False)
    ref = reference.render(bright, W, H, clamp=False)
    mask = ref.interior()
    assert ref.color[mask].max() > 1.5, "the scene should overexpose somewhere"
    rel = np.abs(gpu - ref.color)[mask] / np.maximum(1.0, ref.color[mask])
    assert rel.max() <= FLOAT_TOLERANCE


@pytest.mark.parametrize("frequency", [Frequency.GOURAUD, Frequency.PHONG], ids=str)
def test_error_against_exact_geometry_falls_with_refinement(
    renderer: Renderer, frequency: Frequency
) -> None:
    base = with_shading(point_on_sphere_and_floor(), frequency=frequency)
    exact = reference.render(base, W, H, geometry="exact")
    errors = []
    for resolution in (8, 16, 32, 96):
        objects = (dataclasses.replace(base.objects[0], resolution=resolution),
                   dataclasses.replace(base.objects[1], resolution=resolution))
        scene = dataclasses.replace(base, objects=objects)
        gpu = renderer.render_image(scene, W, H, dtype="f32")
        mask = exact.interior(margin=2) & reference.render(scene, W, H).interior(margin=2)
        errors.append(float(np.sqrt(np.mean((gpu - exact.color)[mask] ** 2))))
    assert all(b < a for a, b in itertools.pairwise(errors)), errors
    assert errors[-1] < errors[0] / 4, errors


def test_mesh_converges_to_exact_sphere(renderer: Renderer) -> None:
    scene = Scene(objects=(SceneObject(resolution=256),))
    scene = with_shading(scene, frequency=Frequency.PHONG)
    gpu = renderer.render_image(scene, W, H, dtype="f32")
    exact = reference.render(scene, W, H, geometry="exact")
    mask = exact.interior(margin=2)
    assert np.abs(gpu - exact.color)[mask].max() < 5e-3


@pytest.mark.parametrize("frequency", list(Frequency), ids=lambda f: f.value)
def test_perturbed_shininess_fails_the_comparison(renderer: Renderer, frequency: Frequency) -> None:
    """The control: the reference with n = 40.4 for the GPU's 40 (1 %) misses by
    five times the tolerance or more (measured: 9 times), so the tolerance sees it."""
    scene = with_shading(point_on_sphere_and_floor(), frequency=frequency)
    objects = tuple(dataclasses.replace(o, material=dataclasses.replace(
        o.material, shininess=o.material.shininess * 1.01)) for o in scene.objects)
    assert any(o.material.ks != (0.0, 0.0, 0.0) for o in scene.objects)
    gpu = renderer.render_image(scene, W, H, dtype="f32")
    ref = reference.render(dataclasses.replace(scene, objects=objects), W, H)
    err = np.abs(gpu.astype(np.float64) - ref.color)[_mask(ref, frequency)]
    assert err.max() >= 5 * FLOAT_TOLERANCE, f"n * 1.01 still matches to {err.max():.1e}"


def _glu_and_flat_vertex(frequency: Frequency, flat_normal: FlatNormal) -> Scene:
    base = with_shading(point_on_sphere_and_floor(), frequency=frequency, flat_normal=flat_normal)
    glu = dataclasses.replace(base.objects[0], slices=20, stacks=16, resolution=0,
                              transform=dataclasses.replace(base.objects[0].transform,
                                                            rotation=(-70.0, 10.0, 0.0)))
    return dataclasses.replace(base, objects=(glu, *base.objects[1:]))


@pytest.mark.parametrize(("frequency", "flat_normal"), [
    (Frequency.PHONG, FlatNormal.FACE), (Frequency.GOURAUD, FlatNormal.FACE),
    (Frequency.FLAT, FlatNormal.FACE), (Frequency.FLAT, FlatNormal.VERTEX)], ids=str)
def test_glu_sphere_and_both_flat_normals_match_reference(
    renderer: Renderer, frequency: Frequency, flat_normal: FlatNormal
) -> None:
    scene = _glu_and_flat_vertex(frequency, flat_normal)
    gpu = renderer.render_image(scene, W, H, dtype="f32")
    ref = reference.render(scene, W, H)
    mask = _mask(ref, frequency)
    assert mask.mean() > 0.1 and ref.color[mask].mean() > 0.05
    err = np.abs(gpu.astype(np.float64) - ref.color)[mask]
    assert err.max() <= FLOAT_TOLERANCE, f"max error {err.max():.2e}"


def test_the_flat_normals_differ() -> None:
    """face and vertex are different pictures (so the test above tells them apart)."""
    face = reference.render(_glu_and_flat_vertex(Frequency.FLAT, FlatNormal.FACE), W, H)
    vertex = reference.render(_glu_and_flat_vertex(Frequency.FLAT, FlatNormal.VERTEX), W, H)
    mask = face.interior(margin=1) & vertex.interior(margin=1)
    assert np.abs(face.color - vertex.color)[mask].max() > 0.05


def test_gl_flat_term_view_uses_the_provoking_vertexs_normal(renderer: Renderer) -> None:
    """The GPU's N·L view of a GL_FLAT scene against app.teaching.termviews' (the probe's N)."""
    scene = _glu_and_flat_vertex(Frequency.FLAT, FlatNormal.VERTEX)
    dots = termviews.dot_images(scene, W, H, 0)
    image = reference.render(scene, W, H)
    # Face by face: on an edge the two may give a pixel to different triangles.
    inner = interior(face_ids(image), neighbourhood=8)
    assert inner.sum() > 1000
    gpu = renderer.render_image(scene, W, H, dtype="f32",
                                term=TermView(Output.N_DOT_L, scene.lights[0]))
    err = np.abs(gpu - termviews.signed_false_colour(dots.n_dot_l)).max(axis=-1)[inner]
    assert err.max() < 1e-3, f"{err.max()}"
    # The face normal's view is another picture: the check can tell them apart.
    face = termviews.dot_images(_glu_and_flat_vertex(Frequency.FLAT, FlatNormal.FACE), W, H, 0)
    other = termviews.signed_false_colour(face.n_dot_l)
    assert np.abs(other - gpu).max(axis=-1)[inner].max() > 0.02
