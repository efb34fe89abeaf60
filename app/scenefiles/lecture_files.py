"""Where lectures are, and how a file says it is one: a .toml with steps, or
the PNG of a lecture's step (it carries "LECTURE-FILE#STEP" beside its scene).
Reading a lecture is app.content.lectures'; this is only what opening a path
needs to tell a lecture from a scene (app.scenefiles.opening)."""

from __future__ import annotations

from pathlib import Path

from app.disk import pngfile, toml_text
from app.files import FileReadError, read_limited
from app.scenefiles import user_presets

MAX_LECTURE_BYTES = 1 << 20
# The PNG chunk a step's picture carries beside its scene: "LECTURE-FILE#STEP".
STEP_CHUNK = "lightlab-lecture-step"


def lectures_dir() -> Path:
    from app.resources import lectures_path

    return lectures_path()


def user_folder() -> Path:
    """The user's own lectures: beside their presets in the user's data folder."""
    return user_presets.folder().parent / "lectures"


def find(name: str) -> Path:
    """A lecture by path, or by name: the lab's own, then the user's."""
    p = Path(name)
    if p.exists() or p.suffix or "/" in name:
        return p
    shipped = lectures_dir() / f"{name}.toml"
    own = user_folder() / f"{name}.toml"
    return own if own.is_file() and not shipped.is_file() else shipped


def parse_marker(text: str) -> tuple[Path, int] | None:
    where, _, number = text.rpartition("#")
    if not where or not (number.isascii() and number.isdigit()) or len(number) > 4:
        return None
    return Path(where), int(number)


def lecture_at(path: Path) -> tuple[Path, int] | None:
    """(lecture file, step from 1) if `path` is a lecture (a .toml with steps)
    or the PNG of a lecture's step, which reopens at its step."""
    if path.suffix.lower() == ".png":
        try:
            marker = pngfile.read(path, STEP_CHUNK).text
        except pngfile.PngError:
            return None
        found = parse_marker(marker) if marker else None
        if found is None:
            return None
        where, number = found
        return (where if where.is_file() else find(where.name), number)
    if path.suffix.lower() == ".toml" and path.is_file():
        try:  # FIFOs and devices refused, the size checked before reading
            raw = read_limited(path, MAX_LECTURE_BYTES)
        except FileReadError:
            return None
        if b"steps" not in raw:  # a preset, the common case: not parsed twice (opening.py)
            return None
        try:
            data = toml_text.parse(raw.decode("utf-8", "replace"))
        except toml_text.TomlError:
            return None
        if isinstance(data.get("steps"), list):
            return (path, 1)
    return None
