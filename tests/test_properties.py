"""Property tests: random valid scenes, drawn on the GPU, stay within the
float32 tolerance of the float64 reference and never show a NaN.

Scenes are drawn from the documented ranges (app/model/limits.py): any mesh,
frequency, specular model and sides; shininess from 0 to 1e5, Warn exponents
to 1e4, cutoffs from 0 to 90 degrees, intensities from 1e-8 to 1e6, any
attenuation. Each scene's tolerance comes from its own numbers
(catalogue.scene_tolerance), and is held against unclamped frames (a clamped
frame cannot be off by more than 1, while a bright scene's tolerance is more).
Hypothesis is derandomised so CI sees the same scenes every run.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from app.geometry.meshes import MESH_KINDS
from app.measure import catalogue as cat
from app.model.limits import MIN_NEAR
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
    Transform,
)
from app.reference import render as reference
from app.render.renderer import Renderer
from app.scenefiles import presets

W, H = 48, 48
# Every mesh at scale <= 1.5 lies within this distance of its position (the
# cube's corner, sqrt(3) x 1.5, and positions are within 0.3 of the origin).
BOUND = math.sqrt(3.0) * 1.5 + 0.3 * math.sqrt(3.0)
RESOLUTION = {"sphere": 24, "cube": 2, "torus": 24, "plane": 8, "teapot": 4}

unit = st.floats(0.0, 1.0)
rgb = st.tuples(unit, unit, unit)


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0**e)


# Mostly a lesson's values, sometimes the ends of the documented range (where
# the tolerance, scaled by the light, says less but NaN would still show).
shininess = st.one_of(st.just(0.0), log_uniform(1e-6, 1e5))
lesson = st.floats(0.0, 4.0)
intensity = st.one_of(lesson, lesson, lesson, st.sampled_from([1e-8, 1e6]))
attenuation = st.tuples(st.floats(0.0, 2.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0)).filter(
    lambda k: sum(k) > 0.0)


@st.composite
def directions(draw: st.DrawFn) -> tuple[float, float, float]:
    v = draw(st.tuples(*(st.floats(-1.0, 1.0),) * 3).filter(
        lambda v: math.sqrt(sum(x * x for x in v)) > 0.1))
    return v


@st.composite
def far_points(draw: st.DrawFn) -> tuple[float, float, float]:
    """A light position clear of every object: at least 0.5 beyond BOUND."""
    d = draw(directions())
    r = draw(st.floats(BOUND + 0.5, 8.0)) / math.sqrt(sum(x * x for x in d))
    return (d[0] * r, d[1] * r, d[2] * r)


@st.composite
def lights(draw: st.DrawFn) -> Light:
    kind = draw(st.sampled_from(list(LightType)))
    return Light(
        type=kind,
        color=draw(rgb),
        intensity=draw(intensity),
        direction=draw(directions()),
        position=draw(far_points()),
        ambient=draw(st.one_of(st.just((0.0, 0.0, 0.0)), rgb)),
        attenuation=draw(attenuation),
        spot_exponent=draw(st.one_of(st.just(0.0), log_uniform(1e-3, 1e4))),
        spot_cutoff=draw(st.floats(0.0, 90.0)),
    )


@st.composite
def objects(draw: st.DrawFn) -> SceneObject:
    kind = draw(st.sampled_from(MESH_KINDS))
    return SceneObject(
        mesh=kind,
        resolution=RESOLUTION[kind],
        transform=Transform(
            position=draw(st.tuples(*(st.floats(-0.3, 0.3),) * 3)),
            rotation=draw(st.tuples(*(st.floats(-180.0, 180.0),) * 3)),
            scale=draw(st.tuples(*(st.floats(0.3, 1.5),) * 3)),
        ),
        material=Material(ka=draw(rgb), kd=draw(rgb), ks=draw(rgb), shininess=draw(shininess),
                          emission=draw(st.one_of(st.just((0.0, 0.0, 0.0)), rgb))),
    )


@st.composite
def scenes(draw: st.DrawFn) -> Scene:
    azimuth = draw(st.floats(0.0, 2.0 * math.pi))
    elevation = draw(st.floats(-1.2, 1.2))  # off the poles: up = +y is never parallel
    r = draw(st.floats(3.5, 7.0))
    eye = (r * math.cos(elevation) * math.cos(azimuth), r * math.sin(elevation),
           r * math.cos(elevation) * math.sin(azimuth))
    # Framed so that a unit object fills much of the view (the near plane may
    # cut into a big one: both codes clip it the same way).
    fov = math.degrees(2.0 * math.atan(draw(st.floats(1.0, 1.8)) / r))
    scene = Scene(
        camera=Camera(eye=eye, fov_y=fov,
                      near=draw(st.floats(MIN_NEAR, 0.5)), far=draw(st.floats(20.0, 1e6))),
        shading=Shading(
            frequency=draw(st.sampled_from(list(Frequency))),
            specular=draw(st.sampled_from(list(SpecularModel))),
            sides=draw(st.sampled_from(list(Sides))),
            local_viewer=draw(st.booleans()),
            global_ambient=draw(st.tuples(*(st.floats(0.0, 0.5),) * 3)),
        ),
        lights=tuple(draw(st.lists(lights(), min_size=1, max_size=4))),
        objects=tuple(draw(st.lists(objects(), min_size=1, max_size=2))),
    )
    # Valid by the loader's own rules, so nothing here is outside what a
    # preset may say.
    presets.check(scene, "<hypothesis>")
    return scene


def _beyond(renderer: Renderer, scene: Scene, drawn: Scene | None = None) -> tuple[int, str]:
    """Pixels where the GPU's unclamped float32 frame of `drawn` (default: the
    scene) is farther from the unclamped float64 reference of `scene` than the
    scene's tolerance, and a line saying how far.

    Unclamped on both sides: the tolerance grows with the lights' intensity
    (float32's error does), so clamped frames, which cannot differ by more
    than 1, would make every bright scene pass whatever the GPU drew."""
    gpu = renderer.render_image(drawn or scene, W, H, dtype="f32", clamp=False).astype(np.float64)
    assert np.isfinite(gpu).all(), "NaN or Inf in the GPU frame"
    ref = reference.render(scene, W, H, clamp=False)
    assert np.isfinite(ref.color).all(), "NaN or Inf in the reference"
    mask = ref.interior(margin=1)
    if scene.shading.frequency is Frequency.FLAT:
        mask &= ref.edge_distance > 1e-2  # vertex snapping (test_gpu_vs_reference.py)
    # The nearest a positional light comes to any surface point.
    nearest = min(math.dist(light.position, (0.0, 0.0, 0.0)) for light in scene.lights) - BOUND
    tolerance = cat.scene_tolerance(scene, max(nearest, 0.5))
    err = np.abs(gpu - ref.color).max(axis=-1)[mask]
    over = int((err > tolerance).sum())
    return over, (f"{over} of {err.size} pixels beyond {tolerance:.2e} (max error "
                  f"{err.max() if err.size else 0.0:.2e}, largest value {ref.color.max():.2e})")


@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(scene=scenes())
def test_random_scenes_match_the_reference(renderer: Renderer, scene: Scene) -> None:
    over, line = _beyond(renderer, scene)
    note(line)
    assert over <= cat.DISCONTINUITY_PIXELS, line


def _bright(factor: float = 1.0) -> Scene:
    """A sun at the top of the documented intensity range, on a sphere."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 4.0), fov_y=30.0),
        lights=(Light(type=LightType.DIRECTIONAL, direction=(-0.4, -0.5, -1.0),
                      intensity=1e6 * factor),),
        objects=(SceneObject(mesh="sphere", resolution=24,
                             material=Material(kd=(0.6, 0.3, 0.2), ks=(0.5, 0.5, 0.5),
                                               shininess=30.0)),),
    )


def test_a_bright_scene_drawn_wrong_fails_the_property(renderer: Renderer) -> None:
    """Negative control: at intensity 1e6 (tolerance about 1) the property
    still sees a GPU frame drawn with the light 0.1% too bright, or with the
    shininess 30 -> 31; with clamped frames both would pass."""
    scene = _bright()
    assert _beyond(renderer, scene)[0] <= cat.DISCONTINUITY_PIXELS
    assert cat.scene_tolerance(scene, 0.5) > 0.5, "the tolerance a clamped frame never reaches"
    brighter = _bright(1.001)
    assert _beyond(renderer, scene, brighter)[0] > 100
    obj = scene.objects[0]
    shinier = replace(scene, objects=(replace(obj, material=replace(obj.material,
                                                                     shininess=31.0)),))
    assert _beyond(renderer, scene, shinier)[0] > 20
    clamped = np.abs(renderer.render_image(brighter, W, H, dtype="f32").astype(np.float64)
                     - reference.render(scene, W, H).color).max()
    assert clamped < cat.scene_tolerance(scene, 0.5), "the old comparison let it pass"


def _edge(name: str) -> Scene:
    """Scenes at the equation's edges, where a wrong comparison, guard or
    constant shows and a lesson's scene does not (found by tests/mutation.py)."""
    m = Material(ka=(0.2, 0.1, 0.1), kd=(0.6, 0.4, 0.3), ks=(0.7, 0.7, 0.7), shininess=20.0)
    sphere = SceneObject(mesh="sphere", resolution=24, material=m)
    sun = Light(type=LightType.DIRECTIONAL, direction=(-0.3, -0.4, -1.0))
    bulb = Light(type=LightType.POINT, position=(0.3, 0.4, 3.0), attenuation=(1.0, 0.3, 0.2),
                 ambient=(0.3, 0.2, 0.1))
    spot = Light(type=LightType.SPOT, position=(0.0, 0.0, 2.5), direction=(0.1, 0.1, -1.0),
                 spot_cutoff=25.0, spot_exponent=8.0, attenuation=(0.5, 0.2, 0.1))
    # Per-pixel Phong with a local viewer (Shading's defaults are OpenGL's:
    # Gouraud, Blinn, an infinite viewer), the light near the eye so that the
    # rim has N.L > 0 but R.V < 0.
    shading = Shading(frequency=Frequency.PHONG, specular=SpecularModel.PHONG,
                      local_viewer=True)
    base = Scene(camera=Camera(eye=(0.0, 0.0, 3.5), fov_y=40.0), lights=(bulb,),
                 objects=(sphere,), shading=shading)
    if name == "shininess 0, Phong":  # 0^0 = 1 and x^0 = 1: ks Ls wherever N.L > 0
        return replace(base, objects=(replace(sphere, material=replace(m, shininess=0.0)),))
    if name == "shininess 0, Blinn":
        return replace(base, objects=(replace(sphere, material=replace(m, shininess=0.0)),),
                       shading=replace(shading, specular=SpecularModel.BLINN))
    if name == "shininess 0.5, infinite viewer":  # x^n for n < 1 near the terminator
        return replace(base, lights=(sun,), shading=replace(shading, local_viewer=False),
                       objects=(replace(sphere, material=replace(m, shininess=0.5)),))
    if name == "spot":
        return replace(base, lights=(spot,))
    if name == "spot, cutoff 0":  # a cone of no width lights nothing
        return replace(base, lights=(replace(spot, spot_cutoff=0.0), sun))
    if name == "spot, exponent 0, cutoff 90":
        return replace(base, lights=(replace(spot, spot_cutoff=90.0, spot_exponent=0.0),))
    if name == "no constant attenuation":  # kc = 0: 1/(kl d + kq d^2), the light close by
        return replace(base, lights=(replace(bulb, position=(0.3, 0.4, 1.3),
                                             attenuation=(0.0, 0.5, 0.5)),))
    if name == "abs sides, from below":  # the floor seen from below, lit from above
        plane = SceneObject(mesh="plane", resolution=4, material=m,
                            transform=Transform(scale=(2.0, 1.0, 2.0)))
        return replace(base, camera=Camera(eye=(0.3, -2.5, 1.5), fov_y=50.0),
                       lights=(replace(bulb, position=(0.5, 1.5, 0.5)),), objects=(plane,),
                       shading=replace(shading, sides=Sides.ABS))
    if name == "two sides, from below":
        plane = SceneObject(mesh="plane", resolution=4, material=m,
                            transform=Transform(scale=(2.0, 1.0, 2.0)))
        return replace(base, camera=Camera(eye=(0.3, -2.5, 1.5), fov_y=50.0),
                       lights=(replace(bulb, position=(0.5, -1.5, 0.5)),), objects=(plane,),
                       shading=replace(shading, sides=Sides.TWO))
    if name == "eye close to the floor":  # V from a short vector
        plane = SceneObject(mesh="plane", resolution=8, material=m,
                            transform=Transform(scale=(2.0, 1.0, 2.0)))
        # Looking straight down from 0.08: every |eye - P| is below 0.1.
        return replace(base, camera=Camera(eye=(0.0, 0.08, 0.0), target=(0.0, 0.0, 0.0),
                                           up=(0.0, 0.0, -1.0), fov_y=60.0, near=0.01),
                       lights=(replace(bulb, position=(0.1, 0.5, 0.2)),), objects=(plane,))
    if name == "Blinn, infinite viewer, sun":
        return replace(base, lights=(sun,), shading=replace(shading, specular=SpecularModel.BLINN,
                                                            local_viewer=False))
    if name == "Blinn, the light straight at the eye":  # L + V = 0 exactly: H undefined
        plane = SceneObject(mesh="plane", resolution=4, material=m,
                            transform=Transform(rotation=(-90.0, 0.0, 0.0)))  # faces away
        return replace(base, lights=(replace(sun, direction=(0.0, 0.0, 1.0)),), objects=(plane,),
                       shading=replace(shading, specular=SpecularModel.BLINN,
                                       local_viewer=False))
    if name == "grazing light, mirror view":  # N.L = 0.06, the eye along R: a bright glint
        plane = SceneObject(mesh="plane", resolution=8, material=replace(m, shininess=10.0),
                            transform=Transform(scale=(2.0, 1.0, 2.0)))
        elevation = math.asin(0.06)
        return replace(base, lights=(replace(sun, direction=(0.0, -0.06, -math.sqrt(1 - 0.0036))),),
                       camera=Camera(eye=(0.0, 5.0 * math.sin(elevation),
                                          -5.0 * math.cos(elevation)), fov_y=4.0),
                       objects=(plane,))
    if name == "grazing light, mirror view, Blinn":
        scene = _edge("grazing light, mirror view")
        return replace(scene, shading=replace(scene.shading, specular=SpecularModel.BLINN))
    if name in ("one side, from below", "one side, from below, Blinn"):
        # A back face seen under one-sided lighting: N.L > 0 but N.V < 0 (and N.H < 0).
        plane = SceneObject(mesh="plane", resolution=4, material=replace(m, shininess=0.5),
                            transform=Transform(scale=(2.0, 1.0, 2.0)))
        model = SpecularModel.BLINN if name.endswith("Blinn") else SpecularModel.PHONG
        return replace(base, camera=Camera(eye=(0.3, -2.5, 1.5), fov_y=50.0),
                       lights=(replace(bulb, position=(-2.0, 0.4, -1.0)),), objects=(plane,),
                       shading=replace(shading, specular=model))
    if name == "grazing light, abs sides":
        scene = _edge("grazing light, mirror view")
        return replace(scene, shading=replace(scene.shading, sides=Sides.ABS))
    if name == "spot, cutoff 90, exponent 2":  # cosines near 0 far out on a wide floor
        plane = SceneObject(mesh="plane", resolution=8, material=m,
                            transform=Transform(scale=(6.0, 1.0, 6.0)))
        return replace(base, camera=Camera(eye=(0.0, 2.5, 4.0), target=(0.0, 0.0, -1.0),
                                           fov_y=60.0),
                       lights=(replace(spot, position=(0.0, 0.15, 0.0), direction=(0.0, -1.0, 0.0),
                                       spot_cutoff=90.0, spot_exponent=2.0,
                                       attenuation=(1.0, 0.0, 0.0)),), objects=(plane,))
    if name == "light just above the surface":  # d < 0.1 around the light's foot
        return replace(base, camera=Camera(eye=(0.0, 0.0, 3.5), fov_y=12.0),
                       lights=(replace(bulb, position=(0.0, 0.0, 1.03),
                                       attenuation=(1.0, 0.0, 0.0)),))
    if name in ("N·L = 0 exactly, Phong, local viewer", "N·L = 0 exactly, Blinn, infinite viewer"):
        # A floor under a horizontal sun: N·L is 0 on every pixel, exactly, so
        # a guard written N·L < 0 instead of <= 0 draws a highlight over it all.
        plane = SceneObject(mesh="plane", resolution=4, material=replace(m, shininess=8.0),
                            transform=Transform(scale=(2.0, 1.0, 2.0)))
        blinn = name.endswith("infinite viewer")
        return replace(base, camera=Camera(eye=(0.4, 2.5, 1.8), fov_y=55.0),
                       lights=(replace(sun, direction=(1.0, 0.0, 0.0)),), objects=(plane,),
                       shading=replace(shading, local_viewer=not blinn,
                                       specular=SpecularModel.BLINN if blinn
                                       else SpecularModel.PHONG))
    if name == "a faint bulb, kq alone and tiny":
        # kc = kl = 0 and kq = 1e-26 pass the preset checks: the denominator is
        # below the floor (1e-24) wherever d < 10, and the floor is what holds.
        return replace(base, lights=(replace(bulb, position=(0.3, 0.4, 2.0), intensity=1e-24,
                                             attenuation=(0.0, 0.0, 1e-26),
                                             ambient=(0.0, 0.0, 0.0)),))
    if name == "emission, ambient only":
        dark = replace(m, kd=(0.0, 0.0, 0.0), ks=(0.0, 0.0, 0.0), emission=(0.2, 0.1, 0.3))
        return replace(base, objects=(replace(sphere, material=dark),))
    if name == "bright, clamped":  # clamping, per pixel and per vertex
        return replace(base, lights=(replace(bulb, intensity=3.0), sun),
                       shading=replace(shading, frequency=Frequency.GOURAUD))
    raise KeyError(name)


EDGES = ("shininess 0, Phong", "shininess 0, Blinn", "shininess 0.5, infinite viewer", "spot",
         "spot, cutoff 0", "spot, exponent 0, cutoff 90", "no constant attenuation",
         "abs sides, from below", "two sides, from below", "eye close to the floor",
         "Blinn, infinite viewer, sun", "Blinn, the light straight at the eye",
         "grazing light, mirror view", "grazing light, mirror view, Blinn",
         "grazing light, abs sides", "one side, from below", "one side, from below, Blinn",
         "spot, cutoff 90, exponent 2", "light just above the surface",
         "emission, ambient only", "bright, clamped", "N·L = 0 exactly, Phong, local viewer",
         "N·L = 0 exactly, Blinn, infinite viewer", "a faint bulb, kq alone and tiny")


@pytest.mark.parametrize("name", EDGES)
def test_the_equations_edges_match_the_reference(renderer: Renderer, name: str) -> None:
    scene = _edge(name)
    over, line = _beyond(renderer, scene)
    assert over <= cat.DISCONTINUITY_PIXELS, line
    # Clamped too, as the class sees it: within the scene's tolerance.
    gpu = renderer.render_image(scene, W, H, dtype="f32").astype(np.float64)
    ref = reference.render(scene, W, H)
    mask = ref.interior(margin=1)
    assert mask.sum() > 0.2 * W * H, "the object fills the frame"
    err = np.abs(gpu - ref.color).max(axis=-1)[mask]
    assert (err > cat.scene_tolerance(scene, 0.5)).sum() <= cat.DISCONTINUITY_PIXELS, (
        f"clamped: max error {err.max():.2e}")
