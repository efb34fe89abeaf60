"""Small ImGui helpers shared by the panels: every slider's range comes from
app.model.limits, so the GUI cannot produce a scene the preset loader would reject."""

from __future__ import annotations

from collections.abc import Callable
from enum import Enum
from typing import Any, TypeVar

from imgui_bundle import imgui

from app.gui import tooltips
from app.model import paths
from app.model.limits import clamp, control_range
from app.model.scene import Light, Material, Vec3
from app.state.state import AppState

E = TypeVar("E", bound=Enum)


def _vec(v: list[float] | tuple[float, ...]) -> Vec3:
    return (float(v[0]), float(v[1]), float(v[2]))


def _clamp3(v: Vec3, owner: str, name: str) -> Vec3:
    return _vec([clamp(owner, name, x) for x in v])


def colour(label: str, value: Vec3, owner: str, name: str, *,
           hdr: bool = False) -> tuple[bool, Vec3]:
    flags = imgui.ColorEditFlags_.float
    if hdr:
        flags |= imgui.ColorEditFlags_.hdr
    # Three number fields in a narrow row cut "0.000" to "0.0" (2x in a 960 x
    # 540 window): there, the swatch alone, whose picker shows the numbers.
    style = imgui.get_style()
    swatch = imgui.get_frame_height() + 3 * style.item_inner_spacing.x
    field = (imgui.calc_item_width() - swatch) / 3
    if field < imgui.calc_text_size("0.000").x + 2 * style.frame_padding.x:
        flags |= imgui.ColorEditFlags_.no_inputs
    # ImGui sizes the picker by the font (12 frame heights wide, with a side
    # preview): at 2.5x and 3x it is taller than a 720 px window. Capped at
    # the window's height it scrolls instead of running off the bottom.
    display = imgui.get_io().display_size
    margin = imgui.get_style().display_safe_area_padding.y + 8.0
    imgui.set_next_window_size_constraints(
        imgui.ImVec2(0.0, 0.0), imgui.ImVec2(display.x, max(100.0, display.y - 2 * margin)))
    changed, new = imgui.color_edit3(label, list(value), flags)
    # Clamped only when edited: nine colour fields a frame, each clamped, cost
    # a share of the frame's time with nothing changing.
    return changed, _clamp3(_vec(new), owner, name) if changed else value


# A slider's value is drawn over its grab; an opaque light grab under white
# digits hides the one it sits on. Half-transparent, the digit keeps its contrast.
GRAB_ALPHA = 0.45


def projector_style() -> None:
    """Opaque popups, menus and tooltips: see-through ones over the 3D view
    cannot be read on a projector. Slider grabs the value reads through."""
    style = imgui.get_style()
    for col in (imgui.Col_.popup_bg, imgui.Col_.window_bg):
        c = style.color_(col)
        style.set_color_(col, imgui.ImVec4(c.x, c.y, c.z, 1.0))
    # Title bars too: hello_imgui's theme has a half-transparent active one
    # (black at 0.47), and the side panel's controls read through the title
    # of the Exercise window or a dialog lying over it. Each is blended once
    # over the window background, so it looks as before over a plain window.
    bg = style.color_(imgui.Col_.window_bg)
    for col in (imgui.Col_.title_bg, imgui.Col_.title_bg_active, imgui.Col_.title_bg_collapsed):
        c = style.color_(col)
        a = c.w
        style.set_color_(col, imgui.ImVec4(c.x * a + bg.x * (1 - a), c.y * a + bg.y * (1 - a),
                                           c.z * a + bg.z * (1 - a), 1.0))
    for col in (imgui.Col_.slider_grab, imgui.Col_.slider_grab_active):
        c = style.color_(col)
        style.set_color_(col, imgui.ImVec4(c.x, c.y, c.z, GRAB_ALPHA))


# A hovered or dragged plot axis gets ImPlot's band over the axis: by default
# the button colour, a solid bar the tick labels read badly through. Faint,
# it still shows which axis the wheel or a drag will move.
AXIS_BAND = imgui.ImVec4(1.0, 1.0, 1.0, 0.06)


def typing_takes_the_queue() -> None:
    """Each frame, before ImGui reads the next frame's input. ImGui trickles
    queued input, a key change or a character a frame, so that a click
    shorter than a frame is not lost; typing into a text field under load (a
    path at 20 ms a key, frames at 60 ms) then fell seconds behind the keys.
    While a field takes text, the whole queue is taken each frame (the
    characters keep their order in it)."""
    io = imgui.get_io()
    io.config_input_trickle_event_queue = not io.want_text_input


def plot_style() -> None:
    """ImPlot's side of the projector style (its context exists once the runner started)."""
    from imgui_bundle import implot

    if implot.get_current_context() is None:  # a window without the plots add-on
        return
    style = implot.get_style()
    for col in (implot.Col_.axis_bg_hovered, implot.Col_.axis_bg_active):
        style.set_color_(col, AXIS_BAND)


def drag3(label: str, value: Vec3, owner: str, name: str, speed: float = 0.01) -> tuple[bool, Vec3]:
    """Three drag fields named x, y, z under `label` (so tests and the ID
    stack tool can address one: "Position/##x"), then the label."""
    low, high = control_range(owner, name)
    new = list(value)
    changed = False
    width = imgui.calc_item_width()
    spacing = imgui.get_style().item_inner_spacing.x
    imgui.begin_group()
    imgui.push_id(label)
    for i, axis in enumerate("xyz"):
        if i:
            imgui.same_line(0, spacing)
        imgui.set_next_item_width((width - 2 * spacing) / 3)
        c, new[i] = imgui.drag_float(f"##{axis}", new[i], speed, low, high, "%.3f",
                                     imgui.SliderFlags_.always_clamp)
        changed |= c
    imgui.pop_id()
    imgui.same_line(0, spacing)
    imgui.text(label.split("##")[0])
    imgui.end_group()
    return changed, _clamp3(_vec(new), owner, name) if changed else value


def slider(label: str, value: float, owner: str, name: str, *, high: float | None = None,
           low: float | None = None, log: bool = False, fmt: str = "%.3f") -> tuple[bool, float]:
    field_low, field_high = control_range(owner, name)
    lo = field_low if low is None else max(low, field_low)
    hi = field_high if high is None else min(high, field_high)
    flags = imgui.SliderFlags_.always_clamp
    if log:
        flags |= imgui.SliderFlags_.logarithmic | imgui.SliderFlags_.no_round_to_format
    changed, new = imgui.slider_float(label, float(value), lo, hi, fmt, flags)
    return changed, float(min(max(new, lo), hi))


def enum_combo(label: str, value: E, choices: type[E],
               name: Callable[[E], str] = lambda e: str(e.value)) -> E:
    """A combo over an Enum's members; returns the chosen one (or `value`)."""
    if imgui.begin_combo(label, name(value)):
        for member in choices:
            if imgui.selectable(name(member), member is value)[0]:
                value = member
        imgui.end_combo()
    return value


def help_marker(text: str) -> None:
    imgui.same_line()
    imgui.text_disabled("(?)")
    tooltips.show(text)


# ---------------------------------------------------------------- edits


def edit_light(state: AppState, index: int, **changes: Any) -> None:
    _edit(state, ("lights", index), changes)


def set_light(state: AppState, index: int, light: Light, key: str | None) -> None:
    state.edit(paths.replaced(state.scene, f"lights[{index}]", light), key=key)


def edit_object(state: AppState, index: int, **changes: Any) -> None:
    _edit(state, ("objects", index), changes)


def edit_material(state: AppState, index: int, key: str, material: Material) -> None:
    """The object's whole material, keyed by the field the control edits
    (`key`: "kd", or "library" for a classic material's four at once)."""
    state.edit(paths.replaced(state.scene, f"objects[{index}].material", material),
               key=f"objects[{index}].material.{key}")


def edit_transform(state: AppState, index: int, **changes: Any) -> None:
    _edit(state, ("objects", index, "transform"), changes)


def _edit(state: AppState, owner: tuple[str | int, ...], changes: dict[str, Any]) -> None:
    """Fields of one light, object or transform changed: one field is
    AppState.edit_field (its path is the undo key); several at once (a mesh
    and its resolution) are one step keyed by their names together."""
    if len(changes) == 1:
        ((name, value),) = changes.items()
        state.edit_field(paths.text((*owner, name)), value)
        return
    scene = state.scene
    for name, value in changes.items():
        scene = paths.replaced(scene, paths.text((*owner, name)), value, "edit")
    state.edit(scene, key=paths.text((*owner, "+".join(sorted(changes)))))


def object_name(state: AppState, index: int) -> str:
    """How the panels name an object: its number and mesh ("object 1: teapot")."""
    objects = state.scene.objects
    return f"object {index}: {objects[index].mesh}" if 0 <= index < len(objects) \
        else f"object {index}"


def ui_thickness() -> float:
    """A line's width in the window's pixels: 2 px at 1x, growing with the UI
    scale (the font's size), so lines stay visible on a projector."""
    return max(2.0, imgui.get_font_size() / 7.5)


def flow(first: bool, label: str) -> None:
    """Before a checkbox or radio button in a row: stay on the line if it
    fits, else start a new one (a row cut at the panel's edge at 2x UI scale
    hid its last choice)."""
    if first:
        return
    style = imgui.get_style()
    width = imgui.get_frame_height() + style.item_inner_spacing.x \
        + imgui.calc_text_size(label.split("##")[0]).x
    right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
    if imgui.get_item_rect_max().x + style.item_spacing.x + width <= right:
        imgui.same_line()
