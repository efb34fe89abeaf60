"""The pixel probe holds its surface point (issue 24), in the real window:

    python tests/gui/probe_driver.py OUT_DIR

- Ctrl+click a pixel on phong-full's sphere, then zoom with the mouse wheel and
  orbit with a drag: the panel's P and N and the view's cross after them;
- pick specular-falloff in the Scene panel's combo: what the panel says then.

Results go to OUT_DIR/results.json; tests/gui/test_probe_window.py asserts on them.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402

from app.gui.app import PANEL_WINDOW, Lab  # noqa: E402
from app.scenefiles import presets  # noqa: E402
from app.teaching import probe as probing  # noqa: E402
from tests.gui.frames import Ctx  # noqa: E402
from tests.gui.instrument_steps import ctrl_click  # noqa: E402
from tests.gui.screen import shown_text, view_on_screen  # noqa: E402
from tests.gui.steps_loop import run_steps, settle, start_lab  # noqa: E402

WINDOW = (1024, 600)
CLOSED = ("Lights", "Objects", "Material", "Shading", "View and classroom")


def _record(lab: Lab, out: Path, name: str, ctx: Ctx) -> dict[str, Any]:
    """What the probe holds and what the window shows of it, now."""
    state = lab.state
    text = shown_text(ctx)
    view = view_on_screen(ctx, lab)
    np.save(out / f"{name}.npy", view)
    scene_file = out / f"{name}.toml"
    scene_file.write_text(presets.dumps(state.scene))
    result = state.current_probe()
    place = state.probe_place
    return {"text": text, "view": str(out / f"{name}.npy"), "scene": str(scene_file),
            "pixel": state.probe_pixel, "where": place.where.value if place else None,
            "point": result.at_pixel.point if result else None,
            "normal": result.at_pixel.normal if result else None,
            "size": list(lab.viewport.size) if lab.viewport else None}


def step_probe_follows(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    state = lab.state
    # The cross alone over the picture: no glyphs, labels or vectors (L is yellow too).
    state.show_glyphs = state.show_labels = state.show_vectors = False
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for name in CLOSED:
        ctx.item_close(name)
    ctx.item_open("Pixel probe")
    settle(ctx)
    w, h = lab.viewport.size if lab.viewport else (1, 1)
    x, y = w // 2 + w // 16, h // 2 - h // 20  # on the sphere, off its centre
    expected = probing.probe(state.scene, w, h, x, y)
    ctrl_click(ctx, x, y)
    off_cross = imgui.ImVec2(w * 0.05, h * 0.95)  # Xvfb draws the pointer into the capture
    ctx.mouse_move_to_pos(off_cross)
    settle(ctx)
    before = _record(lab, out, "before", ctx)
    # Two notches of the wheel over the view, then a drag from the floor
    # (away from the light's handle) 60 px to the right: real gestures.
    ctx.mouse_move_to_pos(imgui.ImVec2(w * 0.3, h * 0.8))
    ctx.mouse_wheel_y(2.0)
    settle(ctx)
    ctx.mouse_move_to_pos(imgui.ImVec2(w * 0.25, h * 0.85))
    ctx.mouse_down(0)
    ctx.mouse_move_to_pos(imgui.ImVec2(w * 0.25 + 60, h * 0.85))
    ctx.mouse_up(0)
    ctx.mouse_move_to_pos(off_cross)
    settle(ctx, 6)
    after = _record(lab, out, "after", ctx)
    return {"asked": [x, y], "object": expected.object_index if expected else None,
            "before": before, "after": after}


def step_another_preset(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    ctx.set_ref(f"//{PANEL_WINDOW}")
    ctx.item_open("Scene")
    ctx.combo_click("##preset/###specular-falloff")
    settle(ctx, 6)
    return {"preset": lab.state.preset_name, **_record(lab, out, "preset", ctx)}


STEPS = (
    ("probe_follows", step_probe_follows),
    ("another_preset", step_another_preset),
)


def main(out: Path) -> int:
    lab = start_lab(out, "phong-full", warm_up=False)
    return run_steps(lab, STEPS, out, out / "results.json", WINDOW)


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve()))
