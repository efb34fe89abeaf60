"""One light at points P: L, the normal it sees, R, H, the dot products,
distance, attenuation and spot factor. The ONE place the per-light guards of
docs/lighting-model.md live (d = 0 takes L as the side normal; `two` flips the
normal on back faces, `abs` per light): the reference's sum (app.reference.shading), the
pixel probe and the term views all read these arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from app.arrays import FloatArray
from app.model.scene import Light, LightType, Sides
from app.reference.terms import attenuation, dot, safe_normalize, spot_warn, to_light


@dataclass(frozen=True, eq=False)
class LightGeometry:
    """The vectors and factors of one light at points (..., 3). L, N, the
    distance and the two factors are what the sum needs; R, H, the dot
    products and the spot cosine are computed when read (the probe and the
    term views read them, a render does not)."""

    L: FloatArray  # (..., 3) unit, towards the light
    N: FloatArray  # (..., 3) the normal this light sees, after the side rule
    V: FloatArray  # (..., 3) the view vectors it was built with
    distance: FloatArray  # (...) |P_light - P|; nan for a directional light
    attenuation: FloatArray  # 1 / (kc + kl d + kq d²); 1 for a directional light
    spot: FloatArray  # Warn's factor; 1 for point and directional lights
    axis: FloatArray | None  # the spot's unit axis; None for other lights

    @property
    def weight(self) -> FloatArray:
        """att · spot: the factor on all three of this light's terms."""
        return self.attenuation * self.spot

    @property
    def n_dot_l(self) -> FloatArray:
        return dot(self.N, self.L)

    @property
    def R(self) -> FloatArray:  # noqa: N802 (the doc's symbol)
        """L mirrored about N."""
        return 2.0 * self.n_dot_l[..., None] * self.N - self.L

    @property
    def H(self) -> FloatArray:  # noqa: N802
        """normalize(L + V), the zero vector where L = -V."""
        return safe_normalize(self.L + self.V)

    @property
    def r_dot_v(self) -> FloatArray:
        return dot(self.R, self.V)

    @property
    def n_dot_h(self) -> FloatArray:
        return dot(self.N, self.H)

    @property
    def spot_cos(self) -> FloatArray:
        """cos(gamma) from the spot's axis; nan for other lights."""
        if self.axis is None:
            return np.full(self.L.shape[:-1], np.nan)
        return -dot(self.L, self.axis)


def side_normal(sides: Sides, n: FloatArray, front: npt.NDArray[np.bool_]) -> FloatArray:
    """`two` flips the normal for every light on a back face."""
    return np.where(front[..., None], n, -n) if sides is Sides.TWO else n


def light_geometry(
    light: Light,
    sides: Sides,
    P: npt.ArrayLike,  # noqa: N803 (the doc's symbols)
    N: npt.ArrayLike,  # noqa: N803
    V: npt.ArrayLike,  # noqa: N803
    front_facing: npt.ArrayLike,
) -> LightGeometry:
    """A directional, point or spot `light` at points P with the mesh's unit
    normals N (before any side flip), view vectors V and facing."""
    p = np.asarray(P, dtype=np.float64)
    v = np.asarray(V, dtype=np.float64)
    front = np.asarray(front_facing, dtype=bool)
    n_side = side_normal(sides, np.asarray(N, dtype=np.float64), front)
    shape = np.broadcast_shapes(p.shape, n_side.shape, v.shape, (*front.shape, 3))
    lead = shape[:-1]
    axis = None
    if light.type is LightType.DIRECTIONAL:
        towards = np.broadcast_to(safe_normalize(-np.asarray(light.direction, dtype=np.float64)),
                                  shape)
        distance = np.full(lead, np.nan)
        weight_att, weight_spot = np.ones(lead), np.ones(lead)
    elif light.type in (LightType.POINT, LightType.SPOT):
        towards, d = to_light(light.position, p, n_side)
        towards = np.broadcast_to(towards, shape)
        distance = np.broadcast_to(d, lead)
        weight_att = np.broadcast_to(attenuation(light.attenuation, distance), lead)
        weight_spot = np.ones(lead)
        if light.type is LightType.SPOT:
            cos_cutoff = math.cos(math.radians(light.spot_cutoff))
            weight_spot = spot_warn(light.direction, towards, cos_cutoff, light.spot_exponent)
            axis = safe_normalize(light.direction)
    else:
        raise ValueError("an ambient light has no direction: it is part of Ia")
    n_i = np.broadcast_to(n_side, shape)
    if sides is Sides.ABS:
        # `abs`: the light sees the face turned towards it, decided with its own L.
        n_i = np.where((dot(n_i, towards) < 0.0)[..., None], -n_i, n_i)
    return LightGeometry(
        L=towards, N=n_i, V=np.broadcast_to(v, shape), distance=distance,
        attenuation=weight_att, spot=weight_spot, axis=axis,
    )
