"""Where a light goes when its type changes or a new one is added (pure numpy).

A light keeps its meaning across a type change (issue 12): a directional light
becoming a point or spot is put where its rays came from, along its old
direction, outside every object's bounds, at a distance where its glyph is
still in the view when that is possible; a spot is aimed at the target (the
selected object, or the scene's centre) with a cone narrower than the object,
so the class sees the cone's edge on it; a point or spot becoming directional
shines the way from the light to the target. Attenuation is compensated in the
intensity, so the brightness at the target stays the same.

A new light comes at a free angle: the direction, of a few on the camera's side
of the target, farthest from every light already there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from app.arrays import unit_or, vec3
from app.geometry import meshes
from app.memo import last_result
from app.model.scene import Camera, Light, LightType, Scene, SceneObject, Vec3
from app.model.transforms import model_matrix, projection_matrix, view_matrix

# Beyond the bounds, in target radii: room for the glyph's sphere.
MARGIN_RADII = 0.25
# The distance a placed light prefers, in target radii: far enough that it
# lights nearly the whole half of the object facing it (a cap of
# acos(1 / 4) = 76 degrees for a sphere), near enough to be on screen.
PREFERRED_RADII = 4.0
# Inside this share of the view's half width and height the glyph counts as in view.
IN_VIEW_NDC = 0.85
# A new spot's cutoff, as a share of the target's angular radius from the
# light: the cone's edge falls on the object, where it can be seen.
SPOT_CONE_SHARE = 0.85
SPOT_EXPONENT = 2.0
NEW_LIGHT_INTENSITY = 0.7
# A light from above reads as natural (the sun, a lamp): a new light prefers
# the upper directions unless a lower one is this much freer.
UPPER_BONUS_DEGREES = 20.0
# How far a new light leans towards the camera (1: 45 degrees): enough to light
# the side the class sees, not so much that it sits in front of the lens.
CAMERA_SIDE = 0.6


@dataclass(frozen=True)
class Bounds:
    """A world-space axis-aligned box and the radius of the mesh about its centre."""

    low: np.ndarray
    high: np.ndarray
    radius: float

    @property
    def centre(self) -> np.ndarray:
        centre: np.ndarray = (self.low + self.high) / 2.0
        return centre


def object_bounds(scene: Scene) -> list[Bounds]:
    # A copy: the boxes are asked for again for every candidate of a placement.
    return list(_bounds_of(scene.objects))


@last_result
def _bounds_of(objects: tuple[SceneObject, ...]) -> tuple[Bounds, ...]:
    out = []
    for obj in objects:
        mesh = meshes.object_mesh(obj)  # GLU spheres and file meshes too
        m = model_matrix(obj.transform)
        world = mesh.positions @ m[:3, :3].T + m[:3, 3]
        low, high = world.min(axis=0), world.max(axis=0)
        centre = (low + high) / 2.0
        radius = float(np.linalg.norm(world - centre, axis=1).max())
        out.append(Bounds(low, high, max(radius, 1e-3)))
    return tuple(out)


def target_of(scene: Scene, selected_object: int | None) -> tuple[np.ndarray, float]:
    """The point a light is aimed at and the size of what is there: the
    selected object's centre and radius, else the centre of all objects, else
    the camera's target."""
    bounds = object_bounds(scene)
    if not bounds:
        return np.asarray(scene.camera.target, dtype=float), 1.0
    if selected_object is not None and 0 <= selected_object < len(bounds):
        b = bounds[selected_object]
        return b.centre, b.radius
    low = np.min([b.low for b in bounds], axis=0)
    high = np.max([b.high for b in bounds], axis=0)
    centre = (low + high) / 2.0
    return centre, max(float(np.linalg.norm(high - low)) / 2.0, 1e-3)


def exit_distance(origin: np.ndarray, towards: np.ndarray, bounds: list[Bounds],
                  margin: float) -> float:
    """The smallest t >= 0 at which origin + t * towards (unit) lies outside every
    box grown by `margin` (a ray that has left a box never re-enters it)."""
    t_out = 0.0
    for b in bounds:
        low, high = b.low - margin, b.high + margin
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (low - origin) / towards
            t2 = (high - origin) / towards
        t_near = np.where(towards == 0.0, np.where((origin >= low) & (origin <= high),
                                                   -np.inf, np.inf), np.minimum(t1, t2))
        t_far = np.where(towards == 0.0, np.where((origin >= low) & (origin <= high),
                                                  np.inf, -np.inf), np.maximum(t1, t2))
        enter, leave = float(t_near.max()), float(t_far.min())
        if enter <= leave and leave >= 0.0:
            t_out = max(t_out, leave)
    return t_out


def in_view(camera: Camera, aspect: float, point: np.ndarray, share: float = IN_VIEW_NDC) -> bool:
    """The point projects inside `share` of the view, in front of the near plane."""
    clip = _view_projection(camera, aspect) @ np.array([*point, 1.0])
    if clip[3] <= 1e-9:
        return False
    ndc = clip[:3] / clip[3]
    return bool(abs(ndc[0]) <= share and abs(ndc[1]) <= share and -1.0 < ndc[2] < 1.0)


@last_result
def _view_projection(camera: Camera, aspect: float) -> np.ndarray:
    # Once per camera: a placement asks whether a hundred points are in view.
    matrix: np.ndarray = projection_matrix(camera, aspect) @ view_matrix(camera)
    return matrix


def place_along(scene: Scene, towards_light: np.ndarray, target: np.ndarray, radius: float,
                aspect: float | None) -> np.ndarray:
    """A position on the ray from `target` towards the light: outside every
    object's bounds, at PREFERRED_RADII when that is in view, else as far as
    the view allows, else (nothing in view) at the preferred distance."""
    d = _unit(towards_light)
    bounds = object_bounds(scene)
    nearest = exit_distance(target, d, bounds, MARGIN_RADII * radius)
    nearest = max(nearest, (1.0 + MARGIN_RADII) * radius)
    preferred = max(nearest, PREFERRED_RADII * radius)

    def at(t: float) -> np.ndarray:
        # numpy's stubs type `array + float * array` as Any; the point is float64.
        return np.asarray(target + t * d, dtype=np.float64)

    if aspect is None or in_view(scene.camera, aspect, at(preferred)):
        return at(preferred)
    if not in_view(scene.camera, aspect, at(nearest)):
        return at(preferred)
    lo, hi = nearest, preferred  # lo in view, hi not: bisect the edge of the view
    for _ in range(24):
        mid = (lo + hi) / 2.0
        lo, hi = (mid, hi) if in_view(scene.camera, aspect, at(mid)) else (lo, mid)
    return at(lo)


def _attenuation_at(light: Light, distance: float, radius: float) -> float:
    """The light's attenuation at the target's near side (distance less the
    target's radius), where most of what it lights is."""
    kc, kl, kq = light.attenuation
    d = max(distance - radius, 0.0)
    return kc + kl * d + kq * d * d


def change_type(scene: Scene, index: int, kind: LightType, selected_object: int | None = 0,
                aspect: float | None = None) -> Light:
    """Light `index` of `scene` as a light of type `kind` that keeps its meaning."""
    light = scene.lights[index]
    if kind is light.type:
        return light
    if kind is LightType.AMBIENT:
        return replace(light, type=kind)  # it lights everything alike: nowhere to put it
    target, radius = target_of(scene, selected_object)
    positional = (LightType.POINT, LightType.SPOT)
    if kind is LightType.DIRECTIONAL:
        # From the light to the target; the brightness it had there, unattenuated.
        towards_target = target - np.asarray(light.position, dtype=float)
        distance = float(np.linalg.norm(towards_target))
        if distance < 1e-9:
            return replace(light, type=kind)
        intensity = light.intensity / _attenuation_at(light, distance, radius)
        return replace(light, type=kind, direction=vec3(towards_target / distance),
                       intensity=intensity)
    if light.type in positional:
        position = np.asarray(light.position, dtype=float)
        if _inside_any(position, object_bounds(scene)):
            position = place_along(scene, position - target, target, radius, aspect)
        moved = replace(light, type=kind, position=vec3(position))
    else:
        # Directional (or ambient) to positional: where its rays came from.
        # A light keeps its position while directional: when it still lies on
        # that ray (the direction was not edited since), it goes back there,
        # so point -> directional -> point (or spot) returns the same light.
        kept = _came_from(scene, light, target)
        position = kept if kept is not None else \
            place_along(scene, -_unit(light.direction), target, radius, aspect)
        distance = float(np.linalg.norm(position - target))
        moved = replace(light, type=kind, position=vec3(position),
                        intensity=light.intensity * _attenuation_at(light, distance, radius))
    if kind is not LightType.SPOT:
        return moved
    # A cone of its own is kept only where the light stayed put (point to spot).
    return aim_spot(moved, target, radius, keep_cone=moved.position == light.position)


def _came_from(scene: Scene, light: Light, target: np.ndarray) -> np.ndarray | None:
    """The light's kept position, if its rays come from there onto `target`."""
    kept = np.asarray(light.position, dtype=float)
    offset = kept - target
    distance = float(np.linalg.norm(offset))
    if distance < 1e-9 or _inside_any(kept, object_bounds(scene)):
        return None
    return kept if float(offset / distance @ -_unit(light.direction)) > 1.0 - 1e-9 else None


def aim_spot(light: Light, target: np.ndarray, radius: float, *, keep_cone: bool = False) -> Light:
    """A spot pointed at `target`, its cone a little narrower than the object
    there (unless `keep_cone` and the cone it had still covers most of it)."""
    towards = target - np.asarray(light.position, dtype=float)
    distance = float(np.linalg.norm(towards))
    if distance < 1e-9:
        return light
    angular = math.degrees(math.asin(min(radius / distance, 1.0)))
    cutoff, exponent = light.spot_cutoff, light.spot_exponent
    if not (keep_cone and 0.6 * angular <= cutoff < 90.0):
        cutoff, exponent = max(SPOT_CONE_SHARE * angular, 1.0), SPOT_EXPONENT
    return replace(light, direction=vec3(towards / distance), spot_cutoff=cutoff,
                   spot_exponent=exponent)


def towards_light(light: Light, target: np.ndarray) -> np.ndarray | None:
    """The unit direction from `target` to where `light` comes from (None: ambient)."""
    if light.type is LightType.AMBIENT:
        return None
    if light.type is LightType.DIRECTIONAL:
        return -_unit(light.direction)
    v = np.asarray(light.position, dtype=float) - target
    return _unit(v) if float(np.linalg.norm(v)) > 1e-9 else None


def new_light(scene: Scene, selected_object: int | None = 0,
              aspect: float | None = None) -> tuple[Light, str]:
    """A point light at a free angle, lighting the side of the target the camera
    sees, its glyph in view where that can be; and words saying where it went."""
    target, radius = target_of(scene, None if selected_object is None else selected_object)
    cam = scene.camera
    back = _unit(np.asarray(cam.eye, dtype=float) - np.asarray(cam.target, dtype=float))
    right = _unit(np.cross(np.asarray(cam.up, dtype=float), back))
    up = np.cross(back, right)
    taken = [t for t in (towards_light(light, target) for light in scene.lights if light.enabled)
             if t is not None]
    names = {(-1, 1): "upper left", (0, 1): "above", (1, 1): "upper right",
             (-1, 0): "left", (1, 0): "right", (-1, -1): "lower left", (1, -1): "lower right"}
    best: tuple[float, np.ndarray, str] | None = None
    for (a, c), name in names.items():
        d = _unit(a * 0.9 * right + c * 0.7 * up + CAMERA_SIDE * back)
        # Farthest from every light there; above rather than below on ties.
        free = min((math.degrees(math.acos(float(np.clip(d @ t, -1.0, 1.0)))) for t in taken),
                   default=180.0)
        position = place_along(scene, d, target, radius, aspect)
        seen = aspect is None or in_view(cam, aspect, position)
        score = free + UPPER_BONUS_DEGREES * c + (0.0 if seen else -1000.0)
        if best is None or score > best[0]:
            best = (score, position, name)
    assert best is not None
    _, position, name = best
    light = Light(type=LightType.POINT, position=vec3(position), intensity=NEW_LIGHT_INTENSITY)
    return light, f"at the {name}" if name != "above" else "above"


def duplicate(scene: Scene, index: int, selected_object: int | None = 0,
              aspect: float | None = None) -> tuple[Light, str]:
    """A copy of light `index` (type, colours, attenuation, cone) moved to the
    free angle a new light would take, so that it is not hidden in the original."""
    light = scene.lights[index]
    if light.type is LightType.AMBIENT:
        return light, "ambient, so it lights everything alike"
    free, where = new_light(scene, selected_object, aspect)
    target, _ = target_of(scene, selected_object)
    towards_target = _unit(target - np.asarray(free.position, dtype=float))
    if light.type is LightType.DIRECTIONAL:
        return replace(light, direction=vec3(towards_target)), where
    moved = replace(light, position=free.position)
    if light.type is LightType.SPOT:
        moved = replace(moved, direction=vec3(towards_target))
    return moved, where


def _inside_any(point: np.ndarray, bounds: list[Bounds]) -> bool:
    return any(bool(np.all(point >= b.low) and np.all(point <= b.high)) for b in bounds)


def _unit(v: np.ndarray | Vec3) -> np.ndarray:
    # A zero vector (a degenerate camera or direction) points at the viewer's +z.
    return unit_or(v, (0.0, 0.0, 1.0))
