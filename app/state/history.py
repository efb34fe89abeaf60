"""Undo and redo of whole scenes.

Scenes are immutable, so a history is simply a list of earlier scenes. A slider
drag sends one edit per frame; `History.record` folds consecutive edits that
carry the same key (one widget, one drag) into a single undo step, so Ctrl+Z
undoes the whole drag rather than one frame of it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from app.model.scene import Scene

MAX_STEPS = 200


@dataclass
class History:
    undo_stack: list[Scene] = field(default_factory=list)
    redo_stack: list[Scene] = field(default_factory=list)
    # The key of the edit still in progress (a widget being dragged), or None.
    open_key: str | None = None
    # A burst of discrete edits (wheel notches): its key and when it last grew.
    burst_key: str | None = None
    burst_at: float = 0.0

    def record(self, before: Scene, key: str | None, *, burst_s: float | None = None,
               now: float | None = None) -> None:
        """Called with the scene as it was before an edit. With `burst_s`, an
        edit of the same key within that many seconds of the last one joins it:
        a burst of wheel notches is one step, although no widget stays active."""
        now = time.monotonic() if now is None else now
        if key is not None and key == self.open_key:
            return  # the same drag continues: its start is already on the stack
        if burst_s is not None and key is not None and key == self.burst_key \
                and now - self.burst_at <= burst_s and self.undo_stack:
            self.burst_at = now
            return
        self.burst_key, self.burst_at = (key, now) if burst_s is not None else (None, 0.0)
        self.undo_stack.append(before)
        del self.undo_stack[:-MAX_STEPS]
        self.redo_stack.clear()
        self.open_key = key

    def close(self) -> None:
        """The current gesture ended (no widget active): the next edit is a new step."""
        self.open_key = None

    def undo(self, current: Scene) -> Scene | None:
        self.open_key = self.burst_key = None
        if not self.undo_stack:
            return None
        self.redo_stack.append(current)
        return self.undo_stack.pop()

    def redo(self, current: Scene) -> Scene | None:
        self.open_key = self.burst_key = None
        if not self.redo_stack:
            return None
        self.undo_stack.append(current)
        return self.redo_stack.pop()
