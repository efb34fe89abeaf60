"""What a mesh file may cost, checked before trimesh parses it.

`check_declared_count(path)`: the face count the file declares, against
MAX_TRIANGLES. `limited_resolver(path)`: the files a mesh names, read within
MAX_FILE_BYTES; `has_content(path, sha256)` hashes only a file within it
(both limits, MeshFileError and content_hash live here; app.geometry.mesh_files
imports them, so the two modules need each other in one direction only).

The face count, read from what the file declares:

trimesh builds every array before the lab can count triangles: a 24 MB OBJ of
3 million faces took 3 s and 640 MB to be refused, and a 512 MiB one (the size
budget) would take over a minute and many GiB. The counts are cheap to read:

- OBJ: the lines that start with `f` (each is at least one triangle), counted
  a block at a time without decoding;
- PLY: `element face N` in the header, and `element vertex N` against the
  bytes after it (each vertex takes one at least);
- binary STL: the uint32 triangle count after the 80-byte header, which must
  also fit in the file's size (84 + 50 N bytes);
- OFF: the counts on the first line of numbers.

`declared_faces(path)` returns the count (None for a format that declares
none: glTF, ASCII STL) or raises ValueError with a one-line reason when the
header contradicts the file.
"""

from __future__ import annotations

import hashlib
import re
import struct
from pathlib import Path
from typing import Any

from app.model.errors import PresetError

_BLOCK = 1 << 20
_HEADER_BYTES = 64 << 10  # a PLY header or OFF's first lines are far shorter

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


def check_declared_count(path: Path) -> None:
    """The face count the file declares, against MAX_TRIANGLES, before trimesh
    builds a single array (the counts are declared_faces', below)."""

    try:
        declared = declared_faces(path)
    except ValueError as e:
        raise MeshFileError(path, str(e)) from None
    except OSError as e:
        raise MeshFileError(path, f"cannot be read ({e.strerror})") from None
    if declared is not None and declared > MAX_TRIANGLES:
        verb = "has" if path.suffix.lower() == ".obj" else "declares"  # counted, or its header
        raise MeshFileError(path, f"{verb} {declared:,} faces; the lab draws at most "
                            f"{MAX_TRIANGLES:,} triangles per object")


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
            for candidate in (name.strip(), name.strip().lstrip("/"), Path(name).name):
                try:
                    target = self.absolute(candidate)
                except ValueError:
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


def declared_faces(path: Path) -> int | None:
    suffix = path.suffix.lower()
    if suffix == ".obj":
        return _obj_faces(path)
    with path.open("rb") as f:
        head = f.read(_HEADER_BYTES)
    if suffix == ".ply":
        return _ply_faces(head, path.stat().st_size)
    if suffix == ".stl":
        return _stl_faces(head, path.stat().st_size)
    if suffix == ".off":
        return _off_faces(head)
    return None


def _obj_faces(path: Path) -> int:
    count, last = 0, b"\n"
    with path.open("rb") as f:
        for block in iter(lambda: f.read(_BLOCK), b""):
            text = last + block  # a line start split across blocks is still seen
            count += text.count(b"\nf ") + text.count(b"\nf\t")
            last = block[-1:]
    return count


def _ply_faces(head: bytes, size: int) -> int | None:
    end = head.find(b"end_header")
    if not head.startswith(b"ply") or end < 0:
        return None  # trimesh says what is wrong
    counts = dict(re.findall(rb"^element\s+(\w+)\s+(-?\d+)\s*$", head[:end], re.MULTILINE))
    for name, value in counts.items():
        if int(value) < 0:
            raise ValueError(f"its header declares {int(value)} {name.decode('ascii', 'replace')}"
                             " elements")
    body = size - (end + len(b"end_header"))
    vertices = int(counts.get(b"vertex", 0))
    if vertices > body:  # every vertex takes a byte at least (its x), in either encoding
        raise ValueError(f"its header declares {vertices:,} vertices, but only {body:,} "
                         "bytes follow it")
    return int(counts[b"face"]) if b"face" in counts else None


def _stl_faces(head: bytes, size: int) -> int | None:
    if head[:5].lower() == b"solid" or len(head) < 84:
        return None  # ASCII STL (or too short to say): trimesh reads it
    (count,) = struct.unpack_from("<I", head, 80)
    if 84 + 50 * count > size:  # trailing bytes some exporters add are left to trimesh
        raise ValueError(f"its header declares {count:,} triangles, which take "
                         f"{84 + 50 * count:,} bytes; the file has {size:,}")
    return int(count)


def _off_faces(head: bytes) -> int | None:
    text = b" ".join(line.split(b"#", 1)[0] for line in head.splitlines())
    tokens = text.split()
    if tokens and tokens[0].upper().endswith(b"OFF"):
        tokens = tokens[1:]  # OFF, COFF, NOFF ... and the counts, on one line or the next
    if len(tokens) < 2 or not all(re.fullmatch(rb"-?\d+", x) for x in tokens[:2]):
        return None
    return int(tokens[1])
