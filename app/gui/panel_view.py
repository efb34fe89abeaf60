"""View panel: glyphs, screenshots, the light animation and the classroom options."""

from __future__ import annotations

from imgui_bundle import imgui

from app.gui import widgets
from app.state import settings
from app.state.state import SHOT_SIZES, AppState, ShotSize

UI_SCALES = settings.SCALES


def draw(state: AppState) -> None:
    _, state.show_glyphs = imgui.checkbox("Show light glyphs", state.show_glyphs)
    imgui.set_item_tooltip("Point: sphere, directional: arrow, spot: cone at its cutoff. "
                           "Never in screenshots.")
    _, state.show_labels = imgui.checkbox("Show labels", state.show_labels)
    imgui.set_item_tooltip("The text under each object (\"n = 5\"), from the scene or the "
                           "lecture's step: hide it to let the class guess first.")
    _, state.motion_resolution = imgui.checkbox("Lower resolution while moving",
                                                state.motion_resolution)
    imgui.set_item_tooltip("Keeps drags and the orbiting light smooth on a slow renderer; "
                           "a still frame and every screenshot are always full resolution.")
    _, state.show_normals = imgui.checkbox("Show normals", state.show_normals)
    imgui.set_item_tooltip("The vertex normals the lighting uses (face normals in flat "
                           "shading), as short lines. Never in screenshots.")
    if state.show_normals:
        imgui.same_line()
        imgui.set_next_item_width(imgui.get_content_region_avail().x)
        _, state.normal_length = imgui.slider_float("##normal-length", state.normal_length,
                                                    0.02, 0.5, "length %.2f")
    if imgui.button("Screenshot (F12)"):
        state.want_screenshot = True
    imgui.same_line()
    imgui.set_next_item_width(imgui.get_content_region_avail().x)
    state.shot_size = widgets.enum_combo("##shot-size", state.shot_size, ShotSize, _size_label)
    _, state.animate_light = imgui.checkbox("Orbit the light", state.animate_light)
    imgui.same_line()
    imgui.set_next_item_width(imgui.get_content_region_avail().x)
    _, state.animation_speed = imgui.slider_float("##speed", state.animation_speed, -180.0,
                                                  180.0, "%.0f deg/s")
    imgui.set_item_tooltip("Turns the selected light about the camera target's vertical axis")
    imgui.set_next_item_width(imgui.get_content_region_avail().x * 0.5)
    if imgui.begin_combo("UI scale", f"{state.ui_scale:g}x"):
        for s in UI_SCALES:
            if imgui.selectable(f"{s:g}x", s == state.ui_scale)[0]:
                state.ui_scale = s
        imgui.end_combo()
    if imgui.button("Presentation (Tab)"):
        state.presentation = True
    imgui.same_line()
    if imgui.button("Full screen (F11)"):
        state.want_fullscreen_toggle = True


def _size_label(size: ShotSize) -> str:
    wh = SHOT_SIZES[size]
    return "view size" if wh is None else f"{wh[0]} x {wh[1]}"
