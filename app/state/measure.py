"""The Stats panel's Measure button: the current frame's error against the
float64 reference, computed off the GUI thread, with a heat map of where it
differs (app.reference.compare does the numbers).

The frame measured is the scene alone, float32, drawn offscreen at the view's
size through the same Renderer.draw the view uses (so no glyph or arrow is
counted as error). The reference takes about a second at 1280x720: it runs on
a worker thread and the lab stays live; a result belongs to the scene and
size it measured and is shown as stale once either changes.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from app.model.scene import Scene
from app.reference.compare import FrameError, frame_error


@dataclass(frozen=True)
class Measurement:
    scene: Scene
    size: tuple[int, int]
    error: FrameError

    def is_for(self, scene: Scene, size: tuple[int, int]) -> bool:
        return self.scene == scene and self.size == size


class Measurer:
    def __init__(self) -> None:
        self.result: Measurement | None = None
        self.failure: str = ""
        self._worker: threading.Thread | None = None

    @property
    def busy(self) -> bool:
        return self._worker is not None and self._worker.is_alive()

    def start(self, scene: Scene, frame: np.ndarray) -> None:
        """Measure `frame` (H, W, 3, float32, top row first) of `scene`."""
        if self.busy:
            return
        height, width = frame.shape[:2]

        def work() -> None:
            try:
                error = frame_error(scene, frame, width, height)
            except Exception as e:  # a measurement must never take the lab down
                self.failure = f"Measure failed: {str(e).splitlines()[0] if str(e) else e!r}"
                return
            self.failure = ""
            self.result = Measurement(scene, (width, height), error)

        self._worker = threading.Thread(target=work, name="measure", daemon=True)
        self._worker.start()

    def wait(self, timeout: float | None = None) -> None:
        if self._worker is not None:
            self._worker.join(timeout)
