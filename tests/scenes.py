"""Small scenes the tests share: each exercises a different part of the equation."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from app.model.scene import (
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Terms,
    Transform,
)

if TYPE_CHECKING:
    import trimesh

SHINY = Material(ka=(0.2, 0.15, 0.1), kd=(0.7, 0.5, 0.3), ks=(0.8, 0.8, 0.8), shininess=40.0)
FLOOR = SceneObject(
    mesh="plane", resolution=24,
    transform=Transform(position=(0.0, -1.0, 0.0), scale=(3.0, 1.0, 3.0)),
    material=Material(kd=(0.6, 0.6, 0.6)),
)
CAMERA = Camera(eye=(0.3, 1.2, 4.0), target=(0.0, -0.2, 0.0))


def with_shading(scene: Scene, **changes: Any) -> Scene:
    """`scene` with its shading's fields changed."""
    return dataclasses.replace(scene, shading=dataclasses.replace(scene.shading, **changes))


def with_material(scene: Scene, index: int = 0, **changes: Any) -> Scene:
    """`scene` with object `index`'s material's fields changed."""
    objects = list(scene.objects)
    objects[index] = dataclasses.replace(
        objects[index], material=dataclasses.replace(objects[index].material, **changes))
    return dataclasses.replace(scene, objects=tuple(objects))


def with_light(scene: Scene, index: int = 0, **changes: Any) -> Scene:
    """`scene` with light `index`'s fields changed."""
    lights = list(scene.lights)
    lights[index] = dataclasses.replace(lights[index], **changes)
    return dataclasses.replace(scene, lights=tuple(lights))


def lumpy_torus() -> trimesh.Trimesh:
    """70,000 triangles: a torus whose tube swells and thins three times round
    (the mesh file of tests/test_mesh_files.py and tests/gui/content_driver.py)."""
    import trimesh

    torus = trimesh.creation.torus(major_radius=1.0, minor_radius=0.4,
                                   major_sections=250, minor_sections=140)
    v = np.array(torus.vertices)
    v[:, 2] *= 1.0 + 0.5 * np.sin(3.0 * np.arctan2(v[:, 1], v[:, 0]))
    return trimesh.Trimesh(v, torus.faces, process=False)


def point_on_sphere_and_floor() -> Scene:
    return Scene(
        camera=CAMERA,
        shading=Shading(specular=SpecularModel.PHONG, local_viewer=True),
        lights=(Light(type=LightType.POINT, position=(1.5, 2.0, 2.0),
                      attenuation=(1.0, 0.1, 0.05)),),
        objects=(SceneObject(resolution=32, material=SHINY), FLOOR),
    )


def spot_and_sun() -> Scene:
    return Scene(
        camera=CAMERA,
        shading=Shading(global_ambient=(0.1, 0.1, 0.1)),
        lights=(
            Light(type=LightType.SPOT, position=(0.0, 2.5, 0.5), direction=(0.0, -1.0, -0.1),
                  spot_exponent=8.0, spot_cutoff=40.0, color=(1.0, 0.9, 0.7),
                  attenuation=(1.0, 0.05, 0.0)),
            Light(type=LightType.DIRECTIONAL, direction=(1.0, -0.5, -1.0), intensity=0.5,
                  ambient=(0.1, 0.0, 0.2)),
        ),
        objects=(SceneObject(mesh="torus", resolution=32, material=SHINY), FLOOR),
    )


def coloured_lights_two_sided() -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 0.5, 3.5)),
        shading=Shading(sides=Sides.TWO, specular=SpecularModel.BLINN, local_viewer=True),
        lights=(
            Light(type=LightType.POINT, color=(1.0, 0.2, 0.1), position=(1.0, 1.0, 2.0)),
            Light(type=LightType.POINT, color=(0.1, 0.3, 1.0), position=(-1.0, -1.0, -2.0)),
            Light(type=LightType.AMBIENT, color=(0.05, 0.1, 0.05)),
        ),
        objects=(SceneObject(mesh="plane", resolution=16,
                             transform=Transform(rotation=(-100.0, 20.0, 0.0)),
                             material=Material(kd=(0.8, 0.8, 0.8), ks=(0.5, 0.5, 0.5),
                                               shininess=20.0, emission=(0.05, 0.0, 0.0))),),
    )


def abs_sided_cube() -> Scene:
    return Scene(
        camera=Camera(eye=(2.5, 2.0, 3.0)),
        shading=Shading(sides=Sides.ABS, specular=SpecularModel.PHONG),
        lights=(Light(type=LightType.DIRECTIONAL, direction=(-0.3, -1.0, -0.5)),
                Light(type=LightType.POINT, position=(0.5, -2.0, 1.5), color=(0.3, 0.6, 0.3))),
        objects=(SceneObject(mesh="cube", resolution=4,
                             transform=Transform(rotation=(10.0, 30.0, 0.0),
                                                 scale=(0.8, 0.5, 1.0)),
                             material=SHINY),),
    )


ALL = {
    "point-sphere-floor": point_on_sphere_and_floor,
    "spot-and-sun": spot_and_sun,
    "coloured-two-sided": coloured_lights_two_sided,
    "abs-cube": abs_sided_cube,
}

__all__ = ["ALL", "Frequency", "Terms", "with_shading"]
