"""The "Sweep and record" panel: the Sweep... dialog (a contact sheet of the
current scene, as `lightlab sweep` makes it) and Record (what the view shows,
for a chosen time, as a clip). Both write into the screenshots folder."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from imgui_bundle import hello_imgui, imgui

from app.files import FileWriteError
from app.gui.viewport import Viewport
from app.scenefiles.presets import PresetError
from app.state.recorder import Recorder
from app.state.state import AppState


class Lab(Protocol):
    """What the panel uses of the window (app.gui.app.Lab has it): said here,
    so that the panel does not import the window that draws it."""

    state: AppState
    recorder: Recorder
    viewport: Viewport | None
    screenshot_dir: Path
    last_screenshot: Path | None

SWEEP_POPUP = "Sweep###sweep-dialog"


@dataclass
class Range:
    path: str
    start: float
    stop: float
    steps: int
    log: bool

    def spec(self) -> str:
        return f"{self.path.strip()}={self.start!r}:{self.stop!r}:{self.steps}" + \
            (":log" if self.log else "")


@dataclass
class SweepForm:
    across: Range
    down: Range
    grid: bool = False
    tile: int = 192
    want_open: bool = False
    record_seconds: float = 4.0


FORM = SweepForm(Range("material.shininess", 1.0, 1000.0, 7, True),
                 Range("material.kd", 0.2, 1.0, 3, False))


def draw(lab: Lab) -> None:
    if imgui.button("Sweep...", imgui.ImVec2(hello_imgui.em_size(6), 0)):
        FORM.want_open = True
    imgui.set_item_tooltip("A labelled contact sheet of this scene across a range of values")
    recorder = lab.recorder
    if recorder.active:
        if imgui.button("Stop", imgui.ImVec2(hello_imgui.em_size(6), 0)):
            lab.state.status = recorder.stop()
        imgui.same_line()
        imgui.text(f"Recording... {recorder.left(time.perf_counter()):.1f} s left")
        return
    if imgui.button("Record", imgui.ImVec2(hello_imgui.em_size(6), 0)) and lab.viewport:
        path = recorder.start(lab.screenshot_dir, FORM.record_seconds, lab.viewport.size)
        lab.state.status = f"Recording {FORM.record_seconds:g} s to {path.name}..."
    imgui.set_item_tooltip("Save what the view shows (an orbiting light, a slider being "
                           "dragged) as an MP4 in the screenshots folder")
    imgui.same_line()
    imgui.set_next_item_width(hello_imgui.em_size(8))
    _, FORM.record_seconds = imgui.slider_float("Duration##record", FORM.record_seconds,
                                                1.0, 60.0, "%.0f s")


def tick(lab: Lab) -> None:
    """Once per frame, outside any window: the dialog and the recorder."""
    if FORM.want_open:
        FORM.want_open = False
        imgui.open_popup(SWEEP_POPUP)
    _dialog(lab)
    viewport = lab.viewport
    if viewport is not None and lab.recorder.active:
        message = lab.recorder.tick(
            time.perf_counter(), lambda w, h: viewport.screenshot_pixels(lab.state.scene, w, h))
        if message:
            lab.state.status = message


def _range_rows(label: str, r: Range) -> None:
    imgui.push_id(label)
    imgui.set_next_item_width(hello_imgui.em_size(14))
    _, r.path = imgui.input_text("Value (as --set)", r.path)
    # Labels before the fields, so the row reads "From 1 to 1000".
    imgui.align_text_to_frame_padding()
    imgui.text("From")
    imgui.same_line()
    imgui.set_next_item_width(hello_imgui.em_size(6))
    _, r.start = imgui.input_float("##from", r.start, 0.0, 0.0, "%g")
    imgui.same_line()
    imgui.text("to")
    imgui.same_line()
    imgui.set_next_item_width(hello_imgui.em_size(6))
    _, r.stop = imgui.input_float("##to", r.stop, 0.0, 0.0, "%g")
    imgui.set_next_item_width(hello_imgui.em_size(6))
    _, r.steps = imgui.slider_int("Steps", r.steps, 1, 16)
    imgui.same_line()
    _, r.log = imgui.checkbox("Log spacing", r.log)
    imgui.pop_id()


def _dialog(lab: Lab) -> None:
    opened, _ = imgui.begin_popup_modal(SWEEP_POPUP, None, imgui.WindowFlags_.always_auto_resize)
    if not opened:
        return
    imgui.text("Across")
    _range_rows("across", FORM.across)
    imgui.separator()
    _, FORM.grid = imgui.checkbox("And down (a grid)", FORM.grid)
    if FORM.grid:
        _range_rows("down", FORM.down)
    imgui.separator()
    imgui.set_next_item_width(hello_imgui.em_size(8))
    _, FORM.tile = imgui.slider_int("Tile size", FORM.tile, 96, 512, "%d px")
    if imgui.button("Make the sheet"):
        imgui.close_current_popup()
        lab.state.status = make_sheet(lab)
    imgui.same_line()
    if imgui.button("Cancel"):
        imgui.close_current_popup()
    imgui.end_popup()


def make_sheet(lab: Lab, form: SweepForm = FORM) -> str:
    """Render the sheet of the current scene into the screenshots folder; the status line."""
    from app.content import sweep
    from app.state import screenshots

    viewport = lab.viewport
    if viewport is None:
        return "Sweep not made: the view is not ready"
    ranges = [form.across, form.down] if form.grid else [form.across]
    try:
        varies = [sweep.parse_vary(r.spec(), source="Sweep") for r in ranges]
        sheet, layout, images = sweep.run_sweep(
            lab.state.scene, varies, (form.tile, form.tile),
            lambda s, w, h: viewport.screenshot_pixels(s, w, h), progress_label=None)
        path = screenshots.next_path(lab.screenshot_dir)
        sweep.write(path, sheet, lab.state.scene, layout, images)
    except (PresetError, FileWriteError, OSError) as e:
        return f"Sweep not made: {e}"
    lab.last_screenshot = path
    return f"Sweep sheet of {len(layout)} tiles saved to {path.resolve()}"
