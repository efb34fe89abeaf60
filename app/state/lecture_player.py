"""Giving a lecture in the lab: where the teacher is in it, and what stepping does
to the lab's state. No ImGui here: a test or a script drives it without a window.

Stepping onto a step puts its scene on show as an opened document (the scene
that was on show stays on the undo stack), sets the instruments the step asks
for and starts its motion. The teacher may change anything live: that is a
detour, noticed as the scene differing from what the step last showed; the
motion stops so as not to fight the hand, R (`restore`) returns to the step as
written, and stepping on leaves the detour without asking. The lecture file
changes only through `update_step` and `insert_step`, each undoable here, and
`save` (below)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from app.content import lecture_edits, lectures
from app.content.lectures import Lecture, Step
from app.model.scene import Scene
from app.model.transforms import screen_position
from app.state.instruments import SplitMode, TermMode
from app.state.state import AppState

# Sections the panel opens for a step's instruments (their headers' text).
PLOTS_SECTION, CODE_SECTION, COMPARE_SECTION = "Plots", "Code view", "Split and term views"
PROBE_SECTION, EXERCISE_SECTION = "Pixel probe", "Exercise"


@dataclass
class LecturePlayer:
    lecture: Lecture
    index: int = 0
    black: bool = False  # B or ".": the projector shows black
    # The scene the step last put on show: the state's scene differing from it is a detour.
    shown: Scene | None = None
    started_at: float = 0.0  # time.monotonic() when the step came on show (its motion's clock)
    # Lecture edits, newest last: Undo in the Lecture section steps back through them.
    edits: list[tuple[Lecture, int]] = field(default_factory=list)
    edited: bool = False  # differs from the file it was read from
    # Requests the window carries out: sections to open, an exercise to open.
    open_sections: set[str] = field(default_factory=set)
    want_exercise: str = ""
    news: str = ""  # the status line's words for the step on show
    moving: bool = False  # the step's motion is playing (not ended, no detour)

    @property
    def step(self) -> Step:
        return self.lecture.steps[self.index]

    @property
    def count(self) -> int:
        return len(self.lecture.steps)

    def detoured(self, state: AppState) -> bool:
        return self.shown is not None and state.scene != self.shown

    # ------------------------------------------------------------ stepping

    def go(self, state: AppState, index: int, *, now: float | None = None) -> None:
        """Put step `index` (from 0) on show as written, whatever the detour."""
        self.index = max(0, min(index, self.count - 1))
        self.black = False
        step = self.step
        self.news = f"{self.lecture.title}: step {step.number} of {self.count}, {step.heading}"
        state.replace_document(step.scene, preset_name=None, path=None, status=self.news)
        state.lecture_label = f"{self.lecture.title}, step {step.number} of {self.count}"
        self.shown = step.scene
        self.started_at = time.monotonic() if now is None else now
        self.moving = step.motion is not None
        self._instruments(state, step)

    def next(self, state: AppState) -> None:
        if self.index + 1 < self.count:
            self.go(state, self.index + 1)
        else:
            self.black = False
            state.status = f"{self.lecture.title}: the last step ({self.count} of {self.count})"

    def previous(self, state: AppState) -> None:
        if self.index > 0:
            self.go(state, self.index - 1)
        else:
            self.black = False
            state.status = f"{self.lecture.title}: the first step"

    def restore(self, state: AppState) -> None:
        """R: back to the step as written (the detour stays on the undo stack)."""
        self.go(state, self.index)
        state.status = f"Step {self.step.number} as written"

    def toggle_black(self) -> None:
        self.black = not self.black

    def tick(self, state: AppState, now: float | None = None) -> bool:
        """Play the step's motion; False when nothing moves (no motion, a
        detour, or the motion's end, after which nothing is computed until the
        step comes on show again). The motion is not an edit: it writes the
        scene without an undo step, and a detour stops it."""
        step = self.step
        if not self.moving or step.motion is None or self.detoured(state):
            self.moving = False
            return False
        elapsed = (time.monotonic() if now is None else now) - self.started_at
        scene = lectures.step_scene(step, elapsed)
        state.scene = state.saved_scene = scene
        self.shown = scene
        self.moving = elapsed < step.motion.seconds
        return self.moving

    def _instruments(self, state: AppState, step: Step) -> None:
        show = step.show
        state.split_mode = show.split
        if show.split is not SplitMode.OFF:
            state.split_x = show.split_at
        state.term_mode = show.false_colour
        state.show_normals = show.normals
        state.labels = step.labels
        state.code_tab, state.code_lines = show.code, show.lines
        state.clear_probe()
        self.open_sections = set()
        if show.plots:
            self.open_sections.add(PLOTS_SECTION)
        if show.code:
            self.open_sections.add(CODE_SECTION)
            # Shown to the class: a line cut at the panel's edge is unreadable
            # from the back of the room, and a projector has no scroll bar.
            state.code_wrap = True
        if show.split is not SplitMode.OFF or show.false_colour is not TermMode.OFF:
            self.open_sections.add(COMPARE_SECTION)
        if show.probe is not None:
            self.open_sections.add(PROBE_SECTION)
        if step.exercise:
            self.open_sections.add(EXERCISE_SECTION)
        self.want_exercise = step.exercise

    def presented_sections(self) -> tuple[str, ...]:
        """The panel sections a step's instruments need the class to see: in
        presentation mode the panel shows these alone (never the Lecture
        section, so never the notes)."""
        show = self.step.show
        return tuple(name for name, wanted in ((PROBE_SECTION, show.probe is not None),
                                               (PLOTS_SECTION, show.plots),
                                               (CODE_SECTION, bool(show.code))) if wanted)

    def probe_pixel(self, state: AppState, width: int, height: int) -> tuple[int, int] | None:
        """The step's probe point as a pixel of a view this size, while the step
        is on show as written and the point is in view."""
        point = self.step.show.probe
        if point is None or self.detoured(state):
            return None
        at = screen_position(state.scene.camera, width, height, point)
        if at is None or not (0 <= at[0] < width and 0 <= at[1] < height):
            return None
        return int(at[0]), int(at[1])

    # ------------------------------------------------------------ editing the lecture

    def update_step(self, state: AppState) -> None:
        """This step becomes what the view shows: its changes are rewritten as
        the differences from the scene it builds on."""
        self._edit(lecture_edits.with_step_scene(self.lecture, self.index, state.scene))
        # The step's scene is the view's but for its words (its title says which step it is).
        self.shown = state.scene = state.saved_scene = state.origin_scene = self.step.scene
        state.status = f"Step {self.step.number} now shows the view's scene (Undo edit returns)"

    def insert_step(self, state: AppState) -> None:
        """A new step after this one, showing what the view shows."""
        self._edit(lecture_edits.with_step_inserted(self.lecture, self.index, state.scene))
        self.go(state, self.index + 1)
        state.status = f"Step {self.step.number} inserted: give it a heading and a caption"

    def undo_edit(self, state: AppState) -> None:
        if not self.edits:
            state.status = "No lecture edit to undo"
            return
        self.lecture, index = self.edits.pop()
        self.go(state, index)
        state.status = "Lecture edit undone"

    def _edit(self, lecture: Lecture) -> None:
        self.edits.append((self.lecture, self.index))
        self.lecture = lecture
        self.edited = True


def save(player: LecturePlayer) -> str:
    """Write the edited lecture through the write path; the status line's news.

    Into its own file when the lab wrote that file; otherwise (a shipped
    lecture, or one written by hand, whose comments a rewrite would lose) into
    the user's lectures folder under a free name, and from then on that file."""
    from app import files

    lecture = player.lecture
    own = lecture.path
    shipped = own is not None and own.resolve().parent == lectures.lectures_dir().resolve()
    if own is None or shipped or not files.written_by_lab(own):
        folder = lectures.user_folder()
        stem = lecture.name if own is None or shipped else f"{lecture.name}-edited"
        own = folder / f"{stem}.toml"
        n = 2
        while own.exists() and not files.written_by_lab(own):
            own, n = folder / f"{stem}-{n}.toml", n + 1
    try:
        files.write_file(own, lecture_edits.dumps(lecture))
    except files.FileWriteError as e:
        return f"Lecture not saved: {e}"
    player.lecture = lectures.Lecture(lecture.title, lecture.steps, lecture.description, own)
    player.edited = False
    return f"Lecture saved to {files.printable(own)}"
