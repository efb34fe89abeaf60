"""Which surface each pixel's ray meets first: the geometry half of app.reference.render.

Two kinds of geometry, both in float64 and world space:

- triangles (`cast_triangles`): the scene's own meshes, hit by Moller-Trumbore
  at every pixel centre, so the barycentrics are the perspective-correct
  interpolation weights a GPU uses for `smooth` varyings;
- analytic shapes (`cast_exact`): the sphere, plane and cube the meshes
  approximate, the continuum limit the meshes converge to.

Both keep a hit only where OpenGL's clipping would: view-space depth (-z) in
[near, far]. Back faces are never culled (OpenGL doesn't by default).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from app.arrays import BoolArray, FloatArray, IntArray
from app.model.scene import Camera, Scene
from app.model.transforms import (
    model_matrix,
    normal_matrix,
    pixel_rays,
    projection_matrix,
    view_matrix,
)
from app.reference.terms import safe_normalize

# Candidate (triangle, pixel) pairs tested at once: bounds the memory of one
# batch (a few hundred bytes per pair) while keeping numpy's per-call overhead small.
PAIR_CHUNK = 1 << 20
# Slack on a triangle's pixel bounding box, in pixels: the projection and the
# unprojected rays round differently, and a pixel centre exactly on an edge counts.
BOX_SLACK = 1e-3
# A clip-space w at or below this cannot be divided by: the box is the whole image.
MIN_W = 1e-9

EXACT_KINDS = ("sphere", "plane", "cube")


@dataclass(frozen=True)
class TriangleHits:
    """The nearest triangle under each pixel centre; arrays are (H, W, ...)."""

    triangle: IntArray  # index into the corners given, -1 where nothing is hit
    bary: FloatArray  # (H, W, 3) weights of corners a, b, c; 0 where nothing is hit
    front_facing: BoolArray  # counter-clockwise as seen along the ray
    edge_distance: FloatArray  # pixels from the centre to the nearest edge; inf if no hit


@dataclass(frozen=True)
class SurfaceHits:
    """The nearest analytic surface under each pixel centre; arrays are (H, W, ...)."""

    object_id: IntArray  # index into scene.objects, -1 where nothing is hit
    point: FloatArray  # (H, W, 3) world position; 0 where nothing is hit
    normal: FloatArray  # (H, W, 3) unit outward world normal; 0 where nothing is hit
    front_facing: BoolArray  # the ray hits the outside: dot(N, ray) < 0


# ---------------------------------------------------------------- camera


def view_depth(camera: Camera, points: FloatArray) -> FloatArray:
    """Distance in front of the camera along its view axis (view-space -z), as
    OpenGL's near and far planes measure it."""
    row = view_matrix(camera)[2]
    depth: FloatArray = -(points @ row[:3] + row[3])
    return depth


def _pixel_homogeneous(camera: Camera, width: int, height: int) -> FloatArray:
    """World point -> homogeneous pixel coordinates (x w, y w, w) with pixel
    (x, y)'s centre at (x, y): the viewport transform folded into the projection
    so that points with w <= 0 (behind the eye) stay representable."""
    to_pixels = np.array(
        [
            [width / 2.0, 0.0, 0.0, width / 2.0 - 0.5],
            [0.0, -height / 2.0, 0.0, height / 2.0 - 0.5],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
    clip = projection_matrix(camera, width / height) @ view_matrix(camera)
    folded: FloatArray = to_pixels @ clip  # (3, 4)
    return folded


# ---------------------------------------------------------------- triangles


def cast_triangles(corners: FloatArray, camera: Camera, width: int, height: int) -> TriangleHits:
    """Intersect the ray through every pixel centre with world triangles
    `corners` (T, 3, 3): corner k of triangle i is corners[i, k]."""
    corners = np.asarray(corners, dtype=np.float64).reshape(-1, 3, 3)
    origins, dirs = pixel_rays(camera, width, height)
    origins, dirs = origins.reshape(-1, 3), dirs.reshape(-1, 3)
    to_pix = _pixel_homogeneous(camera, width, height)
    homog = corners @ to_pix[:, :3].T + to_pix[:, 3]  # (T, 3, 3)
    depth = view_depth(camera, corners)  # (T, 3)
    boxes = _pixel_boxes(homog, depth, camera, width, height)
    tri, u, v = _nearest_hits(corners, depth, boxes, (origins, dirs), camera, width)

    hit = tri >= 0
    bary = np.zeros((width * height, 3))
    bary[hit] = np.stack([1.0 - u[hit] - v[hit], u[hit], v[hit]], axis=-1)
    front = np.zeros(width * height, dtype=bool)
    c = corners[tri[hit]]
    winding = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    front[hit] = np.einsum("ij,ij->i", winding, dirs[hit]) < 0.0
    edge = np.full(width * height, np.inf)
    edge[hit] = _edge_distance(homog[tri[hit]], np.flatnonzero(hit), width)

    shape = (height, width)
    return TriangleHits(
        triangle=tri.reshape(shape),
        bary=bary.reshape(*shape, 3),
        front_facing=front.reshape(shape),
        edge_distance=edge.reshape(shape),
    )


@dataclass(frozen=True)
class _Boxes:
    x0: IntArray  # inclusive pixel ranges; count 0 for a triangle that covers none
    y0: IntArray
    bw: IntArray
    count: IntArray


def _pixel_boxes(
    homog: FloatArray, depth: FloatArray, camera: Camera, width: int, height: int
) -> _Boxes:
    """Each triangle's pixel bounding box, from the part of it in front of the
    near plane (only that part can give a kept hit): its corners there plus the
    points where its edges cross the plane. Clip-space coordinates are affine
    in world space, so those crossings interpolate linearly."""
    rel = depth - camera.near  # (T, 3)
    points = [homog[:, k] for k in range(3)]
    valid = [rel[:, k] >= 0.0 for k in range(3)]
    for i, j in ((0, 1), (1, 2), (2, 0)):
        crosses = rel[:, i] * rel[:, j] < 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.where(crosses, rel[:, i] / (rel[:, i] - rel[:, j]), 0.0)
        points.append(homog[:, i] + s[:, None] * (homog[:, j] - homog[:, i]))
        valid.append(crosses)
    pts = np.stack(points, axis=1)  # (T, 6, 3)
    ok = np.stack(valid, axis=1)  # (T, 6)
    w = pts[..., 2]
    unbounded = (ok & (w <= MIN_W)).any(axis=1)
    safe_w = np.where(ok & (w > MIN_W), w, 1.0)
    xy = pts[..., :2] / safe_w[..., None]
    lo = np.where(ok[..., None], xy, np.inf).min(axis=1)  # (T, 2)
    hi = np.where(ok[..., None], xy, -np.inf).max(axis=1)
    lo[unbounded] = -np.inf
    hi[unbounded] = np.inf
    # Nothing in front of the near plane, wholly beyond the far plane, or not
    # a number (a non-finite corner): no box.
    empty = ~ok.any(axis=1) | (depth > camera.far).all(axis=1)
    empty |= np.isnan(lo).any(axis=1) | np.isnan(hi).any(axis=1)
    lo[empty], hi[empty] = np.inf, -np.inf
    size = np.array([width - 1, height - 1], dtype=np.float64)
    # Clipped one past each side so that a box wholly off the image is empty.
    first = np.clip(np.ceil(lo - BOX_SLACK), 0.0, size + 1.0).astype(np.int64)
    last = np.clip(np.floor(hi + BOX_SLACK), -1.0, size).astype(np.int64)
    span = np.maximum(last - first + 1, 0)
    count = span[:, 0] * span[:, 1]
    return _Boxes(x0=first[:, 0], y0=first[:, 1], bw=np.maximum(span[:, 0], 1), count=count)


def _nearest_hits(
    corners: FloatArray,
    depth: FloatArray,
    boxes: _Boxes,
    rays: tuple[FloatArray, FloatArray],
    camera: Camera,
    width: int,
) -> tuple[IntArray, FloatArray, FloatArray]:
    """Per pixel: the nearest triangle hit (-1 for none) and its (u, v).
    Candidate pairs are enumerated box by box without a Python loop over
    triangles: pair k belongs to the triangle whose [start, end) holds k."""
    a = corners[:, 0]
    e1 = corners[:, 1] - a
    e2 = corners[:, 2] - a
    ends = np.cumsum(boxes.count)
    starts = ends - boxes.count
    total = int(ends[-1]) if len(ends) else 0
    best = _Nearest(len(rays[0]))
    for begin in range(0, total, PAIR_CHUNK):
        k = np.arange(begin, min(begin + PAIR_CHUNK, total), dtype=np.int64)
        tri = np.searchsorted(ends, k, side="right")
        local = k - starts[tri]
        bw = boxes.bw[tri]
        pix = np.asarray((boxes.y0[tri] + local // bw) * width + boxes.x0[tri] + local % bw,
                         dtype=np.int64)
        _test_pairs(best, pix, tri, rays, (a, e1, e2), depth, camera)
    return best.tri, best.u, best.v


def _test_pairs(
    best: _Nearest,
    pix: IntArray,
    tri: IntArray,
    rays: tuple[FloatArray, FloatArray],
    edges: tuple[FloatArray, FloatArray, FloatArray],
    depth: FloatArray,
    camera: Camera,
) -> None:
    """Ray pix[k] against triangle tri[k], for every pair k: hits whose view
    depth lies in [near, far] go to `best` (nearest first, ties to the lower
    triangle index). Both the image cast and the one-pixel cast use this."""
    origins, dirs = rays
    a, e1, e2 = edges
    t, u, v, hit = _moller_trumbore(origins[pix], dirs[pix], a[tri], e1[tri], e2[tri])
    hit &= _within_depth(depth[tri], u, v, camera)
    best.update(pix[hit], t[hit], tri[hit], u[hit], v[hit])


def _within_depth(d: FloatArray, u: FloatArray, v: FloatArray, camera: Camera) -> BoolArray:
    """The hit's view depth lies in [near, far], as OpenGL's clipping keeps it;
    view depth is affine on the triangle, so the corners' depths d interpolate."""
    z = d[:, 0] + u * (d[:, 1] - d[:, 0]) + v * (d[:, 2] - d[:, 0])
    kept: BoolArray = (z >= camera.near) & (z <= camera.far)
    return kept


@dataclass(frozen=True)
class PixelHit:
    triangle: int  # index into the corners given
    t: float  # ray parameter (world units from the near-plane origin)
    bary: FloatArray  # (3,) weights of corners a, b, c: perspective-correct
    front_facing: bool  # counter-clockwise as seen along the ray


def pixel_ray(
    camera: Camera, width: int, height: int, x: float, y: float
) -> tuple[FloatArray, FloatArray]:
    """World origin (on the near plane) and unit direction of the ray through
    pixel (x, y)'s centre: app.model.transforms.pixel_rays' arithmetic for one
    pixel (a fractional (x, y) is the point half a pixel right and down of it)."""
    inv = np.linalg.inv(projection_matrix(camera, width / height) @ view_matrix(camera))
    nx = (x + 0.5) / width * 2.0 - 1.0
    ny = 1.0 - (y + 0.5) / height * 2.0

    def unproject(z: float) -> FloatArray:
        world: FloatArray = np.array([[nx, ny, z, 1.0]]) @ inv.T
        return world[:, :3] / world[:, 3:4]

    near = unproject(-1.0)
    d = unproject(1.0) - near
    return near, d / np.linalg.norm(d, axis=-1, keepdims=True)


def cast_pixel(
    corners: FloatArray, camera: Camera, width: int, height: int, x: int, y: int
) -> PixelHit | None:
    """The nearest of triangles `corners` (T, 3, 3) under pixel (x, y)'s centre:
    cast_triangles' pair test (Moller-Trumbore, [near, far], ties to the lower
    index) for one ray against every triangle, without the pixel boxes."""
    return cast_ray(corners, camera, *pixel_ray(camera, width, height, x, y))


def cast_ray(corners: FloatArray, camera: Camera, o: FloatArray, d: FloatArray) -> PixelHit | None:
    """cast_pixel for the ray from o (1, 3), on the near plane, along unit d (1, 3)."""
    corners = np.asarray(corners, dtype=np.float64).reshape(-1, 3, 3)
    if len(corners) == 0:
        return None
    a = corners[:, 0]
    # The one ray broadcast against every triangle: cast_triangles' pair test
    # without gathering a copy of the ray per pair.
    t, u, v, hit_mask = _moller_trumbore(o, d, a, corners[:, 1] - a, corners[:, 2] - a)
    tri = np.flatnonzero(hit_mask)
    keep = _within_depth(view_depth(camera, corners[tri]), u[tri], v[tri], camera)
    tri = tri[keep]
    best = _Nearest(1)
    best.update(np.zeros(len(tri), dtype=np.int64), t[tri], tri, u[tri], v[tri])
    hit = int(best.tri[0])
    if hit < 0:
        return None
    c = corners[hit]
    winding = np.cross(c[1] - c[0], c[2] - c[0])
    bu, bv = float(best.u[0]), float(best.v[0])
    return PixelHit(triangle=hit, t=float(best.t[0]), bary=np.array([1.0 - bu - bv, bu, bv]),
                    front_facing=bool(winding @ d[0] < 0.0))


def _moller_trumbore(
    o: FloatArray, d: FloatArray, a: FloatArray, e1: FloatArray, e2: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Ray o + t d against triangle (a, a + e1, a + e2): t, barycentrics (u, v)
    of corners b and c, and whether the ray meets the closed triangle. Edges
    count as inside so that neighbouring triangles leave no cracks."""
    pvec = _cross(d, e2)
    det = _dot(e1, pvec)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        tvec = o - a
        u = _dot(tvec, pvec) * inv
        qvec = _cross(tvec, e1)
        v = _dot(d, qvec) * inv
        t = _dot(e2, qvec) * inv
    # det == 0: the ray is parallel to the triangle's plane, or the triangle
    # is degenerate; a GPU rasterises neither.
    hit = (det != 0.0) & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & np.isfinite(t)
    return t, u, v, hit


class _Nearest:
    """The nearest hit so far per pixel, over batches of candidate pairs."""

    def __init__(self, n_pixels: int) -> None:
        self.t = np.full(n_pixels, np.inf)
        self.tri = np.full(n_pixels, -1, dtype=np.int64)
        self.u = np.zeros(n_pixels)
        self.v = np.zeros(n_pixels)

    def update(
        self, pix: IntArray, t: FloatArray, tri: IntArray, u: FloatArray, v: FloatArray
    ) -> None:
        # The first of each pixel's run after sorting by (pixel, t) is its
        # nearest in this batch; lexsort is stable, so equal t keep the lower
        # triangle index, and a later batch must be strictly nearer to win.
        order = np.lexsort((t, pix))
        p = pix[order]
        first = np.ones(len(p), dtype=bool)
        first[1:] = p[1:] != p[:-1]
        sel = order[first]
        p = pix[sel]
        nearer = t[sel] < self.t[p]
        p, sel = p[nearer], sel[nearer]
        self.t[p] = t[sel]
        self.tri[p] = tri[sel]
        self.u[p] = u[sel]
        self.v[p] = v[sel]


def _edge_distance(homog: FloatArray, pix: IntArray, width: int) -> FloatArray:
    """Pixels from each pixel centre to the nearest edge line of its triangle.
    The line through two homogeneous image points is their cross product, which
    stays right when a corner is behind the eye (w <= 0); for a point inside a
    convex polygon the nearest boundary point lies on the nearest edge's line."""
    centre = np.stack([pix % width, pix // width, np.ones(len(pix))], axis=-1).astype(np.float64)
    best = np.full(len(pix), np.inf)
    for i, j in ((0, 1), (1, 2), (2, 0)):
        line = _cross(homog[:, i], homog[:, j])
        with np.errstate(divide="ignore", invalid="ignore"):
            dist = np.abs(_dot(line, centre)) / np.hypot(line[:, 0], line[:, 1])
        # 0/0: the edge projects to a point (it lies along a ray): on it.
        best = np.minimum(best, np.where(np.isnan(dist), 0.0, dist))
    return best


# ---------------------------------------------------------------- analytic shapes


def cast_exact(scene: Scene, width: int, height: int) -> SurfaceHits:
    """Intersect every pixel's ray with the analytic shape of each object (its
    mesh kind must be in EXACT_KINDS) and keep the nearest."""
    cam = scene.camera
    origins, dirs = pixel_rays(cam, width, height)
    origins, dirs = origins.reshape(-1, 3), dirs.reshape(-1, 3)
    n = len(origins)
    best_t = np.full(n, np.inf)
    object_id = np.full(n, -1, dtype=np.int64)
    normal = np.zeros((n, 3))
    for index, obj in enumerate(scene.objects):
        shape = _SHAPES.get(obj.mesh)
        if shape is None:
            raise ValueError(
                f"objects[{index}]: exact geometry has no analytic {obj.mesh!r}; "
                f"it knows {', '.join(EXACT_KINDS)}"
            )
        model = model_matrix(obj.transform)
        inv = np.linalg.inv(model)
        # The world ray's t is kept: the object-space direction is not renormalised.
        o = origins @ inv[:3, :3].T + inv[:3, 3]
        d = dirs @ inv[:3, :3].T
        to_world = normal_matrix(model).T
        for t, n_obj in shape(o, d):
            z = view_depth(cam, origins + np.where(np.isfinite(t), t, 0.0)[:, None] * dirs)
            keep = np.isfinite(t) & (z >= cam.near) & (z <= cam.far) & (t < best_t)
            best_t[keep] = t[keep]
            object_id[keep] = index
            normal[keep] = safe_normalize(n_obj[keep] @ to_world)
    hit = object_id >= 0
    point = np.where(hit[:, None], origins + np.where(hit, best_t, 0.0)[:, None] * dirs, 0.0)
    front = hit & (_dot(normal, dirs) < 0.0)
    shape2 = (height, width)
    return SurfaceHits(
        object_id=object_id.reshape(shape2),
        point=point.reshape(*shape2, 3),
        normal=normal.reshape(*shape2, 3),
        front_facing=front.reshape(shape2),
    )


# Each gives its candidate hits: (t, object-space outward normal), t = inf for none.
Candidates = list[tuple[FloatArray, FloatArray]]


def _sphere(o: FloatArray, d: FloatArray) -> Candidates:
    """|o + t d| = 1: both roots, since the near plane may cut the first away
    and leave the inside of the far side visible, as on the GPU."""
    a = _dot(d, d)
    half_b = _dot(o, d)
    c = _dot(o, o) - 1.0
    disc = half_b * half_b - a * c
    root = np.sqrt(np.maximum(disc, 0.0))
    # The stable form: never subtract two nearly equal numbers.
    q = -(half_b + np.copysign(root, half_b))
    with np.errstate(divide="ignore", invalid="ignore"):
        r1, r2 = q / a, c / q
    miss = disc < 0.0
    out = []
    for t in (np.minimum(r1, r2), np.maximum(r1, r2)):
        t = np.where(miss | ~np.isfinite(t), np.inf, t)
        out.append((t, o + np.where(np.isfinite(t), t, 0.0)[:, None] * d))
    return out


def _plane(o: FloatArray, d: FloatArray) -> Candidates:
    """The square y = 0, |x|, |z| <= 1; its normal is +y on both sides (the
    mesh's front is its +y side)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -o[:, 1] / d[:, 1]
    t = np.where(np.isfinite(t), t, np.inf)
    p = o + np.where(np.isfinite(t), t, 0.0)[:, None] * d
    inside = (np.abs(p[:, 0]) <= 1.0) & (np.abs(p[:, 2]) <= 1.0)
    up = np.broadcast_to(np.array([0.0, 1.0, 0.0]), o.shape)
    return [(np.where(inside, t, np.inf), up)]


def _cube(o: FloatArray, d: FloatArray) -> Candidates:
    """Slab test on [-1, 1]^3: the entry point (outside face) and the exit
    point (inside of the far face, seen when the near plane cuts the cube)."""
    parallel = d == 0.0
    inside_slab = np.abs(o) <= 1.0
    safe_d = np.where(parallel, 1.0, d)
    t0 = (-1.0 - o) / safe_d
    t1 = (1.0 - o) / safe_d
    # A ray parallel to a slab is in it for all t or for none.
    lo = np.where(parallel, np.where(inside_slab, -np.inf, np.inf), np.minimum(t0, t1))
    hi = np.where(parallel, np.where(inside_slab, np.inf, -np.inf), np.maximum(t0, t1))
    t_in, t_out = lo.max(axis=1), hi.min(axis=1)
    miss = t_in > t_out
    rows = np.arange(len(o))
    axis_in, axis_out = lo.argmax(axis=1), hi.argmin(axis=1)
    n_in = np.zeros_like(o)
    n_in[rows, axis_in] = -np.sign(d[rows, axis_in])  # entering against the ray
    n_out = np.zeros_like(o)
    n_out[rows, axis_out] = np.sign(d[rows, axis_out])  # leaving along it
    return [
        (np.where(miss | ~np.isfinite(t_in), np.inf, t_in), n_in),
        (np.where(miss | ~np.isfinite(t_out), np.inf, t_out), n_out),
    ]


_SHAPES: dict[str, Callable[[FloatArray, FloatArray], Candidates]] = {
    "sphere": _sphere,
    "plane": _plane,
    "cube": _cube,
}


# ---------------------------------------------------------------- vector helpers


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    out: FloatArray = np.einsum("...i,...i->...", a, b)
    return out


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    # Written out: np.cross on millions of rows is several times slower.
    return np.stack(
        [
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ],
        axis=-1,
    )
