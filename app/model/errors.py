"""The error a user's scene input raises, kept at the bottom of the layers so that
geometry (a mesh file a preset names) can raise it without importing the presets."""
from __future__ import annotations

from app.disk.messages import printable


class PresetError(ValueError):
    """A user's mistake in a preset or an override: one line, no traceback."""

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source, self.key, self.message = source, key, message
        where = f"{source}: {key}" if key else source
        # A file name, key or value with a newline or an escape sequence in it
        # can neither split the line nor drive the terminal.
        super().__init__(printable(f"{where}: {message}"))
