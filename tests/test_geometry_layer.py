"""The one CPU geometry layer: the probe's one-pixel cast is the image cast's
pair test, so both pick the same triangle at every pixel."""

from __future__ import annotations

import numpy as np

from app.reference.raycast import cast_pixel, cast_triangles
from app.reference.world_meshes import world_meshes
from tests import scenes

W, H = 16, 12


def test_one_pixel_cast_picks_the_image_casts_triangle_everywhere() -> None:
    for scene in (scenes.point_on_sphere_and_floor(), scenes.abs_sided_cube()):
        world = world_meshes(scene.objects)
        image = cast_triangles(world.corners, scene.camera, W, H)
        hits = 0
        for y in range(H):
            for x in range(W):
                hit = cast_pixel(world.corners, scene.camera, W, H, x, y)
                if hit is None:
                    assert image.triangle[y, x] == -1, (x, y)
                    continue
                hits += 1
                assert hit.triangle == image.triangle[y, x], (x, y)
                assert hit.front_facing == image.front_facing[y, x], (x, y)
                np.testing.assert_allclose(hit.bary, image.bary[y, x], atol=1e-12)
        assert 0 < hits < W * H  # both the surface and the background are tested


def test_cached_world_meshes_are_read_only() -> None:
    world = world_meshes(scenes.point_on_sphere_and_floor().objects)
    assert not world.positions.flags.writeable and not world.triangles.flags.writeable
