"""PNG files that remember their scene.

Every PNG the lab writes (renders and screenshots) carries the complete scene
as TOML in a text chunk, so opening the picture restores what made it. Writes
are atomic (a temporary file beside the target, flushed, then renamed), and a
file the lab did not write is never replaced.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, PngImagePlugin

from app import presets
from app.files import FileWriteError, write_stream
from app.scene import Scene

SCENE_CHUNK = "lightlab-scene"


# Kept as a name for callers that catch a failed PNG write.
ImageWriteError = FileWriteError


def save_png(
    path: Path, pixels: np.ndarray, scene: Scene, *, replace_foreign: bool = False
) -> None:
    if path.exists() and not replace_foreign and not written_by_lab(path):
        raise ImageWriteError(
            f"{path}: exists and was not written by the lab; not replacing it "
            "(choose another name, or pass --force)"
        )
    info = PngImagePlugin.PngInfo()
    from app.mesh_files import stamped

    info.add_itxt(SCENE_CHUNK, presets.dumps(stamped(scene)))  # a mesh file's path and hash
    image = Image.fromarray(np.ascontiguousarray(pixels), mode="RGB")
    write_stream(path, lambda f: image.save(f, format="PNG", pnginfo=info))


def scene_text(path: Path) -> str | None:
    """The scene TOML a lab PNG carries, or None."""
    try:
        with Image.open(path) as image:
            text = image.text.get(SCENE_CHUNK) if hasattr(image, "text") else None
    except (OSError, SyntaxError, ValueError):
        return None
    return text if isinstance(text, str) else None


def written_by_lab(path: Path) -> bool:
    return path.suffix.lower() == ".png" and scene_text(path) is not None


def load_scene_from_png(path: Path) -> Scene:
    text = scene_text(path)
    if text is None:
        raise presets.PresetError(str(path), "", "is not a PNG written by Lighting Lab")
    from app.mesh_files import relocated

    return relocated(presets.loads(text, str(path)), path)  # mesh files: here, or beside it
