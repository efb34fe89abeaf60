"""The side panel follows a section the user opens: at 2x the sections below
the first few open out of sight, and a header clicked open showed nothing
until the panel was scrolled by hand. Each section is measured as it is drawn
(its top and bottom in the panel's content coordinates); one that was closed
in the last frame and is open now is scrolled into view: its end shown, or
its header at the top when it is taller than the panel. It is followed for a
few frames after: what lies above it may settle a frame late (a lecture
step's own text), and a scroll worked out in the opening frame alone fell
short of the section's end. Scrolled by hand meanwhile, the panel stays put."""

from __future__ import annotations

from imgui_bundle import imgui

FOLLOW_FRAMES = 10  # frames a newly opened section is kept in view


class SectionScroll:
    def __init__(self) -> None:
        self.extent: dict[str, tuple[float, float]] = {}  # name: (top, bottom)
        self._open: set[str] | None = None  # None: the first frame, nothing "opened"
        self._now: set[str] = set()
        self._target: float | None = None
        self._follow: tuple[str, int] | None = None  # the section opened, frames left
        self._set: float | None = None  # the scroll last asked for while following

    def before(self) -> float:
        return imgui.get_cursor_pos_y()

    def after(self, name: str, top: float) -> None:
        bottom = imgui.get_cursor_pos_y()
        self.extent[name] = (top, bottom)
        # A closed section is its header alone, one frame height and its
        # spacing; an open one has at least a line more.
        header = imgui.get_frame_height_with_spacing()
        if bottom - top > header + 0.5 * imgui.get_text_line_height():
            self._now.add(name)
            if self._open is not None and name not in self._open and self._target is None:
                self._follow, self._set = (name, FOLLOW_FRAMES), None
                self._target = self._into_view(top, bottom)
            elif self._follow is not None and self._follow[0] == name and self._target is None:
                asked = self._set
                if asked is not None and abs(imgui.get_scroll_y()
                                             - min(asked, imgui.get_scroll_max_y())) > 0.5:
                    self._follow = None  # scrolled by hand: the panel stays there
                else:
                    self._target = self._into_view(top, bottom)

    def end_frame(self) -> None:
        """After the last section, inside the panel's window: scroll, then
        remember which sections are open for the next frame."""
        if self._target is not None:
            imgui.set_scroll_y(self._target)
            self._set = self._target
        if self._follow is not None:
            name, left = self._follow
            self._follow = (name, left - 1) if left > 1 and name in self._now else None
        self._open, self._now, self._target = self._now, set(), None

    @staticmethod
    def _into_view(top: float, bottom: float) -> float | None:
        height = imgui.get_window_height()
        scroll = imgui.get_scroll_y()
        if bottom - top > height:
            return top
        if bottom > scroll + height:
            return bottom - height
        return None
