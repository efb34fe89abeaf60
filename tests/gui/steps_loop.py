"""The one loop every GUI driver runs inside the lab's window: its steps in
order through the ImGui Test Engine, each step's record (or its traceback)
kept by name, stopping at the first engine error, and the records written as
JSON for the pytest side (tests/gui/runner.py) to read. Beside it, what every
driver does the same way: start the lab (start_lab), let frames pass (settle),
drop files on the window (drop_files)."""

from __future__ import annotations

import json
import os
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from app.gui.app import Lab
from app.gui.runner import run_with_test
from app.state.recovery import Recovery
from app.state.state import AppState, load_preset
from tests.gui.frames import Ctx

Step = Callable[[Ctx, Lab, Path], dict[str, Any]]


def start_lab(out: Path, preset: str = "phong-full", *, chdir: bool = False,
              warm_up: bool = True, ui_scale: float | None = None,
              recovery: Recovery | None = None) -> Lab:
    """The lab as the GUI drivers start it: `preset` open as the picker opens
    it, screenshots into OUT/screenshots (OUT made first; with `chdir` it is
    also the working folder, where the relative paths a step types land), file
    dialogs typed in the lab (no zenity under Xvfb), and strict: a panel's
    exception fails the run instead of becoming a status line. `warm_up` False
    precompiles nothing, keeping the two cores for the steps."""
    out.mkdir(parents=True, exist_ok=True)
    if chdir:
        os.chdir(out)
    state = AppState.from_scene(load_preset(preset), preset_name=preset)
    if ui_scale is not None:
        state.ui_scale = ui_scale
    lab = Lab(state, screenshot_dir=out / "screenshots", recovery=recovery)
    lab.dialogs.native = False
    lab.strict = True
    lab.warm_up = warm_up
    return lab


def settle(ctx: Ctx, frames: int = 3) -> None:
    """Let `frames` frames pass, so that what a step did is drawn."""
    ctx.yield_(frames)


def run_steps(lab: Lab, steps: Sequence[tuple[str, Step]], out: Path, results_path: Path,
              window: tuple[int, int]) -> int:
    results: dict[str, Any] = {}

    def test(ctx: Any) -> None:
        ctx.yield_(5)  # let the first frames settle before the first step
        for name, step in steps:
            try:
                data = step(ctx, lab, out)
                data["engine_error"] = bool(ctx.is_error())
                results[name] = data
            except Exception:
                results[name] = {"exception": traceback.format_exc()}
            if ctx.is_error():
                break

    error = None
    try:
        run_with_test(lab, test, window)
    except Exception as e:  # the engine reports a failed step after the run
        error = str(e)
    results["_engine"] = {"error": error, "frames": lab.frames}
    results_path.write_text(json.dumps(results, indent=2, default=str))
    return 0


def drop_files(lab: Lab, paths: Sequence[Path]) -> bool:
    """Drop `paths` on the lab's window as glfw does: the callback the window
    registered with glfw, called with glfw's arguments. False when the window
    took no drops (no pyglfw), so the step can say so."""
    callback = getattr(lab.window, "drop_callback", None)
    if callback is None:
        return False
    callback(getattr(lab.window, "handle", None), [str(p) for p in paths])
    return True
