"""The stability catalogue: stiff and extreme scenes the lab must draw right.

`catalogue()` gathers the single cases (catalogue_cases) and the sweeps
(catalogue_sweeps); what a Case and a Sweep are, and how their tolerances are
derived from float32's unit roundoff, is in catalogue_base. `lightlab check`
(app.measure.check) and tests/test_stability.py both run this catalogue.
"""

from __future__ import annotations

from app.measure.catalogue_base import (
    BASE_TOLERANCE,
    CONVERGENCE_ERROR_U,
    CONVERGENCE_FACTOR,
    COSINE_ERROR_U,
    DEFAULT_SIZE,
    DISCONTINUITY_PIXELS,
    FACTOR_ERROR_U,
    LOG2_ABS_ERROR,
    SPECKLE_LEVEL,
    U32,
    Case,
    Catalogue,
    FrameLike,
    Highlight,
    Sweep,
    highlight_bound,
    pow_error,
    pow_relative_error,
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
    "COSINE_ERROR_U",
    "DEFAULT_SIZE",
    "DISCONTINUITY_PIXELS",
    "DISTANCES",
    "FACTOR_ERROR_U",
    "HEIGHTS",
    "LOG2_ABS_ERROR",
    "SHININESS",
    "SPECKLE_LEVEL",
    "TERMINATOR",
    "U32",
    "Case",
    "Catalogue",
    "FrameLike",
    "Highlight",
    "Sweep",
    "broken_normals",
    "bulb_sweep",
    "catalogue",
    "continuous_rising",
    "convergence_sweep",
    "converges",
    "highlight_bound",
    "pow_error",
    "pow_relative_error",
    "scene_tolerance",
    "shininess_sweep",
    "shrinks",
    "shrinks_to_nothing",
    "single_cases",
    "terminator_sweep",
    "with_degenerate_triangles",
]
