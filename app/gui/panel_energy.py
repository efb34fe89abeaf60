"""Energy budget panel: how the selected object's material divides the light
falling on it, per RGB channel, as one bar each: diffuse (kd), specular (ks),
transmission and absorption (the rest); a warning where the parts exceed the
whole. Transmission is the material's own: edit it in the Material section."""

from __future__ import annotations

from imgui_bundle import imgui

from app.gui import widgets
from app.state.state import AppState
from app.teaching import curves as teaching

PART_COLOURS = {
    "kd": imgui.ImVec4(0.35, 0.6, 1.0, 1.0),
    "ks": imgui.ImVec4(1.0, 0.88, 0.55, 1.0),
    "transmission": imgui.ImVec4(0.3, 0.9, 0.5, 1.0),
    "absorption": imgui.ImVec4(0.25, 0.25, 0.25, 1.0),
    "excess": imgui.ImVec4(1.0, 0.3, 0.2, 1.0),
}
WARNING_COLOUR = imgui.ImVec4(1.0, 0.75, 0.2, 1.0)
# The whole (1.0) spans at most this share of the bar's room, so a small
# excess shows past it; a larger one shrinks the scale so the bar still fits.
WHOLE_SHARE = 0.8


def draw(state: AppState) -> None:
    if not state.scene.objects:
        imgui.text_disabled("No object")
        return
    index = state.selected_object
    budget = teaching.energy_budget(state.scene.objects[index].material)
    imgui.text_disabled(f"of {widgets.object_name(state, index)} (click an object to choose)")
    draw_list = imgui.get_window_draw_list()
    bar_h = imgui.get_text_line_height()
    # Letters R, G, B take the same width; the bars share what is left.
    width = imgui.get_content_region_avail().x - imgui.calc_text_size("R").x \
        - imgui.get_style().item_spacing.x
    unit = width * min(WHOLE_SHARE, 1.0 / max(*budget.total, 1e-9))
    for c, name in enumerate("RGB"):
        imgui.text(name)
        imgui.same_line()
        origin = imgui.get_cursor_screen_pos()
        x = origin.x
        parts = (("kd", budget.diffuse[c]), ("ks", budget.specular[c]),
                 ("transmission", budget.transmission[c]), ("absorption", budget.absorption[c]))
        for part, value in parts:
            w = unit * value
            if w > 0:
                draw_list.add_rect_filled(imgui.ImVec2(x, origin.y),
                                          imgui.ImVec2(x + w, origin.y + bar_h),
                                          imgui.get_color_u32(PART_COLOURS[part]))
            x += w
        red = imgui.get_color_u32(PART_COLOURS["excess"])
        thick = widgets.ui_thickness()
        if budget.over[c]:
            # The part past the whole: outlined, so it reads as "too much".
            draw_list.add_rect(imgui.ImVec2(origin.x + unit, origin.y),
                               imgui.ImVec2(origin.x + unit * budget.total[c], origin.y + bar_h),
                               red, 0.0, thick)
        draw_list.add_line(imgui.ImVec2(origin.x + unit, origin.y - 2),
                           imgui.ImVec2(origin.x + unit, origin.y + bar_h + 2), red, thick)
        imgui.dummy(imgui.ImVec2(width, bar_h))
        if imgui.is_item_hovered():
            imgui.set_tooltip(f"{name}: kd {budget.diffuse[c]:.3f} + ks {budget.specular[c]:.3f}"
                              f" + transmission {budget.transmission[c]:.3f} + absorption "
                              f"{budget.absorption[c]:.3f}")
    for i, part in enumerate(("kd", "ks", "transmission", "absorption")):
        label_w = bar_h + imgui.get_style().item_inner_spacing.x + imgui.calc_text_size(part).x
        if i and imgui.get_content_region_avail().x > label_w + imgui.get_style().item_spacing.x:
            imgui.same_line()
        imgui.color_button(f"##{part}", PART_COLOURS[part], 0, imgui.ImVec2(bar_h, bar_h))
        imgui.same_line(0, imgui.get_style().item_inner_spacing.x)
        imgui.text(part)
    imgui.push_text_wrap_pos(0.0)
    if budget.any_over:
        over = [n for n, o in zip("RGB", budget.over, strict=True) if o]
        imgui.text_colored(WARNING_COLOUR, f"kd + ks + transmission > 1 in {', '.join(over)}: "
                           "the parts exceed the whole (past the red line), more light "
                           "leaves than arrives.")
    imgui.text_disabled("Red line: all the light that arrives (1). Transmission is the "
                        "material's own (Material panel); absorption is what is left.")
    imgui.pop_text_wrap_pos()
