"""MeshData, the triangle mesh every consumer takes, and the repair of mesh
input that breaks the lighting (app.geometry.meshes is the catalogue of built meshes)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from app.arrays import unit_rows

# A triangle whose area is below this fraction of the squared bounding-box side
# is a collapsed one (two corners on the same point), never a real sliver: the
# smallest real triangle, at resolution 1024 next to a pole, is about 1e-9.
DEGENERATE_AREA = 1e-12


@dataclass(frozen=True, eq=False)
class MeshData:
    """An indexed triangle mesh. ``eq=False``: identity, since arrays do not compare."""

    positions: np.ndarray  # (V, 3) float64, object space
    normals: np.ndarray  # (V, 3) float64, unit length: the smooth (vertex) normals
    triangles: np.ndarray  # (T, 3) int64, counter-clockwise seen from outside

    def __post_init__(self) -> None:
        positions = np.ascontiguousarray(self.positions, dtype=np.float64)
        normals = np.ascontiguousarray(self.normals, dtype=np.float64)
        triangles = np.ascontiguousarray(self.triangles, dtype=np.int64)
        _check_shapes(positions, normals, triangles)
        # The dataclass is frozen to keep meshes immutable once built; only
        # normalising the inputs' dtypes may bypass that.
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "normals", normals)
        object.__setattr__(self, "triangles", triangles)

    def face_normals(self) -> np.ndarray:
        """(T, 3) unit geometric normals, from each triangle's winding."""
        a, b, c = (self.positions[self.triangles[:, k]] for k in range(3))
        return unit_rows(np.cross(b - a, c - a))

    def unwelded(self) -> MeshData:
        """Three vertices of its own per triangle, each with the face normal: flat shading."""
        corners = self.positions[self.triangles].reshape(-1, 3)
        normals = np.repeat(self.face_normals(), 3, axis=0)
        triangles = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        return MeshData(corners, normals, triangles)


def _check_shapes(positions: np.ndarray, normals: np.ndarray, triangles: np.ndarray) -> None:
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions must have shape (V, 3), got {positions.shape}")
    if normals.shape != positions.shape:
        raise ValueError(f"normals must have shape {positions.shape}, got {normals.shape}")
    if triangles.ndim != 2 or triangles.shape[1] != 3:
        raise ValueError(f"triangles must have shape (T, 3), got {triangles.shape}")
    if triangles.size and (triangles.min() < 0 or triangles.max() >= len(positions)):
        raise ValueError(f"triangle indices must lie in [0, {len(positions)})")


# --------------------------------------------------------------------------
# Mesh input: repaired, or rejected


class MeshInputWarning(UserWarning):
    """Mesh input that needed repair: the message says what was changed."""


# A stored normal whose length is this far from 1 was not meant to be unit:
# float64 generators land within 1e-15 of 1, a float32 round trip within 1e-7.
_UNIT_SLACK = 1e-6


def repair(mesh: MeshData, name: str = "mesh") -> tuple[MeshData, tuple[str, ...]]:
    """Mesh input made safe to light, and what was done to it (one line each).

    Non-finite positions are rejected (ValueError): nothing sensible can be
    drawn there. Degenerate triangles (zero area) are dropped: they cover no
    pixel, and their face normal is 0/0. A zero-length or NaN vertex normal is
    replaced by the area-weighted mean of the face normals around the vertex
    (the usual smooth normal); a non-unit one is rescaled to unit length. The
    generated meshes pass unchanged; the lighting code guards against what
    might still get through (safe_normalize), but repaired input is what makes
    a frame right rather than merely free of NaN."""
    positions = np.array(mesh.positions)
    if not np.isfinite(positions).all():
        bad = int((~np.isfinite(positions)).any(axis=1).sum())
        raise ValueError(f"{name}: {bad} vertex positions are not finite numbers")
    notes: list[str] = []
    a, b, c = (positions[mesh.triangles[:, k]] for k in range(3))
    doubled = np.cross(b - a, c - a)
    area = np.linalg.norm(doubled, axis=1)
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) else 0.0
    keep = area > 2.0 * DEGENERATE_AREA * extent**2
    triangles = mesh.triangles[keep]
    if not keep.all():
        notes.append(f"{name}: dropped {int((~keep).sum())} degenerate (zero-area) triangles")

    normals = np.array(mesh.normals)
    length = np.linalg.norm(normals, axis=1)
    broken = ~np.isfinite(length) | (length == 0.0)
    off_unit = ~broken & (np.abs(length - 1.0) > _UNIT_SLACK)
    if off_unit.any():
        normals[off_unit] /= length[off_unit, None]
        notes.append(f"{name}: rescaled {int(off_unit.sum())} non-unit normals to unit length")
    if broken.any():
        # Each kept triangle adds its doubled-area normal to its three corners.
        smooth = np.zeros_like(positions)
        for k in range(3):
            np.add.at(smooth, triangles[:, k], doubled[keep])
        norm = np.linalg.norm(smooth, axis=1)
        fixable = broken & (norm > 0.0)
        normals[fixable] = smooth[fixable] / norm[fixable, None]
        # A vertex no triangle uses is never drawn: any unit normal will do.
        normals[broken & ~fixable] = (0.0, 1.0, 0.0)
        notes.append(
            f"{name}: replaced {int(broken.sum())} zero-length or NaN normals "
            "by the mean of the faces around them"
        )
    if not notes:
        return mesh, ()
    return MeshData(positions, normals, triangles), tuple(notes)


def repaired(mesh: MeshData, name: str = "mesh") -> MeshData:
    """`repair`, each change reported as a MeshInputWarning."""
    fixed, notes = repair(mesh, name)
    for note in notes:
        warnings.warn(note, MeshInputWarning, stacklevel=2)
    return fixed
