"""The Markdown's summaries, computed on the typed rows (no strings read back)."""

from __future__ import annotations

import statistics

from app.measure.report.rows import Report, Row
from app.reference.compare import ONE_LEVEL


def _at(r: Row, w: int, h: int, model: str) -> bool:
    return (r.point.width, r.point.height) == (w, h) and r.point.model.value == model


def summaries(report: Report) -> list[str]:
    """Where Gouraud reaches one 8-bit step, and what per-pixel lighting costs."""
    sphere = report.plotted_rows()
    out = [
        "## When does the sphere's error fall below 1/255?",
        "",
        "The coarsest sphere (segments round the equator) whose interior error on the "
        "float32 target is below 1/255, MSAA off; `-` if none in the sweep.",
        "",
        "| size | model | n | Gouraud (max) | Gouraud (RMSE) | Phong (max) | Phong (RMSE) "
        "| flat (max) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    sizes = sorted({(r.point.width, r.point.height) for r in sphere})
    models = [m.value for m in report.config.models]
    for w, h in sizes:
        for model in models:
            for n in report.config.exponents:
                def first(freq: str, metric: str, w: int = w, h: int = h, model: str = model,
                          n: float = n) -> str:
                    hits = sorted(r.point.resolution for r in sphere
                                  if _at(r, w, h, model) and r.point.exponent == n
                                  and r.point.frequency.value == freq
                                  and getattr(r.errors["f32_interior"], metric) < ONE_LEVEL)
                    return str(hits[0]) if hits else "-"
                out.append(f"| {w}x{h} | {model} | {n:g} | {first('gouraud', 'max_abs')} | "
                           f"{first('gouraud', 'rmse')} | {first('phong', 'max_abs')} | "
                           f"{first('phong', 'rmse')} | {first('flat', 'max_abs')} |")
    out += [
        "",
        "## What per-pixel Phong costs over Gouraud",
        "",
        f"Minimum {clock_words(report)} of Phong shading over Gouraud's on the same "
        "sphere, same specular model, MSAA off (timings are shared by every n).",
        "",
        "| size | model | " + " | ".join(
            str(s) for s in report.config.meshes.get("sphere", ())) + " |",
        "|---|---|" + "---|" * len(report.config.meshes.get("sphere", ())),
    ]
    for w, h in sizes:
        for model in models:
            cells = []
            for res in report.config.meshes.get("sphere", ()):
                t = {r.point.frequency.value: report.time_of(r) for r in sphere
                     if _at(r, w, h, model) and r.point.resolution == res
                     and r.point.exponent == report.config.exponents[0]}
                both = "phong" in t and "gouraud" in t and t["gouraud"] > 0
                cells.append(f"{t['phong'] / t['gouraud']:.2f}x" if both else "-")
            out.append(f"| {w}x{h} | {model} | " + " | ".join(cells) + " |")
    out += [
        "",
        "## The cheapest point below 1/255",
        "",
        f"The cheapest sphere (minimum {clock_words(report)}) whose interior max error "
        "on the float32 target is below 1/255, MSAA off.",
        "",
        "| size | model | n | Gouraud: res, ms | Phong: res, ms | Gouraud / Phong time |",
        "|---|---|---|---|---|---|",
    ]
    for w, h in sizes:
        for model in models:
            for n in report.config.exponents:
                best: dict[str, tuple[float, int]] = {}
                for freq in ("gouraud", "phong"):
                    below = [(report.time_of(r), r.point.resolution) for r in sphere
                             if _at(r, w, h, model) and r.point.exponent == n
                             and r.point.frequency.value == freq
                             and r.plotted_error < ONE_LEVEL]
                    if below:
                        best[freq] = min(below)
                g, p = best.get("gouraud"), best.get("phong")
                ratio = f"{g[0] / p[0]:.2f}" if g and p else "-"
                out.append(f"| {w}x{h} | {model} | {n:g} | "
                           + (f"{g[1]}, {g[0]:.3g}" if g else "none") + " | "
                           + (f"{p[1]}, {p[0]:.3g}" if p else "none") + f" | {ratio} |")
    out += baseline_summary(report)
    out.append("")
    return out


def baseline_summary(report: Report) -> list[str]:
    """The specialised programs' time against the all-features one's."""
    c = report.config
    rows = [r for r in report.rows if r.point.mesh == "sphere" and r.point.msaa == 0
            and r.point.resolution == c.baseline_resolution
            and r.point.exponent == c.exponents[0]]

    def key(r: Row) -> tuple[int, int, str, str]:
        return r.point.width, r.point.height, r.point.frequency.value, r.point.model.value

    base = {key(r): r for r in rows if r.point.shader == "all-features"}
    if not base:
        return []
    out = [
        "",
        "## The specialised shader against the all-features one",
        "",
        f"The sphere at {c.baseline_resolution} segments, MSAA off; minimum "
        f"{clock_words(report)}; the error columns show the two compute the same image.",
        "",
        "| size | freq | model | specialised ms | all-features ms | all-features / specialised "
        "| f32 int max, specialised | f32 int max, all-features |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r.point.shader != "specialised":
            continue
        b = base.get(key(r))
        if b is None:
            continue
        w, h, freq, model = key(r)
        ts, tb = report.time_of(r), report.time_of(b)
        out.append(f"| {w}x{h} | {freq} | {model} | {ts:.3g} "
                   f"| {tb:.3g} | {tb / ts:.2f} | {r.plotted_error:.3g} "
                   f"| {b.plotted_error:.3g} |")
    return out


def clock_agreement(report: Report, msaa: bool) -> str:
    """Median over the points of (timer query median / wall clock median)."""
    ratios = [r.timing.gpu_median / r.timing.wall_median for r in report.rows
              if (r.point.msaa > 1) == msaa and r.timing.gpu_ms and r.timing.wall_median > 0]
    return f"{statistics.median(ratios):.1%}" if ratios else "n/a"


def clock_words(report: Report) -> str:
    return "GPU time (timer query)" if report.clock == "gpu" else "frame time (wall clock)"
