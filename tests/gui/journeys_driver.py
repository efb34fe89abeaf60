"""Issue 12's teacher journeys in the real window, through the Test Engine:

    python tests/gui/journeys_driver.py OUT_DIR [UI_SCALE]

Each step clicks as a teacher would, then saves the 3D view's pixels and the
scene it shows (OUT_DIR/<step>.npy, <step>.toml); tests/gui/test_journeys_teacher.py
holds the pixels against glyph-free renders of the same scene by the headless
renderer, which the window's code did not draw.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402

from app.gui.app import Lab  # noqa: E402
from app.scenefiles import presets  # noqa: E402
from tests.gui.frames import Ctx, view_pixels  # noqa: E402
from tests.gui.steps_loop import run_steps, start_lab  # noqa: E402

WINDOW = (1280, 720)


def _save(ctx: Ctx, lab: Lab, out: Path, name: str) -> dict[str, Any]:
    ctx.yield_(3)
    np.save(out / f"{name}.npy", view_pixels(ctx, lab))
    (out / f"{name}.toml").write_text(presets.dumps(lab.state.scene))
    state = lab.state
    cam = state.scene.camera
    return {"status": state.status_line(), "label": state.document_label(),
            "selected_object": state.selected_object, "selected_light": state.selected_light,
            "camera": [list(cam.eye), list(cam.target), cam.ortho_height],
            "lights": [light.type.value for light in state.scene.lights],
            "undo_steps": len(state.history.undo_stack), "unsaved_work": state.unsaved_work}


def lights_journey(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """course-init; make the light a point, then a spot; add a second light."""
    seen: dict[str, Any] = {}
    ctx.set_ref("//Controls")
    ctx.item_open("Scene")
    ctx.combo_click("##preset/###course-init")
    seen["course_init"] = _save(ctx, lab, out, "course_init")
    ctx.item_open("Lights")
    ctx.item_click("**/light0/point")
    seen["point"] = _save(ctx, lab, out, "point")
    ctx.item_click("**/light0/spot")
    seen["spot"] = _save(ctx, lab, out, "spot")
    ctx.item_click("**/Add light")
    seen["added"] = _save(ctx, lab, out, "added")
    return seen


def press_journey(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """phong-full, the floor selected; the pointer rests on the panel, then
    presses on the sphere without moving: the camera stays, the sphere is selected."""
    ctx.set_ref("//Controls")
    ctx.combo_click("##preset/###phong-full")
    lab.state.selected_object = 1
    seen = {"before": _save(ctx, lab, out, "press_before")}
    w, h = lab.viewport.size if lab.viewport else (1, 1)
    # The sphere's centre (the camera's target is just below it). The Test
    # Engine moves and presses in separate frames; the press frame's delta of
    # a real pointer is test_journeys_teacher's xdotool test.
    ctx.mouse_move_to_pos(imgui.ImVec2(w + 80.0, h * 0.6))
    ctx.yield_(2)
    ctx.mouse_teleport_to_pos(imgui.ImVec2(w * 0.5, h * 0.45))
    ctx.mouse_down(0)
    ctx.yield_(2)
    ctx.mouse_up(0)
    seen["after"] = _save(ctx, lab, out, "press_after")
    return seen


def zoom_journey(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """course-init (orthographic); ten wheel notches; one Ctrl+Z; would quitting ask?"""
    ctx.set_ref("//Controls")
    ctx.combo_click("##preset/###course-init")
    seen = {"before": _save(ctx, lab, out, "zoom_before")}
    w, h = lab.viewport.size if lab.viewport else (1, 1)
    ctx.mouse_move_to_pos(imgui.ImVec2(w * 0.3, h * 0.3))
    for _ in range(10):  # quickly, as a hand does
        ctx.mouse_wheel_y(1.0)
        ctx.yield_(1)
    seen["zoomed"] = _save(ctx, lab, out, "zoomed")
    seen["zoomed"]["quit_asks"] = not lab.confirm_exit()
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    seen["undone"] = _save(ctx, lab, out, "undone")
    seen["undone"]["quit_asks"] = not lab.confirm_exit()
    ctx.yield_(3)
    seen["undone"]["asked"] = bool(ctx.item_exists("//Unsaved changes/Discard"))
    # Zoom again, then the Camera panel's Reset: the view as the preset had it.
    ctx.mouse_move_to_pos(imgui.ImVec2(w * 0.3, h * 0.3))
    for _ in range(3):
        ctx.mouse_wheel_y(1.0)
        ctx.yield_(1)
    ctx.item_open("//Controls/Camera")
    ctx.item_click("//Controls/**/Reset camera")
    seen["reset"] = _save(ctx, lab, out, "reset")
    return seen


JOURNEYS = (("lights", lights_journey), ("press", press_journey), ("zoom", zoom_journey))


def main(out: Path, scale: float) -> int:
    lab = start_lab(out, "phong-full", chdir=True, ui_scale=scale)
    return run_steps(lab, JOURNEYS, out, out / "results.json", WINDOW)


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve(),
                          float(sys.argv[2]) if len(sys.argv) > 2 else 1.0))
