"""The Exercise panel in the real window, driven as a student would use it.

The driver (this file run as a script, one window for every step) picks the
exercise, writes the template, types a solution into the editor, waits for
the automatic check, saves, changes the file from outside, and clicks a
compile error; it takes screenshots of the screen at 1x and 2x. The tests
below check what each step saw, and the pictures on screen against the
float64 reference's pixels.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from tests.gui.runner import run_driver

ROOT = Path(__file__).resolve().parents[2]
RUN_TIMEOUT_S = 240
WINDOW = (1280, 760)
SOLUTION = "float diffuse(vec3 N, vec3 L) { return max(dot(N, L), 0.0); }"
TYPO = "float diffuse(vec3 N, vec3 L) {\n    return max(dot(N, L), 0.0)\n}\n"
NO_MAX = "float diffuse(vec3 N, vec3 L) {\n    return dot(N, L);\n}\n"


# ---------------------------------------------------------------- the driver


def _drive(out: Path) -> int:
    sys.path.insert(0, str(ROOT))
    from imgui_bundle import imgui

    from app.gui.runner import run_with_test
    from tests.gui.screen import shown_text
    from tests.gui.steps_loop import start_lab

    lab = start_lab(out, "phong-full", chdir=True, warm_up=False)
    panel = lab.exercise
    results: dict[str, Any] = {}
    target = out / "diffuse.glsl"

    busy_frames: list[int] = []  # frames the window drew while a check ran

    def wait_for_grade(ctx: Any, limit_s: float = 60.0) -> str | None:
        start = time.monotonic()
        before = panel.grade
        while time.monotonic() - start < limit_s:
            frame = lab.frames
            ctx.yield_()
            if panel.busy and lab.frames > frame:
                busy_frames.append(int(lab.frame_ms))
            if panel.grade is not before and not panel.busy:
                ctx.yield_(3)
                return panel.grade.status if panel.grade else None
        return None

    def changed_outside(ctx: Any, text: str) -> None:
        """The file rewritten behind the editor's back; wait (2 s at most) for
        the panel to reload it."""
        target.write_text(text)
        for _ in range(40):
            ctx.yield_()
            time.sleep(0.05)
            if panel.text().strip() == text.strip():
                break

    def shot(name: str) -> str:
        path = out / f"{name}.png"
        subprocess.run(["import", "-window", "root", str(path)], check=True, timeout=30)
        return str(path)

    def test(ctx: Any) -> None:
        try:
            ctx.yield_(5)
            ctx.set_ref("//Controls")
            ctx.item_open("Exercise")
            ctx.combo_click("Exercise##pick/###diffuse")
            ctx.item_input_value("File##exercise", str(target))
            ctx.item_click("New from template")
            ctx.yield_(3)
            results["template_written"] = target.exists() and target.read_text().startswith(
                "// lightlab exercise: diffuse")
            results["window_open"] = panel.window_open
            results["template_status"] = wait_for_grade(ctx)
            results["template_failing"] = panel.grade.failing_checks() if panel.grade else None
            # Type the solution as a student would: select all, type over it.
            assert panel.editor_pos is not None
            ex, ey = panel.editor_pos
            ctx.mouse_move_to_pos(imgui.ImVec2(ex + 80, ey + 40))
            ctx.mouse_click(0)
            ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.a)
            ctx.key_chars(SOLUTION)
            ctx.yield_(2)
            results["typed"] = panel.text().strip() == SOLUTION
            results["dirty_after_typing"] = panel.dirty
            busy_frames.clear()
            started = time.monotonic()
            results["solution_status"] = wait_for_grade(ctx)
            results["check_seconds"] = time.monotonic() - started
            results["frames_while_checking"] = len(busy_frames)
            results["longest_frame_ms_while_checking"] = max(busy_frames, default=None)
            ctx.yield_(5)
            results["picture_rect"] = panel.picture_rect
            student, expected, _ = panel.pictures[0]
            np.save(out / "student.npy", student)
            np.save(out / "expected.npy", expected)
            results["split"] = panel.split
            results["shot_1x"] = shot("exercise-1x")
            # The probe: a click in the picture's middle.
            assert panel.picture_rect is not None and panel.editor is not None
            x, y, side = panel.picture_rect
            ctx.mouse_move_to_pos(imgui.ImVec2(x + side * 0.62, y + side * 0.4))
            ctx.mouse_click(0)
            ctx.yield_(3)
            results["probe"] = panel.pixel.lines if panel.pixel else None
            results["shot_probe"] = shot("exercise-probe")
            # Ctrl+S in the editor saves the file, not the scene.
            ctx.mouse_move_to_pos(imgui.ImVec2(ex + 80, ey + 40))
            ctx.mouse_click(0)
            ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.s)
            ctx.yield_(3)
            results["saved"] = target.read_text().strip() == SOLUTION
            results["scene_dialog"] = bool(ctx.item_exists("//Enter a path/##path"))
            ctx.set_ref("//###Exercise")
            # Changed outside while the editor has no edits: reloaded.
            changed_outside(ctx, NO_MAX)
            results["reloaded"] = panel.text() == NO_MAX
            results["no_max_status"] = wait_for_grade(ctx)
            results["no_max_failing"] = panel.grade.failing_checks() if panel.grade else None
            ctx.item_check("**/Difference")
            ctx.yield_(3)
            results["shot_difference"] = shot("exercise-difference")
            ctx.item_uncheck("**/Difference")
            # A typo: the log shows the line; clicking it moves the cursor there.
            changed_outside(ctx, TYPO)
            results["typo_status"] = wait_for_grade(ctx)
            results["errors"] = [t for _, t in panel.error_lines()]
            results["cursor_before"] = panel.editor.get_main_cursor_position().line
            if panel.error_lines():
                ctx.item_click("**/###err0")
                ctx.yield_(3)
            results["cursor_after"] = panel.editor.get_main_cursor_position().line
            results["shot_log"] = shot("exercise-log")
            # 2x for the projector.
            changed_outside(ctx, SOLUTION + "\n")
            wait_for_grade(ctx)
            lab.state.ui_scale = 2.0
            ctx.yield_(10)
            results["shot_2x"] = shot("exercise-2x")
            lab.state.ui_scale = 1.0
            ctx.yield_(5)
            # A student types, the check runs on the editor's text, and the
            # window's X is pressed: nothing typed may go without a question.
            saved_text = target.read_text()
            ctx.mouse_move_to_pos(imgui.ImVec2(ex + 80, ey + 40))
            ctx.mouse_click(0)
            ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.end)
            ctx.key_chars("\n// my note")
            results["unsaved_status"] = wait_for_grade(ctx)
            results["unsaved_section"] = shown_text(ctx)
            ctx.item_click("//###Exercise/#CLOSE")
            ctx.yield_(3)
            results["asked"] = {"window_open": panel.window_open, "buttons": [
                b for b in ("Save and close", "Discard changes", "Keep editing")
                if ctx.item_exists(f"//###exercise-close/{b}")]}
            results["shot_asked"] = shot("exercise-close-asked")
            ctx.item_click("//###exercise-close/Keep editing")
            ctx.yield_(3)
            results["kept"] = {"window_open": panel.window_open,
                               "typed_kept": panel.text().rstrip().endswith("// my note"),
                               "file_unchanged": target.read_text() == saved_text}
            ctx.item_click("//###Exercise/#CLOSE")
            ctx.yield_(3)
            ctx.item_click("//###exercise-close/Save and close")
            ctx.yield_(3)
            results["saved_and_closed"] = {"window_open": panel.window_open,
                                           "file": target.read_text()}
        except Exception:
            results["exception"] = traceback.format_exc()

    error = None
    try:
        run_with_test(lab, test, WINDOW)
    except Exception as e:
        error = str(e)
    results["_engine_error"] = error
    (out / "results.json").write_text(json.dumps(results, indent=1, default=str))
    return 0


# ---------------------------------------------------------------- the tests


@pytest.fixture(scope="module")
def run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    if shutil.which("import") is None:
        pytest.skip("the screenshots need ImageMagick's import (apt-get install imagemagick)")
    out = tmp_path_factory.mktemp("exercise-gui")
    results = run_driver(display, Path(__file__), out, results=out / "results.json",
                         timeout_s=RUN_TIMEOUT_S)
    assert "exception" not in results, results["exception"]
    assert results["_engine_error"] is None, results["_engine_error"]
    return results


def test_template_then_typed_solution_is_graded_as_the_student_types(
        run: dict[str, Any]) -> None:
    assert run["template_written"] and run["window_open"]
    assert run["template_status"] == "fail" and run["template_failing"] == ["diffuse"]
    assert run["typed"] and run["dirty_after_typing"]
    assert run["solution_status"] == "pass"
    # Checked in the background: the window kept drawing meanwhile, no frame
    # longer than the idle pace (3 fps) allows, however long the check took.
    assert run["frames_while_checking"] >= 1, run["check_seconds"]
    assert run["longest_frame_ms_while_checking"] < 1000, run["check_seconds"]
    assert run["saved"] and not run["scene_dialog"]


def test_the_split_picture_on_screen_is_the_student_and_the_reference(
        run: dict[str, Any]) -> None:
    """Sample the screenshot inside the drawn picture: left of the divide the
    student's pixels, right of it the float64 reference's (8-bit)."""
    screen = np.asarray(Image.open(run["shot_1x"]).convert("RGB")).astype(int)
    student = np.load(Path(run["_out"]) / "student.npy")
    expected = np.load(Path(run["_out"]) / "expected.npy")
    x0, y0, side = run["picture_rect"]
    h, w = expected.shape[:2]
    cut = round(run["split"] * w)
    checked = 0
    for py in range(4, h - 4, 7):
        for px in range(4, w - 4, 7):
            if abs(px - cut) < 2:
                continue
            source = student if px < cut else expected
            want = np.rint(255 * np.clip(source[py, px], 0, 1))
            sx = int(x0 + (px + 0.5) * side / w)
            sy = int(y0 + (py + 0.5) * side / h)
            assert np.abs(screen[sy, sx] - want).max() <= 2, (px, py, screen[sy, sx], want)
            checked += 1
    assert checked > 100


def test_probe_compares_both_at_a_pixel(run: dict[str, Any]) -> None:
    lines = run["probe"]
    assert lines and lines[0].startswith("pixel ")
    text = "\n".join(lines)
    assert "N = (" in text and "L (directional) = (" in text
    assert "reference (" in text and "student   (" in text


def test_an_outside_change_reloads_and_a_compile_error_is_clickable(
        run: dict[str, Any]) -> None:
    assert run["reloaded"]
    assert run["no_max_status"] == "fail" and run["no_max_failing"] == ["diffuse"]
    assert run["typo_status"] == "compile error"
    assert run["errors"] and "diffuse.glsl:3: error: syntax error" in run["errors"][0]
    line = int(run["errors"][0].split("diffuse.glsl:", 1)[1].split(":", 1)[0])
    assert run["cursor_after"] == line - 1 != run["cursor_before"]


def test_closing_the_window_with_an_unsaved_answer_asks(run: dict[str, Any]) -> None:
    """The X on the Exercise window asked nothing and dropped the typing,
    while the panel said "Last check: pass" of a file that held other text."""
    assert run["unsaved_status"] == "pass"
    assert "Last check: pass (of the editor's unsaved text)" in run["unsaved_section"]
    asked = run["asked"]
    assert asked["window_open"], "the window stays while the question is open"
    assert asked["buttons"] == ["Save and close", "Discard changes", "Keep editing"]
    assert run["kept"] == {"window_open": True, "typed_kept": True, "file_unchanged": True}
    closed = run["saved_and_closed"]
    assert not closed["window_open"] and closed["file"].rstrip().endswith("// my note")


def test_screenshots_at_1x_and_2x_exist(run: dict[str, Any]) -> None:
    for key in ("shot_1x", "shot_2x", "shot_difference", "shot_log", "shot_probe"):
        assert Path(run[key]).stat().st_size > 10_000


if __name__ == "__main__":
    raise SystemExit(_drive(Path(sys.argv[1]).resolve()))
