"""What a file is, when it is not something the lab opens: one line a user can act on.

The lab opens scene presets (.toml) and the PNGs it saved (their scene rides
along in a text chunk). Anything else (a mesh, a photo, a document) is named
by its extension or first bytes, instead of a parser's "is not valid TOML".
"""

from __future__ import annotations

from pathlib import Path

WHAT_THE_LAB_OPENS = ("the lab opens scene presets (.toml), PNGs the lab saved, and meshes "
                      "(OBJ, PLY, STL, OFF, glTF/GLB), which join the scene")
BY_SUFFIX = {
    ".obj": "a Wavefront OBJ mesh", ".stl": "an STL mesh", ".ply": "a PLY mesh",
    ".gltf": "a glTF model", ".glb": "a glTF model", ".fbx": "an FBX model",
    ".dae": "a COLLADA model", ".3ds": "a 3ds model", ".blend": "a Blender file",
    ".jpg": "a JPEG image", ".jpeg": "a JPEG image", ".gif": "a GIF image",
    ".bmp": "a BMP image", ".tif": "a TIFF image", ".tiff": "a TIFF image",
    ".webp": "a WebP image", ".exr": "an OpenEXR image", ".hdr": "a Radiance HDR image",
    ".pdf": "a PDF document", ".txt": "a text file", ".json": "a JSON file",
    ".py": "a Python file", ".glsl": "a GLSL shader", ".vert": "a GLSL shader",
    ".frag": "a GLSL shader", ".zip": "a zip archive", ".mtl": "an OBJ material library",
}
BY_MAGIC = (
    (b"\xff\xd8\xff", "a JPEG image"), (b"GIF8", "a GIF image"), (b"%PDF", "a PDF document"),
    (b"PK\x03\x04", "a zip archive"), (b"glTF", "a glTF model"), (b"BM", "a BMP image"),
    (b"solid ", "an STL mesh"), (b"ply\n", "a PLY mesh"),
)


def not_a_scene(path: Path, head: bytes | None = None) -> str | None:
    """Why `path` is not a scene the lab opens, or None when it may be one
    (a .toml or .png, left to their own readers and their own errors)."""
    suffix = path.suffix.lower()
    if suffix in (".toml", ".png"):
        return None
    what = BY_SUFFIX.get(suffix)
    if what is None:
        if head is None:
            try:
                with path.open("rb") as f:
                    head = f.read(16)
            except OSError:
                return None  # the reader says why it cannot be read
        what = next((name for magic, name in BY_MAGIC if head.startswith(magic)), None)
    if what is None:
        return None  # a preset with another extension: let the loader judge it
    return f"it is {what}, not a scene; {WHAT_THE_LAB_OPENS}"
