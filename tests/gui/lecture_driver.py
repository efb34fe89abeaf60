"""Issue 23's journey: the shipped lecture given in the real window, through the Test Engine.

    python tests/gui/lecture_driver.py OUT_DIR [UI_SCALE] [WxH] [glyphs]

The lecture is dropped on the window, Tab presents it, and the keys a
presenter's remote sends step it forward to the end and back to the start
(PageDown, Space, Right and Down in turn; PageUp, Backspace, Left and Up back).
On every step the driver saves the 3D view's pixels with the scene and the
instruments it shows (OUT_DIR/<name>.npy, .toml, .json), ImGui's log of the
text drawn in that frame, and the whole window as the X server shows it
(<name>.png), for tests/gui/test_lecture.py to hold against headless renders and
for a person to look at. Then: B blacks the screen, a detour and R, a step that
opens an exercise, and out of presentation mode the notes in the panel.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui  # noqa: E402
from PIL import Image  # noqa: E402

from app.content import lectures  # noqa: E402
from app.gui.app import Lab  # noqa: E402
from app.scenefiles import presets  # noqa: E402
from tests.gui.frames import Ctx  # noqa: E402
from tests.gui.screen import shown_text, window_pixels  # noqa: E402
from tests.gui.steps_loop import drop_files, run_steps, start_lab  # noqa: E402

LECTURE = lectures.find("lighting")
CODE_TAB = "Fixed-function C"  # the tab the lecture's code steps show
FORWARD = (imgui.Key.page_down, imgui.Key.space, imgui.Key.right_arrow, imgui.Key.down_arrow)
BACK = (imgui.Key.page_up, imgui.Key.backspace, imgui.Key.left_arrow, imgui.Key.up_arrow)
SETTLE = 6
GLYPHS = len(sys.argv) > 4 and sys.argv[4] == "glyphs"


def _record(ctx: Ctx, lab: Lab, out: Path, name: str) -> dict[str, Any]:
    """The view's pixels and the scene drawn in the same frame, the text drawn,
    the window as shown, and what the lecture and the instruments say."""
    ctx.yield_(SETTLE)
    state, desk = lab.state, lab.desk
    assert desk.player is not None and lab.viewport is not None
    box: list[tuple[np.ndarray, str]] = []
    viewport = lab.viewport
    lab.call_in_frame(lambda: box.append((viewport.read_pixels(), presets.dumps(state.scene))))
    while not box:
        ctx.yield_()
    pixels, scene = box[0]
    np.save(out / f"{name}.npy", pixels)
    (out / f"{name}.toml").write_text(scene)
    text = shown_text(ctx)
    Image.fromarray(window_pixels(ctx, lab, 2)).save(out / f"{name}.png")
    player = desk.player
    return {"step": player.index + 1, "heading": player.step.heading,
            "caption": player.step.caption, "notes": player.step.notes,
            "text": text, "split": state.split_mode.value, "split_x": state.split_x,
            "term": state.term_mode.value, "term_light": state.term_light,
            "marker": list(state.marker_colour), "normals": state.show_normals,
            "probe_pixel": state.probe_pixel, "labels": list(state.labels),
            "presentation": state.presentation, "black": player.black,
            "motion": player.step.motion is not None, "size": list(viewport.size),
            "detour": player.detoured(state), "status": state.status_line()}


def open_and_present(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    assert drop_files(lab, [LECTURE]), "the window takes drops"
    ctx.yield_(3)
    # The pictures are compared with glyph-free renders; a person's walk keeps them.
    lab.state.show_glyphs = GLYPHS
    lab.state.motion_resolution = False  # a moving step draws at full resolution too
    ctx.key_press(imgui.Key.tab)
    return {"opened": lab.desk.player is not None, **_record(ctx, lab, out, "forward-01")}


def forward(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    assert lab.desk.player is not None
    seen = {}
    for i in range(1, lab.desk.player.count):
        ctx.key_press(FORWARD[i % len(FORWARD)])
        seen[f"{i + 1:02d}"] = _record(ctx, lab, out, f"forward-{i + 1:02d}")
    ctx.key_press(imgui.Key.page_down)  # past the end: stays on the last step
    ctx.yield_(2)
    seen["past_end"] = {"step": lab.desk.player.index + 1}
    return seen


def back(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    assert lab.desk.player is not None
    seen = {}
    for i in range(lab.desk.player.count - 2, -1, -1):
        ctx.key_press(BACK[i % len(BACK)])
        seen[f"{i + 1:02d}"] = _record(ctx, lab, out, f"back-{i + 1:02d}")
    return seen


def at_2x(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """Presented at 2x, every step forward: where the caption band's text ends
    against the band's bottom edge (at 2x beside a step's instruments a caption
    was cut mid-sentence). Then back to step 1 at 1x, as `back` left it."""
    from app.gui.lecture_desk import CAPTION_WINDOW

    player = lab.desk.player
    assert player is not None
    lab.state.ui_scale = 2.0
    ctx.yield_(3)
    seen: dict[str, Any] = {}
    for i in range(player.count):
        if i:
            ctx.key_press(imgui.Key.page_down)
        ctx.yield_(3)
        band = imgui.internal.find_window_by_name(CAPTION_WINDOW)
        seen[f"{i + 1:02d}"] = {
            "heading": player.step.heading, "step": player.index + 1,
            "band": [band.pos.x, band.pos.y, band.size.x, band.size.y],
            "text_bottom": band.dc.cursor_max_pos.y,
            "font": imgui.get_font_size(), "caption": player.step.caption,
            "text": shown_text(ctx)}
        if player.step.show.code:  # the code box the class reads: anything past its edge?
            box = ctx.window_info(f"//Controls/code/{CODE_TAB}/##code-{CODE_TAB}",
                                  imgui.test_engine.TestOpFlags_.no_error).window
            seen[f"{i + 1:02d}"]["code_past_edge"] = box.scroll_max.x if box is not None else None
            if player.step.show.lines is not None and box is not None:
                # Numbered lines: where the box lies and how wide a character
                # is, with the window as shown, for the gutter's pixels.
                from app.gui import fonts

                with fonts.monospace():
                    char = imgui.calc_text_size("M").x
                name = f"at-2x-{i + 1:02d}-code"
                np.save(out / f"{name}.npy", window_pixels(ctx, lab, 2))
                seen[f"{i + 1:02d}"]["numbered_box"] = {
                    "pixels": str(out / f"{name}.npy"), "char": char,
                    "inner": [box.inner_rect.min.x, box.inner_rect.min.y,
                              box.inner_rect.max.x, box.inner_rect.max.y],
                    "padding": box.window_padding.x}
        if i == 9:  # the Lambert step, with the probe's panel beside it: for a person
            Image.fromarray(window_pixels(ctx, lab, 2)).save(out / "at-2x-10.png")
    # Every caption line wrapped as the band wraps it, in its type at 2x, to
    # each width from 12 to 60 em: the rows where an equation would break.
    from app.gui import panel_lecture

    base = imgui.get_style().font_size_base
    imgui.push_font(None, panel_lecture.CAPTION_SCALE * base)
    em = imgui.get_font_size()
    rows = {round(k * em / 2): [row for s in player.lecture.steps for line in s.caption_lines
                                for row in panel_lecture.wrapped_caption(line, k * em / 2)]
            for k in range(24, 121)}
    imgui.pop_font()
    ctx.key_press(imgui.Key.home)
    lab.state.ui_scale = 1.0
    ctx.yield_(3)
    return {"steps": seen, "rows_by_width": rows}


def keys(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """End and Home; B and "."; a detour (the light turned off) and R."""
    player = lab.desk.player
    assert player is not None
    seen: dict[str, Any] = {}
    ctx.key_press(imgui.Key.end)
    ctx.yield_(2)
    seen["end"] = player.index + 1
    ctx.key_press(imgui.Key.home)
    ctx.yield_(2)
    seen["home"] = player.index + 1
    ctx.key_press(imgui.Key.b)
    seen["black"] = _record(ctx, lab, out, "black")
    ctx.key_press(imgui.Key.period)
    ctx.yield_(2)
    seen["unblack"] = player.black
    state = lab.state
    from dataclasses import replace

    state.edit(replace(state.scene, background=(0.5, 0.0, 0.5)), key="detour")
    seen["detour"] = _record(ctx, lab, out, "detour")
    ctx.key_press(imgui.Key.r)
    seen["restored"] = _record(ctx, lab, out, "restored")
    seen["undo_steps"] = len(state.history.undo_stack)
    return seen


def exercise_and_notes(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The last step opens its exercise; out of presentation the panel shows the notes."""
    player = lab.desk.player
    assert player is not None
    ctx.key_press(imgui.Key.end)
    ctx.yield_(4)
    exercise = lab.exercise.exercise.name if lab.exercise.exercise is not None else None
    ctx.key_press(imgui.Key.tab)  # out of presentation
    record = _record(ctx, lab, out, "panel")
    return {"exercise": exercise, "want": player.step.exercise, **record}


def exercise_opened_at_2x(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """Not presenting, at 2x, the Exercise section closed: End steps to the
    exercise's step, which opens the section near the panel's bottom. Where its
    last row of buttons lies against the panel's visible part, once settled."""
    from app.gui.app import PANEL_WINDOW

    ctx.key_press(imgui.Key.home)
    ctx.set_ref("//Controls")
    ctx.item_close("Exercise")
    lab.state.ui_scale = 2.0
    ctx.yield_(4)
    ctx.key_press(imgui.Key.end)
    ctx.yield_(12)
    info = ctx.item_info("//Controls/**/New from template", imgui.test_engine.TestOpFlags_.no_error)
    clip = imgui.internal.find_window_by_name(PANEL_WINDOW).inner_clip_rect
    row = [info.rect_full.min.y, info.rect_full.max.y] if info is not None and info.id_ else None
    Image.fromarray(window_pixels(ctx, lab, 2)).save(out / "exercise-at-2x.png")
    lab.state.ui_scale = 1.0
    ctx.yield_(3)
    return {"row": row, "visible": [clip.min.y, clip.max.y], "step": lab.desk.player.index + 1
            if lab.desk.player is not None else None}


def close_and_pick(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Lecture section's Close, then the Scene panel's lecture list."""
    ctx.set_ref("//Controls")
    ctx.item_click("**/Close")
    ctx.yield_(3)
    closed = lab.desk.player is None and not lab.state.labels
    ctx.item_open("Scene")
    index = lectures.listing().index(LECTURE)
    ctx.combo_click(f"##lecture/###lecture{index}")
    ctx.yield_(3)
    player = lab.desk.player
    return {"closed": closed, "reopened": player is not None,
            "step": player.index + 1 if player is not None else None,
            "label": lab.state.document_label()}


JOURNEY = (("open", open_and_present), ("forward", forward), ("back", back),
           ("at_2x", at_2x), ("keys", keys), ("exercise", exercise_and_notes),
           ("exercise_at_2x", exercise_opened_at_2x), ("pick", close_and_pick))


def main(out: Path, scale: float, window: tuple[int, int]) -> int:
    lab = start_lab(out, "phong-full", warm_up=False, ui_scale=scale)
    code = run_steps(lab, JOURNEY, out, out / "results.json", window)
    (out / "lecture.json").write_text(json.dumps({"steps": len(lectures.load(LECTURE).steps)}))
    return code


if __name__ == "__main__":
    size = sys.argv[3] if len(sys.argv) > 3 else "1280x720"
    w, h = (int(v) for v in size.split("x"))
    raise SystemExit(main(Path(sys.argv[1]).resolve(),
                          float(sys.argv[2]) if len(sys.argv) > 2 else 1.0, (w, h)))
