"""Split and term views panel: the 3D view divided between two shading
settings (or their amplified difference), and the term views: N.L, R.V or
N.H of one light in false colour, or the pixels that clipped in a marker
colour. The viewport draws them on the GPU (docs/instruments.md)."""

from __future__ import annotations

from imgui_bundle import imgui

from app.gui import widgets
from app.state.instruments import SplitMode, TermMode, lit_lights
from app.state.state import AppState, preset_names
from app.teaching.termviews import COOLWARM


def draw(state: AppState) -> None:
    imgui.set_next_item_width(imgui.get_content_region_avail().x * 0.6)
    state.split_mode = widgets.enum_combo("Split view", state.split_mode, SplitMode)
    widgets.help_marker("Left of the line the first setting, right of it the second; "
                        "drag the line in the view.")
    if state.split_mode is SplitMode.SCENE_PRESET:
        imgui.set_next_item_width(imgui.get_content_region_avail().x * 0.6)
        if imgui.begin_combo("Preset (right)", state.split_preset):
            for name in preset_names():
                if imgui.selectable(name, name == state.split_preset)[0]:
                    state.split_preset = name
            imgui.end_combo()
    if state.split_mode is not SplitMode.OFF:
        _, state.split_x = imgui.slider_float("Line", state.split_x, 0.0, 1.0, "%.2f")
        _, state.split_difference = imgui.checkbox("Difference |A - B|", state.split_difference)
        if state.split_difference:
            imgui.same_line()
            imgui.set_next_item_width(imgui.get_content_region_avail().x)
            _, state.difference_gain = imgui.slider_float("##gain", state.difference_gain,
                                                          1.0, 64.0, "gain %.0fx")
    imgui.separator()
    imgui.set_next_item_width(imgui.get_content_region_avail().x * 0.6)
    state.term_mode = widgets.enum_combo("Term view", state.term_mode, TermMode)
    widgets.help_marker("N.L, R.V, N.H: the signed cosine, blue -1, grey 0 (the "
                        "terminator), red +1 (app.teaching.termviews' cool-warm map), at each "
                        "pixel's own point. Overexposure: the pixels whose sum before "
                        "clamping exceeded 1.")
    if state.term_mode in (TermMode.N_DOT_L, TermMode.R_DOT_V, TermMode.N_DOT_H):
        _colour_key()
        lit = lit_lights(state.scene)
        if not lit:
            imgui.text_disabled("no directional, point or spot light on")
        else:
            if state.term_light not in lit:
                state.term_light = lit[0]
            imgui.set_next_item_width(imgui.get_content_region_avail().x * 0.6)
            if imgui.begin_combo("Of light", f"light {state.term_light}"):
                for i in lit:
                    label = f"light {i}: {state.scene.lights[i].type.value}"
                    if imgui.selectable(label, i == state.term_light)[0]:
                        state.term_light = i
                imgui.end_combo()
    elif state.term_mode is TermMode.OVEREXPOSURE:
        changed, colour = imgui.color_edit3("Marker", list(state.marker_colour))
        if changed:
            state.marker_colour = (colour[0], colour[1], colour[2])


def _colour_key() -> None:
    """The false colours' key: app.teaching.termviews.COOLWARM from -1 to +1."""
    draw = imgui.get_window_draw_list()
    origin = imgui.get_cursor_screen_pos()
    width = imgui.get_content_region_avail().x * 0.6
    height = imgui.get_text_line_height()
    step = width / (len(COOLWARM) - 1)
    for i in range(len(COOLWARM) - 1):
        (r0, g0, b0), (r1, g1, b1) = COOLWARM[i], COOLWARM[i + 1]
        left = imgui.get_color_u32(imgui.ImVec4(float(r0), float(g0), float(b0), 1.0))
        right = imgui.get_color_u32(imgui.ImVec4(float(r1), float(g1), float(b1), 1.0))
        draw.add_rect_filled_multi_color(imgui.ImVec2(origin.x + i * step, origin.y),
                                         imgui.ImVec2(origin.x + (i + 1) * step,
                                                      origin.y + height),
                                         left, right, right, left)
    imgui.dummy(imgui.ImVec2(width, height))
    imgui.same_line()
    imgui.text("-1 ... 0 ... +1")
