"""What the lab remembers per user between runs: UI scale, the window's size
and position, the last folder and the recent files.

One small TOML file in the platform's config folder: $LIGHTLAB_SETTINGS (a
file path, for tests) if set, else $XDG_CONFIG_HOME/lightlab/settings.toml,
else ~/.config/lightlab/settings.toml (%APPDATA%\\lightlab on Windows,
~/Library/Application Support/lightlab on macOS). A file that cannot be read
as settings is set aside beside itself (settings.toml.bad-YYYYMMDD-HHMMSS),
never deleted, and the lab starts with the defaults. Written only through
app.files.write_file.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from app import files
from app.disk import toml_text

ENV_FILE = "LIGHTLAB_SETTINGS"
MAX_BYTES = 64 << 10  # a settings file is a few hundred bytes
MAX_RECENT = 10
SCALES = (1.0, 1.25, 1.5, 2.0, 2.5, 3.0)
MIN_WINDOW, MAX_WINDOW = 320, 16384
MAX_POSITION = 1 << 15


@dataclass(frozen=True)
class Settings:
    ui_scale: float = 1.0
    window_size: tuple[int, int] | None = None
    window_pos: tuple[int, int] | None = None
    last_folder: str | None = None
    recent_files: tuple[str, ...] = field(default_factory=tuple)

    def with_file(self, path: Path) -> Settings:
        """`path` first among the recent files, and its folder the last folder."""
        name = str(path.resolve())
        recent = (name, *(r for r in self.recent_files if r != name))[:MAX_RECENT]
        return replace(self, recent_files=recent, last_folder=str(Path(name).parent))


def path() -> Path:
    override = os.environ.get(ENV_FILE)
    if override:
        return Path(override).expanduser()
    if sys.platform == "win32" and os.environ.get("APPDATA"):
        base = Path(os.environ["APPDATA"])
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Application Support"
    else:
        xdg = os.environ.get("XDG_CONFIG_HOME")
        base = Path(xdg).expanduser() if xdg else Path.home() / ".config"
    return base / "lightlab" / "settings.toml"


class SettingsError(ValueError):
    """Why a settings file was not used, in one line."""


def load(where: Path | None = None) -> tuple[Settings, str | None]:
    """The saved settings (defaults if there are none) and, when the file was
    bad and set aside, one line saying so."""
    where = where or path()
    try:
        raw = files.read_limited(where, MAX_BYTES)
    except files.FileReadError as e:
        if not where.exists():
            return Settings(), None
        if where.is_file() and where.stat().st_size > MAX_BYTES:
            return Settings(), _set_aside(where, f"larger than {MAX_BYTES} bytes")
        return Settings(), f"Settings not read: {e}"
    try:
        return parse(raw), None
    except SettingsError as e:
        return Settings(), _set_aside(where, str(e))


def _set_aside(where: Path, why: str) -> str:
    """Set the bad file aside (app.files, never deleted); the line saying so."""
    try:
        kept = files.set_aside(where)
    except OSError as e:
        return f"Settings {where} not used ({why}); could not set it aside: {e}"
    return f"Settings {where} not used ({why}); kept as {kept.name}"


def parse(raw: bytes) -> Settings:
    try:
        data = toml_text.parse(raw.decode("utf-8"))
    except (UnicodeDecodeError, toml_text.TomlSyntaxError) as e:
        raise SettingsError(f"not TOML: {e}") from None
    except toml_text.TomlError as e:
        # Arrays nested 5000 deep, an integer of 5000 digits: a bad file all the same.
        raise SettingsError(f"not a settings file: {e}") from None
    s = Settings()
    scale = data.get("ui_scale", s.ui_scale)
    if not isinstance(scale, int | float) or isinstance(scale, bool) \
            or float(scale) not in SCALES:
        raise SettingsError(f"ui_scale must be one of {', '.join(f'{x:g}' for x in SCALES)}")
    return Settings(
        ui_scale=float(scale),
        window_size=_pair(data, "window_size", MIN_WINDOW, MAX_WINDOW),
        window_pos=_pair(data, "window_pos", -MAX_POSITION, MAX_POSITION),
        last_folder=_text(data.get("last_folder"), "last_folder"),
        recent_files=tuple(_text(r, "recent_files") or "" for r in
                           _list(data.get("recent_files", []), "recent_files"))[:MAX_RECENT])


def save(settings: Settings, where: Path | None = None) -> str | None:
    """Write the settings; None, or one line when a settings file the lab did
    not write (a hand-written one) was in the way: it is set aside, not lost,
    so that the settings are saved from now on (refusing kept them unsaved
    at every exit)."""
    data: dict[str, Any] = {"ui_scale": settings.ui_scale,
                            "recent_files": list(settings.recent_files)}
    if settings.window_size is not None:
        data["window_size"] = list(settings.window_size)
    if settings.window_pos is not None:
        data["window_pos"] = list(settings.window_pos)
    if settings.last_folder is not None:
        data["last_folder"] = settings.last_folder
    where = where or path()
    text = "# Lighting Lab's settings, written at exit.\n" + toml_text.dumps(data)
    try:
        files.write_file(where, text)
    except files.ForeignFileError:
        kept = files.set_aside(where, "old")
        files.write_file(where, text)
        return f"Settings {where}: the lab did not write the file there; kept as {kept.name}"
    return None


def _pair(data: dict[str, Any], key: str, low: int, high: int) -> tuple[int, int] | None:
    value = data.get(key)
    if value is None:
        return None
    if not (isinstance(value, list) and len(value) == 2
            and all(isinstance(v, int) and not isinstance(v, bool) and low <= v <= high
                    for v in value)):
        raise SettingsError(f"{key} must be two whole numbers from {low} to {high}")
    return (value[0], value[1])


def _list(value: object, key: str) -> list[object]:
    if not isinstance(value, list) or len(value) > 100:
        raise SettingsError(f"{key} must be a list of at most 100 paths")
    return value


def _text(value: object, key: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or len(value) > 4096:
        raise SettingsError(f"{key} must be a path (text)")
    return value
