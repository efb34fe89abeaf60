"""The valid range of every number in a scene, as the preset loader (to
reject bad input with a clear error) and the GUI (to size its sliders) read
it, so the two can never disagree: each field's range is declared with the
field, in app.model.fields; the mesh kinds' resolutions and GLU's counts are
here.
"""

from __future__ import annotations

import operator

from app.model.fields import FIELDS, LIGHT_COLOUR, MIN_NEAR, REFLECTANCE, UNBOUNDED
from app.model.ranges import Range

__all__ = ["LIGHT_COLOUR", "MIN_NEAR", "REFLECTANCE", "UNBOUNDED", "Range"]  # re-exported

# (dataclass name, field name) -> range, from each field's declaration
# (app.model.fields). Vec3 fields apply it per component.
RANGES: dict[tuple[str, str], Range] = {
    key: d.range for key, d in FIELDS.items() if d.range is not None}

# The smallest scale of an object along any axis. The normal matrix M⁻ᵀ
# divides by it and reaches the shader in float32, where the squared length
# of a transformed normal must stay finite (1/scale < 1.8e19), and a mesh
# thinner than about 1e-5 z-fights with itself at ordinary distances anyway.
MIN_SCALE = 1e-6

# Vec3 fields that are colours: a single number in a preset means grey.
COLOUR_FIELDS = frozenset(name for (_, name), d in FIELDS.items() if d.colour)

# Vec3 fields that are directions: the zero vector is meaningless.
DIRECTION_FIELDS = frozenset(key for key, d in FIELDS.items() if d.direction)


def range_of(owner: str, name: str) -> Range:
    return RANGES.get((owner, name), UNBOUNDED)


def control_range(owner: str, name: str) -> tuple[float, float]:
    """The closed interval a GUI control may produce: the field's range, with an
    open low end raised to the smallest value that is valid and meaningful."""
    r = range_of(owner, name)
    low = r.low
    if r.low_open:
        low = MIN_SCALE if (owner, name) == ("Transform", "scale") else r.low + 1e-6
    return low, r.high


def clamp(owner: str, name: str, x: float) -> float:
    low, high = control_range(owner, name)
    return min(max(x, low), high)


# ---------------------------------------------------------------- mesh kinds and resolutions

MESH_KINDS: tuple[str, ...] = ("sphere", "cube", "torus", "plane", "teapot")
DEFAULT_RESOLUTION: dict[str, int] = {
    "sphere": 64,
    "cube": 1,
    "torus": 48,
    "plane": 16,
    "teapot": 10,
}
# A sphere or torus needs 3 segments around to enclose any volume at all.
MIN_RESOLUTION: dict[str, int] = {"sphere": 3, "cube": 1, "torus": 3, "plane": 1, "teapot": 1}
# The largest resolution of any kind (slider ends), and of each kind: past
# about a million triangles a mesh only costs memory (the teapot at 1024 would
# be 32 * 1025^2, some 34 million, vertices).
MAX_RESOLUTION = 1024
MAX_RESOLUTION_OF: dict[str, int] = {
    "sphere": 1024, "cube": 256, "torus": 1024, "plane": 1024, "teapot": 128,
}


def check_resolution(kind: str, resolution: int) -> int:
    if isinstance(resolution, bool):
        raise TypeError(f"{kind} resolution must be an integer, got {resolution!r}")
    value = operator.index(resolution)  # any integer type; floats raise TypeError
    low = MIN_RESOLUTION[kind]
    high = MAX_RESOLUTION_OF[kind]
    if not low <= value <= high:
        raise ValueError(f"{kind} resolution must be in [{low}, {high}], got {resolution}")
    return value


# ---------------------------------------------------------------- GLU sphere counts

# quad.c's CACHE_SIZE (app.geometry.glu_sphere): the caches hold CACHE_SIZE - 1 slices or
# stacks and the seam.
GLU_CACHE_SIZE = 240
GLU_MAX_COUNT = GLU_CACHE_SIZE - 1
GLU_MIN_SLICES = 2
# GLU accepts one stack, but then both fans collapse onto the axis and draw
# nothing; the lab asks for at least two so that a GLU sphere is a solid.
GLU_MIN_STACKS = 2


def check_glu_counts(slices: int, stacks: int) -> tuple[str, str] | None:
    """(field, why) when (slices, stacks) is not a GLU sphere the lab draws, else None.

    (0, 0) means "not a GLU sphere" and is fine."""
    if slices == 0 and stacks == 0:
        return None
    if slices == 0 or stacks == 0:
        field = "slices" if slices == 0 else "stacks"
        return field, "expected slices and stacks together (gluSphere's two counts), or neither"
    if not GLU_MIN_SLICES <= slices <= GLU_MAX_COUNT:
        return "slices", (f"expected {GLU_MIN_SLICES} ... {GLU_MAX_COUNT} (gluSphere draws at most "
                          f"{GLU_MAX_COUNT}), got {slices}")
    if not GLU_MIN_STACKS <= stacks <= GLU_MAX_COUNT:
        return "stacks", (f"expected {GLU_MIN_STACKS} ... {GLU_MAX_COUNT} (gluSphere draws at most "
                          f"{GLU_MAX_COUNT}; one stack draws nothing), got {stacks}")
    return None
