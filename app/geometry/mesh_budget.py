"""What a mesh file may cost, checked before trimesh parses it.

`check_triangle_count(path)`: the triangles the file will become, counted from
its polygons' sizes or read from its header (app.geometry.mesh_counts),
against MAX_TRIANGLES. `limited_resolver(path)`: the files a mesh names, read
within MAX_FILE_BYTES; `has_content(path, sha256)` hashes only a file within
it (both limits, MeshFileError and content_hash live here; app.geometry.mesh_files
imports them, so the two modules need each other in one direction only).
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

from app.geometry import mesh_counts
from app.model.errors import PresetError

MAX_TRIANGLES = 2_000_000
# A 2-million-triangle ASCII OBJ is about 150 MB; past this the file is either
# over the budget or not a mesh, and reading it would only cost memory.
MAX_FILE_BYTES = 512 << 20


class MeshFileError(PresetError):
    """A mesh file that cannot be used, in one line naming the file."""

    def __init__(self, path: str | Path, message: str, key: str = "") -> None:
        super().__init__(str(path), key, message)


def content_hash(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def check_triangle_count(path: Path) -> None:
    """The triangles the file will become, against MAX_TRIANGLES, before
    trimesh builds a single array: a polygon of k vertices is k - 2 of them."""

    try:
        counted = mesh_counts.count(path, MAX_TRIANGLES)
    except ValueError as e:
        raise MeshFileError(path, str(e)) from None
    except OSError as e:
        raise MeshFileError(path, f"cannot be read ({e.strerror})") from None
    if counted is not None and counted.number > MAX_TRIANGLES:
        raise MeshFileError(path, f"{counted.said.format(f'{counted.number:,}')}; the lab "
                            f"draws at most {MAX_TRIANGLES:,} triangles per object")


def limited_resolver(path: Path) -> Any:
    """trimesh's resolver for the files a mesh names (an OBJ's mtllib and
    textures, a glTF's buffers and images), each read through
    files.read_limited: a regular file inside the mesh's folder, its size
    checked before a byte is read, all of them together within
    MAX_FILE_BYTES. trimesh's own reads whatever it is pointed at: an OBJ
    naming a 4 GiB sparse .mtl took 29 s and 8 GiB of memory."""
    from trimesh.resolvers import FilePathResolver

    from app.files import FileReadError, printable, read_limited

    class Limited(FilePathResolver):
        used = 0

        def get(self, name: str) -> bytes:
            outside = False
            for candidate in (name.strip(), name.strip().lstrip("/"), Path(name).name):
                try:
                    target = self.absolute(candidate)
                except ValueError:  # trimesh's resolver refuses a path out of the folder
                    outside = True
                    continue
                if not target.exists():
                    continue
                try:
                    data = read_limited(target, MAX_FILE_BYTES - Limited.used)
                except FileReadError as e:
                    raise MeshFileError(path, f"names {printable(name)}, which {e.reason}"
                                        " (for all the files of one mesh)") from None
                Limited.used += len(data)
                return data
            if outside:  # trimesh's own words name its internals (FilePathResolver)
                kind = {".gltf": "glTF", ".glb": "glTF", ".obj": "OBJ"}.get(
                    path.suffix.lower(), "mesh file")
                raise MeshFileError(path, f"refers to {printable(name)} outside its folder; "
                                    f"the lab reads only files beside the {kind}")
            return bytes(super().get(name))  # trimesh's own error for a missing file

    return Limited(str(path))


def has_content(path: Path, digest: str) -> bool:
    """Whether the file's sha256 is `digest`; one over the size budget is not
    read at all (it cannot be drawn, and hashing 3 GiB took 9 s before load
    refused it)."""

    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            return False
        return content_hash(path) == digest
    except OSError:
        return False
