"""Reading what the lab's window SHOWS, from a test-engine step (issue 18):
its pixels as the X server holds them after the frame was presented (not the
view's offscreen framebuffer), and the text ImGui drew in it (ImGui's own log
of rendered text, which records every label, value and text box it draws).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from imgui_bundle import imgui
from PIL import ImageGrab

from app.gui import viewport as viewport_module
from app.gui.app import STATUS_WINDOW, VIEW_WINDOW, Lab
from tests.gui.frames import Ctx

SETTLE = 6  # frames: a still frame after any reduced one, drawn and presented


def window_pixels(ctx: Ctx, lab: Lab, frames: int = SETTLE) -> np.ndarray:
    """The lab's whole window as the X server shows it, uint8 (H, W, 3), top row first."""
    import glfw

    if frames:
        ctx.yield_(frames)
    assert lab.window is not None, "no glfw window to read"
    handle: Any = getattr(lab.window, "handle", None)
    x, y = glfw.get_window_pos(handle)
    w, h = glfw.get_framebuffer_size(handle)
    shot = ImageGrab.grab(bbox=(x, y, x + w, y + h), xdisplay=os.environ["DISPLAY"])
    return np.asarray(shot.convert("RGB")).copy()


def view_rect(lab: Lab) -> tuple[int, int, int, int]:
    """Where the 3D view's image lies in the window: (x, y, width, height) in
    framebuffer pixels (its window has no padding, so the image is at its origin)."""
    window = imgui.internal.find_window_by_name(VIEW_WINDOW)
    scale = imgui.get_io().display_framebuffer_scale
    w, h = lab.viewport.size if lab.viewport else (0, 0)
    return (round(window.pos.x * scale.x), round(window.pos.y * scale.y), w, h)


def view_on_screen(ctx: Ctx, lab: Lab, frames: int = SETTLE) -> np.ndarray:
    pixels = window_pixels(ctx, lab, frames)
    x, y, w, h = view_rect(lab)
    return pixels[y:y + h, x:x + w]


@contextmanager
def flipped_blit() -> Iterator[None]:
    """Negative control: the view's texture drawn with v flipped (the bug the
    on-screen check must catch), by swapping the uv rows imgui.image receives."""
    real = viewport_module.imgui

    class Flipped:
        def __getattr__(self, name: str) -> Any:
            return getattr(real, name)

        @staticmethod
        def image(tex: Any, size: Any, uv0: Any = None, uv1: Any = None, *a: Any) -> None:
            uv0 = uv0 or real.ImVec2(0, 0)
            uv1 = uv1 or real.ImVec2(1, 1)
            real.image(tex, size, real.ImVec2(uv0.x, uv1.y), real.ImVec2(uv1.x, uv0.y), *a)

    viewport_module.imgui = Flipped()  # type: ignore[assignment]
    try:
        yield
    finally:
        viewport_module.imgui = real


def cursor_at(lab: Lab) -> tuple[int, int]:
    """The mouse in window pixels. Xvfb draws the pointer into the capture, and
    the pointer follows the Test Engine's mouse, so the checks leave its box out."""
    pos = imgui.get_io().mouse_pos
    scale = imgui.get_io().display_framebuffer_scale
    return (int(pos.x * scale.x), int(pos.y * scale.y))


def shown_text(ctx: Ctx) -> str:
    """Every text ImGui draws in one whole frame, in drawing order (labels as
    drawn, "[x]" for a ticked box, "{ value }" for a field, a text box's
    contents): ImGui's log, started here and ended by the status bar's End(),
    the frame's last window, so that it covers the panels and the view."""
    context = imgui.get_current_context()
    saved = imgui.get_clipboard_text() or ""
    imgui.log_to_clipboard()
    status = imgui.internal.find_window_by_name(STATUS_WINDOW)
    if status is not None:
        context.log_window = status
    ctx.yield_(1)
    if context.log_enabled:  # no status bar this frame (presentation mode)
        imgui.log_finish()
    text = imgui.get_clipboard_text() or ""
    imgui.set_clipboard_text(saved)
    return text
