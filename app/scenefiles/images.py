"""PNG files that remember their scene.

Every PNG the lab writes (renders and screenshots) carries the complete scene
as TOML in a text chunk, so opening the picture restores what made it. Writes
go through app.files (atomic; a file the lab did not write is never replaced
without force). Reading uses app.disk.pngfile: the header and the scene chunk
only, sizes checked before anything is decompressed, pixels never decoded.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app import files
from app.disk import pngfile
from app.disk.pngfile import SCENE_CHUNK
from app.files import FileWriteError
from app.model.scene import Scene
from app.scenefiles import presets

__all__ = ["SCENE_CHUNK", "ImageWriteError", "load_scene_from_png", "png_data", "save_png",
           "scene_text", "written_by_lab"]

# Kept as a name for callers that catch a failed PNG write.
ImageWriteError = FileWriteError


def png_data(pixels: np.ndarray, scene: Scene, texts: dict[str, str] | None = None) -> bytes:
    """The PNG bytes of a render: its pixels and its scene (a mesh file's path
    and hash stamped in, so reopening can find it and tell if it changed), and
    any further `lightlab-` text chunks (a lecture step's place)."""
    from app.geometry.mesh_files import stamped

    return files.png_bytes(pixels, {SCENE_CHUNK: presets.dumps(stamped(scene)),
                                    **(texts or {})})


def save_png(
    path: Path, pixels: np.ndarray, scene: Scene, *, replace_foreign: bool = False
) -> None:
    files.write_file(path, png_data(pixels, scene), force=replace_foreign)


def scene_text(path: Path) -> str | None:
    """The scene TOML a lab PNG carries, or None (not a PNG, or not the lab's)."""
    try:
        return pngfile.read(path).text
    except pngfile.PngError:
        return None


def written_by_lab(path: Path) -> bool:
    return path.suffix.lower() == ".png" and scene_text(path) is not None


def load_scene_from_png(path: Path) -> Scene:
    try:
        text = pngfile.read(path).text
    except pngfile.PngError as e:
        raise presets.PresetError(str(path), "", _after_name(str(e), path)) from None
    if text is None:
        raise presets.PresetError(str(path), "", "is not a PNG written by Lighting Lab")
    from app.geometry.mesh_files import relocated

    return relocated(presets.loads(text, str(path)), path)  # mesh files: here, or beside it


def _after_name(message: str, path: Path) -> str:
    """PngError's message without its leading 'PATH: ' (PresetError adds it)."""
    prefix = f"{files.printable(path)}: "
    return message[len(prefix):] if message.startswith(prefix) else message
