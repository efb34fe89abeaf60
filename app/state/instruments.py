"""The teaching instruments' logic, without ImGui or GL (docs/instruments.md):
which two scenes a split view compares, which term view to draw, and the
probe's vectors as arrows. The viewport draws what these return; the panels
only set the options in AppState.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from app.arrays import RGB, FloatArray
from app.model.scene import Frequency, LightType, Material, Scene, Sides, SpecularModel
from app.model.variants import Output
from app.render.renderer import TermView
from app.scenefiles import presets
from app.teaching.instrument_modes import SplitMode as SplitMode
from app.teaching.instrument_modes import TermMode as TermMode
from app.teaching.probe import LightProbe, Probe

# SplitMode and TermMode live below, where a lecture file can name them too.


_OUTPUT = {TermMode.N_DOT_L: Output.N_DOT_L, TermMode.R_DOT_V: Output.R_DOT_V,
           TermMode.N_DOT_H: Output.N_DOT_H, TermMode.OVEREXPOSURE: Output.OVEREXPOSURE}

# The course notes' diagram colours: distinct on a dark and a lit background.
VECTOR_COLOURS: dict[str, RGB] = {
    "N": (1.0, 1.0, 1.0),
    "L": (1.0, 0.85, 0.1),
    "V": (0.2, 0.85, 1.0),
    "R": (1.0, 0.3, 0.8),
    "H": (0.3, 1.0, 0.3),
}
NORMALS_COLOUR: RGB = (0.3, 0.9, 1.0)
ARROW_LENGTH = 0.6  # world units: a unit sphere's radius reads well against it
HEAD = 0.12  # arrowhead length, a fraction of the arrow


@functools.lru_cache(maxsize=8)
def preset_scene(name: str) -> Scene:
    return presets.load(presets.find(name))


def split_scenes(scene: Scene, mode: SplitMode, preset: str) -> tuple[Scene, Scene]:
    """(A, B): left and right of the split line. Each setting is the scene
    with one shading option changed; "scene | preset" puts the preset on the
    right, seen through the scene's camera so the two halves show one view."""
    shading = scene.shading
    if mode is SplitMode.GOURAUD_PHONG:
        return (replace(scene, shading=replace(shading, frequency=Frequency.GOURAUD)),
                replace(scene, shading=replace(shading, frequency=Frequency.PHONG)))
    if mode is SplitMode.PHONG_BLINN:
        return (replace(scene, shading=replace(shading, specular=SpecularModel.PHONG)),
                replace(scene, shading=replace(shading, specular=SpecularModel.BLINN)))
    if mode is SplitMode.ONE_TWO:
        return (replace(scene, shading=replace(shading, sides=Sides.ONE)),
                replace(scene, shading=replace(shading, sides=Sides.TWO)))
    if mode is SplitMode.SCENE_PRESET:
        return scene, replace(preset_scene(preset), camera=scene.camera)
    return scene, scene


def lit_lights(scene: Scene) -> list[int]:
    """Indices of the enabled lights that have an L (not ambient)."""
    return [i for i, light in enumerate(scene.lights)
            if light.enabled and light.type is not LightType.AMBIENT]


def term_view(scene: Scene, mode: TermMode, light_index: int,
              marker: RGB) -> TermView | None:
    """What Renderer.draw should output, or None for the lit colour. A dot
    product view with no usable light falls back to the lit colour."""
    if mode is TermMode.OFF:
        return None
    if mode is TermMode.OVEREXPOSURE:
        return TermView(Output.OVEREXPOSURE, None, marker)
    if light_index not in lit_lights(scene):
        return None
    return TermView(_OUTPUT[mode], scene.lights[light_index], marker)


# ---------------------------------------------------------------- the probe's vectors


def light_probe(probe: Probe, light_index: int) -> LightProbe | None:
    """The probe's record of scene.lights[light_index], or of its first lit
    light when that one has none (ambient, or off); None without any."""
    lights = probe.at_pixel.lights
    for lp in lights:
        if lp.index == light_index:
            return lp
    return lights[0] if lights else None


def probe_vectors(probe: Probe, light_index: int) -> list[tuple[str, FloatArray, RGB]]:
    """(name, unit direction, colour) of N, L, V, R and, for Blinn, H at the
    probed point, for the light `light_probe` picks (its N is the one that
    light sees, after the side rule). Only N and V without a light."""
    point = probe.at_pixel
    lp = light_probe(probe, light_index)
    out: list[tuple[str, FloatArray, RGB]] = []
    if lp is not None:
        out.append(("N", np.asarray(lp.N), VECTOR_COLOURS["N"]))
        out.append(("L", np.asarray(lp.L), VECTOR_COLOURS["L"]))
    else:
        out.append(("N", np.asarray(point.normal), VECTOR_COLOURS["N"]))
    out.append(("V", np.asarray(point.view), VECTOR_COLOURS["V"]))
    if lp is not None:
        out.append(("R", np.asarray(lp.R), VECTOR_COLOURS["R"]))
        if probe.specular_model is SpecularModel.BLINN and float(np.dot(lp.H, lp.H)) > 0.0:
            out.append(("H", np.asarray(lp.H), VECTOR_COLOURS["H"]))
    return out


def arrow(origin: npt.ArrayLike, direction: npt.ArrayLike, view: npt.ArrayLike,
          length: float = ARROW_LENGTH) -> FloatArray:
    """(3, 2, 3) segments: the shaft and a two-stroke head, the head spread
    across the view so it reads whatever way the arrow points."""
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    norm = float(np.linalg.norm(d))
    d = d / norm if norm > 0.0 else d
    tip = o + length * d
    side = np.cross(d, np.asarray(view, dtype=np.float64))
    s = float(np.linalg.norm(side))
    if s < 1e-6:  # pointing at the viewer: any perpendicular will do
        side = np.cross(d, [0.0, 1.0, 0.0] if abs(d[1]) < 0.9 else [1.0, 0.0, 0.0])
        s = float(np.linalg.norm(side))
    side = side / s if s > 0.0 else side
    back = tip - HEAD * length * d
    half = 0.5 * HEAD * length
    return np.array([[o, tip], [tip, back + half * side], [tip, back - half * side]])


def angle_label(probe: Probe, light_index: int) -> str:
    """The angles the arrows show, for the label beside them in the view."""
    lp = light_probe(probe, light_index)
    if lp is None:
        return "no light"
    parts = [f"∠NL {_deg(lp.angle_nl)}", f"∠RV {_deg(lp.angle_rv)}"]
    if probe.specular_model is SpecularModel.BLINN:
        parts.append(f"∠NH {_deg(lp.angle_nh)}")
    return f"light {lp.index}: " + ", ".join(parts)


def _r(x: float) -> str:
    """A number in a legend: three significant figures are what a reader needs."""
    return f"{x:.3g}"


def _deg(a: float) -> str:
    return "-" if math.isnan(a) else f"{a:.1f}°"


# ---------------------------------------------------------------- the plots


@dataclass(frozen=True)
class Curve:
    label: str
    x: FloatArray
    y: FloatArray


@dataclass(frozen=True)
class Plot:
    """One plot: its curves, axis labels and the probed pixel's mark (x, y)
    on the first curve, or None when nothing is probed (or it does not apply)."""

    title: str
    x_label: str
    y_label: str
    curves: tuple[Curve, ...]
    mark: tuple[float, float] | None
    x_max: float


ANGLES = np.linspace(0.0, 90.0, 361)


def plots(scene: Scene, material: Material, light_index: int, probe: Probe | None) -> list[Plot]:
    """The four plots of docs/instruments.md for `material` and scene.lights
    [light_index], each marked at the probe's value for that light. The marks
    are the probe's own numbers (app.teaching.probe), and they lie on the curves,
    which are app.teaching.curves's: tests/gui holds both."""
    from app.teaching import curves as teaching

    n = material.shininess
    model = scene.shading.specular
    lp = light_probe(probe, light_index) if probe is not None else None
    if lp is not None and lp.index != light_index:
        lp = None
    out: list[Plot] = []
    # The lobe, both models against alpha, the angle from the mirror direction
    # (Blinn through theta = alpha/2, exact in the plane of N and L).
    if model is SpecularModel.PHONG:
        other, other_n = SpecularModel.BLINN, teaching.blinn_exponent_matching_phong(n)
    else:
        other, other_n = SpecularModel.PHONG, teaching.phong_exponent_matching_blinn(n)
    own = Curve(f"{model.value} n = {_r(n)}", ANGLES,
                teaching.specular_lobe(n, ANGLES, model, axis="mirror"))
    match = Curve(f"{other.value} n = {_r(other_n)} (matched)", ANGLES,
                  teaching.specular_lobe(other_n, ANGLES, other, axis="mirror"))
    mark = None
    if lp is not None and lp.n_dot_l > 0.0:
        # The pixel's angle on this axis: alpha itself, or 2 theta for Blinn.
        x = lp.angle_rv if model is SpecularModel.PHONG else 2.0 * lp.angle_nh
        if not math.isnan(x):
            mark = (x, lp.specular_factor)
    out.append(Plot("Specular lobe", "\u03b1 (° from R)", "factor", (own, match), mark, 90.0))
    # Lambert's cosine against the angle between N and L.
    wide = np.linspace(0.0, 180.0, 361)
    lambert = Curve("max(cos, 0)", wide, teaching.lambert(wide))
    mark = (lp.angle_nl, lp.diffuse_factor) if lp is not None else None
    out.append(Plot("Lambert", "∠NL (°)", "factor", (lambert,), mark, 180.0))
    light = scene.lights[light_index] if 0 <= light_index < len(scene.lights) else None
    if light is not None and light.type in (LightType.POINT, LightType.SPOT):
        reach = max(10.0, 1.5 * (lp.distance or 0.0) if lp is not None else 10.0)
        d = np.linspace(0.0, reach, 401)
        k = light.attenuation
        att = Curve(f"1/({_r(k[0])} + {_r(k[1])}·d + {_r(k[2])}·d²)", d,
                    teaching.attenuation_curve(k, d))
        mark = (lp.distance, lp.attenuation) if lp is not None and lp.distance is not None \
            else None
        out.append(Plot("Attenuation", "distance d", "factor", (att,), mark, reach))
    if light is not None and light.type is LightType.SPOT:
        warn = Curve(f"cos(\u03b3)^{_r(light.spot_exponent)}, cutoff "
                     f"{_r(light.spot_cutoff)}°", ANGLES,
                     teaching.warn_falloff(light.spot_exponent, light.spot_cutoff, ANGLES))
        mark = (lp.spot_angle, lp.spot) if lp is not None and lp.spot_angle is not None \
            else None
        out.append(Plot("Warn spot", "\u03b3 (° from the axis)", "factor", (warn,), mark, 90.0))
    return out
