"""GLU's sphere: the mesh gluSphere (and the original GLUT's glutSolidSphere) draws.

A copy of the GLU_FILL / GLU_SMOOTH / GLU_OUTSIDE / no-texture path of
gluSphere in Mesa's libGLU (src/libutil/quad.c), so that a lab scene can hold
the very triangles the course's light.c draws:

- the counts: ``slices`` and ``stacks`` of CACHE_SIZE (240) or more become 239;
  fewer than 2 slices or 1 stack is GLU_INVALID_VALUE (nothing drawn);
- the axis is z: the fan round (0, 0, r) first, slices walked from the last
  to the first, then the fan round (0, 0, -r), then one GL_QUAD_STRIP per
  stack in between, each vertex given its smooth normal just before it;
- every number is a C ``float`` computed as quad.c computes it: the angle
  ``2 * PI * i / slices`` in double, stored as float, its sine taken in double
  and stored as float, and every product of two caches a float product.

How OpenGL turns those primitives into triangles (Mesa's draw module, with
the last vertex provoking): fan triangle k is (pole, f[k+1], f[k+2]); quad k
of a strip s0 s1 s2 ... is the two triangles (s[2k+2], s[2k], s[2k+3]) and
(s[2k], s[2k+1], s[2k+3]). Both keep the provoking vertex last, which is what
GL_FLAT colours the triangle with. tests/test_meshes.py holds all of this
against what Mesa's GLU emits in GL_FEEDBACK mode.
"""

from __future__ import annotations

import numpy as np

# The counts the lab accepts (quad.c's cache size caps them) are app.model.limits'.
from app.model.limits import GLU_MAX_COUNT as MAX_COUNT
from app.model.limits import GLU_MIN_SLICES as MIN_SLICES
from app.model.limits import GLU_MIN_STACKS as MIN_STACKS

_PI = 3.14159265358979323846  # quad.c's PI, a double

_f32 = np.float32


def glu_counts(slices: int, stacks: int) -> tuple[int, int]:
    """The counts gluSphere really draws: each capped at CACHE_SIZE - 1."""
    return min(slices, MAX_COUNT), min(stacks, MAX_COUNT)



def _sin_cos(angles_f32: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """SIN(angle) and COS(angle) of a float angle: taken in double, stored as float."""
    wide = angles_f32.astype(np.float64)
    return np.sin(wide).astype(_f32), np.cos(wide).astype(_f32)


def glu_sphere_arrays(
    slices: int, stacks: int, radius: float = 1.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(positions (V, 3) float32, normals (V, 3) float32, triangles (T, 3) int64).

    Vertex layout: 0 is the +z pole, 1 the -z pole, then rings j = 1 ...
    stacks - 1 (from +z towards -z) of slices + 1 vertices each, slice i at
    index 2 + (j - 1) * (slices + 1) + i (slice ``slices`` is GLU's repeated
    seam: the same position and normal as slice 0)."""
    slices, stacks = glu_counts(slices, stacks)
    if slices < MIN_SLICES or stacks < MIN_STACKS:
        raise ValueError(f"gluSphere needs slices >= {MIN_SLICES} and stacks >= {MIN_STACKS}")
    # The slice caches: angle = 2 * PI * i / slices in double, stored in a GLfloat.
    angle_a = np.array([2.0 * _PI * i / slices for i in range(slices)], dtype=_f32)
    sin_a, cos_a = _sin_cos(angle_a)
    sin_a, cos_a = np.append(sin_a, sin_a[0]), np.append(cos_a, cos_a[0])  # the seam
    # The stack caches: Cache2b (normals) and Cache1b = radius * SIN (positions).
    angle_b = np.array([_PI * j / stacks for j in range(stacks + 1)], dtype=_f32)
    sin_2b, cos_2b = _sin_cos(angle_b)
    wide_b = angle_b.astype(np.float64)
    sin_1b = (radius * np.sin(wide_b)).astype(_f32)
    cos_1b = (radius * np.cos(wide_b)).astype(_f32)
    sin_1b[0] = sin_1b[stacks] = 0.0  # "Make sure it comes to a point"

    rings = np.arange(1, stacks)[:, None]
    ring_positions = np.stack(np.broadcast_arrays(
        sin_1b[rings] * sin_a, sin_1b[rings] * cos_a, cos_1b[rings]), axis=-1)
    ring_normals = np.stack(np.broadcast_arrays(
        sin_a * sin_2b[rings], cos_a * sin_2b[rings], cos_2b[rings]), axis=-1)
    # The poles' normals are set before their fan's glBegin. The -z one reads
    # sinCache2a[stacks], which quad.c fills only for stacks <= slices (a
    # slice cache indexed by a stack count). Past that its x and y are
    # uninitialised memory times sin(pi) (Mesa gave 1e-9 in one run and 7e20
    # in another): undefined, so a GLU sphere with more stacks than slices
    # lights its -z pole vertex as GLU cannot promise to; the lab takes 0.
    bottom_sin = sin_a[stacks] if stacks <= slices else _f32(0.0)
    bottom_cos = cos_a[stacks] if stacks <= slices else _f32(0.0)
    positions = np.concatenate([
        np.array([[0.0, 0.0, radius], [0.0, 0.0, -radius]], dtype=_f32),
        ring_positions.reshape(-1, 3),
    ])
    normals = np.concatenate([
        np.array([[sin_a[0] * sin_2b[0], cos_a[0] * sin_2b[0], cos_2b[0]],
                  [bottom_sin * sin_2b[stacks], bottom_cos * sin_2b[stacks], cos_2b[stacks]]],
                 dtype=_f32),
        ring_normals.reshape(-1, 3),
    ])

    width = slices + 1

    def ring(j: int) -> np.ndarray:
        return 2 + (j - 1) * width + np.arange(width)

    triangles: list[np.ndarray] = []
    # The +z fan: the pole, then ring 1 from slice `slices` down to 0.
    fan = ring(1)[::-1]
    triangles.append(np.stack([np.zeros(slices, dtype=np.int64), fan[:-1], fan[1:]], axis=1))
    # The -z fan: the pole, then ring stacks - 1 from slice 0 up.
    fan = ring(stacks - 1)
    triangles.append(np.stack([np.ones(slices, dtype=np.int64), fan[:-1], fan[1:]], axis=1))
    # The strips: zHigh = ring j + 1 and zLow = ring j interleaved, slice by slice.
    for j in range(1, stacks - 1):
        strip = np.empty(2 * width, dtype=np.int64)
        strip[0::2], strip[1::2] = ring(j + 1), ring(j)
        k = np.arange(slices) * 2
        triangles.append(np.stack([strip[k + 2], strip[k], strip[k + 3]], axis=1))
        triangles.append(np.stack([strip[k], strip[k + 1], strip[k + 3]], axis=1))
    # Drawing order, primitive by primitive, as GLU emits them (the order
    # decides nothing on screen with a depth test, but keeps the copy literal).
    return positions, normals, _interleave_strip_quads(triangles, slices)


def _interleave_strip_quads(parts: list[np.ndarray], slices: int) -> np.ndarray:
    """Fans as they are; each strip's two triangles per quad put side by side."""
    out = [parts[0], parts[1]]
    for first, second in zip(parts[2::2], parts[3::2], strict=True):
        pair = np.stack([first, second], axis=1)  # (slices, 2, 3)
        out.append(pair.reshape(2 * slices, 3))
    return np.concatenate(out).astype(np.int64)


def triangle_count(slices: int, stacks: int) -> int:
    slices, stacks = glu_counts(slices, stacks)
    return 2 * slices + 2 * slices * (stacks - 2)

