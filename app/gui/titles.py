"""The window's title says what is on show (a preset, an edit of one, a file,
a restored autosave), from AppState.document_label, the one place that decides it."""

from __future__ import annotations

from typing import Any

from app.state.state import AppState

APP_NAME = "Lighting Lab"
_shown: dict[int, str] = {}  # window id -> title last set (set it only when it changes)


def window_title(state: AppState) -> str:
    mark = "* " if state.unsaved_work else ""
    return f"{mark}{state.document_label()} - {APP_NAME}"


def show_in_window(window: Any, state: AppState) -> None:
    handle = getattr(window, "handle", None)
    if handle is None:
        return
    title = window_title(state)
    if _shown.get(id(window)) == title:
        return
    _shown[id(window)] = title
    from imgui_bundle import glfw_utils  # noqa: F401  (sets the library glfw loads)

    import glfw  # isort: skip

    glfw.set_window_title(handle, title)
