"""The lab's GPU images against Mesa's fixed-function pipeline, pixel for pixel.

For every scene fixed function can express (Blinn specular, flat or Gouraud,
one- or two-sided, all terms on; docs/lighting-model.md, "OpenGL's fixed
function in these terms"), the lab's render and OpenGL's own glLight /
glMaterial render (tests/fixed_function.py) must agree to 1/255 per channel on
every interior pixel (tests/ff_compare.py): covered by the same object in both
images, and no pixel of its 3x3 neighbourhood showing the background or
another object in either; the terminator and the spot cone's edge lie inside.
Both sides get the same geometry: a GLU sphere is drawn by Mesa's own
gluSphere, every other mesh through vertex arrays. GL_SMOOTH and GL_FLAT (the
provoking vertex's own normal, and the textbook's face normal fed as
unwelded triangles) are both compared.

Each feature has a negative control near the tolerance (a shininess of 56
for 50, a cutoff of 33 degrees for 30, ...) that must miss by at least twice
the tolerance. The lab side draws with conftest's session renderer
(``renderer``); the fixed-function side runs in one child process for the
whole session. tests/test_fixed_function_random.py adds random scenes and
light.c itself.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np
import pytest

from app.geometry import meshes
from app.model.scene import (
    Camera,
    FlatNormal,
    Frequency,
    Light,
    LightType,
    Material,
    Projection,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Terms,
    Transform,
)
from app.model.transforms import model_matrix
from app.render.renderer import Renderer
from app.resources import presets_path
from app.scenefiles import presets
from tests.ff_compare import compare, describe_worst, id_scene, worst_interior
from tests.fixed_function import Job, MesaChange, check_supported, render_fixed_function_many
from tests.scenes import with_light, with_material, with_shading

WIDTH, HEIGHT = 160, 120
# In 8-bit steps: |lab - fixed function| <= 1/255 per channel. Measured: 1
# (rounding of float32 sums that land next to a step), 0 on most scenes.
TOLERANCE = 1
MIN_INTERIOR_FRACTION = 0.7  # of the pixels covered in both images
MIN_INTERIOR_PIXELS = 1500
MIN_INTERIOR_MEAN = 25 / 255  # the mean channel value over the interior
# The negative controls near the tolerance must miss by at least twice it,
# the far ones (a scene that does not exercise its feature) by far more.
NEAR_MISS = 2 * TOLERANCE
FAR_MISS = 20

COURSE_INIT = "course-init"


# ---------------------------------------------------------------- scenes


def course_init_equivalent() -> Scene:
    """What presets/course-init.toml holds, written out: the course's first
    fixed-function program."""
    return Scene(
        title="course-init (equivalent)",
        camera=Camera(projection=Projection.ORTHOGRAPHIC),
        lights=(Light(type=LightType.DIRECTIONAL, direction=(-1.0, -1.0, -1.0)),),
        objects=(
            SceneObject(
                mesh="sphere", resolution=20,
                material=Material(ks=(1.0, 1.0, 1.0), shininess=50.0),
            ),
        ),
    )


def point_over_plane() -> Scene:
    """An attenuated point light over a sphere on a plane (Gouraud)."""
    return Scene(
        title="point light with attenuation",
        camera=Camera(eye=(0.0, 1.3, 3.0), target=(0.0, -0.3, 0.0)),
        lights=(
            Light(type=LightType.POINT, position=(1.1, 1.7, 1.3),
                  attenuation=(0.6, 0.25, 0.08)),
        ),
        objects=(
            SceneObject(
                mesh="sphere", resolution=24,
                transform=Transform(position=(0.0, 0.0, 0.0), scale=(0.7, 0.7, 0.7)),
                material=Material(kd=(0.8, 0.5, 0.3), ks=(0.7, 0.7, 0.7), shininess=24.0),
            ),
            SceneObject(
                mesh="plane", resolution=24,
                transform=Transform(position=(0.0, -0.7, 0.0), scale=(2.2, 1.0, 2.2)),
                material=Material(kd=(0.4, 0.6, 0.8), ks=(0.3, 0.3, 0.3), shininess=8.0),
            ),
        ),
    )


SPOT_POSITION = (0.037, 1.21, 0.071)  # off the grid's symmetry: no vertex sits on the cutoff
SPOT_DIRECTION = (0.05, -1.0, -0.08)
SPOT_CUTOFF = 30.0


def spot_on_plane() -> Scene:
    """A spot light with an exponent and a 30 degree cutoff on a plane of 32 x 32 quads."""
    return Scene(
        title="spot light",
        camera=Camera(eye=(0.0, 2.6, 2.2), target=(0.0, -0.2, 0.0)),
        shading=Shading(global_ambient=(0.25, 0.25, 0.25)),
        lights=(
            Light(type=LightType.SPOT, position=SPOT_POSITION, direction=SPOT_DIRECTION,
                  spot_exponent=6.0, spot_cutoff=SPOT_CUTOFF, attenuation=(1.0, 0.1, 0.0),
                  color=(1.0, 0.95, 0.8)),
        ),
        objects=(
            SceneObject(
                mesh="plane", resolution=32,
                transform=Transform(scale=(1.6, 1.0, 1.6)),
                material=Material(ka=(0.5, 0.5, 0.5), kd=(0.9, 0.9, 0.9), ks=(0.5, 0.5, 0.5),
                                  shininess=12.0),
            ),
        ),
    )


def local_viewer() -> Scene:
    """GL_LIGHT_MODEL_LOCAL_VIEWER with a close perspective camera: V varies over the sphere."""
    return Scene(
        title="local viewer",
        camera=Camera(eye=(0.4, 0.3, 2.3), fov_y=60.0),
        shading=Shading(local_viewer=True),
        lights=(
            Light(type=LightType.DIRECTIONAL, direction=(-0.6, -0.4, -1.0)),
            Light(type=LightType.POINT, position=(-1.5, 1.0, 1.5), color=(0.6, 0.6, 0.9)),
        ),
        objects=(
            SceneObject(
                mesh="sphere", resolution=32,
                material=Material(kd=(0.6, 0.2, 0.2), ks=(0.9, 0.9, 0.9), shininess=40.0),
            ),
        ),
    )


def two_sided() -> Scene:
    """GL_LIGHT_MODEL_TWO_SIDE: a plane seen from below, lit from the camera's side."""
    return Scene(
        title="two-sided",
        camera=Camera(eye=(0.3, -2.4, 1.8), target=(0.0, 0.0, 0.0)),
        shading=Shading(sides=Sides.TWO),
        lights=(
            Light(type=LightType.POINT, position=(-0.6, -1.5, 1.0)),
            Light(type=LightType.DIRECTIONAL, direction=(0.3, 1.0, -0.4),
                  color=(0.4, 0.8, 0.4)),
        ),
        objects=(
            SceneObject(
                mesh="plane", resolution=20,
                transform=Transform(rotation=(10.0, 0.0, 5.0), scale=(1.5, 1.0, 1.5)),
                material=Material(kd=(0.7, 0.7, 0.3), ks=(0.8, 0.8, 0.8), shininess=16.0),
            ),
        ),
    )


def flat_sphere() -> Scene:
    """Flat shading on a coarse sphere: one colour per face, from its last vertex."""
    return Scene(
        title="flat",
        shading=Shading(frequency=Frequency.FLAT),
        lights=(
            Light(type=LightType.DIRECTIONAL, direction=(-0.5, -0.8, -1.0)),
            Light(type=LightType.POINT, position=(1.5, -0.5, 2.0), color=(0.5, 0.5, 0.2),
                  attenuation=(1.0, 0.0, 0.1)),
        ),
        objects=(
            SceneObject(
                mesh="sphere", resolution=10,
                transform=Transform(rotation=(20.0, 30.0, 0.0)),
                material=Material(kd=(0.3, 0.6, 0.9), ks=(0.6, 0.6, 0.6), shininess=10.0),
            ),
        ),
    )


def coloured_lights() -> Scene:
    """Three coloured lights with separate GL_AMBIENT / DIFFUSE / SPECULAR, an ambient
    light, emission, and shininess from 1.5 to fixed function's 128."""
    return Scene(
        title="coloured lights",
        camera=Camera(eye=(0.0, 1.0, 4.2), target=(0.0, -0.1, 0.0)),
        background=(0.1, 0.1, 0.15),
        shading=Shading(global_ambient=(0.1, 0.05, 0.1)),
        lights=(
            Light(type=LightType.DIRECTIONAL, direction=(-1.0, -0.5, -0.7),
                  ambient=(0.1, 0.0, 0.0), diffuse=(0.8, 0.3, 0.2), specular=(1.0, 0.6, 0.6)),
            Light(type=LightType.POINT, position=(1.6, 1.2, 1.8), ambient=(0.0, 0.08, 0.0),
                  diffuse=(0.2, 0.7, 0.3), specular=(0.5, 1.0, 0.5), intensity=1.2,
                  attenuation=(1.0, 0.05, 0.03)),
            Light(type=LightType.SPOT, position=(-0.3, 2.5, 1.0), direction=(0.1, -1.0, -0.4),
                  ambient=(0.0, 0.0, 0.1), diffuse=(0.2, 0.3, 0.9), specular=(0.6, 0.6, 1.0),
                  spot_exponent=3.0, spot_cutoff=50.0),
            Light(type=LightType.AMBIENT, color=(0.05, 0.05, 0.02)),
            Light(type=LightType.POINT, enabled=False, position=(0.0, 0.0, 3.0)),
        ),
        objects=(
            SceneObject(
                mesh="sphere", resolution=28,
                transform=Transform(position=(-0.75, 0.0, 0.0), scale=(0.7, 0.7, 0.7)),
                material=Material(ka=(0.3, 0.3, 0.3), kd=(0.7, 0.7, 0.7),
                                  ks=(0.9, 0.9, 0.9), shininess=128.0),
            ),
            SceneObject(
                mesh="cube", resolution=4,
                transform=Transform(position=(0.85, -0.05, -0.3), rotation=(25.0, 35.0, 0.0),
                                    scale=(0.5, 0.5, 0.5)),
                material=Material(ka=(0.4, 0.3, 0.2), kd=(0.6, 0.5, 0.4), ks=(0.4, 0.4, 0.4),
                                  shininess=1.5, emission=(0.08, 0.0, 0.05)),
            ),
        ),
    )


def torus() -> Scene:
    """A low-resolution torus under a non-uniform scale (the normal matrix matters)."""
    return Scene(
        title="torus",
        camera=Camera(eye=(0.0, 2.0, 3.0)),
        lights=(
            Light(type=LightType.DIRECTIONAL, direction=(-0.3, -1.0, -0.6)),
            Light(type=LightType.POINT, position=(-2.0, 0.5, 1.0), color=(0.5, 0.4, 0.7)),
        ),
        objects=(
            SceneObject(
                mesh="torus", resolution=16,
                transform=Transform(rotation=(30.0, 0.0, 15.0), scale=(1.0, 1.6, 0.8)),
                material=Material(kd=(0.8, 0.6, 0.2), ks=(0.8, 0.8, 0.8), shininess=30.0),
            ),
        ),
    )


def teapot() -> Scene:
    """The Utah teapot at low resolution, lit by a point light and a directional one."""
    return Scene(
        title="teapot",
        camera=Camera(eye=(0.5, 1.2, 3.0)),
        lights=(
            Light(type=LightType.POINT, position=(1.5, 2.0, 2.0), attenuation=(1.0, 0.1, 0.0)),
            Light(type=LightType.DIRECTIONAL, direction=(1.0, -0.2, -0.5),
                  color=(0.3, 0.3, 0.5)),
        ),
        objects=(
            SceneObject(
                mesh="teapot", resolution=4,
                transform=Transform(rotation=(0.0, -30.0, 0.0), scale=(1.1, 1.1, 1.1)),
                material=Material(kd=(0.7, 0.7, 0.75), ks=(0.9, 0.9, 0.9), shininess=60.0),
            ),
        ),
    )


PRESET_PATH = presets_path() / f"{COURSE_INIT}.toml"
PRESET_NAME = f"preset:{COURSE_INIT}"


def course_init_preset() -> Scene:
    """presets/course-init.toml itself, read as the lab reads it."""
    return presets.load(PRESET_PATH)


def glu_flat() -> Scene:
    """GL_FLAT on GLU's sphere (Mesa draws gluSphere): each triangle the colour
    its provoking vertex was lit with, that vertex's smooth normal included."""
    return Scene(
        title="GL_FLAT on gluSphere",
        shading=Shading(frequency=Frequency.FLAT, flat_normal=FlatNormal.VERTEX),
        lights=(
            Light(type=LightType.DIRECTIONAL, direction=(-0.5, -0.8, -1.0)),
            Light(type=LightType.POINT, position=(1.5, -0.5, 2.0), color=(0.5, 0.5, 0.2),
                  attenuation=(1.0, 0.0, 0.1)),
        ),
        objects=(
            SceneObject(
                mesh="sphere", slices=20, stacks=16,
                transform=Transform(rotation=(-60.0, 0.0, 20.0)),
                material=Material(kd=(0.3, 0.6, 0.9), ks=(0.6, 0.6, 0.6), shininess=10.0),
            ),
        ),
    )


def torus_flat_vertex() -> Scene:
    """GL_FLAT on a scaled torus through vertex arrays: the provoking vertex's normal
    through the inverse transpose."""
    scene = torus()
    return dataclasses.replace(scene, title="GL_FLAT torus", shading=Shading(
        frequency=Frequency.FLAT, flat_normal=FlatNormal.VERTEX))


SCENES: dict[str, Callable[[], Scene]] = {
    PRESET_NAME: course_init_preset,
    "course-init-equivalent": course_init_equivalent,
    "point-over-plane": point_over_plane,
    "spot-on-plane": spot_on_plane,
    "local-viewer": local_viewer,
    "two-sided": two_sided,
    "flat-sphere": flat_sphere,
    "glu-flat": glu_flat,
    "torus-flat-vertex": torus_flat_vertex,
    "coloured-lights": coloured_lights,
    "torus": torus,
    "teapot": teapot,
}


@dataclasses.dataclass(frozen=True)
class Control:
    """The comparison of ``reference``'s fixed-function image with the lab
    drawing ``lab`` (the reference scene itself when None), Mesa changed by
    ``mesa``; it must miss by at least ``miss``."""

    reference: str
    lab: Scene | None = None
    mesa: MesaChange | None = None
    miss: int = NEAR_MISS


_SPOT = spot_on_plane()
_POINT = point_over_plane()
_COLOURED = coloured_lights()
CONTROLS: dict[str, Control] = {
    # One per feature, each a change near the tolerance.
    "shininess-56-for-50": Control(PRESET_NAME, with_material(course_init_preset(),
                                                               shininess=56.0)),
    "spot-cutoff-33-for-30": Control("spot-on-plane", with_light(_SPOT, spot_cutoff=33.0)),
    "kq-times-1.25": Control("point-over-plane", with_light(
        _POINT, attenuation=(*_POINT.lights[0].attenuation[:2],
                             1.25 * _POINT.lights[0].attenuation[2]))),
    "first-provoking-vertex": Control("glu-flat", mesa=MesaChange(provoking_first=True)),
    "first-provoking-vertex-arrays": Control("torus-flat-vertex",
                                             mesa=MesaChange(provoking_first=True)),
    # A light's own GL_AMBIENT and GL_SPECULAR: light 0's (0.1, 0, 0) ambient
    # and (1, 0.6, 0.6) specular, each taken as OpenGL's default for it.
    "light-ambient": Control("coloured-lights", with_light(_COLOURED, ambient=(0.0, 0.0, 0.0))),
    "light-specular": Control("coloured-lights", with_light(_COLOURED, specular=None)),
    "emission": Control("coloured-lights", with_material(_COLOURED, 1, emission=(0.0, 0.0, 0.0))),
    "model-matrix-normals": Control("torus", mesa=MesaChange(model_normals=True)),
    # Far changes: the local-viewer and two-sided scenes exercise what they are named for.
    "infinite-viewer": Control("local-viewer", with_shading(local_viewer(), local_viewer=False),
                               miss=FAR_MISS),
    "one-sided": Control("two-sided", with_shading(two_sided(), sides=Sides.ONE),
                         miss=FAR_MISS),
    "flat-face-for-vertex": Control("glu-flat", with_shading(glu_flat(),
                                                              flat_normal=FlatNormal.FACE)),
}


# ---------------------------------------------------------------- fixtures


@pytest.fixture(scope="session")
def ff_images() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every scene's fixed-function image and id pass, and each control's
    changed-Mesa image, from one child process.

    A scene that cannot be built (the preset missing) is left out here; its own
    test then fails building it, with the reason."""
    scenes: dict[str, Scene] = {}
    for name, build in SCENES.items():
        try:
            scenes[name] = build()
        except presets.PresetError:
            continue
    jobs: list[Job] = []
    names: list[str] = []
    for name, scene in scenes.items():
        jobs += [(scene, WIDTH, HEIGHT), (id_scene(scene), WIDTH, HEIGHT)]
        names.append(name)
    for name, control in CONTROLS.items():
        if control.mesa is not None and control.reference in scenes:
            scene = scenes[control.reference]
            jobs += [(scene, WIDTH, HEIGHT, control.mesa), (id_scene(scene), WIDTH, HEIGHT)]
            names.append(f"control:{name}")
    images = render_fixed_function_many(jobs)
    return {name: (images[2 * i], images[2 * i + 1]) for i, name in enumerate(names)}


# ---------------------------------------------------------------- tests


@pytest.mark.parametrize("name", list(SCENES))
def test_lab_matches_fixed_function(
    name: str, renderer: Renderer, ff_images: dict[str, tuple[np.ndarray, np.ndarray]]
) -> None:
    scene = SCENES[name]()
    check_supported(scene)
    ff, ff_id = ff_images[name]
    result = compare(renderer, scene, scene, ff, ff_id)
    mask = result.interior

    # Not vacuous: most of what both draw is compared, and it is lit, not black.
    assert mask.sum() >= MIN_INTERIOR_PIXELS, f"only {mask.sum()} interior pixels"
    assert mask.sum() >= MIN_INTERIOR_FRACTION * result.covered.sum(), (
        f"{mask.sum()} interior pixels of {result.covered.sum()} covered"
    )
    for i in range(len(scene.objects)):
        assert (mask & (result.lab_ids == i + 1)).any(), f"object {i} has no interior pixel"
    mean = result.lab[mask].mean()
    assert mean >= 255 * MIN_INTERIOR_MEAN, f"the interior's mean is only {mean:.1f}/255"

    interior = np.where(mask[..., None], result.diff, 0)
    assert interior.max() <= TOLERANCE, (
        f"{scene.title}: {describe_worst(interior, result.lab, ff, TOLERANCE)}")


@pytest.mark.parametrize("control", list(CONTROLS))
def test_comparison_can_fail(
    control: str, renderer: Renderer, ff_images: dict[str, tuple[np.ndarray, np.ndarray]]
) -> None:
    """One feature changed on one side alone: the same comparison must then miss."""
    spec = CONTROLS[control]
    reference = SCENES[spec.reference]()
    key = f"control:{control}" if spec.mesa is not None else spec.reference
    ff, ff_id = ff_images[key]
    result = compare(renderer, spec.lab or reference, reference, ff, ff_id)
    assert result.interior.sum() >= MIN_INTERIOR_PIXELS
    worst = worst_interior(result)
    assert worst >= spec.miss, f"the changed scene still matches to {worst}/255"


def test_spot_cutoff_stays_off_the_vertices() -> None:
    """Mesa tests the cutoff strictly (the lab: c >= cos cutoff), so no vertex of the
    spot scene may sit on the cone's edge, where the two would disagree."""
    scene = spot_on_plane()
    obj = scene.objects[0]
    mesh = meshes.build_mesh(obj.mesh, obj.resolution)
    world = mesh.positions @ model_matrix(obj.transform)[:3, :3].T
    world += model_matrix(obj.transform)[:3, 3]
    rays = world - np.asarray(SPOT_POSITION)
    axis = np.asarray(SPOT_DIRECTION) / np.linalg.norm(SPOT_DIRECTION)
    cosines = rays @ axis / np.linalg.norm(rays, axis=1)
    cos_cutoff = math.cos(math.radians(SPOT_CUTOFF))
    assert np.abs(cosines - cos_cutoff).min() > 1e-4  # float32 rounding is ~1e-7
    # ... and the cone's edge does cross the plane, so the cutoff is tested at all.
    assert (cosines > cos_cutoff).any()
    assert (cosines < cos_cutoff).any()


def test_unsupported_scenes_are_refused() -> None:
    base = course_init_equivalent()
    for shading in (
        Shading(frequency=Frequency.PHONG),
        Shading(sides=Sides.ABS),
        Shading(specular=SpecularModel.PHONG),
        Shading(terms=Terms(diffuse=False)),
    ):
        with pytest.raises(ValueError):
            check_supported(dataclasses.replace(base, shading=shading))
    too_shiny = dataclasses.replace(
        base, objects=(SceneObject(material=Material(ks=(1.0, 1.0, 1.0), shininess=200.0)),)
    )
    with pytest.raises(ValueError):
        check_supported(too_shiny)
