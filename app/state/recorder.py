"""Record: what the 3D view shows, for a chosen time, into a clip in the screenshots folder.

Each GUI frame draws the current scene offscreen (the screenshot's path, no
glyphs) and hands it to an encoder thread (ffmpeg through app.content.animate.encode,
so the clip is written atomically). The clip runs at a fixed rate in wall-clock
time: when the window draws slower than that, a frame is repeated, so ten
seconds recorded play as ten seconds. The GUI never waits for the encoder:
a frame is queued with how many times it is due, and while the queue is full
the frames due wait in a count beside the latest picture, so a drag during
Record is drawn as the mouse moves, not played out after it.
"""

from __future__ import annotations

import datetime as dt
import itertools
import queue
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

RECORD_FPS = 25.0
MAX_SECONDS = 120.0
_QUEUE_FRAMES = 8  # pictures waiting for the encoder (each with its repeat count)


def next_clip_path(folder: Path, suffix: str = ".mp4") -> Path:
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    for n in range(1, 1000):
        candidate = folder / f"lightlab-{stamp}-{n:03d}{suffix}"
        if not candidate.exists():
            return candidate
    raise FileExistsError(f"{folder}: 1000 clips within one second")


class Recorder:
    def __init__(self) -> None:
        self.path: Path | None = None
        self.seconds = 0.0
        self.size = (0, 0)
        self.started_at: float | None = None
        self.sent = 0
        self.total = 0
        self.error: str | None = None
        self._queue: queue.Queue[tuple[np.ndarray, int] | None] = queue.Queue(
            maxsize=_QUEUE_FRAMES)
        self._held: tuple[np.ndarray, int] | None = None  # due, while the queue is full
        self._thread: threading.Thread | None = None
        self.finished: Path | None = None  # the last clip written

    @property
    def active(self) -> bool:
        return self._thread is not None

    @property
    def held_back(self) -> int:
        """Frames due that wait beside the latest picture: the encoder's queue is full."""
        return self._held[1] if self._held is not None else 0

    def start(self, folder: Path, seconds: float, size: tuple[int, int]) -> Path:
        """Begin a clip of `seconds` at `size` (made even, which H.264 needs)."""
        from app.content.animate import encode

        width, height = max(2, size[0] // 2 * 2), max(2, size[1] // 2 * 2)
        self.size = (width, height)
        self.seconds = min(max(seconds, 1.0 / RECORD_FPS), MAX_SECONDS)
        self.total = max(1, round(self.seconds * RECORD_FPS))
        self.sent, self.started_at, self.error, self.finished = 0, None, None, None
        self._held = None
        self.path = next_clip_path(folder)
        self._queue = queue.Queue(maxsize=_QUEUE_FRAMES)
        path = self.path
        waiting = self._queue

        def frames() -> Iterator[np.ndarray]:
            # `iter(get, None)` would compare each array with None elementwise.
            while (item := waiting.get()) is not None:
                yield from itertools.repeat(item[0], item[1])

        def work() -> None:
            first = self._queue.get()
            if first is None:  # stopped before a frame: no file at all
                return
            try:
                encode(path, itertools.chain(itertools.repeat(first[0], first[1]), frames()),
                       self.size, RECORD_FPS)
            except Exception as e:  # the status line says it; the lab keeps running
                self.error = f"{type(e).__name__}: {e}"
                while self._queue.get() is not None:  # let stop() finish
                    pass

        self._thread = threading.Thread(target=work, name="lightlab-record", daemon=True)
        self._thread.start()
        return path

    def tick(self, now: float, grab: Callable[[int, int], np.ndarray]) -> str | None:
        """Called once per GUI frame; a status line when the clip is done."""
        if self._thread is None:
            return None
        if self.started_at is None:
            self.started_at = now
        due = min(self.total, int((now - self.started_at) * RECORD_FPS) + 1)
        if due > self.sent:
            # The latest picture stands for every frame due since the last one.
            waiting = self._held[1] if self._held is not None else 0
            self._held = (grab(*self.size), waiting + due - self.sent)
            self.sent = due
            self._hand_over()
        if self.sent < self.total:
            return None
        return self.stop()

    def _hand_over(self) -> None:
        """The held picture to the encoder if it has room; else it waits here."""
        if self._held is None:
            return
        try:
            self._queue.put_nowait(self._held)
        except queue.Full:
            return
        self._held = None

    def stop(self) -> str:
        """End the clip now (with what it has so far) and wait for the encoder."""
        thread, self._thread = self._thread, None
        if thread is None:
            return ""
        if self._held is not None:  # the frames still due: the clip keeps its length
            self._queue.put(self._held)
            self._held = None
        self._queue.put(None)
        thread.join()
        if self.sent == 0:
            return "Recording stopped before its first frame: nothing saved"
        if self.error is not None:
            return f"Recording not saved: {self.error}"
        self.finished = self.path
        w, h = self.size
        return (f"Recorded {self.sent / RECORD_FPS:.1f} s ({self.sent} frames, {w}x{h}) "
                f"to {self.path.resolve() if self.path else ''}")

    def left(self, now: float) -> float:
        if self.started_at is None:
            return self.seconds
        return max(0.0, self.seconds - (now - self.started_at))
