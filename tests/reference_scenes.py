"""The scenes and vectors tests/test_reference.py and tests/test_reference_images.py
work by hand: a sphere lit head-on from the viewer, with no clamping anywhere."""

from __future__ import annotations

import math

import numpy as np

from app.model.scene import Camera, Light, Material, Scene, SceneObject, Shading, Transform

S60, C60 = math.sin(math.radians(60)), 0.5
Z = np.array([0.0, 0.0, 1.0])


def at(deg: float) -> np.ndarray:
    """The unit vector in the xz plane `deg` degrees from +z."""
    return np.array([math.sin(math.radians(deg)), 0.0, math.cos(math.radians(deg))])


# Lit head-on with no clamping anywhere: 0.1·0.2 + 0.5·Ld + 0.3·Ls < 1.
MATTE_SHINY = Material(ka=(0.1, 0.1, 0.1), kd=(0.5, 0.5, 0.5), ks=(0.3, 0.3, 0.3), shininess=20.0)
HEAD_ON = Light(diffuse=(0.8, 0.6, 0.4), specular=(0.5, 0.5, 0.5))  # from the viewer, +z
HEAD_ON_EXPECTED = 0.1 * 0.2 + 0.5 * np.array([0.8, 0.6, 0.4]) + 0.3 * 0.5


def scene(
    *objects: SceneObject,
    lights: tuple[Light, ...] = (HEAD_ON,),
    camera: Camera | None = None,
    **shading: object,
) -> Scene:
    return Scene(
        background=(0.1, 0.2, 0.3),
        camera=camera or Camera(),
        shading=Shading(**shading),  # type: ignore[arg-type]
        lights=lights,
        objects=objects or (SceneObject(material=MATTE_SHINY),),
    )


def sphere(resolution: int = 64, material: Material = MATTE_SHINY, **t: object) -> SceneObject:
    return SceneObject("sphere", resolution, Transform(**t), material)  # type: ignore[arg-type]
