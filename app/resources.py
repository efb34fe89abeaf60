"""Where the lab's shaders and presets live, found from the package itself.

An installed wheel carries them inside the package (app/shaders, app/presets, app/exercises,
mapped there by pyproject.toml); a source checkout or editable install keeps
them beside it at the top level. Never the working directory.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def _find(name: str) -> Path:
    for candidate in (_PACKAGE / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"the lab's {name}/ folder is missing beside {_PACKAGE}")


def shaders_path() -> Path:
    return _find("shaders")


def presets_path() -> Path:
    return _find("presets")


def exercises_path() -> Path:
    return _find("exercises")


def bench_path() -> Path:
    return _find("bench")


def lectures_path() -> Path:
    return _find("lectures")
