"""Shader variants one click away, compiled before they are needed.

A structural change (light type, shading frequency, sides...) needs another
shader variant. Compiling and JIT-ing one on llvmpipe takes about 60 ms: a
visible hitch. While the lab is idle it draws, one per frame, a tiny image of
each scene one click away from the current one, so that the click later finds
its program compiled and its mesh uploaded.

The scenes are made by the same functions the panels' clicks call (a type
change through app.geometry.light_placement, Add light, Remove, Duplicate), so a
neighbour is exactly the scene the click will make; `lightlab bench` measures
what is left (app/gui/bench.py, click_to_frame).
"""

from __future__ import annotations

from dataclasses import replace

from app.geometry import light_placement
from app.model.scene import MAX_LIGHTS, Frequency, Light, LightType, Scene, Sides, SpecularModel

# A tiny target: enough to compile, link and JIT the variant.
WARM_SIZE = 8
# The scene must hold still this long (seconds) before its neighbours are
# compiled: a teacher's pause, not the gap between two quick clicks.
QUIET_S = 0.25
# The Lights panel's attenuation presets: "none" and one row of the table.
SOME_ATTENUATION = (1.0, 0.09, 0.032)


def neighbours(scene: Scene, selected_light: int, selected_object: int = 0,
               aspect: float | None = None) -> list[Scene]:
    """Scenes one structural click away, the likeliest first."""
    s = scene.shading
    out = [replace(scene, shading=replace(s, frequency=f)) for f in Frequency]
    if scene.lights:
        index = min(selected_light, len(scene.lights) - 1)
        for kind in LightType:
            if kind is scene.lights[index].type:
                continue
            light = light_placement.change_type(scene, index, kind, selected_object, aspect)
            out.append(_with_light(scene, index, light))
    out += [replace(scene, shading=replace(s, specular=m)) for m in SpecularModel]
    if len(scene.lights) < MAX_LIGHTS:
        light, _ = light_placement.new_light(scene, selected_object, aspect)
        out.append(replace(scene, lights=(*scene.lights, light)))
    for index, light in enumerate(scene.lights):  # each light's on/off box
        out.append(_with_light(scene, index, replace(light, enabled=not light.enabled)))
    if scene.lights:
        index = min(selected_light, len(scene.lights) - 1)
        light = scene.lights[index]
        lights = list(scene.lights)
        del lights[index]
        out.append(replace(scene, lights=tuple(lights)))  # Remove
        if len(scene.lights) < MAX_LIGHTS:
            copy, _ = light_placement.duplicate(scene, index, selected_object, aspect)
            out.append(replace(scene, lights=(*scene.lights, copy)))  # Duplicate
        if light.type in (LightType.POINT, LightType.SPOT):
            flipped = (1.0, 0.0, 0.0) if light.attenuated else SOME_ATTENUATION
            out.append(_with_light(scene, index, replace(light, attenuation=flipped)))
    out += [replace(scene, shading=replace(s, sides=side)) for side in Sides]
    out.append(replace(scene, shading=replace(s, local_viewer=not s.local_viewer)))
    terms = s.terms
    for name in ("ambient", "diffuse", "specular", "emission"):
        flipped_terms = replace(terms, **{name: not getattr(terms, name)})
        out.append(replace(scene, shading=replace(s, terms=flipped_terms)))
    return out


def _with_light(scene: Scene, index: int, light: Light) -> Scene:
    lights = list(scene.lights)
    lights[index] = light
    return replace(scene, lights=tuple(lights))
