"""The error a user's scene input raises, kept at the bottom of the layers so that
geometry (a mesh file a preset names) can raise it without importing the presets."""
from __future__ import annotations

from app.disk.messages import printable


class PresetError(ValueError):
    """A user's mistake in a preset or an override: one line, no traceback."""

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source, self.key, self.message = source, key, message
        where = f"{source}: {_short(key)}" if key else source
        # A file name, key or value with a newline or an escape sequence in it
        # can neither split the line nor drive the terminal.
        super().__init__(printable(f"{where}: {message}"))


MAX_KEY_SHOWN = 200  # a key is a path like objects[0].material.kd: longer is a paste gone wrong


def _short(key: str) -> str:
    """A key as the error line shows it: a 100,000-character --set key made a
    100 KB error line; past MAX_KEY_SHOWN its start and its length are enough."""
    if len(key) <= MAX_KEY_SHOWN:
        return key
    return f"{key[:60]}... ({len(key):,} characters)"
