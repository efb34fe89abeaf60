"""The lighting model's terms in float64 numpy: the file to hold beside
shaders/lighting.glsl. Same names, same order (tests/test_terms.py compares
them); vectorised over leading axes (arrays (..., 3)). No scene walking here:
the sum over lights is app.reference.shading.shade (GLSL's `shade`), and the side rules
and guards of one light are app.reference.light_geometry's.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from app.arrays import FloatArray
from app.model import floors
from app.model.scene import Scene, SpecularModel
from app.model.transforms import view_direction

ArrayLike = npt.ArrayLike


def safe_normalize(v: ArrayLike) -> FloatArray:
    """v / |v|, and the zero vector for a zero-length v, so no NaN enters the sum."""
    v = np.asarray(v, dtype=np.float64)
    length = np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return np.where(length > 0.0, v / np.where(length > 0.0, length, 1.0), 0.0)


def pow_guarded(x: ArrayLike, n: ArrayLike) -> FloatArray:
    """x^n with OpenGL's x^0 = 1 (0^0 included) and 0^n = 0 for n > 0; x <= 0
    never reaches np.power, which is undefined there for fractional n; x is a
    cosine, capped at 1."""
    x = np.asarray(x, dtype=np.float64)
    n = np.asarray(n, dtype=np.float64)
    positive = x > 0.0
    # Every x here is a cosine: rounding may put it just above 1, which x^n
    # would blow up with n. Capped as the GLSL caps it.
    with np.errstate(over="ignore", under="ignore"):
        powered = np.power(np.where(positive, np.minimum(x, 1.0), 1.0), n)
    return np.where(n == 0.0, 1.0, np.where(positive, powered, 0.0))


def diffuse(n: ArrayLike, l: ArrayLike) -> FloatArray:  # noqa: E741 (the doc's L)
    """Lambert's max(N·L, 0); one-sided."""
    return np.maximum(dot(n, l), 0.0)


def specular_phong(n: ArrayLike, l: ArrayLike, v: ArrayLike, shininess: ArrayLike) -> FloatArray:  # noqa: E741
    """The course notes' max(R·V, 0)^n, R = 2(N·L)N - L; 0 where N·L <= 0."""
    n = np.asarray(n, dtype=np.float64)
    l = np.asarray(l, dtype=np.float64)  # noqa: E741
    n_dot_l = dot(n, l)
    r = 2.0 * n_dot_l[..., None] * n - l
    lit = pow_guarded(np.maximum(dot(r, v), 0.0), shininess)
    return np.where(n_dot_l > 0.0, lit, 0.0)


def specular_blinn(n: ArrayLike, l: ArrayLike, v: ArrayLike, shininess: ArrayLike) -> FloatArray:  # noqa: E741
    """OpenGL's max(N·H, 0)^n, H = normalize(L + V); 0 where N·L <= 0."""
    l = np.asarray(l, dtype=np.float64)  # noqa: E741
    h = safe_normalize(l + np.asarray(v, dtype=np.float64))
    lit = pow_guarded(np.maximum(dot(n, h), 0.0), shininess)
    return np.where(dot(n, l) > 0.0, lit, 0.0)


def specular(model: SpecularModel, n: ArrayLike, l: ArrayLike, v: ArrayLike,  # noqa: E741
             shininess: ArrayLike) -> FloatArray:
    """The model the scene chose (GLSL's USE_BLINN)."""
    chosen = specular_blinn if model is SpecularModel.BLINN else specular_phong
    return chosen(n, l, v, shininess)


# attenuation's denominator is floored (both codes, one value in app/model/floors.py):
# with kc = 0 and d = 0 it is 0, and 1/0 = inf times a zero colour channel is
# NaN. The factor stays <= 1e24, so 8 lights of 1e12 (colour 1e6 x intensity
# 1e6) stay finite in float32.
ATTENUATION_MIN_DENOMINATOR = floors.ATTENUATION_MIN_DENOMINATOR


def attenuation(k: ArrayLike, d: ArrayLike) -> FloatArray:
    """1 / (kc + kl d + kq d²) of a point or spot light, k = (kc, kl, kq); the
    denominator floored at ATTENUATION_MIN_DENOMINATOR."""
    kc, kl, kq = np.asarray(k, dtype=np.float64)
    d = np.asarray(d, dtype=np.float64)
    factor: FloatArray = 1.0 / np.maximum(kc + d * (kl + d * kq), ATTENUATION_MIN_DENOMINATOR)
    return factor


def spot_warn(axis: ArrayLike, l: ArrayLike, cos_cutoff: float, p: float) -> FloatArray:  # noqa: E741
    """Warn's max(c, 0)^p inside the cone c >= cos(cutoff), 0 outside, where
    c = (-L)·normalize(axis) is the cosine from the axis to the ray light -> P.
    A cutoff of 0 is a cone of no width and lights nothing: float32 rounds c
    to 1 near the axis, which would light a spurious dot. The test is on the
    cosine the GPU receives, a float32, which is 1 for every cutoff below
    0.014 degrees: those light nothing in both codes."""
    c = -dot(l, safe_normalize(axis))
    inside = (c >= cos_cutoff) & (np.float32(cos_cutoff) < np.float32(1.0))
    return np.where(inside, pow_guarded(np.maximum(c, 0.0), p), 0.0)


def view_vector(scene: Scene, points: ArrayLike) -> FloatArray:
    """V at each point (..., 3): towards the eye for a local viewer, else the
    one direction for the whole frame."""
    p = np.asarray(points, dtype=np.float64)
    cam = scene.camera
    if scene.shading.local_viewer:
        return safe_normalize(np.asarray(cam.eye, dtype=np.float64) - p)
    return np.broadcast_to(view_direction(cam), p.shape).copy()


def light_terms(n: ArrayLike, l: ArrayLike, v: ArrayLike, ka_la: ArrayLike,  # noqa: E741
                kd_ld: ArrayLike, ks_ls: ArrayLike, shininess: float,
                model: SpecularModel) -> tuple[FloatArray, FloatArray, FloatArray]:
    """One light's (ambient, diffuse, specular) before att · spot, each (..., 3),
    with the colour products premultiplied. N is the normal this light sees:
    the `abs` flip that GLSL does here is app.reference.light_geometry's, done once."""
    shape = np.broadcast_shapes(np.shape(n), np.shape(l), np.shape(v))
    la = np.broadcast_to(np.asarray(ka_la, dtype=np.float64), shape)
    ld = np.asarray(kd_ld, dtype=np.float64) * diffuse(n, l)[..., None]
    ls = np.asarray(ks_ls, dtype=np.float64) * specular(model, n, l, v, shininess)[..., None]
    return la, ld, ls


def to_light(light_position: ArrayLike, p: ArrayLike,
             n: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(L, d): direction and distance to a positional light; on the light
    itself (d = 0) the direction is undefined and taken as straight above (N)."""
    to = np.asarray(light_position, dtype=np.float64) - np.asarray(p, dtype=np.float64)
    d = np.sqrt(np.sum(to * to, axis=-1))
    towards = np.where((d > 0.0)[..., None], to / np.where(d > 0.0, d, 1.0)[..., None], n)
    return towards, d


def finish(colour: FloatArray, clamp: bool) -> FloatArray:
    """Clamped to [0, 1] where the equation is evaluated, as OpenGL does."""
    return np.clip(colour, 0.0, 1.0) if clamp else colour


def dot(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """a · b over the last axis (GLSL's built-in dot)."""
    out: FloatArray = np.sum(np.asarray(a, dtype=np.float64) * np.asarray(b, dtype=np.float64),
                             axis=-1)
    return out
