"""The pixel probe's point: a point on a surface, not a pixel of the screen.

A probe is taken where a pixel's centre meets the scene (app.teaching.probe.probe)
and held as that point of the object's mesh: the object, a triangle of its mesh
and the barycentric weights in it (`SurfacePoint`). That is object space, so
moving the object carries the point along. Each view of the scene places the
point again (`place`): where it projects now, the pixel it lies in, and whether
it is seen there, hidden behind another surface or out of the view; and
`probe_at` takes the probe at the point itself, so that its P and N stay the
same through a zoom, an orbit, a pan or a resized view, while an edited
material or light changes the numbers at that point.

A scene whose objects no longer hold the point (another count of objects, that
object's mesh another mesh or another number of triangles: a preset loaded,
the object removed, its resolution changed) says GONE, and the probe says so
rather than probing a stranger at the same pixel.

Pure numpy: no GL, no GUI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from app.arrays import FloatArray
from app.geometry.meshes import mesh_key, object_mesh
from app.model.scene import Scene, Vec3
from app.model.transforms import screen_position
from app.reference.raycast import cast_ray, pixel_ray, view_depth
from app.reference.surface import interpolate
from app.reference.world_meshes import world_meshes
from app.teaching.probe import Probe, probe_surface

# How much nearer than the point, as a share of its distance along the ray, a
# surface must be to hide it (its own triangle and its neighbours meet the ray
# at the point itself, up to rounding).
HIDDEN_MARGIN = 1e-7


class Where(StrEnum):
    """Where a held point is in a view, as the probe panel says it."""

    SHOWN = "shown"
    HIDDEN = "hidden: the probed point is behind another surface"
    OUT_OF_VIEW = "out of view: the probed point is outside the view"
    GONE = "not on this scene"
    BACKGROUND = "background: no surface at this pixel"  # the pixel probed held none


@dataclass(frozen=True)
class SurfacePoint:
    """A point of one object's mesh, and what that mesh was when it was taken."""

    object_index: int  # into scene.objects
    triangle: int  # within that object's mesh
    barycentric: Vec3  # the weights of the triangle's corners
    mesh: tuple[str, int, int, int]  # app.geometry.meshes.mesh_key of the object
    triangles: int  # how many triangles that mesh has
    objects: int  # how many objects the scene had
    document: int = 0  # which document of the lab it was taken on (AppState.document_number)


@dataclass(frozen=True)
class Placement:
    """A held point in one view of the scene."""

    where: Where
    screen: tuple[float, float] | None = None  # where it projects, pixels from the top left
    pixel: tuple[int, int] | None = None  # the pixel it lies in (SHOWN and HIDDEN)
    triangle: int = -1  # into world_meshes(scene.objects).triangles (-1: not placed yet)
    front_facing: bool = True  # its triangle is seen from the front


def take(scene: Scene, probe: Probe, document: int = 0) -> SurfacePoint:
    """The surface point a probe is of."""
    obj = scene.objects[probe.object_index]
    return SurfacePoint(object_index=probe.object_index, triangle=probe.triangle,
                        barycentric=probe.barycentric, mesh=mesh_key(obj),
                        triangles=len(object_mesh(obj).triangles), objects=len(scene.objects),
                        document=document)


def on_scene(scene: Scene, point: SurfacePoint) -> bool:
    """The scene still has the point: no object removed (an object added
    after it, a mesh opened beside, keeps it), and the point's object the
    same mesh with the same number of triangles."""
    if len(scene.objects) < point.objects or not 0 <= point.object_index < point.objects:
        return False
    obj = scene.objects[point.object_index]
    return (mesh_key(obj) == point.mesh and len(object_mesh(obj).triangles) == point.triangles
            and 0 <= point.triangle < point.triangles)


def world_point(scene: Scene, point: SurfacePoint) -> FloatArray | None:
    """The point in world space through the object's transform now; None when
    the scene no longer has it."""
    if not on_scene(scene, point):
        return None
    return _world(scene, point)[1]


def place(scene: Scene, point: SurfacePoint, width: int, height: int) -> Placement:
    """Where the held point is in a width x height view of `scene`."""
    if not on_scene(scene, point):
        return Placement(Where.GONE)
    tri, p = _world(scene, point)
    cam = scene.camera
    at = screen_position(cam, width, height, p)
    depth = float(view_depth(cam, p[None])[0])
    if at is None or not (cam.near <= depth <= cam.far) \
            or not (0.0 <= at[0] < width and 0.0 <= at[1] < height):
        return Placement(Where.OUT_OF_VIEW, screen=at)
    pixel = (math.floor(at[0]), math.floor(at[1]))
    # The ray through the point's own place on the screen: the first surface it
    # meets is the point's, or one in front of it.
    o, d = pixel_ray(cam, width, height, at[0] - 0.5, at[1] - 0.5)
    corners = world_meshes(scene.objects).corners
    hit = cast_ray(corners, cam, o, d)
    t = float((p - o[0]) @ d[0])
    c = corners[tri]
    front = bool(np.cross(c[1] - c[0], c[2] - c[0]) @ d[0] < 0.0)
    hidden = hit is not None and hit.t < t - HIDDEN_MARGIN * max(abs(t), 1.0)
    return Placement(Where.HIDDEN if hidden else Where.SHOWN, screen=at, pixel=pixel,
                     triangle=tri, front_facing=front)


def probe_at(scene: Scene, point: SurfacePoint, width: int, height: int,
             placement: Placement | None = None) -> Probe | None:
    """The probe at the point itself, in the pixel it lies in; None unless it
    is seen in the view (`placement`: `place`'s answer, if already asked)."""
    placement = placement or place(scene, point, width, height)
    if placement.where is not Where.SHOWN or placement.pixel is None:
        return None
    return probe_surface(scene, width, height, placement.pixel, placement.triangle,
                         np.asarray(point.barycentric, dtype=np.float64),
                         placement.front_facing)


def _world(scene: Scene, point: SurfacePoint) -> tuple[int, FloatArray]:
    """The point's triangle in world_meshes and its world position, as
    app.reference.surface.surface_at interpolates it."""
    geometry = world_meshes(scene.objects)
    # The objects' triangles are concatenated in order.
    tri = int(np.searchsorted(geometry.triangle_object, point.object_index)) + point.triangle
    bary = np.asarray(point.barycentric, dtype=np.float64)
    p: FloatArray = interpolate(geometry.positions[geometry.triangles[tri]][None], bary[None])[0]
    return tri, p
