"""The reference checked at sampled pixels in long double, by code that
shares nothing with the float64 path but the scene."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from app.geometry.meshes import build_mesh
from app.measure.report.references import (
    Reference,
)
from app.model.scene import (
    LightType,
    Material,
    Projection,
    Scene,
    SceneObject,
    Sides,
    SpecularModel,
    Transform,
)
from app.reference.compare import (
    erode,
)

LD = np.longdouble
_PI = LD("3.14159265358979323846264338327950288")


@dataclass(frozen=True)
class ReferenceCheck:
    mesh: str
    width: int
    height: int
    model: str
    exponent: float
    reference: str
    pixels: int
    max_abs: float  # |float64 reference - long double| over the sampled pixels


def check_reference(scene: Scene, ref: Reference, pixels: int, seed: int = 4) -> ReferenceCheck:
    """Re-evaluate the reference at sampled interior pixels in long double
    (x86's 80-bit format: 64-bit mantissa, eps 1.1e-19), from the camera's
    parameters through ray, intersection, normal and the whole sum, by code
    that shares nothing with the float64 path but the scene."""
    h, w = ref.covered.shape
    inner = np.flatnonzero(erode(ref.covered, 2))
    rng = np.random.default_rng(seed)
    count = min(pixels, len(inner))
    # Three quarters spread at random, a quarter at the brightest pixels:
    # the highlight is where a sharp exponent amplifies any rounding most.
    brightest = inner[np.argsort(ref.colour.reshape(-1, 3)[inner].sum(axis=-1))[::-1]]
    chosen = np.unique(np.concatenate([
        rng.choice(inner, size=count - count // 4, replace=False), brightest[: count // 4]
    ]))
    ys, xs = np.divmod(chosen, w)
    scene = ref.scene if ref.scene is not None else scene
    origins, dirs = _rays_ld(scene, w, h, xs, ys)
    obj = scene.objects[0]
    if ref.image is None:
        if obj.mesh != "sphere":
            raise ValueError(f"the long-double check knows the exact sphere, not {obj.mesh!r}")
        p, n = _sphere_hits_ld(obj.transform, origins, dirs)
    else:
        p, n = _triangle_hits_ld(obj, ref.image.triangle_id.reshape(-1)[chosen], origins, dirs)
    colour = _shade_ld(scene, obj.material, p, n)
    err = np.abs(ref.colour.reshape(-1, 3)[chosen].astype(LD) - colour)
    return ReferenceCheck(obj.mesh, w, h, scene.shading.specular.value,
                          obj.material.shininess, ref.label, len(chosen), float(err.max()))


def _ld(v: Iterable[float] | npt.ArrayLike) -> np.ndarray:
    return np.asarray(v, dtype=np.float64).astype(LD)


def _unit_ld(v: np.ndarray) -> np.ndarray:
    out: np.ndarray = v / np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return out


def _dot_ld(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out: np.ndarray = np.sum(a * b, axis=-1)
    return out


def _cross_ld(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def _rays_ld(scene: Scene, width: int, height: int, xs: np.ndarray,
             ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rays through pixel centres from the camera's own parameters (gluLookAt's
    basis, gluPerspective's tan(fov/2)), not by inverting matrices."""
    cam = scene.camera
    eye, target, up = _ld(cam.eye), _ld(cam.target), _ld(cam.up)
    f = _unit_ld(target - eye)
    s = _unit_ld(_cross_ld(f, up))
    u = _cross_ld(s, f)
    nx = ((xs.astype(LD) + LD(0.5)) / LD(width) * 2 - 1)[:, None]
    ny = (1 - (ys.astype(LD) + LD(0.5)) / LD(height) * 2)[:, None]
    aspect = LD(width) / LD(height)
    if cam.projection is Projection.ORTHOGRAPHIC:
        half = LD(cam.ortho_height) / 2
        origins = eye + nx * half * aspect * s + ny * half * u
        return origins, np.broadcast_to(f, origins.shape)
    t = np.tan(LD(cam.fov_y) * _PI / 360)
    dirs = _unit_ld(f + nx * t * aspect * s + ny * t * u)
    return np.broadcast_to(eye, dirs.shape), dirs


def _rotation_ld(t: Transform) -> np.ndarray:
    rx, ry, rz = (LD(a) * _PI / 180 for a in t.rotation)
    one, zero = LD(1), LD(0)
    mx = np.array([[one, zero, zero], [zero, np.cos(rx), -np.sin(rx)],
                   [zero, np.sin(rx), np.cos(rx)]], dtype=LD)
    my = np.array([[np.cos(ry), zero, np.sin(ry)], [zero, one, zero],
                   [-np.sin(ry), zero, np.cos(ry)]], dtype=LD)
    mz = np.array([[np.cos(rz), -np.sin(rz), zero], [np.sin(rz), np.cos(rz), zero],
                   [zero, zero, one]], dtype=LD)
    return mz @ my @ mx


def _sphere_hits_ld(t: Transform, o: np.ndarray,
                    d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nearer root of |S⁻¹Rᵀ(o + t d - c)| = 1; normal R S⁻¹ n_obj."""
    rot, scale, centre = _rotation_ld(t), _ld(t.scale), _ld(t.position)
    oo = ((o - centre) @ rot) / scale  # rows: Rᵀ x is x @ R
    dd = (d @ rot) / scale
    a, b, c = _dot_ld(dd, dd), _dot_ld(oo, dd), _dot_ld(oo, oo) - 1
    root = np.sqrt(b * b - a * c)
    q = -(b + np.copysign(root, b))
    near = np.minimum(q / a, c / q)
    n_obj = oo + near[:, None] * dd
    return o + near[:, None] * d, _unit_ld((n_obj / scale) @ rot.T)


def _triangle_hits_ld(obj: SceneObject, triangles: np.ndarray, o: np.ndarray,
                      d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The float64 reference's triangle under each pixel, intersected again
    (Moller-Trumbore) and interpolated in long double."""
    mesh = build_mesh(obj.mesh, obj.resolution)
    rot, scale, centre = _rotation_ld(obj.transform), _ld(obj.transform.scale), _ld(
        obj.transform.position)
    corners = mesh.triangles[triangles]  # (k, 3)
    pos = (_ld(mesh.positions[corners]) * scale) @ rot.T + centre  # (k, 3, 3)
    nrm = _unit_ld((_ld(mesh.normals[corners]) / scale) @ rot.T)
    e1, e2 = pos[:, 1] - pos[:, 0], pos[:, 2] - pos[:, 0]
    pv = _cross_ld(d, e2)
    inv = 1 / _dot_ld(e1, pv)
    tv = o - pos[:, 0]
    u = _dot_ld(tv, pv) * inv
    qv = _cross_ld(tv, e1)
    v = _dot_ld(d, qv) * inv
    bary = np.stack([1 - u - v, u, v], axis=-1)[..., None]
    return np.sum(bary * pos, axis=1), _unit_ld(np.sum(bary * nrm, axis=1))


def _shade_ld(scene: Scene, m: Material, p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """The equation of docs/lighting-model.md, clamped, for the features the
    sweep uses: directional and point lights, one-sided, either viewer."""
    if scene.shading.sides is not Sides.ONE:
        raise ValueError("the long-double check is one-sided only")
    terms = scene.shading.terms
    cam = scene.camera
    if scene.shading.local_viewer:
        v = _unit_ld(_ld(cam.eye) - p)
    else:
        v = np.broadcast_to(_unit_ld(_ld(cam.eye) - _ld(cam.target)), p.shape)
    ka, kd, ks = _ld(m.ka), _ld(m.kd), _ld(m.ks)
    total = np.zeros(p.shape, dtype=LD)
    if terms.emission:
        total = total + _ld(m.emission)
    if terms.ambient:
        total = total + ka * _ld(scene.ambient_intensity())
    for light in scene.active_lights():
        if light.type is LightType.AMBIENT:
            continue
        if light.type is LightType.DIRECTIONAL:
            to_light = np.broadcast_to(_unit_ld(-_ld(light.direction)), p.shape)
            weight = np.ones(len(p), dtype=LD)
        elif light.type is LightType.POINT:
            to = _ld(light.position) - p
            dist = np.sqrt(_dot_ld(to, to))
            to_light = to / dist[:, None]
            kc, kl, kq = _ld(light.attenuation)
            weight = 1 / (kc + kl * dist + kq * dist * dist)
        else:
            raise ValueError("the long-double check has no spot lights")
        n_dot_l = _dot_ld(n, to_light)
        if scene.shading.specular is SpecularModel.BLINN:
            x = _dot_ld(n, _unit_ld(to_light + v))
        else:
            x = _dot_ld(2 * n_dot_l[:, None] * n - to_light, v)
        positive = x > 0
        powered = np.where(positive, np.power(np.where(positive, x, 1), LD(m.shininess)), 0)
        highlight = np.where(n_dot_l > 0, LD(1) if m.shininess == 0 else powered, 0)
        w = weight[:, None]
        if terms.ambient:
            total = total + w * ka * _ld(light.ambient_rgb())
        if terms.diffuse:
            total = total + w * kd * _ld(light.diffuse_rgb()) * np.maximum(n_dot_l, 0)[:, None]
        if terms.specular:
            total = total + w * ks * _ld(light.specular_rgb()) * highlight[:, None]
    return np.clip(total, 0, 1)
