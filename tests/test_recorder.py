"""Record (app.state.recorder): the clip keeps wall-clock time, and the GUI
never waits for the encoder (issue 28: a drag during Record played out after
the mouse was released while the window waited on ffmpeg)."""

from __future__ import annotations

import threading
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pytest

from app.state.recorder import RECORD_FPS, Recorder


def test_a_stalled_encoder_never_holds_up_the_gui_and_the_clip_keeps_its_length(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    release = threading.Event()
    encoded: list[int] = []

    def slow_encode(path: Path, frames: Iterable[np.ndarray], size: tuple[int, int],
                    fps: float) -> None:
        for frame in frames:
            release.wait()  # ffmpeg stuck: nothing is taken until released
            encoded.append(int(frame[0, 0, 0]))

    monkeypatch.setattr("app.content.animate.encode", slow_encode)
    rec = Recorder()
    rec.start(tmp_path, seconds=2.0, size=(8, 6))
    grabs: list[int] = []

    def grab(w: int, h: int) -> np.ndarray:
        grabs.append(len(grabs))
        return np.full((h, w, 3), len(grabs) % 256, dtype=np.uint8)

    # Forty GUI frames, each a frame's time later, with the encoder taking
    # nothing: every tick must return (the GUI thread draws on).
    ticked = threading.Event()

    def frames() -> None:
        for i in range(40):
            rec.tick((i + 0.5) / RECORD_FPS if i else 0.0, grab)  # clear of frame edges
        ticked.set()

    gui = threading.Thread(target=frames, daemon=True)
    gui.start()
    gui.join(timeout=60)
    assert ticked.is_set(), "a tick waited on the stalled encoder"
    assert len(grabs) == 40, "each frame drew its picture"
    # 40 due, eight in the encoder's queue and perhaps one in its hands (its
    # thread may not have taken it yet): the rest wait here, as one count.
    assert 40 - 8 - 1 <= rec.held_back <= 40 - 8, rec.held_back
    release.set()
    said = rec.stop() if rec.active else ""
    assert said == "" or said.startswith("Recorded")
    # The clip has every frame the wall clock asked for, in order, each
    # picture standing for the frames that fell due while it was held.
    assert len(encoded) == 40 and encoded == sorted(encoded)


def test_a_clip_repeats_a_picture_when_the_window_draws_slower(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    encoded: list[int] = []

    def encode(path: Path, frames: Iterable[np.ndarray], size: tuple[int, int],
               fps: float) -> None:
        encoded.extend(int(f[0, 0, 0]) for f in frames)

    monkeypatch.setattr("app.content.animate.encode", encode)
    rec = Recorder()
    rec.start(tmp_path, seconds=1.0, size=(4, 4))
    n = 0

    def grab(w: int, h: int) -> np.ndarray:
        nonlocal n
        n += 1
        return np.full((h, w, 3), n, dtype=np.uint8)

    # Five GUI frames over a second: the clip still has 25 frames, each
    # picture repeated until the next one was drawn.
    for t in (0.0, 0.2, 0.4, 0.6, 0.8, 1.0):
        said = rec.tick(t, grab)
    assert said is not None and said.startswith("Recorded 1.0 s (25 frames")
    assert len(encoded) == 25 and encoded[0] == 1 and encoded[-1] == n
    assert encoded == sorted(encoded)
