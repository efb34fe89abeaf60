"""The Scene panel's recent files (app/state/recent.py): newest first, no
repeats, ten at most, and what was dropped stays dropped."""

from __future__ import annotations

from pathlib import Path

from app.state.recent import RecentFiles
from app.state.settings import MAX_RECENT


def test_the_document_on_show_goes_first_once(tmp_path: Path) -> None:
    a, b = tmp_path / "a.toml", tmp_path / "b.toml"
    recent = RecentFiles([str(b)])
    recent.note(a)
    recent.note(a)  # drawn every frame: noted once
    assert recent.paths == [a.resolve(), b]
    recent.note(b)
    assert recent.paths == [b.resolve(), a.resolve()], "b moved to the front, not repeated"
    recent.note(None)  # a preset: no file
    assert len(recent.paths) == 2


def test_at_most_ten_and_a_dropped_file_is_gone(tmp_path: Path) -> None:
    recent = RecentFiles()
    for i in range(MAX_RECENT + 3):
        recent.note(tmp_path / f"{i}.toml")
    assert len(recent.paths) == MAX_RECENT
    assert recent.paths[0] == (tmp_path / f"{MAX_RECENT + 2}.toml").resolve()
    gone = recent.paths[3]
    recent.drop(gone)
    assert gone not in recent.paths and len(recent.names()) == MAX_RECENT - 1
