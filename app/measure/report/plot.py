"""Error against time, one panel per image size and exponent."""

from __future__ import annotations

import io
from collections.abc import Iterable
from pathlib import Path

from app import files
from app.files import FileWriter
from app.measure.report.rows import Report
from app.reference.compare import (
    ONE_LEVEL,
)

_COLOURS = {"flat": "#7f7f7f", "gouraud": "#1f77b4", "phong": "#d62728"}
_STYLES = {"phong": "-", "blinn": "--"}


def plot(report: Report, path: Path, write: FileWriter = files.write_file) -> str:
    """Log-log error against GPU time: one panel per image size and exponent, one
    line per shading frequency and specular model (points: mesh resolutions),
    the Pareto front (no other point both faster and more accurate) ringed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib import ticker
    except ImportError:
        return ("skipped: matplotlib is not installed "
                "(it is one of the lab's dependencies: pip install matplotlib)")
    rows = report.plotted_rows()
    sizes = sorted({(r.point.width, r.point.height) for r in rows})
    exps = list(report.config.exponents)
    fig, axes = plt.subplots(len(sizes), len(exps), figsize=(4.4 * len(exps), 3.8 * len(sizes)),
                             squeeze=False)
    for i, (w, h) in enumerate(sizes):
        for j, n in enumerate(exps):
            ax = axes[i][j]
            here = [r for r in rows if (r.point.width, r.point.height) == (w, h)
                    and r.point.exponent == n]
            for freq in (f.value for f in report.config.frequencies):
                for model in (m.value for m in report.config.models):
                    line = sorted((r for r in here if r.point.frequency.value == freq
                                   and r.point.model.value == model),
                                  key=lambda r: r.point.resolution)
                    xs = [report.time_of(r) for r in line]
                    ys = [r.plotted_error for r in line]
                    ax.plot(xs, ys, _STYLES[model], color=_COLOURS[freq], marker="o",
                            markersize=3.5, linewidth=1.2, label=f"{freq}, {model} specular")
                    if line:
                        for x, y, r in ((xs[0], ys[0], line[0]), (xs[-1], ys[-1], line[-1])):
                            ax.annotate(str(r.point.resolution), (x, y), fontsize=6,
                                        textcoords="offset points", xytext=(3, 2),
                                        color=_COLOURS[freq])
            front = pareto_front([(report.time_of(r), r.plotted_error) for r in here])
            if front:
                fx, fy = zip(*front, strict=True)
                ax.step(fx, fy, where="post", color="black", linewidth=0.8, alpha=0.6)
                ax.plot(fx, fy, "o", markersize=8, markerfacecolor="none",
                        markeredgecolor="black", label="Pareto front")
            ax.axhline(ONE_LEVEL, color="green", linestyle=":", linewidth=1.0)
            ax.text(0.99, ONE_LEVEL, "1/255", transform=ax.get_yaxis_transform(),
                    ha="right", va="bottom", fontsize=7, color="green")
            ax.set_xscale("log")
            ax.set_yscale("log")
            # Plain numbers on the time axis; minor-tick labels would overlap.
            ax.xaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
            ax.xaxis.set_minor_formatter(ticker.NullFormatter())
            ax.set_title(f"{w}x{h}, n = {n:g}", fontsize=9)
            ax.tick_params(labelsize=7)
            ax.grid(True, which="both", linewidth=0.3, alpha=0.5)
            if i == len(sizes) - 1:
                ax.set_xlabel(report.time_label, fontsize=8)
            if j == 0:
                ax.set_ylabel("max interior error, float32", fontsize=8)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.suptitle(f"Sphere: error against the exact float64 reference vs time "
                 f"({report.renderer}; reference's own error {report.reference_error():.1e})",
                 fontsize=9)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 0.96))
    # Into memory, then through the one write path; the text chunk marks the
    # picture as the lab's, so the next run may replace it.
    picture = io.BytesIO()
    fig.savefig(picture, format="png", dpi=110, metadata={files.PNG_MARK: "lightlab report"})
    plt.close(fig)
    write(path, picture.getvalue())
    return f"{path.name}: sphere, MSAA off; numbers by the points are mesh resolutions"


def pareto_front(points: Iterable[tuple[float, float]]) -> list[tuple[float, float]]:
    """The points no other point beats in both time and error, fastest first."""
    front: list[tuple[float, float]] = []
    for x, y in sorted(p for p in points if p[0] > 0 and p[1] > 0):
        if not front or y < front[-1][1]:
            front.append((x, y))
    return front
