"""Code view panel: the scene as the course's fixed-function init() in C
(app.teaching.codegen.fixed_function_c, compiled by tests/test_codegen.py), and the
GLSL the active variant was compiled from (the assembled vertex and fragment
sources, which the viewport hands over: no GL here); each with Copy."""

from __future__ import annotations

import functools

from imgui_bundle import hello_imgui, imgui

from app.gui import fonts
from app.gui.state import AppState
from app.model.scene import Scene
from app.teaching.codegen import fixed_function_c


@functools.lru_cache(maxsize=4)
def c_code(scene: Scene) -> str:
    return fixed_function_c(scene)


def _lines(text: str, lines: tuple[int, int] | None) -> str:
    """A lecture step's lines of the code (from 1, both ends included), numbered."""
    if lines is None:
        return text
    first, last = lines
    shown = text.splitlines()[first - 1:last]
    return "\n".join(f"{first + i:3d}  {line}" for i, line in enumerate(shown))


def draw(state: AppState, sources: tuple[str, str, str] | None) -> None:
    """`sources`: (variant label, vertex text, fragment text) of the last draw."""
    if not imgui.collapsing_header("Code view"):
        return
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
            state.code_view_text = text
            with fonts.monospace():
                imgui.input_text_multiline(f"##{title}", text,
                                           imgui.ImVec2(-1, hello_imgui.em_size(22.0)),
                                           imgui.InputTextFlags_.read_only)
            imgui.end_tab_item()
    imgui.end_tab_bar()
