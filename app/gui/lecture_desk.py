"""The window's side of giving a lecture: opening and closing one, the keys,
the caption band under the view, the black screen, the step's probe point and
the exercise a step opens. The stepping itself is app.state.lecture_player's."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from imgui_bundle import imgui

from app.gui import panel_lecture
from app.gui.panel_exercise import ExercisePanel
from app.state import lecture_player
from app.state.lecture_player import LecturePlayer
from app.state.recent import RecentFiles
from app.state.state import AppState

CAPTION_WINDOW = "Caption"
NO_DECORATION = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
                 | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings
                 | imgui.WindowFlags_.no_bring_to_front_on_focus
                 | imgui.WindowFlags_.no_title_bar | imgui.WindowFlags_.no_scrollbar
                 | imgui.WindowFlags_.no_scroll_with_mouse)
CAPTION_BACKGROUND = imgui.ImVec4(0.05, 0.05, 0.06, 1.0)


class LectureDesk:
    def __init__(self) -> None:
        self.player: LecturePlayer | None = None
        self._probed_for: int | None = None  # the step whose probe point was probed
        self._news = ""  # a save's news, for the status line

    def open(self, state: AppState, path: Path, step: int = 1,
             recent: RecentFiles | None = None) -> bool:
        """Open a lecture file at `step` (from 1); a mistake in it is the status line."""
        from app.content import lectures
        from app.scenefiles.presets import PresetError

        try:
            lecture = lectures.load(path)
        except PresetError as e:
            state.status = f"Lecture not opened: {e}"
            return False
        self.player = LecturePlayer(lecture)
        self._probed_for = None
        self.player.go(state, min(max(step, 1), len(lecture.steps)) - 1)
        if recent is not None:
            recent.note(path)
        return True

    def save(self) -> None:
        """The Lecture section's Save; its news goes to the status line on the next frame."""
        if self.player is not None:
            self._news = lecture_player.save(self.player)

    def requests(self, state: AppState, exercise: ExercisePanel, recent: RecentFiles) -> None:
        """Once a frame, before the panels: what was asked for, and the motion."""
        if state.want_lecture is not None:
            path, step = state.want_lecture
            state.want_lecture = None
            self.open(state, path, step, recent)
        if state.want_lecture_closed:
            state.want_lecture_closed = False
            if self.player is not None:
                state.status = f"Lecture {self.player.lecture.title} closed"
            self.player = None
            state.labels, state.lecture_label = (), None
        if self._news:
            state.status, self._news = self._news, ""
        player = self.player
        if player is None:
            return
        if player.want_exercise:
            exercise.choose(player.want_exercise)
            player.want_exercise = ""
        player.tick(state)  # the frame loop keeps idling off while it moves (moving())

    def presented_sections(self) -> tuple[str, ...]:
        return self.player.presented_sections() if self.player is not None else ()

    def step_news(self) -> str:
        """The status a step sets as it comes on show: its caption says as much."""
        return self.player.news if self.player is not None else ""

    def moving(self) -> bool:
        return self.player is not None and self.player.moving

    def key(self, state: AppState, action: str) -> None:
        player = self.player
        if player is None:
            return
        if action == "lecture-black":
            player.toggle_black()
            return
        steps: dict[str, Callable[[AppState], None]] = {
            "lecture-next": player.next, "lecture-back": player.previous,
            "lecture-restore": player.restore,
            "lecture-first": lambda s: player.go(s, 0),
            "lecture-last": lambda s: player.go(s, player.count - 1)}
        steps[action](state)
        self._probed_for = None

    def probe(self, state: AppState, view_size: tuple[int, int]) -> None:
        """A step's probe point, on a surface in world coordinates, is probed
        at the pixel it shows in, once per step (the teacher may probe
        elsewhere): the probe takes the surface point there and holds it
        through a zoom, an orbit or a resized view. Tried again each frame
        while the point is not in the view."""
        player = self.player
        if player is None or player.step.show.probe is None or view_size[0] <= 0:
            return
        if self._probed_for == player.index:
            return
        pixel = player.probe_pixel(state, *view_size)
        if pixel is not None:
            self._probed_for = player.index
            state.probe_pixel = pixel
            state.follow_probe(*view_size)  # the point at that pixel of a view this size

    def caption_window(self, y: float, w: float, h: float, factor: float = 1.0) -> None:
        if self.player is None or h <= 0:
            return
        imgui.set_next_window_pos(imgui.ImVec2(0, y))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        imgui.push_style_color(imgui.Col_.window_bg, CAPTION_BACKGROUND)
        imgui.begin(CAPTION_WINDOW, None, NO_DECORATION)
        panel_lecture.draw_caption(self.player, w, factor)
        imgui.end()
        imgui.pop_style_color()

    def black_screen(self, display: imgui.ImVec2) -> None:
        """B or ".": the projector goes black, over everything, until the next key."""
        if self.player is not None and self.player.black:
            imgui.get_foreground_draw_list().add_rect_filled(
                imgui.ImVec2(0, 0), display, imgui.get_color_u32(imgui.ImVec4(0, 0, 0, 1)))
