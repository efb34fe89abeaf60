"""Pixel probe panel: why the probed pixel has its colour (docs/instruments.md).

Ctrl+click a pixel of the 3D view (or Ctrl+drag across it); a plain click
still selects objects. The probe holds the surface point under that pixel
(app.teaching.surface_point) and follows it through the camera's moves; when
the point is hidden, out of view or not on the scene any more, the panel says
so in one line. The numbers are app.teaching.probe's (the float64 reference's
terms), beside the GPU's value read back at that pixel by the viewport.
"""

from __future__ import annotations

import math

from imgui_bundle import imgui

from app.model.scene import SpecularModel
from app.state.instruments import VECTOR_COLOURS, lit_lights
from app.state.state import AppState
from app.teaching import equation
from app.teaching.probe import LightProbe, Probe
from app.teaching.surface_point import SurfacePoint, Where

WARNING_COLOUR = imgui.ImVec4(1.0, 0.75, 0.2, 1.0)


_selected_for: list[SurfacePoint | None] = [None]  # the point that last chose the object


def follow_probe(state: AppState) -> None:
    """Probing a pixel selects the object under it, once per new point, so the
    Material, Energy and Plots panels all show that object; a later click on
    another object still selects that one (the probe following its point
    through a zoom selects nothing again)."""
    result = state.current_probe()
    if result is None or state.probe_point == _selected_for[0]:
        return
    _selected_for[0] = state.probe_point
    if 0 <= result.object_index < len(state.scene.objects):
        state.selected_object = result.object_index


def draw(state: AppState) -> None:
    # Every line wraps at the panel's edge (at 2x UI scale the sums do not fit).
    imgui.push_text_wrap_pos(0.0)
    try:
        _draw(state)
    finally:
        imgui.pop_text_wrap_pos()


def _draw(state: AppState) -> None:
    result = state.current_probe()
    if state.probe_pixel is None and state.probe_point is None:
        imgui.text_wrapped("Ctrl+click a pixel of the 3D view (Ctrl+drag to sweep): the "
                           "equation there, term by term, with the reference's and the "
                           "GPU's value. The probe holds that point of the surface "
                           "through a zoom or an orbit.")
        return
    if state.probe_pixel is not None:
        x, y = state.probe_pixel
        imgui.text(f"Pixel ({x}, {y})")
    else:
        imgui.text("Probe")
    imgui.same_line()
    if imgui.small_button("Clear probe"):
        state.clear_probe()
        return
    _, state.show_vectors = imgui.checkbox("Vectors in the view", state.show_vectors)
    if result is None:
        place = state.probe_place
        # Where the point has gone, in one line; never the numbers of another point.
        imgui.text_disabled(place.where.value if place is not None
                            and place.where is not Where.SHOWN else "probing...")
        return
    _light_choice(state)
    point = result.at_pixel
    imgui.text(f"object {result.object_index}, triangle {result.triangle}, "
               f"{result.frequency.value} shading")
    imgui.text(f"P = {_v(point.point)}")
    imgui.text(f"N = {_v(point.normal)}{'' if point.front_facing else '  (back face)'}")
    imgui.text(f"V = {_v(point.view)}")
    for lp in point.lights:
        _light_table(result, lp, lp.index == state.selected_light)
    imgui.separator()
    imgui.text(f"emission {_c(point.emission)}   ambient {_c(point.ambient)}")
    imgui.text(f"diffuse {_c(point.diffuse)}   specular {_c(point.specular)}")
    imgui.text(f"sum {_c(point.total)}")
    clipped = [c for c, f in zip("RGB", result.clipped, strict=True) if f]
    if clipped:
        imgui.same_line()
        imgui.text_colored(WARNING_COLOUR, f"clipped in {', '.join(clipped)}")
    imgui.separator()
    imgui.text_disabled(equation.equation_symbols(result.specular_model))
    imgui.push_text_wrap_pos(0.0)
    imgui.text(equation.equation_text(result))
    imgui.pop_text_wrap_pos()
    imgui.separator()
    imgui.text(f"reference {_c(result.reference)}  = {result.reference_u8} / 255")
    if result.gpu is None:
        imgui.text_disabled("GPU: read when the view holds still")
    else:
        gpu8 = tuple(round(255 * c) for c in result.gpu)
        imgui.text(f"GPU       {_c(result.gpu)}  = {gpu8} / 255")
        diff = result.gpu_difference
        if diff is not None:
            worst = max(abs(d) for d in diff) * 255
            imgui.text(f"GPU - reference: {_c(diff, 4)} (max {worst:.2f}/255)")


def _light_choice(state: AppState) -> None:
    lit = lit_lights(state.scene)
    if not lit:
        return
    current = state.selected_light if state.selected_light in lit else lit[0]
    imgui.set_next_item_width(imgui.get_content_region_avail().x * 0.5)
    if imgui.begin_combo("Vectors of", f"light {current}"):
        for i in lit:
            if imgui.selectable(f"light {i}: {state.scene.lights[i].type.value}",
                                i == current)[0]:
                state.selected_light = i
        imgui.end_combo()


def _light_table(result: Probe, lp: LightProbe, selected: bool) -> None:
    flags = imgui.TreeNodeFlags_.default_open if selected else 0
    if not imgui.tree_node_ex(f"light {lp.index} ({lp.type.value})##probe{lp.index}", flags):
        return
    for name, vec in (("L", lp.L), ("N", lp.N), ("R", lp.R), ("H", lp.H)):
        if name == "H" and result.specular_model is not SpecularModel.BLINN:
            continue
        imgui.text_colored(imgui.ImVec4(*VECTOR_COLOURS[name], 1.0), name)
        imgui.same_line()
        imgui.text(f"= {_v(vec)}")
    imgui.text(f"N·L = {lp.n_dot_l:.4f} ({_deg(lp.angle_nl)})")
    imgui.text(f"R·V = {lp.r_dot_v:.4f} ({_deg(lp.angle_rv)})")
    imgui.text(f"N·H = {lp.n_dot_h:.4f} ({_deg(lp.angle_nh)})")
    if lp.distance is not None:
        imgui.text(f"d = {lp.distance:.4f}, att = {lp.attenuation:.4f}")
    if lp.spot_angle is not None:
        imgui.text(f"\u03b3 = {_deg(lp.spot_angle)}, spot = {lp.spot:.4f}")
    imgui.text(f"diffuse factor {lp.diffuse_factor:.4f}, specular factor "
               f"{lp.specular_factor:.4f}")
    imgui.text(f"ambient {_c(lp.ambient)} diffuse {_c(lp.diffuse)}")
    imgui.text(f"specular {_c(lp.specular)}")
    imgui.tree_pop()


def _v(v: tuple[float, float, float]) -> str:
    return f"({v[0]:+.3f}, {v[1]:+.3f}, {v[2]:+.3f})"


def _c(v: tuple[float, float, float], digits: int = 3) -> str:
    return "(" + ", ".join(f"{c:.{digits}f}" for c in v) + ")"


def _deg(a: float) -> str:
    return "no angle" if math.isnan(a) else f"{a:.2f}°"
