"""The fixed-function equivalence on random scenes, and light.c itself.

Random scenes (seeded): 1-8 lights of every kind with attenuation, spots and
their own colours, a local or infinite viewer, one or two sides, emission,
shininess in (0, 128], GL_SMOOTH and GL_FLAT (either flat normal), on GLU
spheres and the lab's meshes, perspective and orthographic. Every one must
match Mesa to 1/255 on every interior pixel (tests/ff_compare.py), and each
of the lab's own conventions, put in place of OpenGL's, must fail on most of
them: a wrong term shows.

light.c: `lightlab render course-init --size 500x500` against the OpenGL
Programming Guide's program (tests/light_c.c, compiled here) run by Mesa.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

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
    Transform,
    Vec3,
)
from app.render.renderer import Renderer
from app.resources import presets_path
from app.scenefiles import presets
from tests.c_compile import CC, NO_CC, compile_library
from tests.conftest import ROOT
from tests.ff_compare import Comparison, compare, id_scene, worst_interior
from tests.fixed_function import Job, Program, render_fixed_function_many

TOLERANCE = 1  # as tests/test_fixed_function.py: 1/255 per channel
NEAR_MISS = 2 * TOLERANCE
SIZE = 64
SCENE_COUNT = 40
SEED = 1302
MIN_INTERIOR = 150  # pixels of a 64 x 64 frame a random scene must compare
# A convention of the lab's in place of OpenGL's must fail on this share of
# the scenes it applies to (those where it changes anything at all).
CONTROL_MIN_SHARE = 0.6



# ---------------------------------------------------------------- random scenes


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    unit: np.ndarray = v / np.linalg.norm(v)
    return unit


def _vec(v: np.ndarray | list[float]) -> Vec3:
    return (float(v[0]), float(v[1]), float(v[2]))


def _colour(rng: np.random.Generator, low: float = 0.0, high: float = 1.0) -> Vec3:
    return _vec(rng.uniform(low, high, 3))


def _random_object(rng: np.random.Generator, position: Vec3, scale: float) -> SceneObject:
    kind = rng.choice(["glu", "glu", "sphere", "torus", "cube", "plane", "teapot"])
    if kind == "glu":
        # stacks <= slices: past that quad.c reads an unfilled cache for the -z pole's normal.
        slices = int(rng.integers(6, 31))
        shape = {"mesh": "sphere", "slices": slices, "stacks": int(rng.integers(3, slices + 1))}
    else:
        resolution = {"sphere": (6, 24), "torus": (8, 20), "cube": (1, 4), "plane": (4, 16),
                      "teapot": (3, 5)}[str(kind)]
        shape = {"mesh": str(kind), "resolution": int(rng.integers(*resolution))}
    emission = _colour(rng, 0.0, 0.2) if rng.random() < 0.3 else (0.0, 0.0, 0.0)
    material = Material(ka=_colour(rng), kd=_colour(rng), ks=_colour(rng),
                        shininess=float(rng.uniform(0.5, 128.0)), emission=emission)
    transform = Transform(position=position, rotation=_vec(rng.uniform(-180, 180, 3)),
                          scale=_vec(scale * rng.uniform(0.7, 1.2, 3)))
    return SceneObject(transform=transform, material=material, **shape)  # type: ignore[arg-type]


def _random_light(rng: np.random.Generator, count: int) -> Light:
    kind = LightType(rng.choice(["directional", "point", "spot", "spot", "ambient"]))
    intensity = float(rng.uniform(0.6, 1.4)) / math.sqrt(count)
    common = {
        "type": kind, "color": _colour(rng, 0.3, 1.0), "intensity": intensity,
        "ambient": _colour(rng, 0.0, 0.3) if rng.random() < 0.4 else (0.0, 0.0, 0.0),
        "specular": _colour(rng) if rng.random() < 0.4 else None,
        "diffuse": _colour(rng) if rng.random() < 0.3 else None,
        "enabled": bool(rng.random() > 0.1),
    }
    if kind is LightType.AMBIENT:
        return Light(type=kind, color=_colour(rng, 0.0, 0.15), enabled=True)
    if kind is LightType.DIRECTIONAL:
        return Light(direction=_vec(-_unit(rng)), **common)  # type: ignore[arg-type]
    position = _unit(rng) * rng.uniform(1.6, 3.0)
    attenuation = ((float(rng.uniform(0.5, 1.0)), float(rng.uniform(0.0, 0.3)),
                    float(rng.uniform(0.0, 0.2))) if rng.random() < 0.6 else (1.0, 0.0, 0.0))
    if kind is LightType.POINT:
        return Light(position=_vec(position), attenuation=attenuation,
                     **common)  # type: ignore[arg-type]
    axis = -position / np.linalg.norm(position) + 0.3 * _unit(rng)
    return Light(position=_vec(position), direction=_vec(axis), attenuation=attenuation,
                 spot_exponent=float(rng.uniform(0.0, 40.0) if rng.random() < 0.8
                                     else rng.uniform(40.0, 128.0)),
                 spot_cutoff=float(rng.uniform(12.0, 80.0)) if rng.random() < 0.85 else 90.0,
                 **common)  # type: ignore[arg-type]


def random_scene(rng: np.random.Generator, index: int) -> Scene:
    eye = _unit(rng) * rng.uniform(3.2, 4.5)
    eye[1] = np.clip(eye[1], -2.5, 2.5)  # never straight down the up vector
    if rng.random() < 0.3:
        camera = Camera(eye=_vec(eye), projection=Projection.ORTHOGRAPHIC,
                        ortho_height=float(rng.uniform(2.6, 3.4)), near=0.5, far=20.0)
    else:
        camera = Camera(eye=_vec(eye), fov_y=float(rng.uniform(35.0, 55.0)), near=0.5, far=20.0)
    objects: tuple[SceneObject, ...]
    if rng.random() < 0.35:
        objects = (_random_object(rng, (-0.6, 0.0, 0.0), 0.5),
                   _random_object(rng, (0.6, 0.1, -0.2), 0.5))
    else:
        objects = (_random_object(rng, (0.0, 0.0, 0.0), 0.9),)
    count = int(rng.integers(1, 9))
    lights = tuple(_random_light(rng, count) for _ in range(count))
    if not any(light.type is not LightType.AMBIENT and light.enabled for light in lights):
        lights = (*lights[:-1], Light(direction=_vec(-_unit(rng))))
    flat = rng.random() < 0.45
    shading = Shading(
        frequency=Frequency.FLAT if flat else Frequency.GOURAUD,
        flat_normal=FlatNormal.VERTEX if rng.random() < 0.7 else FlatNormal.FACE,
        sides=Sides.TWO if rng.random() < 0.4 else Sides.ONE,
        local_viewer=bool(rng.random() < 0.5),
        global_ambient=_colour(rng, 0.0, 0.3),
    )
    return Scene(title=f"random {index}", camera=camera, shading=shading, lights=lights,
                 objects=objects, background=_colour(rng, 0.0, 0.1))


RANDOM_SCENES = [random_scene(np.random.default_rng([SEED, i]), i) for i in range(SCENE_COUNT)]


@pytest.fixture(scope="module")
def random_ff_images() -> list[tuple[np.ndarray, np.ndarray]]:
    jobs: list[Job] = []
    for scene in RANDOM_SCENES:
        jobs += [(scene, SIZE, SIZE), (id_scene(scene), SIZE, SIZE)]
    images = render_fixed_function_many(jobs)
    return [(images[2 * i], images[2 * i + 1]) for i in range(len(RANDOM_SCENES))]


def _compare(renderer: Renderer, lab: Scene, i: int,
             images: list[tuple[np.ndarray, np.ndarray]]) -> Comparison:
    return compare(renderer, lab, RANDOM_SCENES[i], *images[i])


def test_the_random_set_covers_every_feature() -> None:
    """Not vacuous: the set holds every light kind, GLU spheres, both flat normals, ..."""
    lights = [light for scene in RANDOM_SCENES for light in scene.lights]
    assert {light.type for light in lights} == set(LightType)
    assert any(light.attenuated for light in lights)
    assert any(light.spot_cutoff < 90.0 for light in lights if light.type is LightType.SPOT)
    assert any(any(light.ambient) for light in lights)
    assert any(light.specular is not None for light in lights)
    objects = [obj for scene in RANDOM_SCENES for obj in scene.objects]
    assert any(obj.slices for obj in objects) and any(not obj.slices for obj in objects)
    assert any(any(obj.material.emission) for obj in objects)
    shadings = [scene.shading for scene in RANDOM_SCENES]
    flat = [s for s in shadings if s.frequency is Frequency.FLAT]
    assert {s.flat_normal for s in flat} == set(FlatNormal)
    assert any(s.frequency is Frequency.GOURAUD for s in shadings)
    assert {s.sides for s in shadings} == {Sides.ONE, Sides.TWO}
    assert {s.local_viewer for s in shadings} == {True, False}
    assert max(len(scene.lights) for scene in RANDOM_SCENES) == 8
    assert {scene.camera.projection for scene in RANDOM_SCENES} == set(Projection)


def test_random_scenes_match_fixed_function(
    renderer: Renderer, random_ff_images: list[tuple[np.ndarray, np.ndarray]]
) -> None:
    failures = []
    for i, scene in enumerate(RANDOM_SCENES):
        result = _compare(renderer, scene, i, random_ff_images)
        assert result.interior.sum() >= MIN_INTERIOR, f"{scene.title}: too few pixels compared"
        worst = worst_interior(result)
        if worst > TOLERANCE:
            failures.append(f"{scene.title}: {worst}/255")
    assert not failures, "; ".join(failures)


def _textbook_specular(scene: Scene) -> Scene | None:
    if not any(any(o.material.ks) for o in scene.objects):
        return None
    return dataclasses.replace(scene, shading=dataclasses.replace(
        scene.shading, specular=SpecularModel.PHONG))


def _other_flat_normal(scene: Scene) -> Scene | None:
    if scene.shading.frequency is not Frequency.FLAT:
        return None
    other = (FlatNormal.FACE if scene.shading.flat_normal is FlatNormal.VERTEX
             else FlatNormal.VERTEX)
    return dataclasses.replace(scene, shading=dataclasses.replace(scene.shading,
                                                                  flat_normal=other))


def _per_pixel(scene: Scene) -> Scene | None:
    if scene.shading.frequency is not Frequency.GOURAUD:
        return None
    return dataclasses.replace(scene, shading=dataclasses.replace(
        scene.shading, frequency=Frequency.PHONG))


# Each of the lab's conventions in place of OpenGL's: the textbook's (R.V)^n,
# the other flat normal (the textbook's face normal for GL_FLAT, and back),
# and the textbook's per-pixel shading for GL_SMOOTH.
RANDOM_CONTROLS = {"textbook-specular": _textbook_specular,
                   "other-flat-normal": _other_flat_normal,
                   "per-pixel-for-gouraud": _per_pixel}


@pytest.mark.parametrize("control", list(RANDOM_CONTROLS))
def test_each_convention_fails_the_random_set(
    control: str, renderer: Renderer, random_ff_images: list[tuple[np.ndarray, np.ndarray]]
) -> None:
    applies, failed = 0, 0
    for i, scene in enumerate(RANDOM_SCENES):
        changed = RANDOM_CONTROLS[control](scene)
        if changed is None:
            continue
        applies += 1
        failed += worst_interior(_compare(renderer, changed, i, random_ff_images)) >= NEAR_MISS
    assert applies >= 8, f"only {applies} random scenes to try {control} on"
    assert failed >= CONTROL_MIN_SHARE * applies, f"{control} failed only {failed} of {applies}"


# ---------------------------------------------------------------- light.c


@pytest.fixture(scope="module")
def light_c(tmp_path_factory: pytest.TempPathFactory) -> str:
    if CC is None:
        pytest.skip(NO_CC)
    library = compile_library([ROOT / "tests" / "light_c.c"],
                              tmp_path_factory.mktemp("light_c") / "liblight.so")
    return str(library)


LIGHT_C_SIZES = [(500, 500), (300, 500), (500, 320)]


@pytest.fixture(scope="module")
def light_c_images(light_c: str) -> list[np.ndarray]:
    jobs: list[Job] = [(Program(light_c), w, h) for w, h in LIGHT_C_SIZES]
    return render_fixed_function_many(jobs)


def test_course_init_is_light_c_to_the_last_pixel(
    tmp_path: Path, light_c_images: list[np.ndarray]
) -> None:
    """`lightlab render course-init -o c.png --size 500x500` against light.c's display()."""
    out = tmp_path / "c.png"
    run = subprocess.run([sys.executable, "-m", "app", "render", "course-init", "-o", str(out),
                          "--size", "500x500"], cwd=ROOT, capture_output=True, text=True,
                         check=False)
    assert run.returncode == 0, run.stderr
    lab = iio.imread(out)[..., :3].astype(int)
    mesa = light_c_images[0].astype(int)
    assert (mesa > 0).any(axis=-1).mean() > 0.3  # the sphere is there
    diff = np.abs(lab - mesa)
    assert diff.max() <= TOLERANCE, f"{int((diff > TOLERANCE).any(axis=-1).sum())} pixels differ"


def test_course_init_follows_light_c_reshape_at_other_aspects(
    renderer: Renderer, light_c_images: list[np.ndarray]
) -> None:
    scene = presets.load(presets_path() / "course-init.toml")
    for (w, h), mesa in zip(LIGHT_C_SIZES[1:], light_c_images[1:], strict=True):
        diff = np.abs(renderer.render_image(scene, w, h).astype(int) - mesa.astype(int))
        assert diff.max() <= TOLERANCE, f"{w}x{h}: {diff.max()}/255"


def test_the_labs_own_sphere_is_not_light_c(
    renderer: Renderer, light_c_images: list[np.ndarray]
) -> None:
    """The control: course-init with the lab's 20-segment sphere instead of GLU's misses."""
    scene = presets.load(presets_path() / "course-init.toml")
    own = dataclasses.replace(scene, objects=(dataclasses.replace(
        scene.objects[0], slices=0, stacks=0, resolution=20),))
    diff = np.abs(renderer.render_image(own, 500, 500).astype(int)
                  - light_c_images[0].astype(int))
    assert diff.max() >= 10 * TOLERANCE
