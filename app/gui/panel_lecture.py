"""The Lecture section (at the top of the side panel while a lecture is open) and
the caption band under the 3D view: what the teacher sees and what the class reads.

The section has the strip of steps (the current one marked), the step's heading,
caption and speaker notes, the stepping buttons, and the lecture's own edits. The
notes are drawn here only: in presentation mode (Tab) the panel is hidden, so they
never reach the projector."""

from __future__ import annotations

from collections.abc import Callable

from imgui_bundle import hello_imgui, imgui

from app.gui import tooltips
from app.state.lecture_player import LecturePlayer
from app.state.state import AppState

CAPTION_SCALE = 1.7  # the caption's type, in UI font heights: read from the back of the room
HEADING_SCALE = 2.1
MIN_CAPTION_SCALE = 1.0  # a caption too long for its band shrinks to the panels' size, no less
CURRENT = imgui.ImVec4(0.95, 0.75, 0.2, 1.0)


def draw(state: AppState, player: LecturePlayer | None, save: Callable[[], None]) -> None:
    if player is None:
        return
    step = player.step
    _strip(state, player)
    imgui.text(f"Step {step.number} of {player.count}: {step.heading}")
    if player.detoured(state):
        imgui.same_line()
        imgui.text_colored(CURRENT, "(detour: R returns)")
    imgui.push_text_wrap_pos(0.0)
    imgui.text_disabled("Caption (on the projector)")
    imgui.text("\n".join(step.caption_lines))
    imgui.text_disabled("Notes (never on the projector)")
    imgui.text(step.notes or "(none)")
    imgui.pop_text_wrap_pos()
    width = hello_imgui.em_size(5.2)
    imgui.begin_disabled(player.index == 0)
    if imgui.button("< Back", imgui.ImVec2(width, 0)):
        player.previous(state)
    imgui.end_disabled()
    imgui.same_line()
    imgui.begin_disabled(player.index + 1 >= player.count)
    if imgui.button("Next >", imgui.ImVec2(width, 0)):
        player.next(state)
    imgui.end_disabled()
    imgui.same_line()
    if imgui.button("As written", imgui.ImVec2(width, 0)):
        player.restore(state)
    tooltips.show("R: the step as the lecture writes it; the detour stays on the undo stack")
    imgui.same_line()
    if imgui.button("Close", imgui.ImVec2(width, 0)):
        state.want_lecture_closed = True
    if imgui.tree_node("Edit this lecture"):
        if imgui.button("Update this step from the view"):
            player.update_step(state)
        tooltips.show("This step's changes become the differences between the scene it "
                      "builds on and what the view shows")
        if imgui.button("Insert a step after this one"):
            player.insert_step(state)
        imgui.begin_disabled(not player.edits)
        if imgui.button("Undo lecture edit"):
            player.undo_edit(state)
        imgui.end_disabled()
        imgui.same_line()
        imgui.begin_disabled(not player.edited)
        if imgui.button("Save lecture"):
            save()
        imgui.end_disabled()
        imgui.tree_pop()


def _strip(state: AppState, player: LecturePlayer) -> None:
    """One small button per step, wrapping; the current step in the accent colour."""
    style = imgui.get_style()
    side = imgui.get_frame_height() * 1.25
    room = imgui.get_content_region_avail().x
    x = 0.0
    for i, step in enumerate(player.lecture.steps):
        if i and x + side <= room:
            imgui.same_line(0.0, style.item_spacing.x * 0.5)
        elif i:
            x = 0.0
        current = i == player.index
        if current:
            imgui.push_style_color(imgui.Col_.button, CURRENT)
            imgui.push_style_color(imgui.Col_.text, imgui.ImVec4(0, 0, 0, 1))
        if imgui.button(f"{step.number}##step{i}", imgui.ImVec2(side, 0)):
            player.go(state, i)
        if current:
            imgui.pop_style_color(2)
        tooltips.show(step.heading)
        x += side + style.item_spacing.x * 0.5


def caption_fit(player: LecturePlayer | None, width: float,
                room: float) -> tuple[float, float]:
    """The caption band's height under a view `width` wide, and the factor its
    type is drawn at: 1 (CAPTION_SCALE, HEADING_SCALE) when the heading and the
    caption fit in `room`, else the largest that does, down to the panels' own
    text size. At 2x beside a step's instruments a caption was cut mid-sentence."""
    if player is None:
        return 0.0, 1.0
    factor = 1.0
    least = MIN_CAPTION_SCALE / CAPTION_SCALE
    while True:
        height = _caption_height(player, width, factor)
        if height <= room or factor <= least:
            return min(height, room), factor
        factor = max(least, factor * 0.92)


def _caption_height(player: LecturePlayer, width: float, factor: float) -> float:
    """The heading and the caption in their type times `factor`, each caption
    line wrapped as draw_caption wraps it."""
    size = imgui.get_font_size()
    pad = size * 0.6
    base = imgui.get_style().font_size_base
    imgui.push_font(None, HEADING_SCALE * factor * base)
    height = imgui.get_text_line_height_with_spacing()
    imgui.pop_font()
    imgui.push_font(None, CAPTION_SCALE * factor * base)
    for line in player.step.caption_lines or [""]:
        height += imgui.calc_text_size("\n".join(wrapped_caption(line, width - 2 * pad))).y
        height += imgui.get_style().item_spacing.y
    imgui.pop_font()
    return height + 2 * pad


def wrapped_caption(line: str, room: float) -> list[str]:
    """A caption line's rows on screen, in the current font, broken where
    ImGui's word wrap breaks it to fit `room` pixels. The band draws these
    rows itself, so that what it measures is what it draws and the window
    tests read each row in ImGui's log of the text drawn."""
    font, size = imgui.get_font(), imgui.get_font_size()
    rows: list[str] = []
    while True:
        cut = font.calc_word_wrap_position_python(size, line, max(room, 1.0))
        if cut >= len(line) or cut <= 0:
            return [*rows, line]
        rows.append(line[:cut].rstrip(" "))
        line = line[cut:].lstrip(" ")


def draw_caption(player: LecturePlayer, width: float, factor: float = 1.0) -> None:
    """Inside the caption window: the step's heading and caption, never the notes.
    The text is ImGui text (not draw-list text), so the window tests read it in
    ImGui's log of what was drawn."""
    size = imgui.get_font_size()
    pad = size * 0.6
    imgui.set_cursor_pos(imgui.ImVec2(pad, pad))
    step = player.step
    base = imgui.get_style().font_size_base  # unscaled: push_font applies the UI scale
    imgui.push_font(None, HEADING_SCALE * factor * base)
    imgui.text_colored(CURRENT, step.heading)
    imgui.pop_font()
    imgui.push_font(None, CAPTION_SCALE * factor * base)
    for line in step.caption_lines:
        imgui.set_cursor_pos_x(pad)
        imgui.text("\n".join(wrapped_caption(line, width - 2 * pad)))
    imgui.pop_font()
