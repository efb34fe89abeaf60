"""Scene panel: presets with their titles and descriptions, open / save, reset, undo."""

from __future__ import annotations

import functools

from imgui_bundle import hello_imgui, imgui

from app import presets, user_presets
from app.files import printable
from app.gui import documents
from app.gui.dialogs import Dialogs
from app.gui.recent import RecentFiles
from app.gui.state import AppState, preset_names
from app.presets import PresetError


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
    """The user's own presets (app.user_presets), below the teaching ones."""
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


def _description(state: AppState) -> None:
    text = state.scene.description.strip()
    if not text:
        return
    imgui.push_text_wrap_pos(0.0)
    if state.unsaved_work:
        # The description is the one the scene was opened with: say so.
        origin = state.restored_from or state.preset_name or (
            state.path.name if state.path else "the scene as opened")
        imgui.text_disabled(f"Edited since; {origin} was described as:")
    imgui.text_disabled(text)
    imgui.pop_text_wrap_pos()


def _recent(state: AppState, recent: RecentFiles) -> None:
    """The recent files, newest first; one no longer there is said so, in the
    status line, and dropped from the list."""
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


def draw(state: AppState, dialogs: Dialogs, recent: RecentFiles | None = None) -> None:
    if not imgui.collapsing_header("Scene", imgui.TreeNodeFlags_.default_open):
        return
    catalogue = preset_catalogue()
    # The picker names what is on show: a preset only while it is that preset.
    preview = state.document_label()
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

    width = hello_imgui.em_size(5.2)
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
    if imgui.button("Reset to preset", imgui.ImVec2(width * 2 + imgui.get_style().item_spacing.x,
                                                    0)):
        state.reset_to_origin()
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
