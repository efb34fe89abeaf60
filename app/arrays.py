"""The numpy array types the lab's numeric modules annotate with."""

from __future__ import annotations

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


def unit3(v: tuple[float, float, float]) -> Vec3:
    """A 3-tuple scaled to unit length (the caller guarantees it is not zero)."""
    n = float(np.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
    return (v[0] / n, v[1] / n, v[2] / n)
