"""Model, view and projection matrices shared by the renderer and the reference.

Convention: float64 4x4 matrices for column vectors, ``p_world = model @ p_obj``
(numpy order). pyrr builds row-vector matrices, so each is transposed once
here; the renderer transposes back when it writes them to GL, whose uniforms
are column-major. Images are stored top row first; pixel (x, y) has its centre
at NDC ``(2(x + 0.5)/W - 1, 1 - 2(y + 0.5)/H)``.
"""

from __future__ import annotations

import math

import numpy as np
import pyrr

from app.model.scene import Camera, OrthoFit, Projection, Transform, Vec3


def model_matrix(t: Transform) -> np.ndarray:
    """Scale, then rotate about x, y, z (degrees), then translate."""
    rx, ry, rz = (math.radians(a) for a in t.rotation)
    rotation = _rot_z(rz) @ _rot_y(ry) @ _rot_x(rx)
    m = np.eye(4)
    m[:3, :3] = rotation @ np.diag(t.scale)
    m[:3, 3] = t.position
    return m


def normal_matrix(model: np.ndarray) -> np.ndarray:
    """The inverse transpose of the upper 3x3: keeps normals perpendicular under
    non-uniform scale (a normal is a covector, not a position difference)."""
    return np.linalg.inv(model[:3, :3]).T


def view_matrix(cam: Camera) -> np.ndarray:
    return np.asarray(
        pyrr.matrix44.create_look_at(
            np.asarray(cam.eye, dtype=np.float64),
            np.asarray(cam.target, dtype=np.float64),
            np.asarray(cam.up, dtype=np.float64),
            dtype=np.float64,
        )
    ).T


def projection_matrix(cam: Camera, aspect: float) -> np.ndarray:
    if cam.projection is Projection.ORTHOGRAPHIC:
        h = cam.ortho_height / 2.0
        w = h * aspect
        if cam.ortho_fit is OrthoFit.SMALLER and aspect < 1.0:
            # light.c's reshape: the width keeps the extent, the height grows.
            w = cam.ortho_height / 2.0
            h = w / aspect
        proj = pyrr.matrix44.create_orthogonal_projection(
            -w, w, -h, h, cam.near, cam.far, dtype=np.float64
        )
    else:
        proj = pyrr.matrix44.create_perspective_projection(
            cam.fov_y, aspect, cam.near, cam.far, dtype=np.float64
        )
    return np.asarray(proj).T


def screen_position(cam: Camera, width: int, height: int,
                    point: Vec3 | np.ndarray) -> tuple[float, float] | None:
    """Pixel (x, y) of a world point from the view's top left, or None behind the camera."""
    vp = projection_matrix(cam, width / max(height, 1)) @ view_matrix(cam)
    clip = vp @ np.array([*np.asarray(point, dtype=np.float64), 1.0])
    if clip[3] <= 1e-6:
        return None
    return (float((clip[0] / clip[3] + 1.0) / 2.0 * width),
            float((1.0 - clip[1] / clip[3]) / 2.0 * height))


def view_direction(cam: Camera) -> np.ndarray:
    """The infinite viewer's V: from the scene towards the camera, unit length
    (OpenGL's (0, 0, 1) in eye space)."""
    v = np.asarray(cam.eye, dtype=np.float64) - np.asarray(cam.target, dtype=np.float64)
    return v / np.linalg.norm(v)


def pixel_rays(cam: Camera, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """World-space ray origins and unit directions through every pixel centre,
    each (height, width, 3), by unprojecting the near and far planes."""
    inv = np.linalg.inv(projection_matrix(cam, width / height) @ view_matrix(cam))
    xs = (np.arange(width) + 0.5) / width * 2.0 - 1.0
    ys = 1.0 - (np.arange(height) + 0.5) / height * 2.0
    nx, ny = np.meshgrid(xs, ys)
    ones = np.ones_like(nx)

    def unproject(z: float) -> np.ndarray:
        clip = np.stack([nx, ny, z * ones, ones], axis=-1)
        world = clip @ inv.T
        points: np.ndarray = world[..., :3] / world[..., 3:4]
        return points

    near = unproject(-1.0)
    far = unproject(1.0)
    d = far - near
    return near, d / np.linalg.norm(d, axis=-1, keepdims=True)


def _rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
