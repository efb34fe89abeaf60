"""The GUI's yardstick for `lightlab bench`: the lab's window with nothing in
it but the 3D view's picture.

A bare hello_imgui window, started with the lab's own window parameters
(app.gui.runner.window_params: size, fonts, style, no MSAA), drawing the
preset's picture as a texture the size the lab's view has, with no panels, no
status bar and no overlays, idling and vsync off. Its frame time is what a
frame costs before the lab adds anything; the lab's frame with its view
texture reused ("nothing changing") minus it is the GUI's own cost.

    python -m app.gui.yardstick '{"preset": "phong-full", "size": [1280, 720], "seconds": 5}'

prints {"fps": ...}; app.gui.bench runs it beside the lab.
"""

from __future__ import annotations

import json
import sys
import time
from typing import Any

WARMUP_S = 1.0


def run(args: dict[str, Any]) -> dict[str, float]:
    from imgui_bundle import hello_imgui, imgui, immapp

    from app.gui.app import PANEL_EM, VIEW_WINDOW
    from app.gui.runner import window_params
    from app.render.context import window_context
    from app.render.renderer import Renderer
    from app.render.targets import image_texture
    from app.state.state import load_preset

    width, height = (int(v) for v in args["size"])
    params = window_params((width, height))
    params.fps_idling.enable_idling = False
    params.fps_idling.vsync_to_monitor = False
    scene = load_preset(args["preset"])
    held: dict[str, Any] = {}
    clock: dict[str, float] = {}

    def post_init() -> None:
        ctx = window_context()
        # The view's size in the lab's layout: the window less the panel and the status bar.
        view_w = max(int(width - min(hello_imgui.em_size(PANEL_EM), width * 0.5)), 1)
        view_h = max(int(height - imgui.get_frame_height_with_spacing()), 1)
        held["texture"] = image_texture(ctx, Renderer(ctx).render_image(scene, view_w, view_h))
        held["size"] = (view_w, view_h)

    def gui() -> None:
        texture, (w, h) = held["texture"], held["size"]
        imgui.set_next_window_pos(imgui.ImVec2(0, 0))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        imgui.push_style_var(imgui.StyleVar_.window_padding, imgui.ImVec2(0, 0))
        imgui.begin(VIEW_WINDOW, None, imgui.WindowFlags_.no_decoration)
        imgui.image(imgui.ImTextureRef(texture.glo), imgui.ImVec2(w, h),
                    imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
        imgui.end()
        imgui.pop_style_var()
        now = time.perf_counter()
        clock["frames"] = clock.get("frames", 0.0) + 1.0
        if "start" not in clock:
            clock["start"] = now
        elif "measure" not in clock and now - clock["start"] >= WARMUP_S:
            clock["measure"], clock["measure_frame"] = now, clock["frames"]
        elif "measure" in clock and now - clock["measure"] >= float(args["seconds"]):
            clock["fps"] = (clock["frames"] - clock["measure_frame"]) / (now - clock["measure"])
            params.app_shall_exit = True

    def before_exit() -> None:
        held.pop("texture").release()

    params.callbacks.post_init = post_init
    params.callbacks.show_gui = gui
    params.callbacks.before_exit = before_exit
    immapp.run(params, immapp.AddOnsParams(with_implot=True))  # as the lab itself runs
    return {"fps": clock.get("fps", 0.0)}


if __name__ == "__main__":
    print(json.dumps(run(json.loads(sys.argv[1]))))
