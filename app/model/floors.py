"""Numerical floors that the float64 reference (app/reference/render.py) and the GLSL
(shaders/lighting.glsl, where app/render/features.py injects them as
#defines) must share: one value, so the two codes cannot drift apart."""

from __future__ import annotations

# 1 / (kc + kl d + kq d^2) with every coefficient 0 at d = 0 is 1/0 = inf, and
# inf times a zero colour channel is NaN: the denominator is floored here.
ATTENUATION_MIN_DENOMINATOR = 1e-24
