"""`lightlab report`: what each shading choice buys in accuracy, and what it costs.

A sweep over shading frequency x mesh resolution x specular exponent x
specular model x image size x MSAA. At each point: the GPU time per frame
(timer queries, after warm-up) and the error of the frame against the float64
reference, per pixel, on the float32 target and on the 8-bit output, interior
and silhouette pixels apart (app.reference.compare says how they are split).

The reference is the exact geometry (the analytic sphere) lit per pixel: the
continuum limit every mesh and every shading frequency converges to, so the
error counts what the mesh and the frequency cost, not only float32 rounding.
The teapot and the torus have no analytic form in app.reference.raycast; for them the
reference is the same-geometry reference on a much finer mesh, lit per pixel.
The reference itself is checked at sampled pixels against a long-double
evaluation written independently below; the report shows that its error lies
far below the smallest error it plots.

Outputs, in one folder: sweep.csv (every number), sweep.md (the same rows as
a Markdown table, with summaries) and error_vs_time.png (needs matplotlib,
the `report` extra; without it the CSV and the Markdown are still written).
"""

from __future__ import annotations

from app.measure.report.longdouble import (
    ReferenceCheck,
    check_reference,
)
from app.measure.report.output import (
    CSV_NAME,
    MARKDOWN_MARK,
    MARKDOWN_NAME,
    PLOT_NAME,
    TABLE,
    markdown_table,
    read_csv,
    write_csv,
    write_markdown,
)
from app.measure.report.plot import (
    pareto_front,
    plot,
)
from app.measure.report.references import (
    CONTOUR_JUMP,
    CONTOUR_MARGIN,
    ExactGeometry,
    Reference,
    occlusion_contours,
    same_geometry_reference,
)
from app.measure.report.rows import (
    COLUMNS,
    PLOTTED_METRIC,
    REFERENCE_MARGIN,
    REGIONS,
    STATS,
    TARGETS,
    Report,
    Row,
    is_plotted,
    measure_errors,
)
from app.measure.report.run import (
    DEFAULT_OUTPUT,
    QUICK_OUTPUT,
    SOFTWARE_RENDERERS,
    baseline_renderer,
    choose_clock,
    report_plan,
    run_command,
    run_report,
)
from app.measure.report.summaries import (
    clock_agreement,
    summaries,
)
from app.measure.report.sweep import (
    FULL,
    QUICK,
    Point,
    SweepConfig,
    point_scene,
    sweep_points,
    sweep_scene,
)
from app.measure.report.timing import (
    Timing,
    TimingKey,
    time_interleaved,
    timed_frame,
    timing_key,
)

__all__ = [
    "COLUMNS",
    "CONTOUR_JUMP",
    "CONTOUR_MARGIN",
    "CSV_NAME",
    "DEFAULT_OUTPUT",
    "FULL",
    "MARKDOWN_MARK",
    "MARKDOWN_NAME",
    "PLOTTED_METRIC",
    "PLOT_NAME",
    "QUICK",
    "QUICK_OUTPUT",
    "REFERENCE_MARGIN",
    "REGIONS",
    "SOFTWARE_RENDERERS",
    "STATS",
    "TABLE",
    "TARGETS",
    "ExactGeometry",
    "Point",
    "Reference",
    "ReferenceCheck",
    "Report",
    "Row",
    "SweepConfig",
    "Timing",
    "TimingKey",
    "baseline_renderer",
    "check_reference",
    "choose_clock",
    "clock_agreement",
    "is_plotted",
    "markdown_table",
    "measure_errors",
    "occlusion_contours",
    "pareto_front",
    "plot",
    "point_scene",
    "read_csv",
    "report_plan",
    "run_command",
    "run_report",
    "same_geometry_reference",
    "summaries",
    "sweep_points",
    "sweep_scene",
    "time_interleaved",
    "timed_frame",
    "timing_key",
    "write_csv",
    "write_markdown",
]
