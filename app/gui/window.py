"""The few things only the glfw window can do: full screen and file drops.

hello_imgui owns the window; pyglfw reaches it through the address hello_imgui
gives, and uses the libglfw that imgui_bundle ships (imgui_bundle sets
PYGLFW_LIBRARY on import, so imgui_bundle must be imported before glfw).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from imgui_bundle import glfw_utils

import glfw  # isort: skip


class GlfwWindow:
    def __init__(self) -> None:
        self.handle: Any = glfw_utils.glfw_window_hello_imgui()
        self._windowed: tuple[int, int, int, int] | None = None
        self._drop_callback: Any = None  # kept alive: glfw holds only a C pointer

    def on_drop(self, callback: Callable[[list[Path]], None]) -> None:
        def dropped(_window: Any, paths: list[str]) -> None:
            callback([Path(p) for p in paths])
        # pyglfw passes the paths as one list; its stub's (window, count, str) is C's form.
        self._drop_callback = dropped
        glfw.set_drop_callback(self.handle, self._drop_callback)

    @property
    def drop_callback(self) -> Callable[[Any, list[str]], None] | None:
        """The function glfw calls on a drop (None before on_drop): public so a
        test can drop files as glfw does, without a file manager to drag from."""
        callback: Callable[[Any, list[str]], None] | None = self._drop_callback
        return callback

    @property
    def fullscreen(self) -> bool:
        # pyglfw returns a NULL ctypes pointer, not None, for a window: test its truth.
        return bool(glfw.get_window_monitor(self.handle))

    def toggle_fullscreen(self) -> None:
        if self.fullscreen:
            x, y, w, h = self._windowed or (100, 100, 1280, 720)
            # No monitor means windowed again (GLFW's API); the stub does not allow None.
            glfw.set_window_monitor(self.handle, None, x, y, w, h, 0)  # type: ignore[arg-type]
            return
        x, y = glfw.get_window_pos(self.handle)
        w, h = glfw.get_window_size(self.handle)
        self._windowed = (x, y, w, h)
        monitor = glfw.get_primary_monitor()
        if not bool(monitor):  # a NULL ctypes pointer when there is no monitor
            return
        mode = glfw.get_video_mode(monitor)
        glfw.set_window_monitor(self.handle, monitor, 0, 0, mode.size.width, mode.size.height,
                                mode.refresh_rate)

    def geometry(self) -> tuple[tuple[int, int], tuple[int, int]] | None:
        """The windowed size and position in screen coordinates (the size it
        had before full screen, when full screen), for the settings."""
        if self.fullscreen:
            if self._windowed is None:
                return None
            x, y, w, h = self._windowed
            return (w, h), (x, y)
        w, h = glfw.get_window_size(self.handle)
        x, y = glfw.get_window_pos(self.handle)
        return (int(w), int(h)), (int(x), int(y))
