"""A tour of Lighting Lab's Python API (docs/lightlab.md); the test suite runs it.

    python docs/examples/api_tour.py [OUTPUT_FOLDER]

Writes into OUTPUT_FOLDER (default build/api-tour): a render of a preset with
one value changed, a scene built in code around a mesh made with trimesh, a
shininess sweep and a short clip of an orbiting light.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import trimesh

import lightlab


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)

    # 1. A preset, changed through the same key paths as `lightlab render --set`.
    teapot = lightlab.load("teapot-brass").set("material.shininess", 120)
    pixels = teapot.render(320, 240)
    print(f"teapot: {pixels.shape}, mean level {pixels.mean():.1f}")
    teapot.save(out / "teapot.png", 320, 240)

    # 2. A scene built in code: a mesh file (made here with trimesh) on a floor.
    mesh_file = out / "capsule.stl"
    trimesh.creation.capsule(height=1.0, radius=0.5).export(mesh_file)
    part = lightlab.mesh_object(mesh_file, material=lightlab.Material(kd=(0.2, 0.45, 0.8),
                                                       ks=(0.6, 0.6, 0.6), shininess=60.0),
                           transform=lightlab.Transform(rotation=(90.0, 0.0, 50.0)))
    floor = lightlab.SceneObject(mesh="plane", transform=lightlab.Transform(position=(0.0, -1.0, 0.0),
                                                                  scale=(3.0, 1.0, 3.0)))
    lamp = lightlab.Light(type=lightlab.LightType.POINT, position=(1.5, 2.0, 2.0))
    scene = lightlab.build(part, floor, lights=[lamp], title="A capsule from a file",
                      shading=lightlab.Shading(frequency=lightlab.Frequency.PHONG))
    scene.save(out / "capsule.png", 320, 240)
    ref = scene.reference(96, 72)
    inside = ref.interior(margin=1)  # away from silhouettes, where pixels straddle edges
    error = np.abs(scene.render(96, 72, dtype="f32") - ref.color)[inside].max()
    print(f"capsule: largest difference from the float64 reference {error:.1e}")

    # 3. A sweep: one row of seven tiles, each labelled with its exponent.
    sheet = teapot.sweep("material.shininess=1:1000:7:log", size=(128, 96))
    sheet.save(out / "shininess.png")
    print(f"sweep: {len(sheet.scenes)} tiles, sheet {sheet.sheet.shape}")

    # 4. A clip: the light circles the teapot once.
    clip = teapot.animate(out / "orbit.gif", seconds=1.0, fps=8, orbit_light=0,
                          size=(160, 120), samples=0)
    print(f"clip: {clip}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("build/api-tour"))
