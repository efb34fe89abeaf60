"""Material panel: ka, kd, ks, shininess (logarithmic, or typed), emission,
transmission, and the classic library."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from imgui_bundle import hello_imgui, imgui

from app.gui import tooltips, widgets
from app.memo import last_result
from app.model.limits import clamp
from app.model.materials import LIBRARY, energy_excess
from app.model.scene import Material
from app.state.state import AppState

# The slider spans the exponents a lecture uses, three decades over its width
# (about 10% more n per 2 px at 1x); the box beside it takes any value the
# preset loader accepts.
SHININESS_SLIDER = (1.0, 1000.0)
WARNING_COLOUR = imgui.ImVec4(1.0, 0.75, 0.2, 1.0)
CUSTOM = "custom"  # not one of the classics (the list has them)


@last_result
def library_name(m: Material) -> str | None:
    """The library material `m` is, if it is one (whatever its emission and
    transmission); once per material, not on every frame."""
    return next((e.name for e in LIBRARY if e.material(m.emission, m.transmission) == m), None)


def draw(state: AppState) -> None:
    if not state.scene.objects:
        imgui.text_disabled("No object to edit")
        return
    index = state.selected_object
    m = state.scene.objects[index].material
    imgui.text_disabled(f"of {widgets.object_name(state, index)} (click an object to choose)")
    imgui.push_id(f"material{index}")
    current = library_name(m)
    if imgui.begin_combo("Library", current or CUSTOM, imgui.ComboFlags_.height_large):
        for entry in LIBRARY:
            if imgui.selectable(entry.name, entry.name == current)[0]:
                chosen = entry.material(m.emission, m.transmission)
                widgets.edit_material(state, index, "library", chosen)
        imgui.end_combo()
    tooltips.tip("material.library")
    widgets.help_marker("OpenGL's teapots table (McReynolds & Blythe, Advanced Graphics "
                        "Programming Using OpenGL; devernay.free.fr's materials page).")
    m = state.scene.objects[index].material
    for name, label in (("ka", "ka (ambient)"), ("kd", "kd (diffuse)"), ("ks", "ks (specular)"),
                        ("emission", "ke (emission)"), ("transmission", "t (transmission)")):
        changed, value = widgets.colour(label, getattr(m, name), "Material", name)
        tooltips.tip(f"material.{name}")
        if changed:
            change: dict[str, Any] = {name: value}  # name is one of the colours
            m = replace(m, **change)
            widgets.edit_material(state, index, name, m)
    _shininess(state, index, m)
    if any(m.transmission):
        imgui.push_text_wrap_pos(0.0)
        imgui.text_disabled("Transmissive: drawn over what lies behind as (1 - t)·I + t·"
                            "behind; not an OpenGL material parameter.")
        imgui.pop_text_wrap_pos()
    excess = energy_excess(m)
    if excess:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(WARNING_COLOUR, f"kd + ks > 1 in {', '.join(excess)}: more light "
                           "can leave this surface than arrives.")
        imgui.pop_text_wrap_pos()
    imgui.pop_id()


def _shininess(state: AppState, index: int, m: Material) -> None:
    """A logarithmic slider over SHININESS_SLIDER and a box for a typed n."""
    spacing = imgui.get_style().item_inner_spacing.x
    box = hello_imgui.em_size(4.0)
    imgui.begin_group()
    imgui.set_next_item_width(max(imgui.calc_item_width() - box - spacing, box))
    low, high = SHININESS_SLIDER
    changed, n = widgets.slider("##shininess", m.shininess, "Material", "shininess",
                                low=low, high=high, log=True, fmt="%.1f")
    tooltips.tip("material.shininess")
    imgui.same_line(0, spacing)
    imgui.set_next_item_width(box)
    typed, t = imgui.input_float("##shininess-typed", float(m.shininess), 0.0, 0.0, "%.1f",
                                 imgui.InputTextFlags_.enter_returns_true)
    tooltips.tip("material.shininess")
    imgui.same_line(0, spacing)
    imgui.text("Shininess n")
    imgui.end_group()
    if typed:
        changed, n = True, clamp("Material", "shininess", t)
    if changed and n != m.shininess:
        widgets.edit_material(state, index, "shininess", replace(m, shininess=n))
