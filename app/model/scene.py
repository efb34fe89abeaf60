"""The scene: lights, objects with their materials, camera and shading options.

Plain typed data, validated once at the edge (app.scenefiles.presets); nothing downstream
re-checks it. Every default is OpenGL's own (OpenGL 2.1 spec §2.14.1 and the
glLight / glLightModel / glMaterial pages), so a preset that lists only what it
changes means the same thing as the course's fixed-function code.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from app.arrays import Vec3 as Vec3  # re-exported: the scene modules annotate with it

MAX_LIGHTS = 8


class LightType(StrEnum):
    AMBIENT = "ambient"  # adds to the global ambient intensity Ia
    DIRECTIONAL = "directional"  # the sun: parallel rays, L = -direction
    POINT = "point"  # a bulb: radiates equally in all directions, attenuated
    SPOT = "spot"  # Warn's model: I_point * cos^p(gamma), optional cutoff


class Frequency(StrEnum):
    FLAT = "flat"  # lit once per face, at its last vertex (see FlatNormal)
    GOURAUD = "gouraud"  # lit per vertex, colours interpolated (GL_SMOOTH)
    PHONG = "phong"  # normals interpolated, lit per pixel


class FlatNormal(StrEnum):
    """The normal flat shading lights a triangle with (at its last vertex)."""

    FACE = "face"  # the textbook's: the triangle's own (geometric) normal
    VERTEX = "vertex"  # glShadeModel(GL_FLAT): the provoking vertex's own normal


class SpecularModel(StrEnum):
    PHONG = "phong"  # (R.V)^n, the course notes' form
    BLINN = "blinn"  # (N.H)^n, what fixed-function OpenGL computes


class Sides(StrEnum):
    ONE = "one"  # max(N.L, 0): back faces get ambient and emission only
    TWO = "two"  # GL_LIGHT_MODEL_TWO_SIDE: back faces lit with the flipped normal
    ABS = "abs"  # the course notes' abs(N.L): each light sees the side turned to it


class Projection(StrEnum):
    PERSPECTIVE = "perspective"
    ORTHOGRAPHIC = "orthographic"


class OrthoFit(StrEnum):
    """Which side of the view `ortho_height` spans (orthographic cameras)."""

    HEIGHT = "height"  # always the height; the width follows the aspect
    SMALLER = "smaller"  # the smaller side: light.c's reshape (glOrtho(-1.5, 1.5, ...) if w <= h)


@dataclass(frozen=True)
class Light:
    type: LightType = LightType.DIRECTIONAL
    enabled: bool = True
    color: Vec3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    # Directional: the direction the light travels (GL_POSITION = -direction, w = 0).
    # Spot: the axis of the cone (GL_SPOT_DIRECTION).
    direction: Vec3 = (0.0, 0.0, -1.0)
    # Point and spot: where the light is, in world space (GL_POSITION, w = 1).
    position: Vec3 = (0.0, 0.0, 1.0)
    # OpenGL's separate colours. GL_AMBIENT defaults to black; diffuse and
    # specular default to `color`. All three are scaled by `intensity`.
    ambient: Vec3 = (0.0, 0.0, 0.0)
    diffuse: Vec3 | None = None
    specular: Vec3 | None = None
    # 1 / (kc + kl d + kq d^2); point and spot only. Default: no attenuation.
    attenuation: Vec3 = (1.0, 0.0, 0.0)
    spot_exponent: float = 0.0  # Warn's p (GL_SPOT_EXPONENT)
    spot_cutoff: float = 90.0  # degrees in [0, 90]; 0 outside the cone

    def diffuse_rgb(self) -> Vec3:
        return _scale(self.color if self.diffuse is None else self.diffuse, self.intensity)

    def specular_rgb(self) -> Vec3:
        return _scale(self.color if self.specular is None else self.specular, self.intensity)

    def ambient_rgb(self) -> Vec3:
        """GL_AMBIENT of a directional/point/spot light; an ambient light's Ia."""
        if self.type is LightType.AMBIENT:
            return _scale(self.color, self.intensity)
        return _scale(self.ambient, self.intensity)

    @property
    def attenuated(self) -> bool:
        positional = self.type in (LightType.POINT, LightType.SPOT)
        return positional and self.attenuation != (1.0, 0.0, 0.0)


@dataclass(frozen=True)
class Material:
    # OpenGL's material defaults.
    ka: Vec3 = (0.2, 0.2, 0.2)
    kd: Vec3 = (0.8, 0.8, 0.8)
    ks: Vec3 = (0.0, 0.0, 0.0)
    shininess: float = 0.0  # the specular exponent n; the lab accepts 0 ... 1e5
    emission: Vec3 = (0.0, 0.0, 0.0)
    # The share of the light from behind that passes through, per channel: the
    # object is drawn over what lies behind it as (1 - t) I + t behind. Not an
    # OpenGL material parameter; 0 (opaque) is OpenGL's behaviour.
    transmission: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Transform:
    position: Vec3 = (0.0, 0.0, 0.0)
    rotation: Vec3 = (0.0, 0.0, 0.0)  # degrees about x, then y, then z
    scale: Vec3 = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class SceneObject:
    # One of app.geometry.meshes.MESH_KINDS, or "file" (app.geometry.mesh_files).
    mesh: str = "sphere"
    resolution: int = 0  # 0: the mesh's default resolution
    transform: Transform = field(default_factory=Transform)
    material: Material = field(default_factory=Material)
    # A sphere that gives both is GLU's: gluSphere(q, 1.0, slices, stacks), the
    # mesh glutSolidSphere draws (z through the poles; app.geometry.glu_sphere). 0: not.
    slices: int = 0
    stacks: int = 0
    # A mesh from a file (mesh = "file"): its path (a preset's own relative
    # paths are resolved against the preset's folder when it is read), the
    # sha256 of the content it was made with ("" until a picture is saved),
    # the crease angle in degrees past which computed smooth normals split
    # (a file's own normals are used as they are), and whether to keep the
    # file's own size rather than fitting it into the unit sphere.
    path: str = ""
    hash: str = ""
    crease_angle: float = 30.0
    keep_size: bool = False
    # Text the view and the slides print under the object ("n = 5"): what a
    # side-by-side preset compares, named where the class sees it. "": none.
    label: str = ""


@dataclass(frozen=True)
class Camera:
    eye: Vec3 = (0.0, 0.0, 3.5)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = 45.0  # degrees, perspective
    ortho_height: float = 2.5  # world units across the view's height, orthographic
    near: float = 0.1
    far: float = 100.0
    projection: Projection = Projection.PERSPECTIVE
    # Which side `ortho_height` spans: the height, or the smaller side (light.c).
    ortho_fit: OrthoFit = OrthoFit.HEIGHT  # or across its smaller side


@dataclass(frozen=True)
class Terms:
    """Switches so a lesson can show each term alone."""

    ambient: bool = True
    diffuse: bool = True
    specular: bool = True
    emission: bool = True


@dataclass(frozen=True)
class Shading:
    frequency: Frequency = Frequency.GOURAUD  # GL_SMOOTH
    specular: SpecularModel = SpecularModel.BLINN  # OpenGL's half vector
    sides: Sides = Sides.ONE  # GL_LIGHT_MODEL_TWO_SIDE false
    local_viewer: bool = False  # GL_LIGHT_MODEL_LOCAL_VIEWER false
    global_ambient: Vec3 = (0.2, 0.2, 0.2)  # GL_LIGHT_MODEL_AMBIENT
    terms: Terms = field(default_factory=Terms)
    flat_normal: FlatNormal = FlatNormal.FACE  # what `flat` lights with


def _default_lights() -> tuple[Light, ...]:
    # GL_LIGHT0's defaults: white, directional from +z in eye space, which for
    # the default camera looking down -z is the world's +z too.
    return (Light(),)


def _default_objects() -> tuple[SceneObject, ...]:
    return (SceneObject(),)


@dataclass(frozen=True)
class Scene:
    title: str = "Untitled"
    description: str = ""
    background: Vec3 = (0.0, 0.0, 0.0)
    camera: Camera = field(default_factory=Camera)
    shading: Shading = field(default_factory=Shading)
    lights: tuple[Light, ...] = field(default_factory=_default_lights)
    objects: tuple[SceneObject, ...] = field(default_factory=_default_objects)

    def active_lights(self) -> tuple[Light, ...]:
        return tuple(light for light in self.lights if light.enabled)

    def ambient_intensity(self) -> Vec3:
        """Ia: the global ambient plus every enabled ambient light."""
        total = list(self.shading.global_ambient)
        for light in self.active_lights():
            if light.type is LightType.AMBIENT:
                total = [t + c for t, c in zip(total, light.ambient_rgb(), strict=True)]
        return (total[0], total[1], total[2])


def _scale(v: Vec3, s: float) -> Vec3:
    return (v[0] * s, v[1] * s, v[2] * s)
