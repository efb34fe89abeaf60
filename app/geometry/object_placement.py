"""Where a new object goes: beside what the scene holds, in the class's view.

An opened mesh is fitted into the unit sphere at the origin, which is where
most presets already have their sphere: added there, it lands inside it and the
picture barely changes. `place_new` moves it beside the objects instead (to
their right on screen, else their left, above or below: the first side where it
overlaps nothing), and, when it would then be cut by the view's edge, frames
the camera on everything: the same viewing direction, the target moved to the
middle of the objects, and the eye backed off (or an orthographic view widened)
until every object is in sight.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from app.arrays import unit_or, vec3
from app.geometry.light_placement import Bounds, exit_distance, in_view, object_bounds
from app.model.scene import Camera, Projection, Scene, SceneObject

# The space left between the new object and its neighbours, in units of its radius.
GAP = 0.25
# How much of the view (in normalised device coordinates) the framed objects
# may take: a little margin, so the outline is not cut by the view's edge.
FRAMED_NDC = 0.9
VERTICAL_COST = 1.5
MAX_FRAMING_STEPS = 60  # x 1.1 each: up to a 300-fold zoom out


def place_new(scene: Scene, obj: SceneObject, aspect: float) -> tuple[SceneObject, Camera]:
    """`obj` moved to a free place beside the scene's objects, and the camera
    that shows them all (the scene's own where it already does)."""
    if not scene.objects:
        return obj, scene.camera
    alone = object_bounds(replace(scene, objects=(obj,)))[0]
    others = object_bounds(scene)
    low = np.min([b.low for b in others], axis=0)
    high = np.max([b.high for b in others], axis=0)
    middle = (low + high) / 2.0
    cam = scene.camera
    forward = unit_or(np.asarray(cam.target) - np.asarray(cam.eye), (1.0, 0.0, 0.0))
    right = unit_or(np.cross(forward, np.asarray(cam.up)), (1.0, 0.0, 0.0))
    up = np.cross(right, forward)
    margin = alone.radius * (1.0 + GAP)
    # The nearest side where the new object's sphere touches no box; beside
    # (right, then left) before above or below, which must be half as far
    # again to win (a torus floating over a sphere reads worse than one beside it).
    sides = [(right, 1.0), (-right, 1.0), (up, VERTICAL_COST), (-up, VERTICAL_COST)]
    at = _nearest_side(middle, sides, others, margin)
    offset = at - alone.centre
    moved = replace(obj, transform=replace(
        obj.transform, position=vec3(np.asarray(obj.transform.position) + offset)))
    placed = Bounds(alone.low + offset, alone.high + offset, alone.radius)
    if _all_in_view(cam, aspect, [placed]):
        return moved, cam
    # Framed on the new object and on what the class saw whole before: a
    # floor running out of the view stays so, rather than zooming out on it.
    seen = [b for b in others if _all_in_view(cam, aspect, [b])] or \
        [b for b in others if in_view(cam, aspect, b.centre)]  # a sheet wider than the view
    return moved, frame(cam, aspect, [*seen, placed])


def frame(cam: Camera, aspect: float, bounds: list[Bounds]) -> Camera:
    """The camera turned the same way, aimed at the middle of `bounds`, backed
    off (perspective) or widened (orthographic) until they are all in view."""
    low = np.min([b.low for b in bounds], axis=0)
    high = np.max([b.high for b in bounds], axis=0)
    middle = (low + high) / 2.0
    shift = middle - np.asarray(cam.target)
    framed = replace(cam, eye=vec3(np.asarray(cam.eye) + shift), target=vec3(middle))
    reach = float(np.linalg.norm(high - low)) / 2.0
    for _ in range(MAX_FRAMING_STEPS):
        if _all_in_view(framed, aspect, bounds):
            break
        if framed.projection is Projection.ORTHOGRAPHIC:
            framed = replace(framed, ortho_height=framed.ortho_height * 1.1)
        else:
            back = np.asarray(framed.eye) - middle
            framed = replace(framed, eye=vec3(middle + back * 1.1))
        # The far plane follows, so the objects behind the target are not clipped.
        distance = float(np.linalg.norm(np.asarray(framed.eye) - middle))
        framed = replace(framed, far=max(framed.far, distance + 2.0 * reach))
    return framed


def _all_in_view(cam: Camera, aspect: float, bounds: list[Bounds]) -> bool:
    corners = [np.array([x, y, z]) for b in bounds for x in (b.low[0], b.high[0])
               for y in (b.low[1], b.high[1]) for z in (b.low[2], b.high[2])]
    return all(in_view(cam, aspect, c, FRAMED_NDC) for c in corners)


def _nearest_side(middle: np.ndarray, sides: list[tuple[np.ndarray, float]],
                  others: list[Bounds], margin: float) -> np.ndarray:
    best: tuple[float, int, np.ndarray] | None = None
    for k, (d, cost) in enumerate(sides):
        t = exit_distance(middle, d, others, margin)
        if best is None or (t * cost, k) < best[:2]:
            best = (t * cost, k, middle + t * d)
    assert best is not None
    return best[2]
