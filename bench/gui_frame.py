"""The lab's frame with nothing changing, for comparing two trees in one run.

    PYTHONPATH=TREE DISPLAY=:N python bench/gui_frame.py

runs TREE's lab (phong-full with 4 lights, 1280x720, warm-up and idling off,
as `python -m app.gui.bench` runs it) for 400 frames after 120 to settle, and
prints one JSON line: the median frame period, the median time of the lab's
own gui() call (its Python and the ImGui calls it makes), and ImGui's vertex
and window counts. Alternate two trees several times: this machine's pace
drifts by more than the difference being looked for. It imports both the
tree of 13 December (app.gui.state, runner_params in app.gui.app) and the
tree with app.state, so that it runs unchanged against either.
"""

from __future__ import annotations

import importlib
import itertools
import json
import statistics
import time
from typing import Any

from imgui_bundle import imgui, immapp

from app.gui.app import Lab
from app.gui.bench import with_lights


def _lab_api() -> tuple[Any, Any, Any]:
    """runner_params, AppState and load_preset, wherever the tree keeps them."""
    try:
        from app.gui.runner import runner_params
        from app.state.state import AppState, load_preset
    except ImportError:  # the tree before app/state (13 December)
        old_app, old_state = (importlib.import_module(m) for m in ("app.gui.app", "app.gui.state"))
        return old_app.runner_params, old_state.AppState, old_state.load_preset
    return runner_params, AppState, load_preset


SETTLE_FRAMES = 120
FRAMES = 400


def main() -> None:
    runner_params, AppState, load_preset = _lab_api()  # noqa: N806 (a class, as imported)
    state = AppState.from_scene(with_lights(load_preset("phong-full"), 4),
                                preset_name="phong-full")
    lab = Lab(state)
    lab.idling_allowed = False
    lab.warm_up = False  # no neighbours compiled between frames
    params = runner_params(lab, (1280, 720))
    params.fps_idling.enable_idling = False
    params.fps_idling.vsync_to_monitor = False
    inner = lab.gui
    starts: list[float] = []
    gui_ms: list[float] = []
    seen: dict[str, Any] = {}

    def gui() -> None:
        start = time.perf_counter()
        starts.append(start)
        inner()
        if len(starts) > SETTLE_FRAMES:
            gui_ms.append((time.perf_counter() - start) * 1e3)
            io = imgui.get_io()
            seen.update(vertices=io.metrics_render_vertices, windows=io.metrics_render_windows)
        if len(starts) > SETTLE_FRAMES + FRAMES:
            params.app_shall_exit = True

    params.callbacks.show_gui = gui
    immapp.run(params, immapp.AddOnsParams(with_implot=True))
    counted = starts[SETTLE_FRAMES:]
    periods = [(b - a) * 1e3 for a, b in itertools.pairwise(counted)]
    print(json.dumps({"frame_ms": statistics.median(periods),
                      "gui_ms": statistics.median(gui_ms), **seen}))


if __name__ == "__main__":
    main()
