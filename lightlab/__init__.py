"""Lighting Lab from Python: `import lightlab` (docs/api.md).

    import lightlab
    teapot = lightlab.load("teapot-brass").set("material.shininess", 200)
    teapot.save("teapot.png")

The public API under the distribution's own name, so that a script never
depends on the lab's internal package: everything here is app.api's, the one
home of the API (`from app import api` keeps working).
"""

from __future__ import annotations

from app.api import (
    Camera,
    Frequency,
    Lecture,
    Light,
    LightType,
    Material,
    PresetError,
    Projection,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Sweep,
    Transform,
    build,
    lecture,
    load,
    mesh_object,
    use_renderer,
)
from app.version import version as _version

__all__ = [  # app.api's, every name (tests/test_api.py holds the two lists equal)
    "Camera", "Frequency", "Lecture", "Light", "LightType", "Material", "PresetError",
    "Projection", "Scene", "SceneObject", "Shading", "Sides", "SpecularModel", "Sweep",
    "Transform", "__version__", "build", "lecture", "load", "mesh_object", "use_renderer",
]
__version__ = _version()
