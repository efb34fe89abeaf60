"""The report's rows, typed: a point, its timing and its errors. Only the CSV
(app.measure.report.output) turns them into strings."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from app.measure.report.longdouble import (
    ReferenceCheck,
)
from app.measure.report.references import (
    Reference,
)
from app.measure.report.sweep import (
    Point,
    SweepConfig,
    point_scene,
)
from app.measure.report.timing import (
    Timing,
)
from app.reference.compare import (
    RegionError,
    as_unit_float,
    covered,
    region_error,
    regions,
)
from app.render.renderer import Renderer
from app.render.targets import PixelType

# The error the plot shows, and that the reference check is held against:
# the largest interior pixel error on the float32 target, shading and mesh
# error without the 8-bit rounding on top.
PLOTTED_METRIC = "f32_interior_max_abs"
# The reference must be this many times more accurate than anything plotted.
REFERENCE_MARGIN = 10.0


TARGETS: tuple[PixelType, ...] = ("f32", "u8")
REGIONS = ("interior", "silhouette")
STATS = ("max_abs", "rmse", "share_over_1_255")


@dataclass(frozen=True)
class Row:
    point: Point
    triangles: int
    reference: str
    timing: Timing
    timed_at_exponent: float
    errors: dict[str, RegionError] = field(default_factory=dict)  # "f32_interior" -> ...

    @property
    def plotted_error(self) -> float:
        """PLOTTED_METRIC: the largest interior error on the float32 target."""
        return self.errors["f32_interior"].max_abs

    def record(self) -> dict[str, str | int | float]:
        p, t = self.point, self.timing
        out: dict[str, str | int | float] = {
            "mesh": p.mesh, "resolution": p.resolution, "triangles": self.triangles,
            "frequency": p.frequency.value, "model": p.model.value, "exponent": p.exponent,
            "width": p.width, "height": p.height, "msaa": p.msaa, "shader": p.shader,
            "reference": self.reference, "runs": t.runs,
            "timed_at_exponent": self.timed_at_exponent,
            "gpu_ms_min": t.gpu_min, "gpu_ms_median": t.gpu_median,
            "wall_ms_min": t.wall_min, "wall_ms_median": t.wall_median,
        }
        for target in TARGETS:
            for region in REGIONS:
                e = self.errors[f"{target}_{region}"]
                for stat in STATS:
                    out[f"{target}_{region}_{stat}"] = getattr(e, stat)
        out["interior_pixels"] = self.errors["f32_interior"].pixels
        out["silhouette_pixels"] = self.errors["f32_silhouette"].pixels
        return out


COLUMNS: tuple[str, ...] = (
    "mesh", "resolution", "triangles", "frequency", "model", "exponent", "width", "height",
    "msaa", "shader", "reference", "runs", "timed_at_exponent", "gpu_ms_min", "gpu_ms_median",
    "wall_ms_min", "wall_ms_median",
    *(f"{t}_{r}_{s}" for t in TARGETS for r in REGIONS for s in STATS),
    "interior_pixels", "silhouette_pixels",
)


def measure_errors(renderer: Renderer, p: Point,
                   ref: Reference) -> tuple[str, dict[str, RegionError]]:
    """Render the point on the float32 and the 8-bit target and hold both
    against `ref`: (what the silhouettes were held against, the errors)."""
    scene = point_scene(p)
    errors: dict[str, RegionError] = {}
    msaa_ref = p.msaa > 1 and ref.msaa_colour is not None
    for target in TARGETS:
        frame = renderer.render_image(scene, p.width, p.height, dtype=target, samples=p.msaa)
        interior, silhouette = regions(ref.covered, covered(frame, scene.background),
                                       contours=ref.contours)
        gpu = as_unit_float(frame)
        errors[f"{target}_interior"] = region_error(np.abs(gpu - ref.colour), interior)
        along = ref.msaa_colour if msaa_ref and ref.msaa_colour is not None else ref.colour
        errors[f"{target}_silhouette"] = region_error(np.abs(gpu - along), silhouette)
    return ref.label + ("; silhouette: 2x2 sub-samples" if msaa_ref else ""), errors


@dataclass
class Report:
    config: SweepConfig
    rows: list[Row]
    checks: list[ReferenceCheck]
    renderer: str
    seconds: float
    baseline: str  # what happened to the all-features point
    clock: str  # "gpu" (timer queries) or "wall": the time the plot and summaries use
    plot: str = ""  # the plot's file name, or why it was skipped

    @property
    def time_column(self) -> str:
        return "gpu_ms_min" if self.clock == "gpu" else "wall_ms_min"

    @property
    def time_label(self) -> str:
        return ("GPU time per frame (timer query), min of N, ms" if self.clock == "gpu"
                else "frame time to GPU finish (wall clock), min of N, ms")

    def time_of(self, row: Row) -> float:
        """The row's time on the clock the plot and the summaries use (time_column)."""
        return row.timing.gpu_min if self.clock == "gpu" else row.timing.wall_min

    def plotted_rows(self) -> list[Row]:
        return [r for r in self.rows if plotted(r.point)]

    def smallest_plotted_error(self) -> float:
        return min(r.plotted_error for r in self.plotted_rows())

    def reference_error(self) -> float:
        return max(c.max_abs for c in self.checks)


def plotted(p: Point) -> bool:
    """The plot shows the sphere (exact reference) without MSAA, specialised."""
    return p.mesh == "sphere" and p.msaa == 0 and p.shader == "specialised"


def is_plotted(rec: Mapping[str, str | int | float]) -> bool:
    """`plotted` for a record (a row of sweep.csv, or Row.record())."""
    return (rec["mesh"] == "sphere" and int(rec["msaa"]) == 0
            and rec["shader"] == "specialised")
