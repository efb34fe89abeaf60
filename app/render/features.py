"""The constants the GLSL takes from Python, so that each has one home.

shaders/lighting.glsl declares each of these as `#define NAME FROM_PYTHON`;
app.render.source.assemble writes the value below in its place (and fails,
naming it, where a file declares one that is not here). They are:

- the enum codes (SHADING_FLAT, SPECULAR_BLINN, SIDES_ABS, OUTPUT_N_DOT_L...),
  generated from app.model.variants' tables and Output;
- MAX_LIGHTS, app.model.scene's (the baseline's array sizes);
- the numerical floors shared with the float64 reference (app.model.floors).

The per-scene options (SPECULAR, NUM_POINT, ...) are Variant.defines().
"""

from __future__ import annotations

import functools

from app.model import floors, scene
from app.model.variants import enum_codes

# The value a shader file gives a constant that only Python may set.
PLACEHOLDER = "FROM_PYTHON"


@functools.cache
def constants() -> dict[str, int | float]:
    return {
        **enum_codes(),
        "MAX_LIGHTS": scene.MAX_LIGHTS,
        "ATTENUATION_MIN_DENOMINATOR": floors.ATTENUATION_MIN_DENOMINATOR,
    }


def glsl_literal(value: int | float) -> str:
    """An int as itself; a float in a form GLSL reads back to the same value
    (repr is the shortest round-trip form, and has a '.' or an exponent)."""
    if isinstance(value, int):  # bool too
        return str(int(value))
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        raise ValueError(f"{value!r} has no GLSL literal")
    return text
