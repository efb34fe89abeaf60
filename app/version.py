"""The lab's version: pyproject.toml's, as the installed package's metadata says it."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as installed


def version() -> str:
    try:
        return installed("lightlab")
    except PackageNotFoundError:  # a tree run from its folder, never installed
        return "unknown (not installed)"
