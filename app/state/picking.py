"""What is under the mouse in the 3D view: an object's surface or a light's handle.

Pure numpy, from the same matrices the renderer uses: a ray through the pixel,
Moller-Trumbore against each object's triangles, and light positions projected
to the screen.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from app.arrays import unit_or, vec3
from app.geometry import meshes
from app.model import transforms
from app.model.scene import Light, LightType, Scene, Vec3
from app.model.transforms import model_matrix, projection_matrix, view_matrix
from app.render.glyphs import ARROW_DISTANCE, CONE_LENGTH

HANDLE_RADIUS_PIXELS = 14.0
# Where a light with a zero direction points: down the view, as the glyphs draw it.
DOWN_VIEW = (0.0, 0.0, -1.0)


def _view_proj(scene: Scene, width: int, height: int) -> np.ndarray:
    vp: np.ndarray = (projection_matrix(scene.camera, width / max(height, 1))
                      @ view_matrix(scene.camera))
    return vp


def pixel_ray(scene: Scene, width: int, height: int, x: float,
              y: float) -> tuple[np.ndarray, np.ndarray]:
    """Origin and unit direction through (x, y) pixels from the view's top left."""
    inv = np.linalg.inv(_view_proj(scene, width, height))
    nx, ny = x / width * 2.0 - 1.0, 1.0 - y / height * 2.0

    def unproject(z: float) -> np.ndarray:
        p = inv @ np.array([nx, ny, z, 1.0])
        point: np.ndarray = p[:3] / p[3]
        return point

    near, far = unproject(-1.0), unproject(1.0)
    d = far - near
    return near, d / np.linalg.norm(d)


def pick_object(scene: Scene, width: int, height: int, x: float, y: float) -> int | None:
    origin, direction = pixel_ray(scene, width, height, x, y)
    best, best_t = None, np.inf
    for index, obj in enumerate(scene.objects):
        mesh = meshes.object_mesh(obj)
        model = model_matrix(obj.transform)
        world = mesh.positions @ model[:3, :3].T + model[:3, 3]
        tri = world[mesh.triangles]
        t = _ray_triangles(origin, direction, tri)
        if t is not None and t < best_t:
            best, best_t = index, t
    return best


def _ray_triangles(o: np.ndarray, d: np.ndarray, tri: np.ndarray) -> float | None:
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    e1, e2 = b - a, c - a
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = o - a
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    v = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)
    return float(t[hit].min()) if hit.any() else None


@dataclass(frozen=True)
class Handle:
    """A point of a light's glyph the mouse can drag: a point or spot light's
    sphere moves it; the tip of a directional light's arrow, or the centre of a
    spot's cone, turns it."""

    light: int
    kind: str  # "position" or "direction"
    point: Vec3  # world space


def handles(scene: Scene) -> list[Handle]:
    target = np.asarray(scene.camera.target, dtype=float)
    out = []
    for index, light in enumerate(scene.lights):
        if not light.enabled:
            continue
        if light.type in (LightType.POINT, LightType.SPOT):
            out.append(Handle(index, "position", light.position))
        if light.type is LightType.SPOT:
            tip = np.asarray(light.position) + unit_or(light.direction, DOWN_VIEW) * CONE_LENGTH
            out.append(Handle(index, "direction", vec3(tip)))
        elif light.type is LightType.DIRECTIONAL:
            tip = target - unit_or(light.direction, DOWN_VIEW) * ARROW_DISTANCE
            out.append(Handle(index, "direction", vec3(tip)))
    return out


def screen_position(scene: Scene, width: int, height: int,
                    point: Vec3) -> tuple[float, float] | None:
    """Pixel (x, y) from the view's top left, or None behind the camera."""
    return transforms.screen_position(scene.camera, width, height, point)


def pick_handle(scene: Scene, width: int, height: int, x: float, y: float) -> Handle | None:
    best, best_d = None, HANDLE_RADIUS_PIXELS
    for handle in handles(scene):
        at = screen_position(scene, width, height, handle.point)
        if at is None:
            continue
        d = float(np.hypot(at[0] - x, at[1] - y))
        if d <= best_d:
            best, best_d = handle, d
    return best


def drag_handle(scene: Scene, handle: Handle, width: int, height: int, x: float,
                y: float) -> Light:
    """The handle's light with the handle moved to pixel (x, y), keeping its depth."""
    light = scene.lights[handle.light]
    p = np.asarray(move_in_view_plane(scene, handle.point, width, height, x, y))
    if handle.kind == "position":
        return replace(light, position=vec3(p))
    if light.type is LightType.DIRECTIONAL:
        d = np.asarray(scene.camera.target, dtype=float) - p
    else:
        d = p - np.asarray(light.position, dtype=float)
    # A zero direction means nothing: keep the old one (the loader rejects it too).
    if float(np.linalg.norm(d)) < 1e-6:
        return light
    return replace(light, direction=vec3(d / np.linalg.norm(d)))


def move_in_view_plane(scene: Scene, position: tuple[float, float, float], width: int,
                       height: int, x: float, y: float) -> tuple[float, float, float]:
    """Where `position` goes when dragged to pixel (x, y), keeping its depth."""
    vp = _view_proj(scene, width, height)
    clip = vp @ np.array([*position, 1.0])
    ndc_z = clip[2] / clip[3]
    inv = np.linalg.inv(vp)
    nx, ny = x / width * 2.0 - 1.0, 1.0 - y / height * 2.0
    p = inv @ np.array([nx, ny, ndc_z, 1.0])
    p = p[:3] / p[3]
    return (float(p[0]), float(p[1]), float(p[2]))
