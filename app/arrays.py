"""The numpy array types the lab's numeric modules annotate with."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

Vec3 = tuple[float, float, float]
RGB = tuple[float, float, float]  # a colour; the same triple as Vec3, named for what it holds
Flags = tuple[bool, bool, bool]  # one flag per colour channel
U8Array = npt.NDArray[np.uint8]
ArrayLike = npt.ArrayLike


def unit_rows(vectors: npt.ArrayLike) -> FloatArray:
    """Each row divided by its length; a zero row gives NaN, on purpose: mesh
    code checks for it (app.reference.terms.safe_normalize gives the zero vector instead)."""
    v = np.asarray(vectors, dtype=np.float64)
    unit: FloatArray = v / np.linalg.norm(v, axis=-1, keepdims=True)
    return unit


def unit3(v: Sequence[float], sign: float = 1.0) -> Vec3:
    """A 3-vector scaled to length `sign` (the caller guarantees it is not zero):
    -1 turns a light's direction into the unit vector towards it."""
    n = float(np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])) / sign
    return (v[0] / n, v[1] / n, v[2] / n)


def unit_or(v: npt.ArrayLike, fallback: npt.ArrayLike) -> FloatArray:
    """`v` scaled to unit length, or `fallback` for a vector too short to have
    a direction (a direction a user typed as zero, a degenerate camera): the
    GUI's geometry must draw something rather than NaN."""
    a = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(a))
    unit: FloatArray = a / n if n > 1e-12 else np.asarray(fallback, dtype=np.float64)
    return unit


def vec3(v: Sequence[float] | npt.NDArray[np.floating]) -> Vec3:
    """A 3-vector as the plain float triple the model's frozen dataclasses hold."""
    return (float(v[0]), float(v[1]), float(v[2]))


def vec_text(v: Sequence[float] | npt.NDArray[np.floating], digits: int = 3) -> str:
    """A vector as the lab prints it in a grade or a probe: "(0.254, 0.210, 0.944)"."""
    return "(" + ", ".join(f"{float(c):.{digits}f}" for c in v) + ")"
