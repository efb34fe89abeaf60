"""The recent files the Scene panel offers: seeded from the settings at start,
each file opened or saved put first, saved back into the settings at exit."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from app.state.settings import MAX_RECENT


class RecentFiles:
    def __init__(self, names: Iterable[str] = ()) -> None:
        self.paths: list[Path] = [Path(n) for n in names if n][:MAX_RECENT]
        self._last: Path | None = None

    def note(self, path: Path | None) -> None:
        """`path` (the document on show) first, once per change of document."""
        if path is None or path == self._last:
            return
        self._last = path
        full = path.resolve()
        self.paths = [full, *(p for p in self.paths if p != full)][:MAX_RECENT]

    def drop(self, path: Path) -> None:
        self.paths = [p for p in self.paths if p != path]

    def names(self) -> tuple[str, ...]:
        return tuple(str(p) for p in self.paths)
