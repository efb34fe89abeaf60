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
- budget: at most MAX_TRIANGLES triangles and MAX_FILE_BYTES bytes.

A scene records the file's path and the sha256 of its content (`stamped`,
when a picture is saved); reopening a picture finds the file at its path or
beside the picture and says in one line when it is missing or changed
(`relocated`).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
import stat
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from app.disk.messages import printable
from app.geometry.mesh_budget import check_declared_count, has_content, limited_resolver
from app.geometry.meshes import MeshData, MeshInputWarning, repair
from app.model.errors import PresetError
from app.model.scene import Scene, SceneObject

FILE_KIND = "file"
SUFFIXES = (".obj", ".ply", ".stl", ".off", ".gltf", ".glb")
MAX_TRIANGLES = 2_000_000
# A 2-million-triangle ASCII OBJ is about 150 MB; past this the file is either
# over the budget or not a mesh, and reading it would only cost memory.
MAX_FILE_BYTES = 512 << 20
MAX_COORDINATE = 1e12  # beyond any model's units; its squares stay finite, as does float32
DEFAULT_CREASE_ANGLE = 30.0  # degrees: Blender's auto-smooth default


class MeshFileError(PresetError):
    """A mesh file that cannot be used, in one line naming the file."""

    def __init__(self, path: str | Path, message: str, key: str = "") -> None:
        super().__init__(str(path), key, message)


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


def content_hash(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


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


@functools.lru_cache(maxsize=8)
def _load(path_text: str, mtime_ns: int, size: int, crease_angle: float,
          keep_size: bool) -> LoadedMesh:
    del mtime_ns  # part of the cache key only: a rewritten file is read again
    path = Path(path_text)
    if path.suffix.lower() not in SUFFIXES:
        raise MeshFileError(path, f"expected a mesh file ({', '.join(SUFFIXES)}), "
                            f"got {path.suffix or 'no suffix'!r}")
    if size > MAX_FILE_BYTES:
        raise MeshFileError(path, f"is {size / 2**20:.0f} MiB; a mesh file is at most "
                            f"{MAX_FILE_BYTES >> 20} MiB")
    if size == 0:
        raise MeshFileError(path, "is empty")
    check_declared_count(path)  # app.geometry.mesh_budget
    positions, normals, triangles = _read(path)
    if len(triangles) == 0:
        raise MeshFileError(path, "contains no triangles")
    if len(triangles) > MAX_TRIANGLES:
        raise MeshFileError(path, f"has {len(triangles):,} triangles; the lab draws at most "
                            f"{MAX_TRIANGLES:,} per object")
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
        triangles, flipped = _agree_with_normals(positions, normals, triangles)
        mesh = MeshData(positions, normals, triangles)
    else:
        mesh, flipped = _smooth(positions, triangles, crease_angle)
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
    for note in notes:
        warnings.warn(note, MeshInputWarning, stacklevel=4)
    return LoadedMesh(mesh, content_hash(path), tuple(notes), own)


def _read(path: Path) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """Positions, the file's own vertex normals (or None) and triangles, every
    part of a glTF scene placed by its node transform."""
    import trimesh

    try:
        # process=False: the file's vertices as they are, so its normals (and
        # the seams they need) survive; welding is the lab's own choice below.
        loaded = trimesh.load(str(path), process=False, resolver=limited_resolver(path))
    except MeshFileError:
        raise
    except Exception as e:  # trimesh raises anything from a broken file
        first = (str(e).splitlines() or [""])[0][:120]
        raise MeshFileError(path, f"is not a mesh trimesh can read "
                            f"({type(e).__name__}{': ' + first if first else ''})") from None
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
    if count > MAX_TRIANGLES:
        raise MeshFileError(path, f"has {count:,} triangles; the lab draws at most "
                            f"{MAX_TRIANGLES:,} per object")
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
        # reverses the winding, which _agree_with_normals then puts right.
        normals = np.concatenate([np.asarray(m.vertex_normals, dtype=np.float64)
                                  @ np.linalg.inv(t[:3, :3]) for m, t in placed])
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            normals = normals / length
    if triangles.min() < 0 or triangles.max() >= len(positions):
        raise MeshFileError(path, "has triangles that refer to vertices it does not have")
    return positions, normals, triangles


def _agree_with_normals(positions: np.ndarray, normals: np.ndarray,
                        triangles: np.ndarray) -> tuple[np.ndarray, int]:
    """Each triangle wound so its face normal points the way the file's vertex
    normals do: they are the file's statement of which side is out."""
    a, b, c = (positions[triangles[:, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    corner_mean = normals[triangles].sum(axis=1)
    backwards = np.einsum("ij,ij->i", face, corner_mean) < 0.0
    if backwards.any():
        triangles = triangles.copy()
        triangles[backwards] = triangles[backwards][:, ::-1]
    return triangles, int(backwards.sum())


def _smooth(positions: np.ndarray, triangles: np.ndarray,
            crease_angle: float) -> tuple[MeshData, int]:
    """Welded, consistently wound, with smooth normals split at the crease angle.

    The corners of one vertex share a normal when their faces are joined
    through edges round that vertex whose dihedral angle is within the crease
    angle; each such group of corners becomes one vertex with the mean of its
    faces' normals weighted by each face's angle at the corner (Thürmer and
    Wüthrich's weights: unlike area weights they do not depend on how a flat
    face is cut into triangles, so a cube's corner normal is its diagonal).
    """
    import trimesh
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    welding = trimesh.Trimesh(positions, triangles, process=False)
    welding.merge_vertices(merge_tex=True, merge_norm=True)
    points = np.asarray(welding.vertices, dtype=np.float64)
    fixed, flipped = consistent_winding(points, np.asarray(welding.faces, dtype=np.int64))
    tm = trimesh.Trimesh(points, fixed, process=False)

    count = len(fixed)
    weighted = _corner_weighted_normals(points, fixed)
    pairs = np.asarray(tm.face_adjacency, dtype=np.int64).reshape(-1, 2)
    edges = np.asarray(tm.face_adjacency_edges, dtype=np.int64).reshape(-1, 2)
    angles = np.asarray(tm.face_adjacency_angles, dtype=np.float64).reshape(-1)
    smooth = angles <= math.radians(crease_angle) + 1e-9
    pairs, edges = pairs[smooth], edges[smooth]
    # Corner id 3 f + k is the corner of face f at its k-th vertex.
    rows, cols = [], []
    for end in (0, 1):
        vertex = edges[:, end]
        left = 3 * pairs[:, 0] + np.argmax(fixed[pairs[:, 0]] == vertex[:, None], axis=1)
        right = 3 * pairs[:, 1] + np.argmax(fixed[pairs[:, 1]] == vertex[:, None], axis=1)
        rows.append(left)
        cols.append(right)
    i, j = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(3 * count, 3 * count))
    _, label = connected_components(graph, directed=False)
    # Relabel in order of first appearance, so the output does not depend on scipy's numbering.
    _, first, label = np.unique(label, return_index=True, return_inverse=True)
    corners_vertex = fixed.reshape(-1)
    out_positions = points[corners_vertex[first]]
    summed = np.zeros((len(first), 3))
    np.add.at(summed, label, weighted.reshape(-1, 3))
    length = np.linalg.norm(summed, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        out_normals = summed / length  # 0/0 where only degenerate faces meet: repair() fixes it
    return MeshData(out_positions, out_normals, label.reshape(count, 3)), flipped


def _corner_weighted_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(T, 3, 3): each triangle's unit normal times its angle at each corner."""
    corners = points[triangles]
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        unit = np.cross(b - a, c - a)
        unit /= np.linalg.norm(unit, axis=1, keepdims=True)
    angles = np.empty((len(triangles), 3))
    for k in range(3):
        e1 = corners[:, (k + 1) % 3] - corners[:, k]
        e2 = corners[:, (k + 2) % 3] - corners[:, k]
        # atan2(|e1 x e2|, e1 . e2): accurate for small and near-straight angles alike.
        angles[:, k] = np.arctan2(np.linalg.norm(np.cross(e1, e2), axis=1),
                                  np.einsum("ij,ij->i", e1, e2))
    weighted = np.nan_to_num(unit[:, None, :] * angles[:, :, None])  # degenerate: 0
    return weighted


def consistent_winding(points: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int]:
    """Faces wound alike across every shared edge, each closed piece outward,
    and how many were reversed.

    Two faces sharing an edge agree when they run along it in opposite
    directions. Each face gets an orientation s = +1 or -1 such that s_f s_g
    is +1 across an agreeing edge and -1 across a disagreeing one, propagated
    from a root through a breadth-first spanning tree of the face graph
    (scipy's), the product along each tree path taken by pointer jumping in
    numpy: trimesh's own repair walks the graph in networkx, minutes for a
    million faces. A closed piece whose signed volume is then negative is
    inside out, and turned round as a whole.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import (
        breadth_first_order,
        connected_components,
    )

    count = len(faces)
    start = faces.reshape(-1)
    end = np.roll(faces, -1, axis=1).reshape(-1)
    owner = np.repeat(np.arange(count), 3)
    low, high = np.minimum(start, end), np.maximum(start, end)
    order = np.lexsort((high, low))
    low, high, owner, forward = low[order], high[order], owner[order], (start < end)[order]
    # Consecutive half-edges of the same undirected edge: the faces that share it.
    same = (low[1:] == low[:-1]) & (high[1:] == high[:-1])
    left, right = owner[:-1][same], owner[1:][same]
    agree = forward[:-1][same] != forward[1:][same]
    # Two faces sharing more than one edge (a doubled face) are joined once.
    _, once = np.unique(np.minimum(left, right) * count + np.maximum(left, right),
                        return_index=True)
    left, right, agree = left[once], right[once], agree[once]
    # How many faces meet at each edge: exactly two everywhere means closed.
    starts = np.flatnonzero(np.r_[True, ~((low[1:] == low[:-1]) & (high[1:] == high[:-1]))])
    uses = np.diff(np.r_[starts, len(low)])
    open_faces = np.zeros(count, dtype=bool)
    open_faces[owner[starts[uses != 2]]] = True

    pieces, piece = connected_components(
        coo_matrix((np.ones(len(left)), (left, right)), shape=(count, count)), directed=False)
    # One extra root node joined to the first face of each piece: one search covers all.
    root = count
    firsts = np.unique(piece, return_index=True)[1]
    rows = np.r_[left, right, np.full(len(firsts), root)]
    cols = np.r_[right, left, firsts]
    sign = np.r_[np.where(agree, 1, 2), np.where(agree, 1, 2), np.ones(len(firsts), int)]
    graph = coo_matrix((sign, (rows, cols)), shape=(count + 1, count + 1)).tocsr()
    visit, parent = breadth_first_order(graph, root, directed=True, return_predecessors=True)
    visit = visit[1:]  # every face; the root came first
    # Each face's orientation relative to its parent in the tree, then to the
    # root: the product along the path, by pointer jumping (log-depth passes).
    orientation = np.ones(count + 1, dtype=np.int64)
    relation = np.asarray(graph[parent[visit], visit]).reshape(-1)  # 1 agree, 2 disagree
    orientation[visit] = np.where(relation == 1, 1, -1)
    up = np.full(count + 1, root, dtype=np.int64)
    up[visit] = parent[visit]
    while (up != root).any():
        orientation, up = orientation * orientation[up], up[up]
    flip = orientation[:count] < 0
    out = faces.copy()
    out[flip] = out[flip][:, ::-1]
    # Inside-out closed pieces: negative signed volume (the divergence theorem).
    a, b, c = (points[out[:, k]] for k in range(3))
    volume = np.bincount(piece, weights=np.einsum("ij,ij->i", a, np.cross(b, c)),
                         minlength=pieces)
    closed = np.bincount(piece, weights=open_faces, minlength=pieces) == 0
    inside_out = (volume < 0.0) & closed
    turn = inside_out[piece]
    out[turn] = out[turn][:, ::-1]
    return out, int((flip ^ turn).sum())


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
