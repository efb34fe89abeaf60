"""The stability catalogue: stiff and extreme scenes the lab must draw right.

Each Case is a small scene and the largest error its float32 GPU frame may
show against the float64 reference, with the reason for that number
(docs/lighting-model.md, "Tolerances"). A Sweep is a run of cases along one
parameter, with the behaviour the picture must show along it (the highlight
shrinks as n grows; the brightness never jumps at the terminator; a far point
light becomes the directional light). `lightlab check` (app.measure.check) and
tests/test_stability.py both run this catalogue.

Tolerances are derived, not fitted: u = 2^-24 is float32's unit roundoff, and
every figure below is a budget of u's (or of pow's exponent times them), argued
in the doc. Nothing here knows GL.
"""

from __future__ import annotations

from app.measure.catalogue_base import (
    BASE_TOLERANCE,
    CONVERGENCE_ERROR_U,
    CONVERGENCE_FACTOR,
    DEFAULT_SIZE,
    DISCONTINUITY_PIXELS,
    FACTOR_ERROR_U,
    POW_PER_EXPONENT,
    SPECKLE_LEVEL,
    U32,
    Case,
    Catalogue,
    FrameLike,
    Sweep,
    pow_error,
    scene_tolerance,
)
from app.measure.catalogue_cases import (
    broken_normals,
    single_cases,
    with_degenerate_triangles,
)
from app.measure.catalogue_sweeps import (
    DISTANCES,
    HEIGHTS,
    SHININESS,
    TERMINATOR,
    bulb_sweep,
    continuous_rising,
    convergence_sweep,
    converges,
    shininess_sweep,
    shrinks,
    shrinks_to_nothing,
    terminator_sweep,
)


def catalogue() -> Catalogue:
    return Catalogue(
        cases=single_cases(),
        sweeps=(shininess_sweep(), terminator_sweep(), convergence_sweep(), bulb_sweep()),
    )


__all__ = [
    "BASE_TOLERANCE",
    "CONVERGENCE_ERROR_U",
    "CONVERGENCE_FACTOR",
    "DEFAULT_SIZE",
    "DISCONTINUITY_PIXELS",
    "DISTANCES",
    "FACTOR_ERROR_U",
    "HEIGHTS",
    "POW_PER_EXPONENT",
    "SHININESS",
    "SPECKLE_LEVEL",
    "TERMINATOR",
    "U32",
    "Case",
    "Catalogue",
    "FrameLike",
    "Sweep",
    "broken_normals",
    "bulb_sweep",
    "catalogue",
    "continuous_rising",
    "convergence_sweep",
    "converges",
    "pow_error",
    "scene_tolerance",
    "shininess_sweep",
    "shrinks",
    "shrinks_to_nothing",
    "single_cases",
    "terminator_sweep",
    "with_degenerate_triangles",
]
