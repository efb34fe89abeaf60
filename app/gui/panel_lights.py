"""Lights panel: up to eight lights, each showing only the controls its type uses."""

from __future__ import annotations

import math
from dataclasses import replace

from imgui_bundle import imgui

from app.geometry import light_placement
from app.gui import tooltips, widgets
from app.model.scene import MAX_LIGHTS, Light, LightType
from app.state.state import AppState
from app.teaching.curves import ATTENUATION_RANGES

# The range presets, (range in world units, kc, kl, kq) as the combo lists
# them: app.teaching.curves's Ogre3D / LearnOpenGL table, so the light fades out near `range`.
ATTENUATION_TABLE: tuple[tuple[int, float, float, float], ...] = tuple(
    (int(row.range), row.kc, row.kl, row.kq) for row in ATTENUATION_RANGES
)
TYPES = (LightType.AMBIENT, LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT)


def draw(state: AppState) -> None:
    scene = state.scene
    _list(state)
    full = len(scene.lights) >= MAX_LIGHTS
    imgui.begin_disabled(full)
    if imgui.button("Add light"):
        add_light(state)
    imgui.same_line()
    if imgui.button("Duplicate") and scene.lights:
        copy, where = light_placement.duplicate(scene, state.selected_light,
                                                state.selected_object, state.view_aspect)
        original = state.selected_light
        state.edit(replace(scene, lights=(*scene.lights, copy)))
        state.selected_light = len(state.scene.lights) - 1
        state.status = f"Light {state.selected_light}: a copy of light {original}, {where}"
    imgui.end_disabled()
    if full:
        imgui.set_item_tooltip(f"At most {MAX_LIGHTS} lights (OpenGL's GL_MAX_LIGHTS)")
    imgui.same_line()
    imgui.begin_disabled(not scene.lights)
    if imgui.button("Remove") and scene.lights:
        lights = list(scene.lights)
        del lights[state.selected_light]
        state.edit(replace(scene, lights=tuple(lights)))
    imgui.end_disabled()
    if state.scene.lights:
        imgui.separator()
        _editor(state, state.selected_light)


def add_light(state: AppState) -> None:
    """A new point light at a free angle, in view, lighting what the camera sees."""
    scene = state.scene
    light, where = light_placement.new_light(scene, state.selected_object, state.view_aspect)
    state.edit(replace(scene, lights=(*scene.lights, light)))
    state.selected_light = len(state.scene.lights) - 1
    state.status = (f"Light {state.selected_light} added: a point light {where} "
                    f"of the selected object, at {_fmt(light.position)}")


def change_light_type(state: AppState, index: int, kind: LightType) -> None:
    """The light as `kind`, keeping its meaning (app.geometry.light_placement)."""
    before = state.scene.lights[index]
    light = light_placement.change_type(state.scene, index, kind, state.selected_object,
                                        state.view_aspect)
    widgets.set_light(state, index, light, None)
    if kind is LightType.DIRECTIONAL and before.type in (LightType.POINT, LightType.SPOT):
        state.status = (f"Light {index} is now directional, shining the way it did from "
                        f"{_fmt(before.position)} onto the selected object")
    elif kind is LightType.SPOT:
        state.status = (f"Light {index} is now a spot at {_fmt(light.position)}, aimed at the "
                        f"selected object, cutoff {light.spot_cutoff:.0f} deg, p = "
                        f"{light.spot_exponent:g}")
    elif kind is LightType.POINT and before.type is not LightType.SPOT:
        state.status = (f"Light {index} is now a point light at {_fmt(light.position)}, "
                        "where its rays came from")
    else:
        state.status = f"Light {index} is now {kind.value}"


def _fmt(v: tuple[float, float, float]) -> str:
    return f"({v[0]:.2f}, {v[1]:.2f}, {v[2]:.2f})"


def _list(state: AppState) -> None:
    for index, light in enumerate(state.scene.lights):
        imgui.push_id(f"light-row{index}")
        changed, enabled = imgui.checkbox("##on", light.enabled)
        tooltips.tip("light.enabled")
        if changed:
            widgets.edit_light(state, index, enabled=enabled)
        imgui.same_line()
        label = f"Light {index}: {light.type.value}{'' if light.enabled else ' (off)'}"
        chosen, _ = imgui.selectable(label, index == state.selected_light)
        if chosen:
            state.selected_light = index
        imgui.pop_id()


def _editor(state: AppState, index: int) -> None:
    light = state.scene.lights[index]
    imgui.push_id(f"light{index}")
    for kind in TYPES:
        widgets.flow(kind is TYPES[0], kind.value)  # "spot" ran past the edge at 2x
        if imgui.radio_button(kind.value, light.type is kind) and light.type is not kind:
            change_light_type(state, index, kind)
        tooltips.tip("light.type")
    light = state.scene.lights[index]
    changed, colour = widgets.colour("Colour", light.color, "Light", "color", hdr=True)
    tooltips.tip("light.color")
    if changed:
        widgets.edit_light(state, index, color=colour)
    changed, value = widgets.slider("Intensity", light.intensity, "Light", "intensity",
                                    high=10.0, fmt="%.2f")
    tooltips.tip("light.intensity")
    if changed:
        widgets.edit_light(state, index, intensity=value)
    if light.type in (LightType.POINT, LightType.SPOT):
        changed, pos = widgets.drag3("Position", light.position, "Light", "position", 0.02)
        tooltips.tip("light.position")
        if changed:
            widgets.edit_light(state, index, position=pos)
    if light.type in (LightType.DIRECTIONAL, LightType.SPOT):
        label = "Direction" if light.type is LightType.DIRECTIONAL else "Axis"
        changed, d = widgets.drag3(label, light.direction, "Light", "direction", 0.01)
        tooltips.tip("light.direction" if light.type is LightType.DIRECTIONAL else "light.axis")
        # A zero vector has no direction; the loader rejects it, so the GUI must too.
        if changed and math.hypot(*d) > 1e-6:
            widgets.edit_light(state, index, direction=d)
        widgets.help_marker("The way the light travels; the renderer normalises it.")
        if light.type is LightType.DIRECTIONAL:
            _gl_position(state, index, light)
    if light.type is not LightType.AMBIENT:
        changed, amb = widgets.colour("Own ambient", light.ambient, "Light", "ambient",
                                      hdr=True)
        tooltips.tip("light.ambient")
        if changed:
            widgets.edit_light(state, index, ambient=amb)
        widgets.help_marker("GL_AMBIENT of this light: added as Ia ka wherever it shines.")
    if light.type in (LightType.POINT, LightType.SPOT):
        _attenuation(state, index, light)
    if light.type is LightType.SPOT:
        changed, cutoff = widgets.slider("Cutoff", light.spot_cutoff, "Light", "spot_cutoff",
                                         fmt="%.1f deg")
        tooltips.tip("light.spot_cutoff")
        if changed:
            widgets.edit_light(state, index, spot_cutoff=cutoff)
        changed, p = widgets.slider("Warn exponent p", light.spot_exponent, "Light",
                                    "spot_exponent", high=128.0, log=True, fmt="%.2f")
        tooltips.tip("light.spot_exponent")
        if changed:
            widgets.edit_light(state, index, spot_exponent=p)
        widgets.help_marker("Warn's model: I cos^p(gamma) inside the cutoff cone, 0 outside.")
    imgui.pop_id()


def _gl_position(state: AppState, index: int, light: Light) -> None:
    """The same light as the course's code gives it: GL_POSITION's (x, y, z)
    with w = 0 points towards the light, minus the lab's Direction (a teacher
    typing the slide's {1, 1, 1, 0} gets the slide's light). One undo key with
    Direction: both edit the one field."""
    towards = (0.0 - light.direction[0], 0.0 - light.direction[1], 0.0 - light.direction[2])
    changed, typed = widgets.drag3("GL_POSITION, w = 0", towards, "Light", "direction", 0.01)
    tooltips.tip("light.gl_position")
    if changed and math.hypot(*typed) > 1e-6:
        widgets.edit_light(state, index,
                           direction=(0.0 - typed[0], 0.0 - typed[1], 0.0 - typed[2]))


def _attenuation(state: AppState, index: int, light: Light) -> None:
    kc, kl, kq = light.attenuation
    imgui.text("Attenuation 1 / (kc + kl d + kq d^2)")
    new = list(light.attenuation)
    for i, (name, value, high) in enumerate((("kc", kc, 10.0), ("kl", kl, 2.0),
                                             ("kq", kq, 2.0))):
        changed, v = widgets.slider(name, value, "Light", "attenuation", high=high,
                                    log=i > 0, fmt="%.5f")
        tooltips.tip(f"light.{name}")
        if changed:
            new[i] = v
    # kc = kl = kq = 0 divides by zero: keep at least the constant term.
    if tuple(new) != light.attenuation and any(new):
        widgets.edit_light(state, index, attenuation=(new[0], new[1], new[2]))
    current = next((f"range {r}" for r, c, lin, q in ATTENUATION_TABLE
                    if (c, lin, q) == light.attenuation), "custom")
    if light.attenuation == (1.0, 0.0, 0.0):
        current = "none"
    if imgui.begin_combo("Range preset", current):
        if imgui.selectable("none (1, 0, 0)", current == "none")[0]:
            widgets.edit_light(state, index, attenuation=(1.0, 0.0, 0.0))
        for r, c, lin, q in ATTENUATION_TABLE:
            if imgui.selectable(f"range {r}: {c:g}, {lin:g}, {q:g}", current == f"range {r}")[0]:
                widgets.edit_light(state, index, attenuation=(c, lin, q))
        imgui.end_combo()
    tooltips.tip("light.range")
    widgets.help_marker("The Ogre/LearnOpenGL table: the light fades out near that distance.")
