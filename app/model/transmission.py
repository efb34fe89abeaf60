"""The order objects are drawn in, which transmission makes visible.

Opaque objects come first, in scene order. Each transmissive object is then
drawn over what is already there, from the farthest to the nearest (by the
distance from the eye to the object's position; ties by scene order): only
its nearest surface counts, and it shows as (1 - t) I + t behind, per channel.
The renderer and the reference both follow this order, so they agree pixel
for pixel; objects that interpenetrate are composited by this order, not
sorted per pixel.
"""

from __future__ import annotations

import math

from app.model.scene import Material, Scene


def is_transmissive(material: Material) -> bool:
    return any(t > 0.0 for t in material.transmission)


def drawing_order(scene: Scene) -> list[int]:
    opaque = [i for i, o in enumerate(scene.objects) if not is_transmissive(o.material)]
    eye = scene.camera.eye

    def farthest_first(i: int) -> tuple[float, int]:
        return (-math.dist(eye, scene.objects[i].transform.position), i)

    clear = sorted((i for i, o in enumerate(scene.objects) if is_transmissive(o.material)),
                   key=farthest_first)
    return opaque + clear
