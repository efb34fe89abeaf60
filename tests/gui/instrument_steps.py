"""The teaching instruments' steps for tests/gui/driver.py (issue 7): each
drives one instrument in the real window as a user would and records what
the GUI showed; tests/gui/test_gui_instruments.py compares it with the
reference, app.teaching.probe, app.teaching.termviews and app.teaching.codegen."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
from imgui_bundle import imgui

from app.gui.app import Lab
from app.scenefiles import presets
from app.state.instruments import SplitMode, TermMode
from app.state.state import load_preset
from app.teaching import probe as probing
from app.teaching.equation import equation_text
from tests.gui.frames import Ctx, view_pixels
from tests.gui.screen import shown_text
from tests.scenes import with_material


def clean_scene(ctx: Ctx, lab: Lab, name: str = "phong-full") -> None:
    """A known scene and nothing over the view: no glyphs, probe, split or term view."""
    state = lab.state
    state.edit(load_preset(name))
    state.selected_object = state.selected_light = 0
    state.show_glyphs = state.show_labels = False
    state.probe_pixel = None
    state.split_mode, state.term_mode = SplitMode.OFF, TermMode.OFF
    state.split_difference = False
    ctx.yield_(3)


def highlight_pixel(lab: Lab) -> tuple[int, int]:
    """A pixel on object 0 with some specular in it, found with app.teaching.probe."""
    w, h = lab.viewport.size if lab.viewport else (1, 1)
    best, best_s = (w // 2, h // 2), -1.0
    for y in range(h // 6, 5 * h // 6, 16):
        for x in range(w // 6, 5 * w // 6, 16):
            p = probing.probe(lab.state.scene, w, h, x, y)
            if p is None or p.object_index != 0 or any(p.clipped):
                continue
            s = max(p.at_pixel.specular)
            if 0.05 < s < 0.6 and s > best_s:
                best, best_s = (x, y), s
    return best


def ctrl_click(ctx: Ctx, x: float, y: float) -> None:
    ctx.mouse_move_to_pos(imgui.ImVec2(x + 0.5, y + 0.5))
    ctx.key_down(imgui.Key.mod_ctrl)
    ctx.mouse_click(0)
    ctx.key_up(imgui.Key.mod_ctrl)
    ctx.yield_(3)


def step_probe(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    clean_scene(ctx, lab)
    state = lab.state
    camera_before = state.scene.camera
    selected_before = state.selected_object
    x, y = highlight_pixel(lab)
    state.show_vectors = False
    ctx.yield_(3)
    without = view_pixels(ctx, lab)
    state.show_vectors = True
    ctrl_click(ctx, x, y)
    ctx.set_ref("//Controls")
    ctx.item_open("Pixel probe")
    ctx.yield_(3)
    panel_text = shown_text(ctx)  # what the panel shows, as ImGui drew it
    with_vectors = view_pixels(ctx, lab)
    result = state.probe
    w, h = lab.viewport.size if lab.viewport else (1, 1)
    scene_file = out / "probe-scene.toml"
    scene_file.write_text(presets.dumps(state.scene))
    data: dict[str, Any] = {
        "pixel": state.probe_pixel, "asked": [x, y], "size": [w, h],
        "scene": str(scene_file), "panel_text": panel_text,
        "camera_kept": state.scene.camera == camera_before,
        "selection_kept": state.selected_object == selected_before,
        "arrow_pixels": int((np.abs(with_vectors.astype(int) - without.astype(int))
                             .max(axis=-1) > 30).sum()),
    }
    if result is not None:
        lp = result.at_pixel.lights[0]
        data.update({
            "reference": result.reference, "gpu": result.gpu,
            "equation": equation_text(result), "object": result.object_index,
            "total": result.at_pixel.total, "specular": result.at_pixel.specular,
            "n_dot_l": lp.n_dot_l, "r_dot_v": lp.r_dot_v, "angle_nl": lp.angle_nl,
            "angle_rv": lp.angle_rv, "distance": lp.distance, "attenuation": lp.attenuation,
            "diffuse_factor": lp.diffuse_factor, "specular_factor": lp.specular_factor,
            "light_index": lp.index,
        })
    return data


def step_plots(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """After step_probe: the plots are marked at the probed pixel's values."""
    state = lab.state
    ctx.set_ref("//Controls")
    ctx.item_close("Pixel probe")
    ctx.item_open("Plots")
    ctx.yield_(3)
    marks = {k: list(v) if v is not None else None for k, v in state.plot_marks.items()}
    m = state.scene.objects[0].material
    model_before, n_before = state.scene.shading.specular.value, m.shininess
    ctx.item_click("**/Convert to Blinn (n -> matching m)")
    ctx.yield_(3)
    after = state.scene
    converted = {"model": after.shading.specular.value,
                 "n": after.objects[0].material.shininess}
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    ctx.yield_(3)
    ctx.item_close("Plots")
    return {"marks": marks, "model_before": model_before, "n_before": n_before,
            "converted": converted,
            "undone": state.scene.objects[0].material.shininess == n_before,
            "material": asdict(m), "light": state.selected_light}


def step_split(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    clean_scene(ctx, lab)
    state = lab.state
    ctx.set_ref("//Controls")
    ctx.item_open("Split and term views")
    ctx.combo_click("Split view/gouraud | phong")
    ctx.yield_(3)
    mode = state.split_mode.value
    w, h = lab.viewport.size if lab.viewport else (1, 1)
    # Drag the line from the middle to a third of the view.
    ctx.mouse_move_to_pos(imgui.ImVec2(0.5 * w, 0.5 * h))
    ctx.mouse_down(0)
    ctx.mouse_move_to_pos(imgui.ImVec2(w / 3.0, 0.5 * h))
    ctx.mouse_up(0)
    ctx.yield_(3)
    camera_kept = state.scene.camera == load_preset("phong-full").camera
    split = view_pixels(ctx, lab)
    np.save(out / "split.npy", split)
    ctx.item_check("**/Difference |A - B|")
    ctx.yield_(3)
    difference = view_pixels(ctx, lab)
    np.save(out / "difference.npy", difference)
    ctx.item_uncheck("**/Difference |A - B|")
    ctx.combo_click("Split view/off")
    ctx.yield_(3)
    (out / "split-scene.toml").write_text(presets.dumps(state.scene))
    return {"mode": mode, "split_x": state.split_x, "size": [w, h],
            "camera_kept": camera_kept, "gain": state.difference_gain,
            "split": str(out / "split.npy"), "difference": str(out / "difference.npy"),
            "scene": str(out / "split-scene.toml")}


def step_termview(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    clean_scene(ctx, lab)
    state = lab.state
    ctx.set_ref("//Controls")
    ctx.item_open("Split and term views")
    files = {}
    for mode in (TermMode.N_DOT_L, TermMode.R_DOT_V, TermMode.OVEREXPOSURE):
        ctx.combo_click(f"Term view/{mode.value}")
        ctx.yield_(3)
        name = mode.name.lower()
        np.save(out / f"term-{name}.npy", view_pixels(ctx, lab))
        files[name] = str(out / f"term-{name}.npy")
    chosen = state.term_mode.value
    ctx.combo_click(f"Term view/{TermMode.OFF.value}")
    ctx.item_close("Split and term views")
    ctx.yield_(3)
    # The overexposure view needs something overexposed: phong-full's sphere
    # highlight clips? Record the scene as drawn.
    (out / "term-scene.toml").write_text(presets.dumps(state.scene))
    return {"files": files, "light": state.term_light, "last_mode": chosen,
            "marker": list(state.marker_colour), "scene": str(out / "term-scene.toml")}


def step_normals(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    clean_scene(ctx, lab)
    ctx.set_ref("//Controls")
    ctx.item_open("View and classroom")
    before = view_pixels(ctx, lab)
    ctx.item_check("**/Show normals")
    ctx.yield_(3)
    shown = lab.state.show_normals
    after = view_pixels(ctx, lab)
    ctx.item_uncheck("**/Show normals")
    ctx.yield_(3)
    again = view_pixels(ctx, lab)
    changed = int((np.abs(after.astype(int) - before.astype(int)).max(axis=-1) > 30).sum())
    return {"shown": shown, "changed_pixels": changed,
            "back": bool(np.array_equal(again, before))}


def step_code_view(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    clean_scene(ctx, lab)
    state = lab.state
    ctx.set_ref("//Controls")
    ctx.item_close("View and classroom")
    ctx.item_open("Code view")
    ctx.yield_(3)
    c_text = state.code_view_text
    ctx.item_click("**/Copy##Fixed-function C")
    ctx.yield_(2)
    clipboard = imgui.get_clipboard_text()
    c_shown = shown_text(ctx)
    ctx.item_click("**/GLSL fragment")
    ctx.yield_(3)
    glsl = state.code_view_text
    glsl_shown = shown_text(ctx)
    sources = lab.viewport.sources if lab.viewport else None
    ctx.item_close("Code view")
    (out / "code-scene.toml").write_text(presets.dumps(state.scene))
    return {"c": c_text, "clipboard": clipboard, "glsl": glsl,
            "c_shown": c_shown, "glsl_shown": glsl_shown,
            "variant_fragment": sources[2] if sources else None,
            "scene": str(out / "code-scene.toml")}


def _with_material(ctx: Ctx, lab: Lab, kd: tuple[float, float, float],
                   ks: tuple[float, float, float]) -> None:
    lab.state.edit(with_material(lab.state.scene, kd=kd, ks=ks))
    ctx.yield_(3)


def step_energy(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Energy budget panel's text for a chrome-like material (kd + ks > 1
    in every channel), then for one within budget (the control)."""
    clean_scene(ctx, lab)
    ctx.set_ref("//Controls")
    ctx.item_open("Energy budget")
    shown = {}
    for name, kd, ks in (("over", (0.8, 0.8, 0.8), (0.6, 0.6, 0.6)),
                         ("red_over", (0.8, 0.3, 0.3), (0.5, 0.5, 0.5)),
                         ("within", (0.5, 0.4, 0.3), (0.3, 0.3, 0.3))):
        _with_material(ctx, lab, kd, ks)
        shown[name] = {"kd": kd, "ks": ks, "text": shown_text(ctx),
                       "object": lab.state.selected_object}
    ctx.item_close("Energy budget")
    for _ in range(3):
        ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    ctx.yield_(2)
    return {"shown": shown}


STEPS: tuple[tuple[str, Callable[[Ctx, Lab, Path], dict[str, Any]]], ...] = (
    ("probe", step_probe),
    ("plots", step_plots),
    ("split", step_split),
    ("termview", step_termview),
    ("normals", step_normals),
    ("code_view", step_code_view),
    ("energy", step_energy),
)
