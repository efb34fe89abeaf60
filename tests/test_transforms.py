"""app.model.transforms against matrices worked out by hand, and against Mesa's own
gluLookAt, gluPerspective, glOrtho and glTranslate / glRotate / glScale (read
back with glGetFloatv in a compatibility context, tests/fixed_function.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.model.scene import Camera, OrthoFit, Projection, Transform
from app.model.transforms import (
    model_matrix,
    normal_matrix,
    pixel_rays,
    projection_matrix,
    view_direction,
    view_matrix,
)
from tests.fixed_function import mesa_matrices

# ---------------------------------------------------------------- by hand


def test_view_matrix_of_the_default_camera_is_a_translation() -> None:
    expected = np.eye(4)
    expected[2, 3] = -3.5  # the eye at z = 3.5 looking at the origin
    np.testing.assert_allclose(view_matrix(Camera()), expected, atol=1e-15)


def test_view_matrix_looking_down_minus_x() -> None:
    """Eye at (3, 0, 0) looking at the origin, y up: the eye's -z is world -x,
    so world +x is the eye's +z, world -z its +x."""
    expected = np.array([[0.0, 0.0, -1.0, 0.0],
                         [0.0, 1.0, 0.0, 0.0],
                         [1.0, 0.0, 0.0, -3.0],
                         [0.0, 0.0, 0.0, 1.0]])
    got = view_matrix(Camera(eye=(3.0, 0.0, 0.0)))
    np.testing.assert_allclose(got, expected, atol=1e-15)


def test_perspective_matrix_by_hand() -> None:
    """fov 90 degrees, aspect 2, near 1, far 3: f = cot(45) = 1."""
    cam = Camera(fov_y=90.0, near=1.0, far=3.0)
    expected = np.array([[0.5, 0.0, 0.0, 0.0],
                         [0.0, 1.0, 0.0, 0.0],
                         [0.0, 0.0, -2.0, -3.0],  # -(f + n)/(f - n), -2 f n/(f - n)
                         [0.0, 0.0, -1.0, 0.0]])
    np.testing.assert_allclose(projection_matrix(cam, 2.0), expected, atol=1e-15)


@pytest.mark.parametrize(("fit", "aspect", "half_w", "half_h"), [
    (OrthoFit.HEIGHT, 2.0, 2.0, 1.0), (OrthoFit.HEIGHT, 0.5, 0.5, 1.0),
    (OrthoFit.SMALLER, 2.0, 2.0, 1.0), (OrthoFit.SMALLER, 0.5, 1.0, 2.0)])
def test_orthographic_matrix_by_hand(fit: OrthoFit, aspect: float, half_w: float,
                                     half_h: float) -> None:
    cam = Camera(projection=Projection.ORTHOGRAPHIC, ortho_height=2.0, ortho_fit=fit,
                 near=1.0, far=3.0)
    expected = np.array([[1.0 / half_w, 0.0, 0.0, 0.0],
                         [0.0, 1.0 / half_h, 0.0, 0.0],
                         [0.0, 0.0, -1.0, -2.0],  # -2/(f - n), -(f + n)/(f - n)
                         [0.0, 0.0, 0.0, 1.0]])
    np.testing.assert_allclose(projection_matrix(cam, aspect), expected, atol=1e-15)


def test_model_matrix_scales_then_rotates_x_y_z_then_translates() -> None:
    t = Transform(position=(1.0, 2.0, 3.0), rotation=(90.0, 0.0, 90.0), scale=(2.0, 1.0, 1.0))
    m = model_matrix(t)
    # x: scaled to 2, about x it stays, about z it turns to +y; then moved.
    np.testing.assert_allclose(m @ [1.0, 0.0, 0.0, 1.0], [1.0, 4.0, 3.0, 1.0], atol=1e-15)
    # y: about x to +z, about z it stays +z.
    np.testing.assert_allclose(m @ [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], atol=1e-15)
    # z: about x to -y, about z to +x.
    np.testing.assert_allclose(m @ [0.0, 0.0, 1.0, 0.0], [1.0, 0.0, 0.0, 0.0], atol=1e-15)


def test_normal_matrix_keeps_normals_perpendicular_under_non_uniform_scale() -> None:
    m = model_matrix(Transform(rotation=(10.0, 20.0, 30.0), scale=(1.0, 3.0, 0.5)))
    # The plane x + y = 0 has the normal (1, 1, 0) and contains (1, -1, 0) and z.
    normal = normal_matrix(m) @ [1.0, 1.0, 0.0]
    for tangent in ([1.0, -1.0, 0.0], [0.0, 0.0, 1.0]):
        assert abs(normal @ (m[:3, :3] @ tangent)) < 1e-12
    # The model matrix itself would not (the control).
    assert abs((m[:3, :3] @ [1.0, 1.0, 0.0]) @ (m[:3, :3] @ [1.0, -1.0, 0.0])) > 0.5


def test_view_direction_and_pixel_rays() -> None:
    cam = Camera(eye=(0.0, 0.0, 4.0), fov_y=90.0)
    np.testing.assert_allclose(view_direction(cam), [0.0, 0.0, 1.0])
    origins, directions = pixel_rays(cam, 2, 2)
    # Pixel (0, 0)'s centre is NDC (-0.5, 0.5): at tan 45 = 1, direction (-0.5, 0.5, -1).
    np.testing.assert_allclose(directions[0, 0], np.array([-0.5, 0.5, -1.0]) / math.sqrt(1.5),
                               atol=1e-12)
    assert origins[0, 0, 2] < 4.0


# ---------------------------------------------------------------- against Mesa

CAMERAS = [
    Camera(),
    Camera(eye=(1.3, 2.1, 3.7), target=(0.2, -0.3, 0.1), up=(0.1, 1.0, 0.2), fov_y=35.0,
           near=0.3, far=40.0),
    Camera(eye=(-4.0, 0.5, -2.0), target=(0.5, 0.0, 0.5), up=(0.0, 0.0, 1.0), fov_y=70.0),
    Camera(eye=(0.0, 0.0, 5.0), projection=Projection.ORTHOGRAPHIC, ortho_height=3.0,
           near=0.1, far=20.0),
    Camera(eye=(2.0, -1.0, 3.0), projection=Projection.ORTHOGRAPHIC, ortho_height=2.2,
           ortho_fit=OrthoFit.SMALLER, near=0.5, far=9.0),
]
ASPECTS = [1.0, 4.0 / 3.0, 0.6]
TRANSFORMS = [
    Transform(),
    Transform(position=(0.3, -1.2, 2.0), rotation=(25.0, -40.0, 110.0), scale=(1.0, 1.6, 0.8)),
    Transform(position=(-2.0, 0.0, 0.5), rotation=(-170.0, 33.0, 0.0), scale=(0.2, 0.2, 3.0)),
]


def _gl_projection(cam: Camera, aspect: float) -> tuple[str, tuple[float, ...]]:
    if cam.projection is Projection.PERSPECTIVE:
        return ("gluPerspective", (cam.fov_y, aspect, cam.near, cam.far))
    half = cam.ortho_height / 2.0
    if cam.ortho_fit is OrthoFit.SMALLER and aspect < 1.0:
        # light.c's reshape for w <= h.
        return ("glOrtho", (-half, half, -half / aspect, half / aspect, cam.near, cam.far))
    return ("glOrtho", (-half * aspect, half * aspect, -half, half, cam.near, cam.far))


def _gl_model(t: Transform) -> list[tuple[str, tuple[float, ...]]]:
    """Translate, then rotate about z, y, x, then scale: p' = T Rz Ry Rx S p."""
    rx, ry, rz = t.rotation
    return [("glTranslated", t.position), ("glRotated", (rz, 0.0, 0.0, 1.0)),
            ("glRotated", (ry, 0.0, 1.0, 0.0)), ("glRotated", (rx, 1.0, 0.0, 0.0)),
            ("glScaled", t.scale)]


@pytest.fixture(scope="module")
def mesa() -> dict[str, np.ndarray]:
    calls: list[list[tuple[str, tuple[float, ...]]]] = []
    calls += [[("gluLookAt", (*c.eye, *c.target, *c.up))] for c in CAMERAS]
    calls += [[_gl_projection(c, a)] for c in CAMERAS for a in ASPECTS]
    calls += [_gl_model(t) for t in TRANSFORMS]
    out = mesa_matrices(calls)
    n, m = len(CAMERAS), len(CAMERAS) * len(ASPECTS)
    return {"view": out[:n], "projection": out[n:n + m], "model": out[n + m:]}


def _close(lab: np.ndarray, gl: np.ndarray) -> None:
    # Mesa keeps float32 matrices: a few ulps of the largest entry.
    scale = max(1.0, float(np.abs(gl).max()))
    np.testing.assert_allclose(lab, gl.astype(np.float64), rtol=0, atol=4e-7 * scale)


@pytest.mark.parametrize("index", range(len(CAMERAS)))
def test_view_matrix_is_glu_look_at(index: int, mesa: dict[str, np.ndarray]) -> None:
    _close(view_matrix(CAMERAS[index]), mesa["view"][index])


@pytest.mark.parametrize("index", range(len(CAMERAS) * len(ASPECTS)))
def test_projection_matrix_is_glu_perspective_or_gl_ortho(
    index: int, mesa: dict[str, np.ndarray]
) -> None:
    cam, aspect = CAMERAS[index // len(ASPECTS)], ASPECTS[index % len(ASPECTS)]
    _close(projection_matrix(cam, aspect), mesa["projection"][index])


@pytest.mark.parametrize("index", range(len(TRANSFORMS)))
def test_model_matrix_is_gl_translate_rotate_scale(index: int,
                                                    mesa: dict[str, np.ndarray]) -> None:
    _close(model_matrix(TRANSFORMS[index]), mesa["model"][index])


def test_the_comparison_with_mesa_can_fail(mesa: dict[str, np.ndarray]) -> None:
    """Controls: a field of view off by half a degree, an up vector tilted by a
    degree, and the rotations in the other order all miss Mesa's matrices."""
    cam = CAMERAS[1]
    wider = Camera(eye=cam.eye, target=cam.target, up=cam.up, fov_y=cam.fov_y + 0.5,
                   near=cam.near, far=cam.far)
    with pytest.raises(AssertionError):
        _close(projection_matrix(wider, ASPECTS[0]), mesa["projection"][len(ASPECTS)])
    tilted = Camera(eye=cam.eye, target=cam.target,
                    up=(cam.up[0] + 0.02, cam.up[1], cam.up[2]))
    with pytest.raises(AssertionError):
        _close(view_matrix(tilted), mesa["view"][1])
    t = TRANSFORMS[1]
    reversed_order = Transform(position=t.position, rotation=t.rotation[::-1], scale=t.scale)
    with pytest.raises(AssertionError):
        _close(model_matrix(reversed_order), mesa["model"][1])
