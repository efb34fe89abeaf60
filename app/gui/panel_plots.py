"""Plots panel (implot): the specular lobe with the matching exponent of the
other model and a button converting between them, Lambert's cosine, the
selected light's attenuation and Warn's spot falloff, each marked at the
probed pixel's value. The curves come from app.state.instruments.plots."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from imgui_bundle import hello_imgui, imgui, implot

from app.gui import widgets
from app.model.scene import Shading, SpecularModel
from app.state import instruments
from app.state.state import AppState
from app.teaching import curves as teaching

MARK_COLOUR = imgui.ImVec4(1.0, 0.9, 0.1, 1.0)


def draw(state: AppState) -> None:
    scene = state.scene
    if not scene.objects:
        imgui.text_disabled("No object")
        return
    # The selected object, as the Material and Energy panels (probing an
    # object selects it, app.gui.panel_probe).
    index = state.selected_object
    material = scene.objects[index].material
    probe = state.current_probe()
    if probe is None:
        hint = "; Ctrl+click the view to mark a pixel"
    elif probe.object_index != index:
        hint = f"; the probed pixel is on object {probe.object_index}, not marked"
        probe = None
    else:
        hint = ""
    imgui.push_text_wrap_pos(0.0)
    imgui.text_disabled(f"{widgets.object_name(state, index)}, light {state.selected_light}"
                        + hint)
    imgui.pop_text_wrap_pos()
    _convert_button(state, index)
    drawn = instruments.plots(scene, material, state.selected_light, probe)
    state.plot_marks = {p.title: p.mark for p in drawn}
    height = hello_imgui.em_size(10.0)
    for plot in drawn:
        _plot(plot, height)


def _convert_button(state: AppState, index: int) -> None:
    scene = state.scene
    m = scene.objects[index].material
    model = scene.shading.specular
    if model is SpecularModel.PHONG:
        label = "Convert to Blinn (n -> matching m)"
        target, n = SpecularModel.BLINN, teaching.blinn_exponent_matching_phong(m.shininess)
    else:
        label = "Convert to Phong (m -> matching n)"
        target, n = SpecularModel.PHONG, teaching.phong_exponent_matching_blinn(m.shininess)
    if imgui.button(label):
        shading: Shading = replace(scene.shading, specular=target)
        objects = list(scene.objects)
        objects[index] = replace(objects[index], material=replace(m, shininess=n))
        state.edit(replace(scene, shading=shading, objects=tuple(objects)))
    widgets.help_marker("Same half width at half maximum (app.teaching.curves): the highlight "
                        "keeps its size when the model changes.")


def _plot(plot: instruments.Plot, height: float) -> None:
    flags = implot.Flags_.no_menus | implot.Flags_.no_box_select
    if not implot.begin_plot(f"{plot.title}##plot", imgui.ImVec2(-1, height), flags):
        return
    implot.setup_axes(plot.x_label, plot.y_label)
    # Every curve starts high on the left: the top right is where nothing is drawn.
    implot.setup_legend(implot.Location_.north_east)
    # Attenuation with kc < 1 rises above 1 (to infinity at d = 0 with kc = 0).
    peak = max(float(np.max(c.y[np.isfinite(c.y)], initial=0.0)) for c in plot.curves)
    top = min(max(1.05, peak * 1.05), 10.0)
    implot.setup_axes_limits(0.0, plot.x_max, 0.0, top, imgui.Cond_.always)
    # Curves and the mark grow with the UI scale, like the rest of the view.
    scale = imgui.get_font_size() / 15.0
    for curve in plot.curves:
        implot.plot_line(curve.label, curve.x, curve.y, implot.Spec(line_weight=1.5 * scale))
    if plot.mark is not None:
        # Every colour the item has, so the legend's swatch is the marker's.
        spec = implot.Spec(marker=implot.Marker_.circle, marker_size=5 * scale,
                           line_color=MARK_COLOUR, fill_color=MARK_COLOUR,
                           marker_line_color=MARK_COLOUR, marker_fill_color=MARK_COLOUR)
        implot.plot_scatter(f"pixel ({plot.mark[0]:.1f}, {plot.mark[1]:.3g})",
                            np.array([plot.mark[0]]), np.array([plot.mark[1]]), spec)
    implot.end_plot()
