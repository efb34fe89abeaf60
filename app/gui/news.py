"""The status line's news while the panels are hidden (presentation mode).

In front of the class the status bar is gone with the panels, so F12 (a
screenshot saved, or not) or a refused file would give no sign at all. The
latest message shows instead for a few seconds in a small box over the view's
lower-left corner. Only news that came while presenting: pressing Tab right
after an edit shows the class the view, not the edit's message. ImGui draws
the box over the window only: a screenshot file is rendered offscreen
(Lab.take_screenshot) and never contains it.
"""

from __future__ import annotations

import time

from imgui_bundle import hello_imgui, imgui

from app.state.state import AppState

WINDOW = "##news"
SECONDS = 4.0  # long enough to read a path aloud, short of the status line's 8 s
_FLAGS = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.no_inputs
          | imgui.WindowFlags_.always_auto_resize | imgui.WindowFlags_.no_saved_settings
          | imgui.WindowFlags_.no_focus_on_appearing | imgui.WindowFlags_.no_nav
          | imgui.WindowFlags_.no_move)


class News:
    def __init__(self) -> None:
        self.presenting_since: float | None = None

    def draw(self, state: AppState, now: float | None = None, *, bottom: float = 0.0,
             quiet: str = "") -> bool:
        """Draw the news box when presenting and fresh news came since; True if drawn.
        `bottom`: the height kept free under it (a lecture's caption band); `quiet`:
        a message the class has on screen already (a lecture's step, in its caption)."""
        now = time.monotonic() if now is None else now
        if not state.presentation:
            self.presenting_since = None
            return False
        if self.presenting_since is None:
            self.presenting_since = now
        if not state.status or state.status_at < self.presenting_since \
                or now - state.status_at >= SECONDS or state.status == quiet:
            return False
        _box(state.status, bottom)
        return True


def _box(text: str, bottom: float) -> None:
    display = imgui.get_io().display_size
    margin = hello_imgui.em_size(0.8)
    imgui.set_next_window_pos(imgui.ImVec2(margin, display.y - margin - bottom),
                              imgui.Cond_.always,
                              imgui.ImVec2(0.0, 1.0))
    # Wrapped at most across the view, so a long path stays on screen.
    imgui.set_next_window_size_constraints(imgui.ImVec2(0, 0),
                                           imgui.ImVec2(display.x - 2 * margin, display.y))
    imgui.set_next_window_bg_alpha(0.85)
    imgui.begin(WINDOW, None, _FLAGS)
    imgui.push_text_wrap_pos(display.x - 3 * margin)
    imgui.text_unformatted(text)
    imgui.pop_text_wrap_pos()
    imgui.end()
