"""The teacher's third walk (issue 28), in the real window:

    python tests/gui/walk_driver.py OUT_DIR

- the default scene opens with no energy warning in the Material panel;
- a directional light shows GL_POSITION (x, y, z, 0) beside Direction, and
  typing the slide's numbers there gives the slide's light;
- the Code view at 2x: light.c's long glOrtho line scrolls sideways with
  Shift + wheel, and with Wrap lines nothing is beyond the box's edge;
- the side panel's edge drags wider;
- a light's marker at the view's edge never covers the probe's angles;
- specular-falloff's spheres carry their labels in the view.

Results go to OUT_DIR/walk.json; tests/gui/test_walk.py asserts on them.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402

from app.gui import view_labels  # noqa: E402
from app.gui.app import PANEL_WINDOW, VIEW_WINDOW, Lab  # noqa: E402
from app.model.scene import Light, LightType  # noqa: E402
from app.state.state import load_preset  # noqa: E402
from tests.gui.frames import Ctx  # noqa: E402
from tests.gui.screen import shown_text, view_on_screen, window_pixels  # noqa: E402
from tests.gui.steps_loop import run_steps, settle, start_lab  # noqa: E402

WINDOW = (1280, 720)
DRAWN: list[tuple[str, tuple[float, float, float, float]]] = []  # view_labels.label's boxes


def _record_labels() -> None:
    real = view_labels.label

    def label(draw_list: Any, x: float, y: float, colour: int, text: str,
              inside: Any = None) -> Any:
        box = real(draw_list, x, y, colour, text, inside)
        DRAWN.append((text, box))
        return box

    view_labels.label = label  # type: ignore[assignment]


def _open(ctx: Ctx, lab: Lab, preset: str) -> None:
    lab.state.replace_document(load_preset(preset), preset_name=preset, path=None, status="")
    settle(ctx)


def step_start_energy(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    ctx.set_ref(f"//{PANEL_WINDOW}")
    ctx.item_open("Material")
    text = shown_text(ctx)
    ctx.item_close("Material")
    return {"preset": lab.state.preset_name, "material_shown": "Shininess" in text,
            "warning": "kd + ks > 1" in text}


def step_gl_position(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    _open(ctx, lab, "course-init")
    ctx.set_ref(f"//{PANEL_WINDOW}")
    ctx.item_open("Lights")
    lab.state.selected_light = 0
    settle(ctx)
    before = shown_text(ctx)
    # The slide says glLightfv(GL_LIGHT0, GL_POSITION, {0, 1, 0, 0}): a sun overhead.
    for axis, value in zip("xyz", (0.0, 1.0, 0.0), strict=True):
        ctx.item_input_value(f"**/GL_POSITION, w = 0/##{axis}", value)
        settle(ctx)
    after = shown_text(ctx)
    ctx.item_close("Lights")
    return {"before": before, "after": after,
            "direction": list(lab.state.scene.lights[0].direction)}


def _code_window() -> Any:
    for window in imgui.get_current_context().windows:
        if "##code-Fixed-function C" in window.name:
            return window
    return None


def step_code_view_2x(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    _open(ctx, lab, "course-init")
    lab.state.ui_scale = 2.0
    settle(ctx, 8)
    ctx.set_ref(f"//{PANEL_WINDOW}")
    ctx.item_open("Code view")
    settle(ctx, 2)
    ctx.scroll_to_bottom(f"//{PANEL_WINDOW}")  # the box under its header, in view
    settle(ctx, 4)
    box = _code_window()
    result: dict[str, Any] = {"found": box is not None}
    if box is None:
        return result
    result["scroll_max_x"] = float(box.scroll_max.x)
    result["code"] = lab.state.code_view_text
    # Shift + wheel over the box, as a teacher reaches for the line's end.
    centre = imgui.ImVec2(box.pos.x + box.size.x / 2, box.pos.y + box.size.y / 2)
    ctx.mouse_move_to_pos(centre)
    before_px = window_pixels(ctx, lab)
    ctx.key_down(imgui.Key.mod_shift)
    ctx.mouse_wheel_y(-6.0)
    ctx.key_up(imgui.Key.mod_shift)
    settle(ctx, 4)
    box = _code_window()
    result["scroll_x_after_wheel"] = float(box.scroll.x)
    after_px = window_pixels(ctx, lab)
    x0, y0 = max(int(box.pos.x), 0), max(int(box.pos.y), 0)  # its top may be scrolled off
    x1, y1 = int(box.pos.x + box.size.x), int(box.pos.y + box.size.y)
    result["box_pixels_changed"] = float(
        (np.abs(after_px[y0:y1, x0:x1].astype(int) - before_px[y0:y1, x0:x1].astype(int))
         .max(axis=-1) > 30).mean())
    np.save(out / "code-scrolled.npy", after_px)
    lab.state.code_wrap = True
    settle(ctx, 4)
    box = _code_window()
    result["wrapped_scroll_max_x"] = float(box.scroll_max.x)
    result["wrapped_text"] = shown_text(ctx)
    np.save(out / "code-wrapped.npy", window_pixels(ctx, lab))
    lab.state.code_wrap = False
    ctx.item_close("Code view")
    lab.state.ui_scale = 1.0
    settle(ctx, 8)
    return result


def step_panel_edge(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    panel = imgui.internal.find_window_by_name(PANEL_WINDOW)
    width_before, view_before = float(panel.size.x), lab.viewport.size[0] if lab.viewport else 0
    edge = imgui.ImVec2(panel.pos.x, panel.pos.y + panel.size.y / 2)
    # A little inside the panel is the panel's, not the grip's.
    ctx.mouse_move_to_pos(imgui.ImVec2(edge.x + 12, edge.y))
    settle(ctx, 2)
    inside = imgui.get_current_context().hovered_window
    inside_name = inside.name if inside is not None else None
    ctx.mouse_move_to_pos(edge)
    settle(ctx, 2)
    hovered = imgui.get_current_context().hovered_window
    hovered_name = hovered.name if hovered is not None else None
    ctx.mouse_down(0)
    ctx.mouse_move_to_pos(imgui.ImVec2(edge.x - 200, edge.y))
    ctx.mouse_up(0)
    settle(ctx, 4)
    panel = imgui.internal.find_window_by_name(PANEL_WINDOW)
    result = {"width_before": width_before, "width_after": float(panel.size.x),
              "view_before": view_before,
              "view_after": lab.viewport.size[0] if lab.viewport else 0,
              "hovered": hovered_name, "inside": inside_name,
              "panel_em": lab.state.panel_em}
    lab.state.panel_em = None
    settle(ctx, 4)
    return result


def step_marker_and_probe(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """A magenta bulb up and to the left, out of view: its marker would land on
    the view's top edge at x = 90 px, in the middle of the probe's angles
    (printed in the top left corner at x = 7 ... 178), and a probed pixel."""
    _open(ctx, lab, "phong-full")
    state = lab.state
    sun = Light(type=LightType.POINT, position=(-10.0, 10.0, 0.0), color=(1.0, 0.0, 1.0))
    state.edit(replace(state.scene, lights=(*state.scene.lights, sun)))
    state.show_glyphs = state.show_vectors = True
    w, h = lab.viewport.size if lab.viewport else (0, 0)
    state.probe_pixel = (w // 2, h // 2)
    settle(ctx, 6)
    DRAWN.clear()
    settle(ctx, 1)
    drawn = list(DRAWN)
    view = view_on_screen(ctx, lab)
    np.save(out / "marker-probe.npy", view)
    origin = imgui.internal.find_window_by_name(VIEW_WINDOW).pos
    return {"labels": drawn, "view_origin": [origin.x, origin.y],
            "light": len(state.scene.lights) - 1}


def step_falloff_labels(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    _open(ctx, lab, "specular-falloff")
    DRAWN.clear()
    settle(ctx, 1)
    return {"labels": [text for text, _ in DRAWN]}


STEPS = (
    ("start_energy", step_start_energy),
    ("gl_position", step_gl_position),
    ("code_view_2x", step_code_view_2x),
    ("panel_edge", step_panel_edge),
    ("marker_and_probe", step_marker_and_probe),
    ("falloff_labels", step_falloff_labels),
)


def main(out: Path) -> int:
    _record_labels()
    lab = start_lab(out, "phong-full", warm_up=False)
    return run_steps(lab, STEPS, out, out / "walk.json", WINDOW)


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve()))
