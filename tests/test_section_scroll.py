"""app.gui.section_scroll against a panel simulated frame by frame: ImGui's
calls it makes (the cursor, the window's height and scroll, set_scroll_y
applied at the next frame and clamped to the content) answered by a model,
so that the layout can shift between frames as it did in the window.

Walking the lecture at 2x in a 1400x860 window, stepping to the exercise's
step opened the Exercise section at the panel's bottom with its buttons cut
off: the scroll was worked out in the opening frame, and what lay above the
section settled 22 px taller a frame later (tests/gui/test_lecture.py holds
the same journey in its own window, where the layout happens to settle at once).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from app.gui import section_scroll
from app.gui.section_scroll import SectionScroll

HEADER = 20.0  # a closed section's height (its header and spacing)
LINE = 16.0


@dataclass
class Panel:
    """The side panel: a window `height` tall over content `content` tall."""

    height: float = 800.0
    scroll: float = 0.0
    content: float = 0.0
    cursor: float = 0.0
    asked: list[float] = field(default_factory=list)

    # The ImGui calls SectionScroll makes.
    def get_cursor_pos_y(self) -> float:
        return self.cursor

    def get_frame_height_with_spacing(self) -> float:
        return HEADER

    def get_text_line_height(self) -> float:
        return LINE

    def get_window_height(self) -> float:
        return self.height

    def get_scroll_y(self) -> float:
        return self.scroll

    def get_scroll_max_y(self) -> float:
        return max(0.0, self.content - self.height)

    def set_scroll_y(self, y: float) -> None:
        self.asked.append(y)

    def frame(self, scroller: SectionScroll, sections: list[tuple[str, float]]) -> None:
        """One frame: each (name, height) drawn in order, then the scroll
        asked for applied as ImGui applies it, at the next frame's Begin."""
        self.cursor = 0.0
        for name, tall in sections:
            top = scroller.before()
            self.cursor += tall
            scroller.after(name, top)
        scroller.end_frame()
        self.content = self.cursor
        if self.asked:
            self.scroll = min(max(self.asked[-1], 0.0), self.get_scroll_max_y())
            self.asked.clear()

    def shows_whole(self, sections: list[tuple[str, float]], name: str) -> bool:
        top = 0.0
        for n, tall in sections:
            if n == name:
                return self.scroll <= top and top + tall <= self.scroll + self.height
            top += tall
        raise KeyError(name)


@pytest.fixture
def panel(monkeypatch: pytest.MonkeyPatch) -> Panel:
    model = Panel()
    monkeypatch.setattr(section_scroll, "imgui", model)
    return model


def _layout(above: float, exercise_open: bool) -> list[tuple[str, float]]:
    return [("Lecture", above), ("Scene", 900.0), ("Lights", 700.0), ("Stats", HEADER),
            ("Exercise", 200.0 if exercise_open else HEADER), ("Help", HEADER)]


def test_a_section_opened_while_the_layout_above_settles_ends_in_view(panel: Panel) -> None:
    scroller = SectionScroll()
    for _ in range(3):
        panel.frame(scroller, _layout(600.0, exercise_open=False))
    # The step: the Exercise section opens, and the Lecture section's text
    # for the new step is one line taller from the next frame on.
    panel.frame(scroller, _layout(600.0, exercise_open=True))
    for _ in range(4):
        panel.frame(scroller, _layout(622.0, exercise_open=True))
    assert panel.shows_whole(_layout(622.0, True), "Exercise"), panel.scroll


def test_a_panel_scrolled_by_hand_while_followed_stays_where_it_was_put(panel: Panel) -> None:
    scroller = SectionScroll()
    for _ in range(3):
        panel.frame(scroller, _layout(600.0, exercise_open=False))
    panel.frame(scroller, _layout(600.0, exercise_open=True))
    panel.scroll = 100.0  # the wheel, towards the top
    for _ in range(6):
        panel.frame(scroller, _layout(622.0, exercise_open=True))
    assert panel.scroll == 100.0


def test_an_open_section_is_not_followed_once_its_frames_are_over(panel: Panel) -> None:
    scroller = SectionScroll()
    panel.frame(scroller, _layout(600.0, exercise_open=False))
    panel.frame(scroller, _layout(600.0, exercise_open=True))
    for _ in range(section_scroll.FOLLOW_FRAMES + 2):
        panel.frame(scroller, _layout(600.0, exercise_open=True))
    settled = panel.scroll
    # Long after it opened, the text above grows: the panel no longer moves for it.
    for _ in range(3):
        panel.frame(scroller, _layout(700.0, exercise_open=True))
    assert panel.scroll == settled
