"""Code view panel: the scene as the course's fixed-function init() in C
(app.teaching.codegen.fixed_function_c, compiled by tests/test_codegen.py), and the
GLSL the active variant was compiled from (the assembled vertex and fragment
sources, which the viewport hands over: no GL here); each with Copy."""

from __future__ import annotations

import functools

from imgui_bundle import hello_imgui, imgui

from app.gui import fonts
from app.model.scene import Scene
from app.state.state import AppState
from app.teaching.codegen import fixed_function_c

GUTTER = 5  # a step's numbered lines: the number right-aligned in 3, then 2 spaces


@functools.lru_cache(maxsize=4)
def c_code(scene: Scene) -> str:
    return fixed_function_c(scene)


def _lines(text: str, lines: tuple[int, int] | None) -> str:
    """A lecture step's lines of the code (from 1, both ends included), numbered."""
    if lines is None:
        return text
    first, last = lines
    shown = text.splitlines()[first - 1:last]
    return "\n".join(f"{first + i:{GUTTER - 2}d}  {line}" for i, line in enumerate(shown))


def draw(state: AppState, sources: tuple[str, str, str] | None) -> None:
    """`sources`: (variant label, vertex text, fragment text) of the last draw."""
    if not imgui.begin_tab_bar("code"):
        return
    texts: list[tuple[str, str]] = [("Fixed-function C", c_code(state.scene))]
    if sources is not None:
        _, vertex, fragment = sources
        texts += [("GLSL fragment", fragment), ("GLSL vertex", vertex)]
    wanted, state.code_tab = state.code_tab, ""  # a lecture step's tab, chosen once
    for title, text in texts:
        flags = imgui.TabItemFlags_.set_selected if title == wanted else 0
        if imgui.begin_tab_item(title, None, flags)[0]:
            text = _lines(text, state.code_lines)
            if imgui.button(f"Copy##{title}"):
                imgui.set_clipboard_text(text)
                state.status = f"{title} copied to the clipboard ({len(text.splitlines())} lines)"
            if title.startswith("GLSL") and sources is not None:
                imgui.same_line()
                imgui.text_disabled(f"variant: {sources[0]}")
            imgui.same_line()
            _, state.code_wrap = imgui.checkbox(f"Wrap lines##{title}", state.code_wrap)
            imgui.set_item_tooltip("Long lines continue on the next one, indented, instead "
                                   "of running past the panel's edge (which scrolls sideways: "
                                   "the scroll bar, or Shift + the wheel)")
            state.code_view_text = text
            _code_box(title, text, state.code_wrap, GUTTER if state.code_lines else 0)
            imgui.end_tab_item()
    imgui.end_tab_bar()


def _code_box(title: str, text: str, wrap: bool, gutter: int) -> None:
    """The code in a scrolling box of its own. A line wider than the panel
    (light.c's glOrtho at 2x) either scrolls sideways (a horizontal scroll
    bar; Shift + wheel) or wraps, each continuation indented under its line:
    a read-only text field, as it was, could neither and cut lines mid-token."""
    with fonts.monospace():
        imgui.begin_child(f"##code-{title}", imgui.ImVec2(-1, hello_imgui.em_size(22.0)),
                          imgui.ChildFlags_.borders,
                          0 if wrap else imgui.WindowFlags_.horizontal_scrollbar)
        if wrap:
            for line in text.splitlines() or [""]:
                _wrapped_line(line, gutter)
        else:
            imgui.text_unformatted(text)
        imgui.end_child()


def _wrapped_line(line: str, gutter: int) -> None:
    """One line of code wrapped at the box's edge; its continuations start
    under the code's own indentation plus two characters, past the `gutter`
    characters of a line number (a step's numbered lines), not under it."""
    code = line[gutter:]
    body = code.lstrip(" ")
    indent = imgui.calc_text_size(" " * (gutter + len(code) - len(body) + 2)).x if body else 0.0
    width = imgui.get_content_region_avail().x
    first = True
    while True:
        room = max(width - (0.0 if first else indent), imgui.calc_text_size("MMMM").x)
        cut = _fitting(line, room)
        if not first:
            imgui.set_cursor_pos_x(imgui.get_cursor_pos_x() + indent)
        imgui.text_unformatted(line[:cut])
        line, first = line[cut:], False
        if not line:
            return


def _fitting(line: str, room: float) -> int:
    """How many characters of `line` fit in `room` pixels (at least one), cut
    after a space or a comma where one is near the edge, never mid-token when
    it can be helped."""
    if imgui.calc_text_size(line).x <= room:
        return len(line)
    low, high = 1, len(line)
    while low < high:  # the longest prefix that fits
        mid = (low + high + 1) // 2
        if imgui.calc_text_size(line[:mid]).x <= room:
            low = mid
        else:
            high = mid - 1
    breaks = [i + 1 for i, ch in enumerate(line[:low]) if ch in " ," and i + 1 > low // 2]
    return breaks[-1] if breaks else low
