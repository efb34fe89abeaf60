"""The command line's argument helpers, one home for every command module
(cli, content_cli, lecture_cli) and the API: a picture's size, --set, and a
scene from a preset name, a .toml file or a lab PNG with its overrides."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from app.model.scene import Scene
from app.scenefiles import presets


def scene_options(p: argparse.ArgumentParser) -> None:
    """--set KEY=VALUE, the same on every command that takes a scene."""
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scene value, e.g. material.shininess=200 (repeatable)")


def parse_size(text: str) -> tuple[int, int]:
    """An argparse type: WxH, each side 1 ... 8192."""
    parts = text.lower().split("x")
    # ASCII digits, a few of them: int() would take " 12" and "1_0", and read
    # thousands of digits before saying no.
    if len(parts) != 2 or not all(v.isascii() and v.isdigit() and len(v) <= 6 for v in parts):
        raise argparse.ArgumentTypeError(f"expected WxH like 1280x720, got {text!r}")
    w, h = int(parts[0]), int(parts[1])
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"each side must be 1 ... 8192 pixels, got {text!r}")
    return w, h


def load_scene(name: str | Path, overrides: Sequence[str] = ()) -> Scene:
    """A scene from a preset name, a .toml file or a lab PNG (a lecture step's
    too), with overrides; what a path is, app.scenefiles.opening says."""
    from app.scenefiles.opening import open_path, scene_of

    path = presets.find(str(name))
    scene = scene_of(open_path(path, check_meshes=False), check_meshes=False)
    for assignment in overrides:
        scene = presets.apply_override(scene, assignment)
    from app.geometry.mesh_files import check_files

    check_files(scene)  # a broken mesh file fails here, before anything is written
    return scene
