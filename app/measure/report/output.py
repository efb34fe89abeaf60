"""The report's files: sweep.csv and sweep.md."""

from __future__ import annotations

import csv
import datetime
import io
import math
from collections.abc import Sequence
from pathlib import Path

from app import files
from app.files import FileWriter
from app.measure.report.references import (
    CONTOUR_JUMP,
    CONTOUR_MARGIN,
)
from app.measure.report.rows import (
    COLUMNS,
    PLOTTED_METRIC,
    REFERENCE_MARGIN,
    REGIONS,
    STATS,
    TARGETS,
    Report,
)
from app.measure.report.summaries import (
    clock_agreement,
    summaries,
)

CSV_NAME, MARKDOWN_NAME, PLOT_NAME = "sweep.csv", "sweep.md", "error_vs_time.png"


def _number(value: str | int | float) -> str:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    return str(value)


def write_csv(report: Report, path: Path, write: FileWriter = files.write_file) -> None:
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(COLUMNS)
    for row in report.rows:
        rec = row.record()
        writer.writerow([_number(rec[c]) for c in COLUMNS])
    write(path, text.getvalue())


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


# The Markdown table's columns: (header, CSV column); numbers to 3 digits.
TABLE: tuple[tuple[str, str], ...] = (
    ("mesh", "mesh"), ("res", "resolution"), ("tris", "triangles"), ("freq", "frequency"),
    ("model", "model"), ("n", "exponent"), ("size", "size"), ("MSAA", "msaa"),
    ("shader", "shader"), ("N", "runs"), ("GPU min ms", "gpu_ms_min"),
    ("GPU med ms", "gpu_ms_median"), ("wall min ms", "wall_ms_min"),
    ("wall med ms", "wall_ms_median"),
    *((f"{t} {r[:3]} {s.replace('share_over_1_255', '>1/255').replace('_abs', '')}",
       f"{t}_{r}_{s}") for t in TARGETS for r in REGIONS for s in STATS),
)


def _cell(rec: dict[str, str | int | float], column: str) -> str:
    if column == "size":
        return f"{rec['width']}x{rec['height']}"
    value = rec[column]
    if isinstance(value, float):
        if column == "exponent":
            return f"{value:g}"
        return "nan" if math.isnan(value) else f"{value:.3g}"
    return str(value)


def markdown_table(records: Sequence[dict[str, str | int | float]],
                   columns: Sequence[tuple[str, str]]) -> list[str]:
    lines = ["| " + " | ".join(h for h, _ in columns) + " |",
             "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(_cell(rec, c) for _, c in columns) + " |" for rec in records]
    return lines


# The Markdown's first line: marks the file as the lab's (app.files), unseen when rendered.
MARKDOWN_MARK = files.lab_header("lightlab report", "<!--").rstrip("\n")


def write_markdown(report: Report, path: Path, write: FileWriter = files.write_file) -> None:
    records = [row.record() for row in report.rows]
    c = report.config
    runs = [r.timing.runs for r in report.rows]
    smallest, ref_err = report.smallest_plotted_error(), report.reference_error()
    lines = [
        MARKDOWN_MARK,
        f"# Error against run time: the `{c.name}` sweep",
        "",
        f"Written by `lightlab report{' --quick' if c.name == 'quick' else ''}` on "
        f"{datetime.date.today().isoformat()}, {report.renderer}, in {report.seconds:.0f} s. "
        "Every number below is in sweep.csv (to 6 digits; here to 3); what they teach "
        "is in [docs/report.md](../report.md).",
        "",
        "- **Scene:** one object, one white directional light from the upper right, "
        "infinite viewer; ka 0.3, kd (0.5, 0.35, 0.2), ks 0.45, so the highlight's "
        "peak stays below 1 and nothing is clamped away.",
        "- **Error:** abs(GPU - float64 reference) per pixel and channel; a pixel's error is "
        "its largest channel; RMSE over pixels and channels; `>1/255` is the share of "
        "pixels off by more than one 8-bit step. The 8-bit output counts as value/255 "
        "against the unrounded reference, so it carries up to 0.5/255 (RMSE about "
        "1/(255·√12) = 1.1e-3) of rounding on top of everything else.",
        "- **Reference:** the exact sphere lit per pixel (mesh and shading-frequency "
        "error both count). The torus and the teapot have no analytic form: their "
        "reference is the same-geometry reference on a finer mesh ("
        + ", ".join(f"{k} at {v}" for k, v in c.reference_level.items())
        + "), lit per pixel. MSAA shades once per pixel at its centre, so MSAA interiors "
        "are held against the pixel-centre reference; MSAA silhouettes against the "
        "average of the exact geometry's 2x2 sub-samples where they disagree on coverage.",
        "- **Interior / silhouette:** interior pixels are covered, with all 8 neighbours, "
        "in both the reference and the frame; silhouette pixels are all others within a "
        "pixel of anything covered. For the torus and the teapot, the reference's "
        "outlines over themselves and its creases (neighbouring pixels on triangles more "
        f"than {CONTOUR_JUMP:g} apart, as the handle over the body, or with normals more "
        "than 30° apart, as where the spout meets the body), widened by "
        f"{CONTOUR_MARGIN} pixels, count as silhouette too.",
        f"- **Time:** GPU time per frame by GL_TIME_ELAPSED queries: minimum and median of "
        f"N = {min(runs)} frames, one in each of N interleaved rounds over every point "
        f"(after {c.warmup} uncounted round), so that a slow spell of the machine is "
        "spread over all points. The plot and the summaries use the minimum, the least "
        "disturbed figure. MSAA frames include "
        "the resolve. The exponent is a uniform, so each (mesh, frequency, model, size, "
        "MSAA) is timed once, at the first exponent, and shared. `wall` is the same frames "
        "by the CPU clock, waiting for the query's result. "
        + ("The plot and the summaries use the timer queries." if report.clock == "gpu" else
           f"On this renderer ({report.renderer}) the plot and the summaries use the wall "
           "clock: llvmpipe rasterises a frame only when something forces it, and writes a "
           "time query's timestamps from its tile commands, so without MSAA (nothing "
           "inside the query forces the work) the query spans anything from a sliver of "
           "the frame to most of it; the "
           "resolve blit of an MSAA frame forces it, and there the query agrees with the "
           "wall clock. In this run the timer query's median was "
           f"{clock_agreement(report, False)} of the wall clock's without MSAA and "
           f"{clock_agreement(report, True)} with it (median over points). The wall clock "
           "includes the draw call's Python (some 0.3 ms)."),
        "- **Noise:** this machine's 2 cores are shared with other work and llvmpipe "
        "rasterises on those same cores, so single frames vary by 2x or more and a "
        "ratio of two minima can be off by tens of percent; read trends over several "
        "resolutions, not single cells.",
        f"- **All-features shader:** {report.baseline}.",
        f"- **Plot:** {report.plot}.",
        "",
        "## The reference's own error",
        "",
        f"The float64 reference was re-evaluated at sampled interior pixels in long double "
        f"(64-bit mantissa), ray to colour, by independent code. Largest difference: "
        f"**{ref_err:.2e}**; the smallest error plotted ({PLOTTED_METRIC}) is "
        f"**{smallest:.2e}**, {smallest / ref_err if ref_err > 0 else math.inf:.2g} times "
        f"larger (required: at least {REFERENCE_MARGIN:g}).",
        "",
        "| mesh | size | model | n | reference | pixels | max abs |",
        "|---|---|---|---|---|---|---|",
        *(f"| {k.mesh} | {k.width}x{k.height} | {k.model} | {k.exponent:g} | {k.reference} "
          f"| {k.pixels} | {k.max_abs:.2e} |" for k in report.checks),
        "",
        *summaries(report),
        "## Every point",
        "",
        *markdown_table(records, TABLE),
        "",
    ]
    write(path, "\n".join(lines))
