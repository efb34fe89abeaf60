"""The stability catalogue's single cases: one stiff or extreme scene each,
with its tolerance and the reason for it."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from app.geometry.meshes import MeshData, build_mesh, repair
from app.measure.catalogue_base import (
    FLOOR,
    OVERHEAD,
    PHONG,
    SHINY,
    Case,
    case,
    pow_error,
    sphere,
)
from app.model.scene import (
    MAX_LIGHTS,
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
    Transform,
)


def _light_on_vertex() -> Scene:
    """kc = 0 and the bulb exactly on a vertex, lit per vertex: d = 0 there, and
    1/0 = inf times the zero blue of kd is NaN unless attenuation is guarded."""
    return Scene(
        camera=OVERHEAD,
        shading=Shading(frequency=Frequency.GOURAUD),
        lights=(Light(type=LightType.POINT, position=(0.0, 0.0, 0.0),
                      attenuation=(0.0, 0.0, 1.0)),),
        objects=(dataclasses.replace(FLOOR, material=Material(kd=(1.0, 0.5, 0.0))),),
    )


def _light_inside() -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 0.5, 3.5)),
        shading=PHONG,
        lights=(Light(type=LightType.POINT, position=(0.1, 0.0, 0.0),
                      attenuation=(0.0, 0.0, 1.0)),),
        objects=(sphere(),),
    )


def _point_over_floor(attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0),
                      intensity: float = 1.0) -> Scene:
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=(Light(type=LightType.POINT, position=(0.3, 1.0, 0.2), attenuation=attenuation,
                      intensity=intensity),),
        objects=(dataclasses.replace(FLOOR, material=SHINY),),
    )


def broken_normals() -> MeshData:
    """A sphere whose normals are zero, NaN or five times too long in places."""
    good = build_mesh("sphere", 32)
    normals = np.array(good.normals)
    normals[::5] *= 5.0
    normals[::7] = 0.0
    normals[3::11] = np.nan
    return MeshData(good.positions, normals, good.triangles)


def with_degenerate_triangles() -> MeshData:
    """A sphere with zero-area triangles added: repeated and collinear corners."""
    good = build_mesh("sphere", 32)
    t = good.triangles
    mids = (good.positions[t[:40, 0]] + good.positions[t[:40, 1]]) / 2.0
    base = len(good.positions)
    repeated = np.stack([t[:40, 0], t[:40, 0], t[:40, 1]], axis=1)
    collinear = np.stack([t[:40, 0], base + np.arange(40), t[:40, 1]], axis=1)
    positions = np.concatenate([good.positions, mids])
    normals = np.concatenate([good.normals, mids / np.linalg.norm(mids, axis=1, keepdims=True)])
    return MeshData(positions, normals, np.concatenate([t, repeated, collinear]))


def _spot(cutoff: float, exponent: float) -> Scene:
    """A spot straight above the floor's centre, pointing down; the image has
    an odd size so that its middle pixel's ray runs exactly along the axis."""
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=(Light(type=LightType.SPOT, position=(0.0, 1.5, 0.0), direction=(0.0, -1.0, 0.0),
                      spot_cutoff=cutoff, spot_exponent=exponent),),
        objects=(FLOOR,),
    )


def _mirror_viewer() -> Scene:
    """A tilted plane, the sun and the (infinite) viewer both along its normal:
    R = V exactly in real numbers, R·V = 1 ± a few u in float32, and at
    n = 1e5 a cosine rounded above 1 would be raised to 1.01."""
    tilt = 30.0
    normal = (0.0, math.cos(math.radians(tilt)), math.sin(math.radians(tilt)))
    return Scene(
        camera=Camera(eye=(3 * normal[0], 3 * normal[1], 3 * normal[2]), up=(0.0, 0.0, -1.0),
                      fov_y=30.0),
        shading=dataclasses.replace(PHONG, specular=SpecularModel.PHONG),
        lights=(Light(direction=(-normal[0], -normal[1], -normal[2])),),
        objects=(SceneObject(mesh="plane", resolution=4, transform=Transform(rotation=(tilt, 0, 0)),
                             material=Material(kd=(0.3, 0.3, 0.3), ks=(0.5, 0.5, 0.5),
                                               shininess=1e5)),),
    )


def _eight_lights(intensity: float) -> Scene:
    ring = [(1.2 * math.cos(k * math.pi / 4), 1.0, 1.2 * math.sin(k * math.pi / 4))
            for k in range(MAX_LIGHTS)]
    return Scene(
        camera=OVERHEAD,
        shading=PHONG,
        lights=tuple(Light(type=LightType.POINT, position=p, intensity=intensity,
                           color=(1.0, 0.9, 0.8)) for p in ring),
        objects=(dataclasses.replace(FLOOR, material=SHINY),),
    )


def _scaled(scale: tuple[float, float, float], rotation: tuple[float, float, float]) -> Scene:
    """A sphere squashed 1000:1 into a lens (the normal matrix stretches its
    normals 1000:1 back), turned so that its lit face is seen."""
    return Scene(
        camera=Camera(eye=(0.5, 2.0, 3.0)),
        shading=PHONG,
        lights=(Light(direction=(-0.3, -1.0, -0.4), intensity=0.5),
                Light(type=LightType.POINT, position=(1.0, 1.0, 1.5), color=(0.4, 0.5, 0.9),
                      intensity=0.5)),
        objects=(sphere(resolution=64, transform=Transform(scale=scale, rotation=rotation)),),
    )


def _deep_depth() -> Scene:
    """near 1e-4, far 1e6: the 24-bit depth resolves Δz = z²/(near·2^24) ~
    1e-2 at z = 4 (docs); the sphere floats 0.4 above the floor, far more."""
    return Scene(
        camera=Camera(eye=(0.3, 1.2, 4.0), target=(0.0, -0.2, 0.0), near=1e-4, far=1e6),
        shading=PHONG,
        lights=(Light(direction=(-0.3, -1.0, -0.5)),),
        objects=(sphere(resolution=48),
                 dataclasses.replace(FLOOR, transform=Transform(position=(0.0, -1.4, 0.0),
                                                                scale=(3.0, 1.0, 3.0)))),
    )


def _camera_on_sphere() -> Scene:
    """The eye exactly on the unit sphere, looking in: the near plane cuts the
    front away and the inside of the far side shows (lit from both sides)."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 1.0), target=(0.0, 0.0, 0.0), fov_y=60.0),
        shading=dataclasses.replace(PHONG, sides=Sides.TWO),
        lights=(Light(type=LightType.POINT, position=(0.2, 0.3, 0.0)),),
        objects=(sphere(),),
    )


def _camera_on_floor() -> Scene:
    """The eye exactly in the floor's plane: the floor is seen edge-on (no
    pixels in either code) and the sphere above it is drawn as usual."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.5), target=(0.0, 0.8, 0.0)),
        shading=PHONG,
        lights=(Light(direction=(-0.3, -1.0, -0.5)),),
        objects=(sphere(transform=Transform(position=(0.0, 1.2, 0.0))),
                 dataclasses.replace(FLOOR, transform=Transform(scale=(3.0, 1.0, 3.0)))),
    )


def single_cases() -> tuple[Case, ...]:
    base = "2e-4 (ordinary float32 depth)"
    warn = 1e3
    return (
        case("light on a vertex (d = 0, kc = 0)", _light_on_vertex(),
              "the guarded 1/d²: 2e-4"),
        case("light inside the sphere", _light_inside(), "N·L < 0 everywhere: ambient only"),
        case("attenuation inverse-square", _point_over_floor(attenuation=(0.0, 0.0, 1.0)), base),
        case("attenuation huge (1e6)", _point_over_floor(attenuation=(1e6, 1e6, 1e6)),
              "a light of 1e-7: 2e-4 (absolute)"),
        case("intensity 1e6 x attenuation 1e6",
              _point_over_floor(attenuation=(0.0, 0.0, 1e6), intensity=1e6),
              "1e6 / (1e6 d²): relative error of a few u; 2e-4"),
        case("intensity 1e-8", _point_over_floor(intensity=1e-8), "ambient only: 2e-4"),
        case("intensity 1e6", _point_over_floor(intensity=1e6),
              "N·L > 0.3 everywhere: saturated, 2e-4"),
        case("intensity 1e6 unclamped", _point_over_floor(intensity=1e6),
              "relative to max(1, I): a few u each factor; 2e-4", clamp=False),
        case("normals zero/NaN/non-unit, raw", Scene(shading=PHONG, objects=(sphere(),)),
              "safe_normalize on both sides: 2e-4", mesh=broken_normals()),
        case("normals zero/NaN/non-unit, repaired", Scene(shading=PHONG, objects=(sphere(),)),
              "a clean mesh after repair: 2e-4", mesh=_repaired(broken_normals())),
        case("degenerate triangles (flat)",
              Scene(shading=Shading(frequency=Frequency.FLAT), objects=(sphere(),)),
              "zero-area triangles cover no pixel: 2e-4", mesh=with_degenerate_triangles()),
        case("non-uniform scale 1000:1", _scaled((1.5, 1.5e-3, 1.5), (20.0, 30.0, 0.0)),
              "M⁻ᵀ formed in float64, rounded once: 2e-4"),
        case("non-uniform scale 1:1000", _scaled((1.2, 1.2, 1.2e-3), (-30.0, 15.0, 0.0)),
              "M⁻ᵀ formed in float64, rounded once: 2e-4"),
        case("near 1e-4, far 1e6", _deep_depth(), "Δz ~ 1e-2 << 0.4 gap: 2e-4"),
        case("camera on the sphere", _camera_on_sphere(), base),
        case("camera in the floor's plane", _camera_on_floor(), base),
        case("spot cutoff 0", _spot(0.0, 0.0), "a cone of no width lights nothing: 2e-4",
              size=(95, 95)),
        case("spot cutoff 0.01 deg", _spot(0.01, 0.0),
              "float32 cos(0.01 deg) = 1: lights nothing in both codes; 2e-4", size=(95, 95)),
        case("spot cutoff 1 deg", _spot(1.0, 0.0),
              "a 3-pixel disc, edge off the pixel centres; 2e-4", size=(95, 95)),
        case("spot cutoff 90", _spot(90.0, 2.0), "2e-4 + pow_error(p)", pow_error(2.0)),
        case("Warn exponent 1e3", _spot(90.0, warn), "2e-4 + pow_error(p)", pow_error(warn)),
        case("viewer in the mirror direction", _mirror_viewer(),
              "R·V = 1: x^n at x = 1 is exact once x <= 1; 2e-4 + ks·pow_error(n) for the rest",
              0.5 * pow_error(1e5)),
        case("every light off",
              dataclasses.replace(_point_over_floor(), lights=(
                  Light(enabled=False), Light(type=LightType.POINT, enabled=False))),
              "ambient only: 2e-4"),
        case("8 lights at full intensity", _eight_lights(1e6), "clamped: 2e-4"),
        case("8 lights unclamped", _eight_lights(1e6), "relative to max(1, I): 2e-4",
              clamp=False),
        case("kd + ks > 1", Scene(
            camera=Camera(eye=(0.0, 0.5, 3.5)), shading=PHONG,
            lights=(Light(direction=(-0.3, -0.5, -1.0)),),
            objects=(sphere(Material(ka=(1, 1, 1), kd=(1, 1, 1), ks=(1, 1, 1),
                                      shininess=20.0)),)), "clamped: 2e-4"),
    )


def _repaired(mesh: MeshData) -> MeshData:
    return repair(mesh, "catalogue sphere")[0]
