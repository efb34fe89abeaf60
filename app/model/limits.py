"""The valid range of every number in a scene.

One table, read by the preset loader (to reject bad input with a clear error)
and by the GUI (to size its sliders), so the two can never disagree.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    low: float
    high: float
    low_open: bool = False  # the low end itself is not allowed (e.g. a scale of 0)

    def contains(self, x: float) -> bool:
        above = x > self.low if self.low_open else x >= self.low
        return above and x <= self.high

    def describe(self) -> str:
        left = "(" if self.low_open else "["
        return f"a number in {left}{self.low:g}, {self.high:g}]"


UNBOUNDED = Range(-1e9, 1e9)
# The 24-bit depth buffer resolves dz = z^2 / (near * 2^24): 1e-2 at z = 4 for
# near = 1e-4, where lightlab check's catalogue shows a clean frame; a nearer
# plane makes ordinary scenes z-fight (docs/lighting-model.md), and 0 leaves
# the perspective projection singular.
MIN_NEAR = 1e-4
REFLECTANCE = Range(0.0, 1.0)
LIGHT_COLOUR = Range(0.0, 1e6)

# (dataclass name, field name) -> range. Vec3 fields apply it per component.
RANGES: dict[tuple[str, str], Range] = {
    ("Light", "color"): LIGHT_COLOUR,
    ("Light", "intensity"): Range(0.0, 1e6),
    ("Light", "ambient"): LIGHT_COLOUR,
    ("Light", "diffuse"): LIGHT_COLOUR,
    ("Light", "specular"): LIGHT_COLOUR,
    ("Light", "attenuation"): Range(0.0, 1e6),
    ("Light", "spot_exponent"): Range(0.0, 1e4),
    ("Light", "spot_cutoff"): Range(0.0, 90.0),
    ("Material", "ka"): REFLECTANCE,
    ("Material", "kd"): REFLECTANCE,
    ("Material", "ks"): REFLECTANCE,
    ("Material", "shininess"): Range(0.0, 1e5),
    ("Material", "emission"): Range(0.0, 1e3),
    ("Material", "transmission"): REFLECTANCE,
    ("Transform", "scale"): Range(0.0, 1e6, low_open=True),
    ("Transform", "rotation"): Range(-3600.0, 3600.0),
    ("SceneObject", "resolution"): Range(0, 1024),
    ("SceneObject", "slices"): Range(0, 239),  # gluSphere's CACHE_SIZE - 1
    ("SceneObject", "stacks"): Range(0, 239),
    ("SceneObject", "crease_angle"): Range(0.0, 180.0),
    ("Camera", "fov_y"): Range(1.0, 179.0),
    ("Camera", "ortho_height"): Range(0.0, 1e6, low_open=True),
    ("Camera", "near"): Range(MIN_NEAR, 1e6),
    ("Camera", "far"): Range(0.0, 1e9, low_open=True),
    ("Shading", "global_ambient"): LIGHT_COLOUR,
    ("Scene", "background"): REFLECTANCE,
}

# The smallest scale of an object along any axis. The normal matrix M⁻ᵀ
# divides by it and reaches the shader in float32, where the squared length
# of a transformed normal must stay finite (1/scale < 1.8e19), and a mesh
# thinner than about 1e-5 z-fights with itself at ordinary distances anyway.
MIN_SCALE = 1e-6

# Vec3 fields that are colours: a single number in a preset means grey.
COLOUR_FIELDS = frozenset(
    {"color", "ambient", "diffuse", "specular", "ka", "kd", "ks", "emission",
     "transmission", "global_ambient", "background"}
)

# Vec3 fields that are directions: the zero vector is meaningless.
DIRECTION_FIELDS = frozenset({("Light", "direction"), ("Camera", "up")})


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
