"""The lab in a real window for a real pointer (xdotool, from the test):

    python tests/gui/pointer_driver.py OUT_DIR

The Test Engine feeds ImGui its own mouse, one event a frame, so it cannot
make what a hand makes: the pointer resting on the panel, then, between two
frames, the motion into the view and the press, so the press frame carries
the whole way from the panel as its mouse delta. X events through glfw do.

Writes OUT_DIR/ready (with the view's size) once drawing; when OUT_DIR/done
appears, writes OUT_DIR/state.json and the view's pixels, and quits.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import immapp  # noqa: E402

from app.gui.runner import runner_params  # noqa: E402
from app.state.state import load_preset  # noqa: E402
from tests.gui.steps_loop import start_lab  # noqa: E402

WINDOW = (1280, 720)


def main(out: Path) -> int:
    lab = start_lab(out, "phong-full", warm_up=False)
    lab.state.selected_object = 1  # the floor: a click on the sphere must select it
    params = runner_params(lab, WINDOW)
    inner = lab.gui

    def gui() -> None:
        inner()
        viewport = lab.viewport
        if lab.frames == 30 and viewport is not None:
            np.save(out / "before.npy", viewport.read_pixels())
            (out / "ready").write_text(json.dumps(list(viewport.size)))
        if (out / "done").exists() and viewport is not None:
            np.save(out / "after.npy", viewport.read_pixels())
            cam = lab.state.scene.camera
            (out / "state.json").write_text(json.dumps({
                "camera_kept": cam == load_preset("phong-full").camera,
                "selected_object": lab.state.selected_object,
                "undo_steps": len(lab.state.history.undo_stack)}))
            params.app_shall_exit = True

    params.callbacks.show_gui = gui
    params.fps_idling.enable_idling = False
    immapp.run(params, immapp.AddOnsParams(with_implot=True))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve()))
