"""Screenshot file names: unique, sortable, never overwriting.

lightlab-YYYYMMDD-HHMMSS-NNN.png in screenshots/ under the current working
directory. NNN counts up within one second, so names sort in the order taken.
"""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Protocol

import numpy as np

from app.model.scene import Scene
from app.scenefiles.images import ImageWriteError, save_png
from app.state import documents
from app.state.state import SHOT_SIZES, AppState

FOLDER = Path("screenshots")
MAX_PER_SECOND = 1000


def next_path(folder: Path, now: dt.datetime | None = None) -> Path:
    stamp = (now or dt.datetime.now()).strftime("%Y%m%d-%H%M%S")
    for n in range(1, MAX_PER_SECOND):
        candidate = folder / f"lightlab-{stamp}-{n:03d}.png"
        if not candidate.exists():
            return candidate
    raise FileExistsError(f"{folder}: {MAX_PER_SECOND} screenshots within one second")


class Drawing(Protocol):
    """What a screenshot needs of the 3D view (app.gui.viewport.Viewport)."""

    @property
    def size(self) -> tuple[int, int]: ...

    def screenshot_pixels(self, scene: Scene, width: int, height: int) -> np.ndarray: ...


def take(state: AppState, view: Drawing, folder: Path) -> Path | None:
    """The 3D view without glyphs, offscreen through Renderer.render_image,
    into a new file in `folder`; the status line says where it went (or why
    not, and then None)."""
    size = SHOT_SIZES[state.shot_size] or view.size
    try:
        path = next_path(folder)
        pixels = view.screenshot_pixels(state.scene, size[0], size[1])
        # The picture carries its scene: an edited preset's is titled as an
        # edit, as Save As titles it, so that reopened it claims nothing untrue
        # ("light.c, exactly") of the edit.
        save_png(path, pixels, documents.retitled(state, path))
    except (ImageWriteError, OSError) as e:
        state.status = f"Screenshot not saved: {e}"
        return None
    state.status = f"Screenshot {size[0]}x{size[1]} saved to {path.resolve()}"
    return path
