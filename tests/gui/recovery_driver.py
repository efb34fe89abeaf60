"""The real lab with crash recovery on, driven by the ImGui Test Engine
(tests/gui/test_recovery.py starts it as a subprocess):

    python tests/gui/recovery_driver.py crash OUT STATE_DIR
        edits the scene, waits for the autosave, prints "autosaved", then
        keeps running until the test kills it with SIGKILL;
    python tests/gui/recovery_driver.py restore OUT STATE_DIR
        answers the restore modal (Restore for the newest leftover, Discard
        for the next), then F5 with a broken and a fixed shader, then exits
        cleanly. Results go to OUT/results.json.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import traceback
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402

from app.gui.app import Lab  # noqa: E402
from app.gui.panel_shader_log import WINDOW as LOG_WINDOW  # noqa: E402
from app.gui.recovery_prompt import POPUP  # noqa: E402
from app.gui.runner import run_with_test  # noqa: E402
from app.resources import shaders_path  # noqa: E402
from app.scenefiles import presets  # noqa: E402
from app.state.recovery import Recovery  # noqa: E402
from app.state.state import load_preset  # noqa: E402
from tests.gui.frames import Ctx, view_pixels  # noqa: E402
from tests.gui.steps_loop import settle, start_lab  # noqa: E402

WINDOW = (960, 600)
AUTOSAVE_S = 0.2


def make_lab(out: Path, state_dir: Path) -> Lab:
    # No warm-up: fewer compiles, and the shader steps count programs.
    return start_lab(out, "phong-full", warm_up=False,
                     recovery=Recovery(state_dir, interval_s=AUTOSAVE_S))


def crash(out: Path, state_dir: Path) -> int:
    lab = make_lab(out, state_dir)
    assert lab.recovery is not None
    recovery = lab.recovery

    def test(ctx: Ctx) -> None:
        settle(ctx, 5)
        state = lab.state
        obj = state.scene.objects[0]
        edited = replace(state.scene, title="work before the crash",
                         objects=(replace(obj, material=replace(obj.material, shininess=77.0)),
                                  *state.scene.objects[1:]))
        state.edit(edited)
        for _ in range(600):
            ctx.yield_()
            if recovery.path.exists() and recovery.writes:
                break
        (out / "expected.toml").write_text(presets.dumps(state.scene))
        print(f"autosaved {recovery.path}", flush=True)
        while True:  # running, with unsaved work, until SIGKILL
            ctx.yield_()

    run_with_test(lab, test, WINDOW)
    return 0


def restore(out: Path, state_dir: Path) -> int:
    lab = make_lab(out, state_dir)
    results: dict[str, Any] = {"pid": os.getpid()}
    prompt = lab.recovery_prompt
    assert prompt is not None
    results["offered"] = [str(item.path) for item in prompt.queue]

    def test(ctx: Ctx) -> None:
        try:
            settle(ctx, 5)
            results["asked"] = bool(ctx.item_exists(f"//{POPUP}/Restore"))
            ctx.item_click(f"//{POPUP}/Restore")
            settle(ctx, 3)
            results["asked_again"] = bool(ctx.item_exists(f"//{POPUP}/Discard"))
            ctx.item_click(f"//{POPUP}/Discard")
            settle(ctx, 3)
            state = lab.state
            results["scene"] = presets.dumps(state.scene)
            results["dirty"] = state.dirty
            results["status"] = state.status
            results["answers"] = [(a, str(p)) for a, p in prompt.answers]
            results["prompt_done"] = not prompt.pending
            assert lab.recovery is not None
            results["own_file_after_restore"] = lab.recovery.path.exists()
            ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
            settle(ctx)
            results["undo_returns_to_preset"] = state.scene == load_preset("phong-full")
            ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.mod_shift | imgui.Key.z)
            settle(ctx)
            shader_steps(ctx, lab, out, results)
        except Exception:
            results["exception"] = traceback.format_exc()
        results["engine_error"] = bool(ctx.is_error())

    error = None
    try:
        run_with_test(lab, test, WINDOW)
    except Exception as e:
        error = str(e)
    results["engine"] = error
    assert lab.recovery is not None
    results["own_file_after_exit"] = lab.recovery.path.exists()
    (out / "results.json").write_text(json.dumps(results, indent=2, default=str))
    return 0


def shader_steps(ctx: Ctx, lab: Lab, out: Path, results: dict[str, Any]) -> None:
    """F5 with a broken shader (log window, file and line, picture kept), then
    with a fixed one that halves every colour (the new program draws)."""
    assert lab.viewport is not None
    lab.state.show_glyphs = False  # only the scene's own pixels
    shaders = out / "shaders"
    shutil.copytree(shaders_path(), shaders)
    lab.viewport.renderer.programs.root = shaders
    settle(ctx, 3)
    before = view_pixels(ctx, lab).astype(int)
    frag = shaders / "mesh.frag"
    good = frag.read_text()
    lines = good.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("void main()"))
    lines.insert(at + 1, "    this is not glsl;")
    frag.write_text("\n".join(lines) + "\n")
    results["broken_line"] = at + 2
    ctx.key_press(imgui.Key.f5)
    settle(ctx, 3)
    results["log_shown"] = bool(ctx.item_exists(f"//{LOG_WINDOW}/Close"))
    results["log_text"] = lab.shader_log.text
    results["broken_status"] = lab.state.status
    # Draw again (as any edit would): with the programs kept from before.
    lab.viewport.invalidate()
    settle(ctx, 3)
    kept = view_pixels(ctx, lab).astype(int)
    results["kept_picture"] = bool(np.array_equal(kept, before))
    body = good.rstrip()
    frag.write_text(body[:-1] + "    f_color.rgb *= 0.5;\n}\n")
    ctx.key_press(imgui.Key.f5)
    settle(ctx, 3)
    results["fixed_status"] = lab.state.status
    results["log_closed"] = not lab.shader_log.open
    after = view_pixels(ctx, lab).astype(int)
    results["halved"] = float(np.abs(after - before * 0.5).max())
    lab.state.show_glyphs = True


if __name__ == "__main__":
    mode, out_dir, folder = sys.argv[1], Path(sys.argv[2]).resolve(), Path(sys.argv[3])
    raise SystemExit((crash if mode == "crash" else restore)(out_dir, folder))
