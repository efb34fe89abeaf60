"""Open / Save As dialogs and the questions the lab asks before losing anything.

The operating system's dialogs come from portable_file_dialogs, which runs
zenity, kdialog, qarma or matedialog in the background; they are polled each
frame so the lab keeps drawing. Where none of those programs is installed (a
bare X server, a test run), an ImGui popup asks for the path instead.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from imgui_bundle import hello_imgui, imgui
from imgui_bundle import portable_file_dialogs as pfd

from app import files
from app.scenefiles import user_presets
from app.state import documents
from app.state.state import AppState

_BACKENDS = ("zenity", "kdialog", "qarma", "matedialog")
SCENE_FILTERS = ["Lab scenes (.toml .png)", "*.toml *.png",
                 "Meshes (.obj .ply .stl .off .gltf .glb)", "*.obj *.ply *.stl *.off *.gltf *.glb",
                 "All files", "*"]
SAVE_FILTERS = ["Presets (.toml)", "*.toml"]

REPLACE_POPUP = "Replace file?"
UNSAVED_POPUP = "Unsaved changes"
PATH_POPUP = "Enter a path"


def native_dialogs_available() -> bool:
    return any(shutil.which(name) for name in _BACKENDS)


@dataclass
class Dialogs:
    native: bool = field(default_factory=native_dialogs_available)
    start_folder: Path | None = None  # where Open... starts: the settings' last folder
    _pending_open: pfd.open_file | None = None
    _pending_save: pfd.save_file | None = None
    # The in-app fallback: which action the typed path is for.
    _path_action: Callable[[Path], None] | None = None
    _path_text: str = ""
    _path_title: str = ""
    _replace_target: Path | None = None
    _replace_foreign: bool = False  # the file in the way was not written by the lab
    # What to do once the unsaved-changes question is answered "Discard".
    _after_discard: Callable[[], None] | None = None
    # What to do once a save asked for by that question has succeeded.
    _after_save: Callable[[], None] | None = None
    _open_requests: list[str] = field(default_factory=list)

    # ------------------------------------------------------------ requests

    @property
    def path_text(self) -> str:
        """What the path dialog's field holds now (typed, or offered)."""
        return self._path_text

    def ask_open(self, state: AppState) -> None:
        def on_path(p: Path) -> None:
            documents.open_path(state, p)
        if self.native:
            start = self.start_folder if self.start_folder is not None else Path.cwd()
            self._pending_open = pfd.open_file("Open a scene", str(start), SCENE_FILTERS)
        else:
            self._ask_path("Open a .toml preset, a lab PNG or a mesh file", on_path)

    def ask_save_as(self, state: AppState) -> None:
        def on_path(p: Path) -> None:
            self._save_checked(state, p)
        # The user's own presets folder, listed in the picker (app.scenefiles.user_presets).
        where = user_presets.ensure_folder() or Path.cwd()
        if self.native:
            # force_overwrite: the native dialog does not ask; the lab asks
            # itself, the same way on every platform.
            self._pending_save = pfd.save_file("Save the scene as", str(where),
                                               SAVE_FILTERS, pfd.opt.force_overwrite)
        else:
            self._ask_path("Save the scene as (.toml)", on_path)
            self._path_text = str(where / (state.path.name if state.path else
                                           f"{state.preset_name or 'my-scene'}.toml"))

    def save(self, state: AppState) -> None:
        if documents.can_save_in_place(state) and state.path is not None:
            documents.save_to(state, state.path)
        else:
            self.ask_save_as(state)

    def confirm_discard(self, state: AppState, action: Callable[[], None]) -> None:
        """Run `action` now if nothing is unsaved, else after the user agrees."""
        if not state.unsaved_work:  # a camera moved alone is not work to lose
            action()
            return
        self._after_discard = action
        self._open_requests.append(UNSAVED_POPUP)

    # ------------------------------------------------------------ per frame

    def draw(self, state: AppState) -> None:
        self._poll_native(state)
        for name in self._open_requests:
            imgui.open_popup(name)
        self._open_requests.clear()
        self._draw_path_popup()
        self._draw_replace_popup(state)
        self._draw_unsaved_popup(state)

    def _poll_native(self, state: AppState) -> None:
        if self._pending_open is not None and self._pending_open.ready(0):
            chosen = self._pending_open.result()
            self._pending_open = None
            if chosen:
                documents.open_path(state, Path(chosen[0]))
        if self._pending_save is not None and self._pending_save.ready(0):
            target = self._pending_save.result()
            self._pending_save = None
            if target:
                self._save_checked(state, Path(target))
            else:
                self._after_save = None  # cancelled: nothing follows

    def _save_checked(self, state: AppState, path: Path) -> None:
        if path.suffix.lower() != ".toml":
            path = path.with_suffix(".toml")
        if path.exists() and path != state.path:
            # Every existing file is asked about; one the lab did not write
            # is named as such, since it may be the user's own work.
            self._replace_target = path
            self._replace_foreign = not files.written_by_lab(path)
            self._open_requests.append(REPLACE_POPUP)
            return
        self._saved(documents.save_to(state, path))

    def _saved(self, ok: bool) -> None:
        action, self._after_save = self._after_save, None
        if ok and action is not None:
            action()

    def _ask_path(self, title: str, action: Callable[[Path], None]) -> None:
        self._path_title, self._path_action = title, action
        self._open_requests.append(PATH_POPUP)

    def _draw_path_popup(self) -> None:
        opened, _ = imgui.begin_popup_modal(PATH_POPUP, None,
                                            imgui.WindowFlags_.always_auto_resize)
        if not opened:
            return
        imgui.text(self._path_title)
        imgui.set_next_item_width(hello_imgui.em_size(30))
        if imgui.is_window_appearing():
            imgui.set_keyboard_focus_here()
        # Selected whole on appearing, so typing replaces it: without the flag
        # ImGui kept the last dialog's caret when the text was the same (Open
        # after a Save As), and a typed path was appended to the old one.
        entered, self._path_text = imgui.input_text(
            "##path", self._path_text,
            imgui.InputTextFlags_.enter_returns_true | imgui.InputTextFlags_.auto_select_all)
        if (imgui.button("OK") or entered) and self._path_text.strip():
            action, self._path_action = self._path_action, None
            imgui.close_current_popup()
            if action is not None:
                action(Path(self._path_text.strip()).expanduser())
        imgui.same_line()
        if imgui.button("Cancel"):
            self._path_action = self._after_save = None
            imgui.close_current_popup()
        imgui.end_popup()

    def _draw_replace_popup(self, state: AppState) -> None:
        opened, _ = imgui.begin_popup_modal(REPLACE_POPUP, None,
                                            imgui.WindowFlags_.always_auto_resize)
        if not opened:
            return
        imgui.text(f"{files.printable(self._replace_target)} already exists.")
        if self._replace_foreign:
            imgui.text("It was not written by the lab: it may be someone's own file.")
        imgui.text("Replace it with this scene?")
        if imgui.button("Replace"):
            if self._replace_target is not None:
                self._saved(documents.save_to(state, self._replace_target, replace=True))
            self._replace_target = None
            imgui.close_current_popup()
        imgui.same_line()
        if imgui.button("Cancel"):
            state.status = "Not saved: the file was kept"
            self._replace_target = None
            self._after_save = None
            imgui.close_current_popup()
        imgui.end_popup()

    def _draw_unsaved_popup(self, state: AppState) -> None:
        opened, _ = imgui.begin_popup_modal(UNSAVED_POPUP, None,
                                            imgui.WindowFlags_.always_auto_resize)
        if not opened:
            return
        imgui.text("The scene has edits that are not saved.")
        in_place = documents.can_save_in_place(state)
        if imgui.button("Save" if in_place else "Save As..."):
            imgui.close_current_popup()
            # Carry on (quit, say) once the save has succeeded.
            self._after_save, self._after_discard = self._after_discard, None
            if in_place and state.path is not None:
                self._saved(documents.save_to(state, state.path))
            else:
                self.ask_save_as(state)
        imgui.same_line()
        if imgui.button("Discard"):
            imgui.close_current_popup()
            action, self._after_discard = self._after_discard, None
            if action is not None:
                action()
        imgui.same_line()
        if imgui.button("Cancel"):
            self._after_discard = None
            imgui.close_current_popup()
        imgui.end_popup()
