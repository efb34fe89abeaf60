"""The one loop every GUI driver runs inside the lab's window: its steps in
order through the ImGui Test Engine, each step's record (or its traceback)
kept by name, stopping at the first engine error, and the records written as
JSON for the pytest side (tests/gui/runner.py) to read."""

from __future__ import annotations

import json
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from app.gui.app import Lab
from app.gui.runner import run_with_test

Step = Callable[[Any, Lab, Path], dict[str, Any]]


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
