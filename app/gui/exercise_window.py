"""The Exercise window's parts beyond the editor: the student's picture
against the reference with its pixel probe (`comparison`), and the question
its close button asks when the answer is not saved (`close_question`).
Both read and set the panel (app.gui.panel_exercise.ExercisePanel) through
the Protocols below, so that the two modules need not import each other."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
from imgui_bundle import hello_imgui, imgui

from app.grading.catalogue import Exercise
from app.gui.exercise_pictures import difference_rgb, draw_picture, split_rgb

CLOSE_POPUP = "Unsaved answer###exercise-close"


@dataclass
class PixelReport:
    x: int
    y: int
    lines: list[str]


class ComparedPanel(Protocol):
    exercise: Exercise | None
    pictures: list[tuple[np.ndarray, np.ndarray, np.ndarray]]
    scene_index: int
    pixel: PixelReport | None
    difference: bool
    split: float
    picture_side: float
    picture_rect: tuple[float, float, float] | None

    def probe_pixel(self, x: int, y: int) -> PixelReport: ...


class ClosingPanel(Protocol):
    asking_close: bool
    window_open: bool
    path: Path | None

    def save(self) -> bool: ...

    def discard_changes(self) -> None: ...


def comparison(panel: ComparedPanel) -> None:
    ex = panel.exercise
    assert ex is not None
    count = len(panel.pictures)
    panel.scene_index = min(panel.scene_index, count - 1)
    for i in range(count):
        if i:
            imgui.same_line()
        if imgui.radio_button(f"shown {i + 1}", panel.scene_index == i):
            panel.scene_index, panel.pixel = i, None
    imgui.same_line()
    _, panel.difference = imgui.checkbox("Difference", panel.difference)
    if not panel.difference:
        _, panel.split = imgui.slider_float("Split##exercise", panel.split, 0.0, 1.0,
                                           "student | reference")
    student, expected, covered = panel.pictures[panel.scene_index]
    rgb = difference_rgb(student, expected, covered, ex.tolerance) if panel.difference \
        else split_rgb(student, expected, panel.split)
    side = panel.picture_side
    origin = imgui.get_cursor_screen_pos()
    panel.picture_rect = (origin.x, origin.y, side)
    clicked = draw_picture(rgb, side, None if panel.difference else panel.split)
    if clicked is not None:
        panel.pixel = panel.probe_pixel(*clicked)
    if panel.pixel is not None:  # a cross on the probed pixel
        h, w = rgb.shape[:2]
        cx = origin.x + (panel.pixel.x + 0.5) * side / w
        cy = origin.y + (panel.pixel.y + 0.5) * side / h
        draw, r = imgui.get_window_draw_list(), hello_imgui.em_size(0.6)
        draw.add_line(imgui.ImVec2(cx - r, cy), imgui.ImVec2(cx + r, cy), 0xFF00FFFF, 2.0)
        draw.add_line(imgui.ImVec2(cx, cy - r), imgui.ImVec2(cx, cy + r), 0xFF00FFFF, 2.0)
    if panel.pixel is not None:
        for line in panel.pixel.lines:
            imgui.text(line)


def close_question(panel: ClosingPanel) -> None:
    """Save, discard or keep editing: closing never drops what the student typed."""
    if panel.asking_close:
        imgui.open_popup(CLOSE_POPUP)
        panel.asking_close = False
    opened, _ = imgui.begin_popup_modal(CLOSE_POPUP, None,
                                        imgui.WindowFlags_.always_auto_resize)
    if not opened:
        return
    where = panel.path.name if panel.path is not None else "the answer"
    imgui.text(f"{where} has changes that are not saved.")
    imgui.text_disabled("The file still holds the last saved text: that is what "
                        "`lightlab grade` checks.")
    if imgui.button("Save and close"):
        if panel.save():
            panel.window_open = False
        imgui.close_current_popup()
    imgui.same_line()
    if imgui.button("Discard changes"):
        panel.discard_changes()
        panel.window_open = False
        imgui.close_current_popup()
    imgui.same_line()
    if imgui.button("Keep editing"):
        imgui.close_current_popup()
    imgui.end_popup()
