"""Scene panel: presets with their titles and descriptions, open / save, reset, undo."""

from __future__ import annotations

import functools
import sys

from imgui_bundle import hello_imgui, imgui

from app.files import printable
from app.gui.dialogs import Dialogs
from app.scenefiles import presets, user_presets
from app.scenefiles.presets import PresetError
from app.state import documents
from app.state.recent import RecentFiles
from app.state.state import AppState, preset_names


@functools.cache
def preset_catalogue() -> tuple[tuple[str, str, str], ...]:
    """(name, title, description) of every preset; read once, they are the lab's files."""
    out = []
    for name in preset_names():
        try:
            scene = presets.load(presets.find(name))
        except PresetError as e:
            out.append((name, name, f"(cannot be read: {e})"))
            continue
        out.append((name, scene.title, scene.description.strip()))
    return tuple(out)


def _user_presets(state: AppState) -> None:
    """The user's own presets (app.scenefiles.user_presets), below the teaching ones."""
    imgui.separator_text("Your presets")
    mine = user_presets.listing()
    if not mine:
        imgui.text_disabled(f"none yet: Save As puts them in {user_presets.folder()}")
        return
    for path in mine:
        current = state.path is not None and state.path == path
        if imgui.selectable(f"{path.stem}###user:{path.name}", current)[0]:
            documents.open_path(state, path)
        imgui.set_item_tooltip(str(path))


FLT_MAX = sys.float_info.max


def _fit(text: str, room: float) -> str:
    """`text` cut at a word to fit `room` pixels, "..." after it (ImGui would
    clip it mid-word at the box's edge: "one sun on a shiny" at 2x)."""
    if imgui.calc_text_size(text).x <= room:
        return text
    words = text.split(" ")
    while len(words) > 1:
        words.pop()
        short = " ".join(words).rstrip(":,") + "..."
        if imgui.calc_text_size(short).x <= room:
            return short
    return text


def _description(state: AppState) -> None:
    text = state.scene.description.strip()
    if not text:
        return
    # The line above the text is always there, so that the buttons below do
    # not jump by a line when the scene becomes edited or is saved (a click
    # aimed at "Recent files" after Save As hit "Reset" instead).
    if state.unsaved_work:
        # The description is the one the scene was opened with: say so.
        origin = state.restored_from or state.preset_name or (
            state.path.name if state.path else "the scene as opened")
        imgui.text_disabled(f"Edited since; {origin} was described as:")
    else:
        imgui.text_disabled("Described as:")
    # At 2x a long description filled the panel: at most a fifth of the
    # window's height (all of course-init's at 1x in 720 px), the rest scrolls.
    high = max(3 * imgui.get_text_line_height(), 0.2 * imgui.get_io().display_size.y)
    imgui.set_next_window_size_constraints(imgui.ImVec2(0.0, 0.0), imgui.ImVec2(FLT_MAX, high))
    if imgui.begin_child("##description", imgui.ImVec2(0.0, 0.0),
                         imgui.ChildFlags_.auto_resize_y):
        imgui.push_text_wrap_pos(0.0)
        imgui.text_disabled(text)
        imgui.pop_text_wrap_pos()
    imgui.end_child()


def _recent(state: AppState, recent: RecentFiles) -> None:
    """The recent files, newest first; one no longer there is said so, in the
    status line, and dropped from the list."""
    while state.opened_files:
        recent.note(state.opened_files.pop(0))
    recent.note(state.path)
    imgui.set_next_item_width(-1)
    shown = f"Recent files ({len(recent.paths)})" if recent.paths else "Recent files (none yet)"
    if not imgui.begin_combo("##recent", shown):
        return
    for i, path in enumerate(list(recent.paths)):
        if imgui.selectable(f"{path.name}###recent{i}", path == state.path)[0]:
            if not path.is_file():
                recent.drop(path)
                state.status = f"Not opened: {printable(path)} is no longer there; " \
                    "dropped from the recent files"
            else:
                documents.open_path(state, path)
        imgui.set_item_tooltip(printable(path))
    imgui.end_combo()


def _lectures(state: AppState) -> None:
    """The lab's lectures and the user's own: choosing one opens it at its first step."""
    from app.content import lectures

    imgui.set_next_item_width(-1)
    if not imgui.begin_combo("##lecture", "Give a lecture..."):
        return
    for i, path in enumerate(lectures.listing()):
        if imgui.selectable(f"{path.stem}###lecture{i}", False)[0]:
            state.want_lecture = (path, 1)
        imgui.set_item_tooltip(printable(path))
    imgui.end_combo()


def draw(state: AppState, dialogs: Dialogs, recent: RecentFiles | None = None) -> None:
    catalogue = preset_catalogue()
    # The picker names what is on show: a preset only while it is that preset.
    room = imgui.get_content_region_avail().x - imgui.get_frame_height() \
        - 2 * imgui.get_style().frame_padding.x
    preview = _fit(state.document_label(), room)
    showing_preset = state.preset_name if not state.unsaved_work else None
    imgui.set_next_item_width(-1)
    if imgui.begin_combo("##preset", preview, imgui.ComboFlags_.height_large):
        for name, title, description in catalogue:
            chosen, _ = imgui.selectable(f"{name}: {title}###{name}", name == showing_preset)
            if description:
                imgui.set_item_tooltip(description)
            if chosen:
                # No question asked: the edited scene stays on the undo stack.
                documents.open_preset(state, name)
        _user_presets(state)
        imgui.end_combo()
    _description(state)

    # Three buttons a row, as wide as the panel allows (at 2x in a small
    # window "Save As..." ran past the panel's edge).
    spacing = imgui.get_style().item_spacing.x
    width = min(hello_imgui.em_size(5.2), (imgui.get_content_region_avail().x - 2 * spacing) / 3)
    if imgui.button("Open...", imgui.ImVec2(width, 0)):
        dialogs.ask_open(state)
    imgui.same_line()
    if imgui.button("Save", imgui.ImVec2(width, 0)):
        dialogs.save(state)
    imgui.same_line()
    if imgui.button("Save As...", imgui.ImVec2(width, 0)):
        dialogs.ask_save_as(state)
    if recent is not None:
        _recent(state, recent)
    _lectures(state)
    # A file is not a preset: the reset goes back to the scene as opened.
    reset = "Reset to preset" if state.preset_name else "Reset to opened"
    pad = 2 * imgui.get_style().frame_padding.x
    room = imgui.get_content_region_avail().x - 2 * spacing - pad * 2 \
        - imgui.calc_text_size("Undo").x - imgui.calc_text_size("Redo").x
    if imgui.button(f"{reset}###reset", imgui.ImVec2(min(width * 2 + spacing, room), 0)):
        state.reset_to_origin()
    imgui.set_item_tooltip("Back to the scene as it was opened (Undo brings the edits back)")
    imgui.same_line()
    imgui.begin_disabled(not state.history.undo_stack)
    if imgui.button("Undo"):
        state.undo()
    imgui.end_disabled()
    imgui.same_line()
    imgui.begin_disabled(not state.history.redo_stack)
    if imgui.button("Redo"):
        state.redo()
    imgui.end_disabled()
    where = str(state.path) if state.path else (f"preset {state.preset_name}"
                                                if state.preset_name else "not saved")
    imgui.text_disabled(f"{where}{' (edited)' if state.unsaved_work else ''}")
