"""The user's own presets: a folder in the user's data folder, listed in the
picker below the teaching presets, where Save As proposes to save.

    $LIGHTLAB_USER_PRESETS            (an override, for tests and odd setups)
    $XDG_DATA_HOME/lightlab/presets   (the XDG base directory spec)
    ~/.local/share/lightlab/presets   (its default)
"""

from __future__ import annotations

import os
from pathlib import Path

ENV = "LIGHTLAB_USER_PRESETS"
MAX_LISTED = 500  # a folder of thousands of files must not slow the picker down


def folder() -> Path:
    override = os.environ.get(ENV)
    if override:
        return Path(override).expanduser()
    data = os.environ.get("XDG_DATA_HOME")
    base = Path(data) if data and Path(data).is_absolute() else Path.home() / ".local" / "share"
    return base / "lightlab" / "presets"


def listing() -> list[Path]:
    """The .toml files in the folder, by name; none if it does not exist."""
    try:
        found = sorted(p for p in folder().glob("*.toml") if p.is_file())
    except OSError:
        return []
    return found[:MAX_LISTED]


def ensure_folder() -> Path | None:
    """The folder, made if missing (for Save As to start in); None if it cannot be."""
    where = folder()
    try:
        where.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return where
