"""Typing faster than the frames come (issue 28), in the real window without
the test engine (which takes the input queue over while a test runs):

    python tests/gui/typing_driver.py OUT_DIR [trickle]

The lab opens, its Open dialog asks for a path, and one frame queues the keys
and characters glfw would for a 56-character path typed in a burst (key down,
character, key up for each). The path field's text after each of the next
frames goes to OUT_DIR/typing.json. With `trickle`, ImGui's own trickling is
forced back on: the control that shows what the lab's fix changes.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from imgui_bundle import imgui, immapp  # noqa: E402

from app.gui.runner import runner_params  # noqa: E402
from tests.gui.steps_loop import start_lab  # noqa: E402

TYPED = "/home/teacher/lectures/week-03/presets/torus-and-sphere.t"
FRAMES_AFTER = 6


def main(out: Path, trickle: bool) -> int:
    lab = start_lab(out, "phong-full", warm_up=False)
    params = runner_params(lab, (1280, 720))
    inner = lab.gui
    seen: list[str] = []
    frame = [0]

    def gui() -> None:
        inner()
        io = imgui.get_io()
        if trickle:
            io.config_input_trickle_event_queue = True
        frame[0] += 1
        if frame[0] == 5:
            lab.dialogs.ask_open(lab.state)
        elif frame[0] == 12:
            for ch in TYPED:
                key = imgui.Key.slash if ch == "/" else imgui.Key.a
                io.add_key_event(key, True)
                io.add_input_character(ord(ch))
                io.add_key_event(key, False)
        elif frame[0] > 12:
            seen.append(lab.dialogs.path_text)
            if len(seen) == FRAMES_AFTER:
                params.app_shall_exit = True

    params.callbacks.show_gui = gui
    immapp.run(params, immapp.AddOnsParams(with_implot=True))
    (out / "typing.json").write_text(json.dumps({"typed": TYPED, "seen": seen}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve(), sys.argv[2:] == ["trickle"]))
