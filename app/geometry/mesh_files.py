"""Meshes from files (OBJ, PLY, STL, OFF, glTF/GLB) through trimesh.

A file mesh becomes the same MeshData the built-in shapes are, so the
renderer, the float64 reference, the probe and Measure draw it with no case of
their own. What the lab does to a file, each step said in one line when it
changes something:

- normals: the file's own when it has them; otherwise smooth normals, split
  where two faces meet at more than the object's crease angle (so a cube's
  edges stay sharp and a bunny's back stays smooth);
- winding: made consistent (and outward, for a closed mesh), because the lab's
  one-sided lighting and flat normals read the front face from it;
- size: fitted into the unit sphere at the origin unless `keep_size`;
- budget: at most MAX_TRIANGLES triangles and MAX_FILE_BYTES bytes (app.geometry.mesh_budget).

A scene records the file's path and the sha256 of its content (`stamped`,
when a picture is saved); reopening a picture finds the file at its path or
beside the picture and says in one line when it is missing or changed
(`relocated`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import logging
import stat
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app.disk.messages import printable
from app.geometry import mesh_budget  # the limits, read where used: one home for each
from app.geometry.mesh_budget import MeshFileError as MeshFileError
from app.geometry.mesh_budget import (
    check_triangle_count,
    content_hash,
    has_content,
    limited_resolver,
)
from app.geometry.mesh_data import MeshData, MeshInputWarning, repair
from app.geometry.mesh_normals import agree_with_normals, smooth_normals
from app.model.errors import PresetError
from app.model.scene import Scene, SceneObject

FILE_KIND = "file"
SUFFIXES = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")
MAX_COORDINATE = 1e12  # beyond any model's units; its squares stay finite, as does float32
DEFAULT_CREASE_ANGLE = 30.0  # degrees: Blender's auto-smooth default


@dataclass(frozen=True)
class LoadedMesh:
    mesh: MeshData  # read-only arrays, shared through the cache
    sha256: str
    notes: tuple[str, ...]  # what was repaired, one line each
    own_normals: bool  # the file's normals (True) or computed ones


def is_mesh_file(path: str | Path) -> bool:
    return Path(path).suffix.lower() in SUFFIXES


def file_object(path: str | Path, **changes: Any) -> SceneObject:
    """A scene object drawing the mesh at `path` with the default material."""
    return SceneObject(mesh=FILE_KIND, path=absolute(path), **changes)


def absolute(path: str | Path) -> str:
    """The path made absolute, symbolic links followed; a loop of links (which
    pathlib raises as RuntimeError) is a MeshFileError naming the path."""
    try:
        return str(Path(path).expanduser().resolve())
    except (RuntimeError, OSError) as e:
        raise MeshFileError(path, f"cannot be followed ({printable(str(e))})") from None


def mesh_of(obj: SceneObject) -> MeshData:
    """The mesh to draw. The command line and the API check every file first
    (check_files); in the live lab a file that breaks later (removed before
    its first read, a crease angle asked of a deleted file) draws as nothing,
    with one warning, rather than take the window and the scene down with it."""
    try:
        return load(obj).mesh
    except MeshFileError as e:
        if str(e) not in _WARNED:
            _WARNED.add(str(e))
            warnings.warn(f"{e}; drawn as nothing", MeshInputWarning, stacklevel=2)
        return _NOTHING


# One degenerate triangle: covers no pixel, and GL buffers may not be empty.
_NOTHING = MeshData(np.zeros((3, 3)), np.tile([0.0, 1.0, 0.0], (3, 1)),
                    np.array([[0, 1, 2]]))
_WARNED: set[str] = set()


def load(obj: SceneObject) -> LoadedMesh:
    """The object's file mesh: read once per content and options (cached)."""
    path = Path(obj.path).expanduser()
    if not obj.path:
        raise MeshFileError("<scene>", 'expected a path for mesh = "file"', "path")
    options = (absolute(path), float(obj.crease_angle), bool(obj.keep_size))
    try:
        info = path.stat()
    except OSError as e:
        # Deleted or moved while the lab runs: keep drawing the copy already read.
        if options in _LAST:
            return _LAST[options][1]
        why = "no such file" if isinstance(e, FileNotFoundError) else \
            f"cannot be read ({e.strerror})"
        raise MeshFileError(path, why) from None
    if not stat.S_ISREG(info.st_mode):  # a FIFO would block the reader; its size says 0
        raise MeshFileError(path, "is a folder, not a mesh file" if stat.S_ISDIR(info.st_mode)
                            else "is not a regular file; not reading it")
    loaded = _load(options[0], info.st_mtime_ns, info.st_size, options[1], options[2])
    _LAST[options] = (_identity(options, info.st_mtime_ns, info.st_size), loaded)
    return loaded


# The last mesh read for each (path, crease angle, keep size), and its identity.
_LAST: dict[tuple[str, float, bool], tuple[str, LoadedMesh]] = {}


def identity(obj: SceneObject) -> str:
    """What a cached GPU copy of the object's mesh depends on."""
    path = Path(obj.path).expanduser()
    try:
        options = (absolute(path), float(obj.crease_angle), bool(obj.keep_size))
    except MeshFileError:
        return f"file:{obj.path}:unresolvable"
    try:
        info = path.stat()
    except OSError:
        return _LAST[options][0] if options in _LAST else f"file:{options}:missing"
    return _identity(options, info.st_mtime_ns, info.st_size)


def _identity(options: tuple[str, float, bool], mtime_ns: int, size: int) -> str:
    return f"file:{options}:{mtime_ns}:{size}"


# ---------------------------------------------------------------- the scene's record


def resolved(scene: Scene, folder: Path) -> Scene:
    """A preset's relative mesh paths made absolute against its own folder."""
    return _map_files(scene, lambda i, o: dataclasses.replace(
        o, path=absolute(folder / Path(o.path).expanduser())))


def stamped(scene: Scene) -> Scene:
    """The scene with each file mesh's absolute path and content hash filled in."""
    def stamp(index: int, obj: SceneObject) -> SceneObject:
        try:
            digest = load(obj).sha256
        except PresetError:
            digest = obj.hash  # unreadable now: keep what the scene knew
        try:
            path = absolute(obj.path)
        except MeshFileError:
            path = obj.path  # as the scene knew it
        return dataclasses.replace(obj, path=path, hash=digest)

    return _map_files(scene, stamp)


def relocated(scene: Scene, picture: Path) -> Scene:
    """A scene read from a lab PNG, each file mesh found at its recorded path or
    beside the picture. Missing: a MeshFileError; changed: one warning line."""

    def find(index: int, obj: SceneObject) -> SceneObject:
        recorded = Path(obj.path).expanduser()
        candidates = [recorded, picture.parent / recorded.name]
        existing = [p for p in candidates if p.is_file()]
        if not existing:
            raise MeshFileError(
                picture, f"the mesh file {recorded} is missing (looked at its path "
                f"and beside the picture)", f"objects[{index}].path")
        for p in existing:
            if not obj.hash or has_content(p, obj.hash):
                return dataclasses.replace(obj, path=str(p.resolve()))
        chosen = existing[0]
        warnings.warn(f"{chosen}: changed since {picture.name} was made "
                      "(its content hash differs); drawing it as it is now",
                      MeshInputWarning, stacklevel=3)
        return dataclasses.replace(obj, path=str(chosen.resolve()), hash="")

    return _map_files(scene, find)


def check_files(scene: Scene) -> None:
    """Load every file mesh now, so a bad one fails before anything is written."""
    for obj in scene.objects:
        if obj.mesh == FILE_KIND:
            load(obj)


def _map_files(scene: Scene, change: Any) -> Scene:
    objects = tuple(change(i, o) if o.mesh == FILE_KIND and o.path else o
                    for i, o in enumerate(scene.objects))
    return dataclasses.replace(scene, objects=objects)


# ---------------------------------------------------------------- reading


def forget_loaded() -> None:
    """Drop the meshes read so far, so the next load reads its file again even
    though it did not change (a changed budget, as a test sets one)."""
    _load.cache_clear()


@functools.lru_cache(maxsize=8)
def _load(path_text: str, mtime_ns: int, size: int, crease_angle: float,
          keep_size: bool) -> LoadedMesh:
    del mtime_ns  # part of the cache key only: a rewritten file is read again
    path = Path(path_text)
    if path.suffix.lower() not in SUFFIXES:
        raise MeshFileError(path, f"expected a mesh file ({', '.join(SUFFIXES)}), "
                            f"got {path.suffix or 'no suffix'!r}")
    if size > mesh_budget.MAX_FILE_BYTES:
        raise MeshFileError(path, f"is {size / 2**20:.0f} MiB; a mesh file is at most "
                            f"{mesh_budget.MAX_FILE_BYTES >> 20} MiB")
    if size == 0:
        raise MeshFileError(path, "is empty")
    check_triangle_count(path)  # app.geometry.mesh_budget, before trimesh reads a byte
    with _libraries_heard() as heard:
        mesh, notes, own = _built(path, crease_angle, keep_size, heard)
    if heard:  # the mesh is drawn: what trimesh said is worth a note, in the notes' form
        more = f" (and {len(heard) - 1} more)" if len(heard) > 1 else ""
        notes.append(f"{path.name}: trimesh warned: {heard[0]}{more}")
    for note in notes:
        warnings.warn(note, MeshInputWarning, stacklevel=4)
    return LoadedMesh(mesh, content_hash(path), tuple(notes), own)


def _built(path: Path, crease_angle: float, keep_size: bool,
           heard: list[str]) -> tuple[MeshData, list[str], bool]:
    """The mesh ready to draw, the notes on what was repaired, and whether
    the normals are the file's own."""
    positions, normals, triangles = _read(path, heard)
    if len(triangles) == 0:
        raise MeshFileError(path, "contains no triangles")
    if len(triangles) > mesh_budget.MAX_TRIANGLES:
        raise MeshFileError(path, f"has {len(triangles):,} triangles; the lab draws at most "
                            f"{mesh_budget.MAX_TRIANGLES:,} per object")
    if not np.isfinite(positions).all():
        raise MeshFileError(path, "has vertex positions that are not finite numbers")
    largest = float(np.abs(positions).max())
    if largest > MAX_COORDINATE:  # 1e308 overflowed in repair() (a traceback), 1e30 in float32
        raise MeshFileError(path, f"has a vertex coordinate of {largest:.3g}; the lab reads "
                            f"coordinates up to {MAX_COORDINATE:.0e} in size")
    name = path.name
    notes: list[str] = []
    own = normals is not None
    if normals is not None:
        triangles, flipped = agree_with_normals(positions, normals, triangles)
        mesh = MeshData(positions, normals, triangles)
    else:
        mesh, flipped = smooth_normals(positions, triangles, crease_angle)
    if flipped:
        notes.append(f"{name}: reversed the winding of {flipped:,} of {len(triangles):,} "
                     "triangles to make it consistent")
    mesh, repaired = repair(mesh, name)
    notes.extend(repaired)
    if len(mesh.triangles) == 0:  # every one degenerate (a 1e-300 triangle): nothing to draw
        raise MeshFileError(path, "has only degenerate (zero-area) triangles")
    if not keep_size:
        mesh = _fitted(mesh)
    for array in (mesh.positions, mesh.normals, mesh.triangles):
        array.flags.writeable = False
    return mesh, notes, own


@contextlib.contextmanager
def _libraries_heard() -> Iterator[list[str]]:
    """What numpy and trimesh would print while a mesh is read (Python
    warnings, trimesh's log at WARNING and above), kept instead, one line
    each: the lab says what matters in its own one line, and folds them into
    it only where trimesh's failure is the message. numpy's floating-point
    warnings are not raised at all (an inf vertex printed "invalid value
    encountered in matmul" before the lab's own error): the lab checks the
    numbers itself. The lab's own notes are warned after the block."""
    heard: list[str] = []

    class Heard(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            heard.append(_one_line(record.getMessage()))

    def shown(message: Warning | str, *_: Any, **__: Any) -> None:
        heard.append(_one_line(str(message)))

    log = logging.getLogger("trimesh")
    handler = Heard(logging.WARNING)
    log.addHandler(handler)  # a handler: Python's last resort no longer prints to stderr
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("always")
            warnings.showwarning = shown
            yield heard
    finally:
        log.removeHandler(handler)


def _one_line(text: str) -> str:
    return printable((text.strip().splitlines() or [""])[0][:120])


def _read(path: Path, heard: list[str]) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """Positions, the file's own vertex normals (or None) and triangles, every
    part of a glTF scene placed by its node transform. A file trimesh cannot
    read says why in one line, with the first thing trimesh warned of."""
    import trimesh

    try:
        # process=False: the file's vertices as they are, so its normals (and
        # the seams they need) survive; welding is the lab's own choice below.
        loaded = trimesh.load(str(path), process=False, resolver=limited_resolver(path))
    except MeshFileError:
        raise
    except ModuleNotFoundError as e:  # an optional package of trimesh's: the install, not the file
        raise MeshFileError(path, f"reading it needs the Python package {e.name!r}, which is "
                                  "not installed (reinstall Lighting Lab)") from None
    except Exception as e:  # trimesh raises anything from a broken file
        first = _one_line(str(e))
        warned = f"; trimesh warned: {heard[0]}" if heard else ""
        raise MeshFileError(path, f"is not a mesh trimesh can read "
                            f"({type(e).__name__}{': ' + first if first else ''}{warned})"
                            ) from None
    # (mesh, node transform) pairs; a glTF scene may place one mesh many times.
    placed: list[tuple[Any, np.ndarray]] = []
    if isinstance(loaded, trimesh.Scene):
        for node in loaded.graph.nodes_geometry:
            transform, name = loaded.graph[node]
            geometry = loaded.geometry.get(name)
            if isinstance(geometry, trimesh.Trimesh):
                placed.append((geometry, np.asarray(transform, dtype=np.float64)))
    elif isinstance(loaded, trimesh.Trimesh):
        placed.append((loaded, np.eye(4)))
    placed = [(m, t) for m, t in placed if len(m.faces)]
    parts = [m for m, _ in placed]
    if not parts:
        raise MeshFileError(path, "contains no triangles (not a surface mesh)")
    count = sum(len(p.faces) for p in parts)
    if count > mesh_budget.MAX_TRIANGLES:
        raise MeshFileError(path, f"has {count:,} triangles; the lab draws at most "
                            f"{mesh_budget.MAX_TRIANGLES:,} per object")
    # A normal the file carries sits in trimesh's cache; a computed one would
    # only be put there on first access, which nothing has made yet.
    own = all("vertex_normals" in p._cache for p in parts)
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
    positions = np.concatenate([np.asarray(m.vertices, dtype=np.float64) @ t[:3, :3].T + t[:3, 3]
                                for m, t in placed])
    triangles = np.concatenate([np.asarray(p.faces, dtype=np.int64) + o
                                for p, o in zip(parts, offsets, strict=True)])
    normals = None
    if own:
        # Normals go through the inverse transpose; a mirroring node also
        # reverses the winding, which agree_with_normals then puts right.
        normals = np.concatenate([np.asarray(m.vertex_normals, dtype=np.float64)
                                  @ np.linalg.inv(t[:3, :3]) for m, t in placed])
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            normals = normals / length
    if triangles.min() < 0 or triangles.max() >= len(positions):
        raise MeshFileError(path, "has triangles that refer to vertices it does not have")
    return positions, normals, triangles


def _fitted(mesh: MeshData) -> MeshData:
    """Centred on its bounding box and scaled into the unit sphere."""
    used = mesh.positions[np.unique(mesh.triangles)]
    centre = (used.min(axis=0) + used.max(axis=0)) / 2.0
    radius = float(np.linalg.norm(used - centre, axis=1).max())
    scale = 1.0 / radius if radius > 0.0 else 1.0
    return MeshData((mesh.positions - centre) * scale, mesh.normals, mesh.triangles)


def one_line_warnings() -> None:
    """Warnings as `lightlab: warning: ...`, one line each (the command line's form)."""
    def show(message: Warning | str, category: type[Warning], *_: Any, **__: Any) -> str:
        return f"lightlab: warning: {message}\n"

    warnings.formatwarning = show
