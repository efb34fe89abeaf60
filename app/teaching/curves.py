"""The curves and tables the teaching plots draw: pure functions, no GUI.

Each curve is the factor app.reference.render multiplies by, as a function of the one
angle or distance the plot puts on its x axis, so a plot marked at the probed
pixel's value (app.teaching.probe) lands on its curve:

- `specular_lobe`: Phong's max(cos alpha, 0)^n against alpha, the angle between R
  and V; Blinn's max(cos theta, 0)^n against theta, the angle between N and H, or
  against alpha (theta = alpha/2 when V lies in the plane of N and L);
- `blinn_exponent_matching_phong` and its inverse: the Blinn exponent whose
  lobe has the Phong lobe's half width at half maximum, and the classic 4n;
- `lambert`, `attenuation_curve`, `warn_falloff`;
- `ATTENUATION_RANGES`: the Ogre / LearnOpenGL table of (kc, kl, kq) by range;
- `energy_budget`: how a material divides the light it receives, per channel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from app.arrays import RGB, Flags, FloatArray
from app.model.scene import Material, SpecularModel
from app.reference import render as reference

LobeAxis = Literal["own", "mirror", "half"]
MatchMethod = Literal["hwhm", "classic"]

# The classic rule of thumb (e.g. Real-Time Rendering; Fabian Giesen's notes):
# near the peak cos^n(alpha) ≈ exp(-n alpha²/2) and cos^m(alpha/2) ≈ exp(-m alpha²/8), so m ≈ 4n.
CLASSIC_RATIO = 4.0


# ---------------------------------------------------------------- specular lobes


def specular_lobe(
    n: float,
    angles_deg: npt.ArrayLike,
    model: SpecularModel | str,
    *,
    axis: LobeAxis = "own",
) -> FloatArray:
    """The specular factor max(cos x, 0)^n of `model` at the angles given.

    axis="own": Phong against alpha (R to V), Blinn against theta (N to H), each its
    own formula's angle. axis="mirror": both against alpha, the angle from the
    mirror direction, Blinn through theta = alpha/2. axis="half": both against theta,
    Phong through alpha = 2theta. The alpha = 2theta relation is exact when V lies in the
    plane of N and L (the plot's slice); out of that plane Blinn's lobe is
    wider. N·L > 0 is assumed: the real term is 0 behind the surface."""
    model = SpecularModel(model)
    angles = np.radians(np.asarray(angles_deg, dtype=np.float64))
    if axis == "own":
        axis = "mirror" if model is SpecularModel.PHONG else "half"
    if model is SpecularModel.PHONG:
        alpha = angles if axis == "mirror" else 2.0 * angles
        return reference.pow_guarded(np.maximum(np.cos(alpha), 0.0), n)
    theta = angles if axis == "half" else angles / 2.0
    return reference.pow_guarded(np.maximum(np.cos(theta), 0.0), n)


def lobe_half_width_deg(n: float, model: SpecularModel | str) -> float:
    """The angle from the mirror direction alpha at which the lobe is half its
    peak (in the plane of incidence); 90 for n = 0, where the Phong lobe is
    flat up to 90 degrees, and 180 for Blinn's flat lobe."""
    model = SpecularModel(model)
    if n <= 0.0:
        return 90.0 if model is SpecularModel.PHONG else 180.0
    x = math.degrees(math.acos(2.0 ** (-1.0 / n)))  # cos^n x = 1/2
    return x if model is SpecularModel.PHONG else 2.0 * x


def blinn_exponent_matching_phong(n: float, method: MatchMethod = "hwhm") -> float:
    """The Blinn exponent m whose lobe best stands in for Phong's exponent n.

    method="hwhm" (the default, the better fit): the lobes cos^n(alpha) and
    cos^m(alpha/2), both against the angle alpha from the mirror direction in the
    plane of incidence, have the same half width at half maximum alpha_h:
    cos alpha_h = 2^(-1/n) and m = ln(1/2) / ln cos(alpha_h / 2), in closed
    form. The curves then meet at the peak and at half height; over [0, 90]
    degrees they differ by at most 0.19 at n = 1, 0.021 at n = 5 and 0.0019
    at n = 50, where m = 4n gives 0.25, 0.030 and 0.0027
    (tests/test_teaching.py holds it). For large n, m -> 4n + ln 2: the
    classic ratio's next term. A least-squares fit over the lobe would need
    an iterative solve for little gain; the half width is what the eye reads
    as the highlight's size, so it is the property matched.
    method="classic": m = 4n, the small-angle approximation."""
    if n < 0.0:
        raise ValueError(f"a specular exponent is >= 0, got {n}")
    if method == "classic":
        return CLASSIC_RATIO * n
    if method != "hwhm":
        raise ValueError(f"method must be 'hwhm' or 'classic', got {method!r}")
    if n == 0.0:
        return 0.0  # both lobes are flat: x^0 = 1
    half_width = math.acos(2.0 ** (-1.0 / n))
    return math.log(0.5) / math.log(math.cos(half_width / 2.0))


def phong_exponent_matching_blinn(m: float, method: MatchMethod = "hwhm") -> float:
    """The inverse of `blinn_exponent_matching_phong`.

    With "hwhm", a Blinn lobe with m <= 2 is half its peak at alpha >= 90
    degrees, wider than any Phong lobe (Phong's half width tends to 90 as
    n -> 0): the nearest Phong exponent there is 0, which this returns."""
    if m < 0.0:
        raise ValueError(f"a specular exponent is >= 0, got {m}")
    if method == "classic":
        return m / CLASSIC_RATIO
    if method != "hwhm":
        raise ValueError(f"method must be 'hwhm' or 'classic', got {method!r}")
    if m <= 2.0:
        return 0.0
    half_width = 2.0 * math.acos(2.0 ** (-1.0 / m))  # alpha_h of the Blinn lobe
    return math.log(0.5) / math.log(math.cos(half_width))


# ---------------------------------------------------------------- the other curves


def lambert(angles_deg: npt.ArrayLike) -> FloatArray:
    """Lambert's cosine law max(cos theta, 0), theta the angle between N and L."""
    return np.maximum(np.cos(np.radians(np.asarray(angles_deg, dtype=np.float64))), 0.0)


def attenuation_curve(k: npt.ArrayLike, distances: npt.ArrayLike) -> FloatArray:
    """1 / (kc + kl d + kq d²) at each distance, k = (kc, kl, kq): the reference's own."""
    return reference.attenuation(k, distances)


def warn_falloff(p: float, cutoff_deg: float, angles_deg: npt.ArrayLike) -> FloatArray:
    """Warn's spot factor against gamma, the angle between the spot's axis and the
    ray from the light to the point: max(cos gamma, 0)^p inside the cone
    (cos gamma >= cos cutoff, as reference.spot_warn compares), 0 outside."""
    c = np.cos(np.radians(np.asarray(angles_deg, dtype=np.float64)))
    inside = c >= math.cos(math.radians(cutoff_deg))
    return np.where(inside, reference.pow_guarded(np.maximum(c, 0.0), p), 0.0)


# ---------------------------------------------------------------- attenuation by range


@dataclass(frozen=True)
class AttenuationRange:
    """One row: a light meant to reach about `range` units, and its (kc, kl, kq).
    At its range each row's attenuation is about 1/80 to 1/95."""

    range: float
    kc: float
    kl: float
    kq: float

    @property
    def k(self) -> tuple[float, float, float]:
        return (self.kc, self.kl, self.kq)


ATTENUATION_RANGES_SOURCE = (
    "Ogre3D wiki, '-Point Light Attenuation' "
    "(https://wiki.ogre3d.org/tiki-index.php?page=-Point+Light+Attenuation, CC BY-SA), "
    "as reprinted in LearnOpenGL, 'Light casters' "
    "(https://learnopengl.com/Lighting/Light-casters)"
)

ATTENUATION_RANGES: tuple[AttenuationRange, ...] = (
    AttenuationRange(7.0, 1.0, 0.7, 1.8),
    AttenuationRange(13.0, 1.0, 0.35, 0.44),
    AttenuationRange(20.0, 1.0, 0.22, 0.20),
    AttenuationRange(32.0, 1.0, 0.14, 0.07),
    AttenuationRange(50.0, 1.0, 0.09, 0.032),
    AttenuationRange(65.0, 1.0, 0.07, 0.017),
    AttenuationRange(100.0, 1.0, 0.045, 0.0075),
    AttenuationRange(160.0, 1.0, 0.027, 0.0028),
    AttenuationRange(200.0, 1.0, 0.022, 0.0019),
    AttenuationRange(325.0, 1.0, 0.014, 0.0007),
    AttenuationRange(600.0, 1.0, 0.007, 0.0002),
    AttenuationRange(3250.0, 1.0, 0.0014, 0.000007),
)


def attenuation_for_range(distance: float) -> AttenuationRange:
    """The table's first row that reaches at least `distance` (its last row
    beyond 3250): the preset a "light range" control would pick."""
    for row in ATTENUATION_RANGES:
        if row.range >= distance:
            return row
    return ATTENUATION_RANGES[-1]


# ---------------------------------------------------------------- energy budget

TRANSMISSION_NOTE = (
    "Transmission is the material's own (Material.transmission): the share of the "
    "light from behind that passes through, drawn as (1 - t) I + t behind."
)


@dataclass(frozen=True)
class EnergyBudget:
    """How a material divides the light falling on it, per RGB channel, as
    the course notes list a surface's properties: diffuse reflection (kd),
    specular reflection (ks), transmission, and absorption (the rest).

    This is the coefficients' bookkeeping, not radiometry: the Phong lobe is
    not normalised (ks · cos^n reflects less than ks of the light in total),
    ka is a stand-in for kd under indirect light rather than a share of its
    own, and emission is light the surface adds, so neither is in the budget."""

    diffuse: RGB  # kd
    specular: RGB  # ks
    transmission: RGB  # t: the share of the light from behind that passes through
    absorption: RGB  # 1 - (kd + ks + t), 0 where the parts exceed the whole
    total: RGB  # kd + ks + t
    over: Flags  # per channel: kd + ks + t > 1, more light out than in
    excess: RGB  # max(kd + ks + t - 1, 0)
    note: str = TRANSMISSION_NOTE

    @property
    def any_over(self) -> bool:
        return any(self.over)


def energy_budget(material: Material, transmission: npt.ArrayLike | None = None) -> EnergyBudget:
    """The material's budget: kd, ks, its transmission (or `transmission`, per
    channel or one number, to preview another) and absorption, the rest."""
    kd = np.asarray(material.kd, dtype=np.float64)
    ks = np.asarray(material.ks, dtype=np.float64)
    given = material.transmission if transmission is None else transmission
    t = np.broadcast_to(np.asarray(given, dtype=np.float64), (3,))
    total = kd + ks + t
    return EnergyBudget(
        diffuse=_rgb(kd),
        specular=_rgb(ks),
        transmission=_rgb(t),
        absorption=_rgb(np.maximum(1.0 - total, 0.0)),
        total=_rgb(total),
        over=(bool(total[0] > 1.0), bool(total[1] > 1.0), bool(total[2] > 1.0)),
        excess=_rgb(np.maximum(total - 1.0, 0.0)),
    )


def _rgb(v: npt.ArrayLike) -> RGB:
    a = np.asarray(v, dtype=np.float64).reshape(3)
    return (float(a[0]), float(a[1]), float(a[2]))
