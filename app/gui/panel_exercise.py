"""The Exercise panel: write a term of the equation, see it graded as you type.

A section in the side panel picks the exercise and the file; the Exercise
window holds the instructions, the editor (ImGuiColorTextEdit, GLSL
highlighting), the compile log (click a line to go there), the per-check
numbers, and the student's picture against the reference: a split image
with a draggable divide, the difference view, and a probe comparing both at
a pixel. Grading runs in a child process (app.grading.runner) started from a
worker thread, so the window never freezes and a student's endless loop
cannot hang it; the pictures come back as arrays and are drawn with ImGui's
draw list, so this module makes no GL calls.
"""

from __future__ import annotations

import atexit
import contextlib
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from imgui_bundle import hello_imgui, imgui
from imgui_bundle import imgui_color_text_edit as ed

from app.arrays import vec_text
from app.files import FileWriteError, write_file
from app.grading import catalogue, runner
from app.grading.catalogue import Exercise, ExerciseError
from app.grading.grading import Grade
from app.gui import exercise_window, fonts
from app.gui.exercise_pictures import reflow
from app.gui.exercise_window import PixelReport
from app.state.state import AppState
from app.teaching.probe import probe

WINDOW = "Exercise"
# Lines the results column keeps beside the picture: the verdict, a table of
# checks, the picture's controls and the probe's report.
RESULTS_LINES = 17.0
RECHECK_AFTER_S = 0.8  # quiet typing time before the text is graded again
POLL_S = 0.5  # how often the file on disk is looked at
TIME_LIMIT_S = 30.0
_ERROR_LINE_COLOUR = 0xFF4040FF  # ImU32 ABGR: red


@dataclass
class _Job:
    text: str
    exercise: str
    thread: threading.Thread
    result: Grade | None = None
    pictures: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list)


class ExercisePanel:
    def __init__(self) -> None:
        self.names = [e.name for e in catalogue.all_exercises()]  # the course's order
        self.exercise: Exercise | None = None
        self.path_text = ""
        self.path: Path | None = None
        self.window_open = False
        self.asking_close = False  # the window's X was pressed with unsaved edits
        self.editor: ed.TextEditor | None = None
        self.disk_text = ""  # the file's text as last loaded or saved
        self._disk_stamp: tuple[float, int] | None = None
        self.outside_change = False  # the file changed on disk while the editor had edits
        self.auto_check = True
        self.grade: Grade | None = None
        self.pictures: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self.checked_text: str | None = None
        self.scene_index = 0
        self.split = 0.5  # share of the picture showing the student's side
        self.difference = False
        self.pixel: PixelReport | None = None
        self.message = ""
        self._job: _Job | None = None
        self._last_change = 0.0
        self._last_text = ""
        self._last_poll = 0.0
        # The child processes' pictures pass through here; removed at exit.
        self._scratch_dir = tempfile.TemporaryDirectory(prefix="lightlab-exercise-")
        self._scratch = Path(self._scratch_dir.name)
        # Where the picture was last drawn, screen pixels (x, y, side): what a
        # test reads back from the screen.
        self.picture_rect: tuple[float, float, float] | None = None
        self.picture_side = 0.0  # the comparison's side, from the column's height
        self.editor_pos: tuple[float, float] | None = None
        self._sized_for = 0.0
        self._runs = 0
        self._child: subprocess.Popen[str] | None = None  # the grading process now running
        atexit.register(self.stop)  # a check still running when the lab closes ends with it

    def stop(self) -> None:
        if self._child is not None:
            runner.stop(self._child)

    # ------------------------------------------------------------ files

    def choose(self, name: str) -> None:
        try:
            self.exercise = catalogue.load(name)
        except ExerciseError as e:
            self.message = str(e)
            return
        self.grade, self.pictures, self.pixel, self.checked_text = None, [], None, None
        self.scene_index = 0
        if not self.path_text:
            self.path_text = str(Path.cwd() / f"{name}.glsl")

    def new_from_template(self) -> None:
        """Write the template to the path, never over an existing file."""
        # Each click says what it did: a silent button reads as a broken one.
        if self.exercise is None:
            self.message = "Choose an exercise first, in the Exercise list above"
            return
        if not self.path_text.strip():
            self.message = "Type the file to write the template to, in File above"
            return
        path = Path(self.path_text.strip()).expanduser()
        if path.is_dir():
            self.message = f"{path} is a folder: type a file name in it, such as " \
                           f"{path / (self.exercise.name + '.glsl')}"
            return
        if path.exists():
            self.message = f"{path} exists; opened it instead of writing the template"
            self.open(path)
            return
        try:
            write_file(path, self.exercise.template())
        except FileWriteError as e:
            self.message = str(e)
            return
        self.open(path)
        self.message = f"Template written to {path}"

    def open(self, path: Path) -> None:
        try:
            text = runner.read_submission(path)
        except (OSError, ValueError) as e:
            self.message = f"{path}: cannot open it ({runner.read_error(e)})"
            return
        named = catalogue.named_in(text)
        if named in self.names and (self.exercise is None or self.exercise.name != named):
            self.choose(named)  # the file says which exercise it is
        self.path = path
        self.path_text = str(path)
        self.disk_text = text
        self._disk_stamp = _stamp(path)
        self.outside_change = False
        self._editor().set_text(text)
        self._last_text = self.text()
        self._last_change = 0.0
        self.window_open = True
        self.checked_text = None

    def save(self) -> bool:
        if self.path is None or self.outside_change:
            return False
        text = self.text()
        try:
            # The file open in the editor is the student's document: saving
            # back into it is what they asked, whoever wrote it first.
            write_file(self.path, text, force=True)
        except FileWriteError as e:
            self.message = str(e)
            return False
        self.disk_text, self._disk_stamp = text, _stamp(self.path)
        self.message = f"Saved {self.path}"
        return True

    def discard_changes(self) -> None:
        """Back to the file's text: the editor, and what a check reports, agree with it."""
        where = self.path.name if self.path is not None else "the answer"
        self._editor().set_text(self.disk_text)
        self._last_text, self.checked_text, self.grade = self.disk_text, None, None
        self.message = f"Changes to {where} discarded"

    def text(self) -> str:
        return self._editor().get_text() if self.editor is not None else ""

    @property
    def dirty(self) -> bool:
        return self.editor is not None and self.text() != self.disk_text

    def poll_disk(self, now: float) -> None:
        """Reload a file changed outside; with unsaved edits, ask first."""
        if self.path is None or now - self._last_poll < POLL_S:
            return
        self._last_poll = now
        stamp = _stamp(self.path)
        if stamp is None or stamp == self._disk_stamp:
            return
        self._disk_stamp = stamp
        try:
            text = runner.read_submission(self.path)
        except (OSError, ValueError):
            return
        if text == self.disk_text:
            return
        if self.dirty:
            self.outside_change = True
            return
        self.reload()

    def reload(self) -> None:
        if self.path is not None:
            self.open(self.path)
            self.message = f"Reloaded {self.path}: it changed on disk"

    # ------------------------------------------------------------ checking

    def check(self) -> None:
        """Grade the editor's text in the background (a child process)."""
        if self.exercise is None or self._job is not None:
            return
        text, exercise = self.text(), self.exercise
        self._runs += 1
        npz = self._scratch / f"pictures-{self._runs}.npz"
        name = str(self.path) if self.path is not None else f"{exercise.name}.glsl"

        def work() -> None:
            g = runner.grade_text(text, name, exercise, time_limit=TIME_LIMIT_S, pictures=npz,
                                  started=lambda child: setattr(self, "_child", child))
            pictures: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
            if npz.exists():
                with contextlib.suppress(OSError, ValueError, KeyError):
                    pictures = runner.load_pictures(npz, len(exercise.shown) + 1)
                with contextlib.suppress(OSError):
                    npz.unlink()
            job.pictures, job.result = pictures, g

        job = _Job(text, exercise.name, threading.Thread(target=work, daemon=True))
        self._job = job
        self.checked_text = text
        job.thread.start()

    @property
    def busy(self) -> bool:
        return self._job is not None

    def collect(self, now: float) -> None:
        """Take a finished grade; start the next one when the text has rested."""
        job = self._job
        if job is not None and job.result is not None:
            self._job = None
        if job is not None and job.result is not None and self.exercise is not None \
                and job.exercise == self.exercise.name:  # not one for an exercise left
            self.grade = job.result
            if job.pictures or job.result.status not in ("pass", "fail"):
                self.pictures = job.pictures
            self.pixel = None
            self._mark_errors()
        text = self.text()
        if text != self._last_text:
            self._last_text, self._last_change = text, now
        if self.auto_check and self.exercise is not None and self.editor is not None \
                and self._job is None and text != self.checked_text \
                and now - self._last_change >= RECHECK_AFTER_S:
            self.check()

    def _mark_errors(self) -> None:
        editor = self._editor()
        editor.clear_markers()
        for line, message in self.error_lines():
            if line is not None:
                editor.add_marker(line - 1, _ERROR_LINE_COLOUR, _ERROR_LINE_COLOUR, message,
                                  message)

    def error_lines(self) -> list[tuple[int | None, str]]:
        """(line in the student's file or None, the one-line message)."""
        g = self.grade
        if g is None:
            return []
        lines = g.errors if g.status == "compile error" else (
            [g.message] if g.status in ("refused", "timed out", "crashed") else [])
        out: list[tuple[int | None, str]] = []
        for text in lines:
            rest = text[len(g.file) + 1:] if text.startswith(f"{g.file}:") else ""
            number = rest.split(":", 1)[0]
            out.append((int(number) if number.isdigit() else None, text))
        return out

    def go_to_line(self, line: int) -> None:
        editor = self._editor()
        editor.set_cursor(ed.TextEditor.DocPos(max(line - 1, 0), 0))
        editor.set_focus()

    # ------------------------------------------------------------ drawing

    def draw_section(self, state: AppState) -> None:
        """The side panel's section: which exercise, which file."""
        current = self.exercise.name if self.exercise else "(choose)"
        if imgui.begin_combo("Exercise##pick", current):
            for name in self.names:
                if imgui.selectable(f"{name}###{name}", name == current)[0]:
                    self.choose(name)
            imgui.end_combo()
        _, self.path_text = imgui.input_text("File##exercise", self.path_text)
        if imgui.button("New from template"):
            self.new_from_template()
        imgui.same_line()
        if imgui.button("Open##exercise-file") and self.path_text:
            self.open(Path(self.path_text).expanduser())
        imgui.same_line()
        if imgui.button("Window##exercise"):
            self.window_open = True
        if self.grade is not None:
            # A check grades the editor's text: say so when the file holds other text.
            unsaved = self.checked_text is not None and self.checked_text != self.disk_text
            imgui.text_wrapped(f"Last check: {self.grade.status}"
                               + (" (of the editor's unsaved text)" if unsaved else ""))
        if self.message:
            imgui.text_wrapped(self.message)

    def draw_window(self, state: AppState) -> None:
        now = time.monotonic()
        self.poll_disk(now)
        self.collect(now)
        if not self.window_open or self.exercise is None:
            return
        if self._sized_for != state.ui_scale:
            # Sized again when the UI scale changes (a projector's 2x needs room).
            self._sized_for = state.ui_scale
            display, em = imgui.get_io().display_size, imgui.get_font_size()
            imgui.set_next_window_pos(imgui.ImVec2(em * 0.5, em * 0.5))
            imgui.set_next_window_size(imgui.ImVec2(min(em * 62, display.x - em),
                                                    min(em * 36, display.y - 2.5 * em)))
        imgui.set_next_window_bg_alpha(1.0)  # opaque: the panels behind would show through
        expanded, still_open = imgui.begin(f"{WINDOW}: {self.exercise.title}###{WINDOW}",
                                           self.window_open)
        if not still_open and self.dirty:
            # The window's X with an unsaved answer: the file still holds the
            # last saved text, which `lightlab grade` reads. Ask, as the scene does.
            self.asking_close = True
        else:
            self.window_open = bool(still_open)
        if expanded:
            left = imgui.get_content_region_avail().x * 0.5
            imgui.begin_child("##exercise-left", imgui.ImVec2(left, 0))
            self._draw_editor_side()
            imgui.end_child()
            imgui.same_line()
            imgui.begin_child("##exercise-right", imgui.ImVec2(0, 0))
            self._draw_results_side()
            imgui.end_child()
        imgui.end()
        exercise_window.close_question(self)

    def _draw_editor_side(self) -> None:
        ex = self.exercise
        assert ex is not None
        if imgui.collapsing_header("Instructions", imgui.TreeNodeFlags_.default_open):
            # A scrolling box of its own: at 2x the text alone would push the
            # editor out of the window.
            height = imgui.get_content_region_avail().y * 0.38
            imgui.begin_child("##instructions", imgui.ImVec2(0, height))
            imgui.text_wrapped(reflow(ex.instructions))
            imgui.text_wrapped(ex.rules())  # the model, the viewer, what may be called
            imgui.text_disabled("Signatures: " + "; ".join(f.signature for f in ex.functions))
            imgui.end_child()
        if self.outside_change:
            imgui.text_colored(imgui.ImVec4(1, 0.7, 0.2, 1),
                               "The file changed on disk, and the editor has unsaved edits.")
            if imgui.button("Reload from disk"):
                self.reload()
            imgui.same_line()
            if imgui.button("Keep mine"):
                self.outside_change = False
        if imgui.button("Save") or (imgui.is_window_focused(
                imgui.FocusedFlags_.root_and_child_windows) and imgui.get_io().key_ctrl
                and imgui.is_key_pressed(imgui.Key.s, False)):
            self.save()
        imgui.same_line()
        if imgui.button("Check") and self._job is None:
            self.check()
        imgui.same_line()
        _, self.auto_check = imgui.checkbox("Check as I type", self.auto_check)
        imgui.same_line()
        imgui.text_disabled(("checking..." if self.busy else "")
                            + (" (unsaved)" if self.dirty else ""))
        log_h = hello_imgui.em_size(5.5)
        origin = imgui.get_cursor_screen_pos()
        self.editor_pos = (origin.x, origin.y)
        with fonts.monospace():
            self._editor().render("##glsl", imgui.ImVec2(0, -log_h))
        imgui.begin_child("##compile-log", imgui.ImVec2(0, 0), imgui.ChildFlags_.borders)
        errors = self.error_lines()
        if not errors:
            imgui.text_disabled("Compile log: no errors" if self.grade else "Compile log")
        for i, (line, text) in enumerate(errors):
            if imgui.selectable(f"{text}###err{i}", False)[0] and line is not None:
                self.go_to_line(line)
        imgui.end_child()

    def _draw_results_side(self) -> None:
        # The picture's side from the whole column, fixed room kept for the
        # verdict, the table and the probe's lines: the same size after every
        # check (it followed the table's length and jumped between checks).
        avail = imgui.get_content_region_avail()
        line = imgui.get_text_line_height_with_spacing()
        self.picture_side = max(min(avail.x, avail.y - RESULTS_LINES * line),
                                hello_imgui.em_size(8))
        g = self.grade
        if g is None:
            imgui.text_wrapped("Not checked yet: press Check, or type (Check as I type).")
            return
        colour = imgui.ImVec4(0.3, 0.9, 0.3, 1) if g.passed else imgui.ImVec4(1, 0.4, 0.3, 1)
        imgui.text_colored(colour, g.status.upper())
        if g.message:
            imgui.same_line()
            imgui.text_wrapped(g.message)
        if g.results and imgui.begin_table("##checks", 4, imgui.TableFlags_.borders):
            for head in ("check", "result", "max (levels)", "over tol."):
                imgui.table_setup_column(head)
            imgui.table_headers_row()
            for check, rows in _by_check(g).items():
                imgui.table_next_row()
                imgui.table_next_column()
                imgui.text(check)
                imgui.table_next_column()
                failed = sum(not r.passed for r in rows)
                imgui.text("pass" if not failed else f"FAIL {failed}/{len(rows)}")
                imgui.table_next_column()
                imgui.text(f"{max(r.max_error for r in rows):.3g}")
                imgui.table_next_column()
                imgui.text(f"{100 * max(r.share_over for r in rows):.1f}%")
            imgui.end_table()
        if not self.pictures:
            return
        exercise_window.comparison(self)

    def probe_pixel(self, x: int, y: int) -> PixelReport:
        """The reference's probe at (x, y) of the shown scene, and the student's value."""
        assert self.exercise is not None
        student, expected, _ = self.pictures[self.scene_index]
        h, w = expected.shape[:2]
        scene = self.exercise.scenes(generated=0)[self.scene_index][1]
        p = probe(scene, w, h, x + 0.5, y + 0.5)
        lines = [f"pixel {x},{y}"]
        if p is None:
            return PixelReport(x, y, [*lines, "background"])
        at = p.at_pixel
        lines.append(f"N = {vec_text(at.normal)}   V = {vec_text(at.view)}")
        for light in at.lights:
            lines.append(f"L ({light.type.value}) = {vec_text(light.L)}"
                         f"   N·L = {light.n_dot_l:.3f}")
        lines.append(f"reference {vec_text(expected[y, x])}")
        lines.append(f"student   {vec_text(student[y, x])}")
        lines.append(f"difference {255 * float(np.abs(student[y, x] - expected[y, x]).max()):.2f}"
                     " levels")
        return PixelReport(x, y, lines)

    def _editor(self) -> ed.TextEditor:
        if self.editor is None:
            editor = ed.TextEditor()
            editor.set_language(ed.TextEditor.Language.glsl())
            editor.set_tab_size(4)
            editor.set_insert_spaces_on_tabs(True)
            editor.set_show_whitespaces_enabled(False)
            editor.set_complete_paired_glyphs(False)  # typed text stays as typed
            self.editor = editor
        return self.editor


def _by_check(g: Grade) -> dict[str, list]:  # type: ignore[type-arg]
    out: dict[str, list] = {}  # type: ignore[type-arg]
    for r in g.results:
        out.setdefault(r.check, []).append(r)
    return out


def _stamp(path: Path) -> tuple[float, int] | None:
    try:
        st = path.stat()
    except OSError:
        return None
    return (st.st_mtime, st.st_size)
