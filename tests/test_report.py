"""`lightlab report`: its numbers checked for consistency on the --quick sweep.

Never a timed test (the machines are shared and noisy): the timings are only
checked to be there. What is checked is what the errors must do whatever the
machine: per-pixel Phong converges with the mesh, Gouraud converges for a
smooth highlight, the reference is far more accurate than anything it judges,
and the CSV and the Markdown table say the same thing.
"""

from __future__ import annotations

import itertools
import math
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

import moderngl
import numpy as np
import pytest
from PIL import Image

from app.cli import parser
from app.measure import report as rp
from app.model.scene import Frequency, SpecularModel
from app.reference import render as reference
from app.reference.compare import ONE_LEVEL, frame_error
from app.render.renderer import Renderer

# Phong's error may stay level (not grow) from one resolution to the next by
# this much. Two things move it without the shading getting worse: the
# interior mask follows the mesh's outline, which grows towards the circle as
# the mesh refines, so the set of pixels changes by a ring; and once the mesh
# error nears float32 rounding (about 1e-4 here for n <= 200, the tolerance of
# test_gpu_vs_reference) the remainder is rounding noise. The quick sweep's
# meshes sit far above that floor (each doubling divides the error by 3 to 4),
# so 5% and 2e-4 leave a real regression nowhere to hide.
RELATIVE_SLACK = 0.05
ABSOLUTE_SLACK = 2e-4


@pytest.fixture(scope="module")
def quick(gl_context: moderngl.Context,
          tmp_path_factory: pytest.TempPathFactory) -> tuple[rp.Report, Path]:
    out = tmp_path_factory.mktemp("report")
    return rp.run_report(rp.QUICK, out, ctx=gl_context), out


def _series(report: rp.Report, mesh: str | None, frequency: Frequency,
            exponent: float | None = None) -> dict[tuple[object, ...], list[rp.Row]]:
    """Rows along mesh resolution, one list per everything else."""
    out: dict[tuple[object, ...], list[rp.Row]] = defaultdict(list)
    for row in report.rows:
        p = row.point
        if p.frequency is not frequency or p.shader != "specialised":
            continue
        if (mesh is not None and p.mesh != mesh) or (exponent is not None
                                                      and p.exponent != exponent):
            continue
        out[(p.mesh, p.model, p.exponent, p.width, p.height, p.msaa)].append(row)
    return {k: sorted(v, key=lambda r: r.point.resolution) for k, v in out.items()}


@pytest.mark.parametrize("metric", ["max_abs", "rmse"])
def test_phong_error_does_not_grow_with_mesh_resolution(quick: tuple[rp.Report, Path],
                                                        metric: str) -> None:
    report, _ = quick
    series = _series(report, None, Frequency.PHONG)
    assert series
    for key, rows in series.items():
        errors = [getattr(r.errors["f32_interior"], metric) for r in rows]
        for a, b in itertools.pairwise(errors):
            assert b <= a * (1 + RELATIVE_SLACK) + ABSOLUTE_SLACK, (key, errors)


@pytest.mark.parametrize("metric", ["max_abs", "rmse"])
def test_gouraud_error_falls_with_resolution_for_a_smooth_highlight(
        quick: tuple[rp.Report, Path], metric: str) -> None:
    report, _ = quick
    series = _series(report, "sphere", Frequency.GOURAUD, exponent=10.0)
    assert series
    for key, rows in series.items():
        errors = [getattr(r.errors["f32_interior"], metric) for r in rows]
        assert all(b < a for a, b in itertools.pairwise(errors)), (key, errors)
        # Second order in the vertex spacing: 8x finer is far more than 4x better.
        assert errors[-1] < errors[0] / 4, (key, errors)


def test_reference_error_is_below_every_plotted_error(quick: tuple[rp.Report, Path]) -> None:
    report, out = quick
    needed = {(r.point.width, r.point.height, r.point.mesh, r.point.model.value,
               r.point.exponent) for r in report.rows}
    checked = {(c.width, c.height, c.mesh, c.model, c.exponent) for c in report.checks}
    assert checked == needed, "every reference used must have been checked"
    assert all(c.pixels >= 100 for c in report.checks)
    plotted = [float(r[rp.PLOTTED_METRIC]) for r in rp.read_csv(out / rp.CSV_NAME)
               if rp.is_plotted(r)]
    assert plotted
    assert report.reference_error() * rp.REFERENCE_MARGIN <= min(plotted)
    assert report.reference_error() * rp.REFERENCE_MARGIN <= report.smallest_plotted_error()


def test_csv_and_markdown_are_written_and_agree(quick: tuple[rp.Report, Path]) -> None:
    report, out = quick
    rows = rp.read_csv(out / rp.CSV_NAME)
    assert len(rows) == len(report.rows)
    assert list(rows[0]) == list(rp.COLUMNS)
    table = _markdown_table(out / rp.MARKDOWN_NAME, "## Every point")
    assert len(table) == len(rows)
    headers = [h for h, _ in rp.TABLE]
    for md, csv_row in zip(table, rows, strict=True):
        assert len(md) == len(headers)
        for (_, column), cell in zip(rp.TABLE, md, strict=True):
            want = (f"{csv_row['width']}x{csv_row['height']}" if column == "size"
                    else csv_row[column])
            try:
                a, b = float(cell), float(want)
            except ValueError:
                assert cell == want, column
                continue
            # The table has 3 significant digits, the CSV 6.
            assert math.isclose(a, b, rel_tol=6e-3, abs_tol=1e-12) or (
                math.isnan(a) and math.isnan(b)), (column, cell, want)
    text = (out / rp.MARKDOWN_NAME).read_text()
    assert f"{report.reference_error():.2e}" in text
    for row in rows:
        for column in ("wall_ms_min", "wall_ms_median"):
            assert float(row[column]) > 0
        assert int(row["runs"]) == rp.QUICK.rounds


def _plot_problems(fig: Any, report: rp.Report) -> list[str]:
    """What is wrong with the error-vs-time figure: one panel per (size, exponent),
    in each one line per (frequency, model) through exactly that series' points."""
    recs = [r.record() for r in report.plotted_rows()]
    sizes = sorted({(int(r["width"]), int(r["height"])) for r in recs})
    exps = list(report.config.exponents)
    axes = [ax for ax in fig.get_axes() if ax.get_title()]
    problems: list[str] = []
    titles = sorted(ax.get_title() for ax in axes)
    want = sorted(f"{w}x{h}, n = {n:g}" for w, h in sizes for n in exps)
    if titles != want:
        problems.append(f"panels {titles}, expected {want}")
    for ax in axes:
        if ax.get_xscale() != "log" or ax.get_yscale() != "log":
            problems.append(f"{ax.get_title()}: not log-log")
        size, n = ax.get_title().split(", n = ")
        w, h = (int(v) for v in size.split("x"))
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for freq in report.config.frequencies:
            for model in report.config.models:
                label = f"{freq.value}, {model.value} specular"
                series = sorted((r for r in recs if (int(r["width"]), int(r["height"])) == (w, h)
                                 and float(r["exponent"]) == float(n)
                                 and r["frequency"] == freq.value and r["model"] == model.value),
                                key=lambda r: int(r["resolution"]))
                if label not in lines:
                    problems.append(f"{ax.get_title()}: no curve {label!r}")
                    continue
                xs, ys = (np.asarray(v, float) for v in lines[label].get_data())
                want_x = [float(r[report.time_column]) for r in series]
                want_y = [float(r[rp.PLOTTED_METRIC]) for r in series]
                if not (len(series) >= 2 and np.array_equal(xs, want_x)
                        and np.array_equal(ys, want_y)):
                    problems.append(f"{ax.get_title()}: {label!r} is not its rows' points")
        if "Pareto front" not in lines:
            problems.append(f"{ax.get_title()}: no Pareto front")
    return problems


def test_the_plot_has_a_panel_per_size_and_exponent_and_a_curve_per_series(
        quick: tuple[rp.Report, Path], tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    """matplotlib is a main dependency (pyproject.toml): the real plot is drawn."""
    import matplotlib.pyplot as plt

    report, out = quick
    assert not report.plot.startswith("skipped"), report.plot
    with Image.open(out / rp.PLOT_NAME) as png:
        assert png.format == "PNG" and png.size[0] > 600 and png.size[1] > 400
        pixels = np.asarray(png.convert("RGB")).reshape(-1, 3)
    # The curves' colours are in the picture, not only in the figure object.
    for colour in ("#7f7f7f", "#1f77b4", "#d62728"):
        rgb = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])
        assert (np.abs(pixels.astype(int) - rgb).max(axis=1) <= 8).sum() > 50, colour
    # Draw it again, keeping the figure, and read its panels and curves.
    figures: list[Any] = []
    monkeypatch.setattr(plt, "close", figures.append)
    rp.plot(report, tmp_path / rp.PLOT_NAME)
    (fig,) = figures
    assert _plot_problems(fig, report) == []
    # Control: the same check rejects a figure with a curve gone and one moved.
    fig.get_axes()[0].get_lines()[0].remove()
    line = fig.get_axes()[-1].get_lines()[1]
    line.set_ydata(np.asarray(line.get_ydata()) * 1.01)
    assert len(_plot_problems(fig, report)) == 2
    monkeypatch.undo()
    plt.close(fig)


def test_without_matplotlib_the_plot_is_skipped_with_a_reason(
        tmp_path: Path, quick: tuple[rp.Report, Path],
        monkeypatch: pytest.MonkeyPatch) -> None:
    report, _ = quick
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    message = rp.plot(report, tmp_path / rp.PLOT_NAME)
    assert message.startswith("skipped") and "matplotlib" in message
    assert not (tmp_path / rp.PLOT_NAME).exists()


def test_all_features_shader_draws_the_same_image(quick: tuple[rp.Report, Path]) -> None:
    report, _ = quick
    base = {(r.point.frequency, r.point.model, r.point.exponent, r.point.width): r
            for r in report.rows if r.point.shader == "all-features"}
    if not base:
        pytest.skip(report.baseline)
    for row in report.rows:
        p = row.point
        twin = base.get((p.frequency, p.model, p.exponent, p.width))
        if (twin is None or p.shader != "specialised" or p.msaa or p.mesh != "sphere"
                or p.resolution != twin.point.resolution):
            continue
        for key in ("f32_interior", "f32_silhouette"):
            assert abs(row.errors[key].max_abs - twin.errors[key].max_abs) <= 2e-4


def test_exact_reference_cache_is_reference_render(gl_context: moderngl.Context) -> None:
    w, h = 96, 72
    scene = rp.sweep_scene("sphere", 16, Frequency.PHONG, SpecularModel.BLINN, 200.0)
    geometry = rp.ExactGeometry(scene, w, h, supersample=True)
    cached = geometry.shade(scene)
    direct = reference.render(scene, w, h, geometry="exact")
    np.testing.assert_array_equal(cached.colour, direct.color)
    np.testing.assert_array_equal(cached.covered, direct.object_id >= 0)
    assert cached.msaa_colour is not None and geometry.mixed is not None
    mixed = geometry.mixed
    assert 0 < mixed.sum() < 0.2 * w * h, "a thin ring along the silhouette"
    np.testing.assert_array_equal(cached.msaa_colour[~mixed], cached.colour[~mixed])
    # A partly covered pixel averages object and black background: darker
    # than the brightest sub-sample, never negative.
    assert np.all(cached.msaa_colour[mixed] >= 0)
    assert np.all(cached.msaa_colour[mixed] <= 1)


def test_long_double_check_sees_a_small_error() -> None:
    """The check is not vacuous: a 1e-9 error in the reference shows."""
    w, h = 64, 64
    scene = rp.sweep_scene("sphere", 16, Frequency.PHONG, SpecularModel.PHONG, 5000.0)
    ref = rp.ExactGeometry(scene, w, h, supersample=False).shade(scene)
    clean = rp.check_reference(scene, ref, pixels=4096)
    assert clean.max_abs < 1e-11
    ref.colour[ref.covered] += 1e-9
    assert rp.check_reference(scene, ref, pixels=4096).max_abs >= 1e-9


def test_pareto_front() -> None:
    points = [(1.0, 0.5), (2.0, 0.6), (2.0, 0.1), (3.0, 0.2), (4.0, 0.01)]
    assert rp.pareto_front(points) == [(1.0, 0.5), (2.0, 0.1), (4.0, 0.01)]


def test_report_command_in_the_parser() -> None:
    args = parser().parse_args(["report", "--quick", "-o", "out"])
    assert args.quick and args.output == Path("out") and args.clock == "auto"


def test_llvmpipe_uses_the_wall_clock() -> None:
    assert rp.choose_clock("auto", "llvmpipe (LLVM 15.0.6, 256 bits)") == "wall"
    assert rp.choose_clock("auto", "NVIDIA GeForce RTX 4090/PCIe/SSE2") == "gpu"
    assert rp.choose_clock("gpu", "llvmpipe") == "gpu"


# ---------------------------------------------------------------- the GUI's Measure


def test_frame_error_of_a_good_and_a_bad_frame(renderer: Renderer) -> None:
    w, h = 128, 96
    scene = rp.sweep_scene("sphere", 128, Frequency.PHONG, SpecularModel.PHONG, 10.0)
    frame = renderer.render_image(scene, w, h, dtype="f32")
    good = frame_error(scene, frame, w, h)
    assert good.reference.startswith("exact")
    assert 0 < good.max_abs < 2 * ONE_LEVEL and good.rmse < good.max_abs
    assert good.pixels > 0.2 * w * h
    assert good.heatmap_rgb_u8.shape == (h, w, 3) and good.heatmap_rgb_u8.dtype == np.uint8
    u8 = frame_error(scene, renderer.render_image(scene, w, h, dtype="u8"), w, h)
    assert u8.max_abs >= good.max_abs - 1e-6 and u8.max_abs < 3 * ONE_LEVEL
    black = frame_error(scene, np.zeros_like(frame), w, h)
    assert black.pixels == 0, "a black frame covers nothing: no interior"
    assert black.silhouette.pixels > 0.2 * w * h and black.silhouette.max_abs > 0.5
    # Warm colours where it is off by more than one 8-bit step.
    hot = black.heatmap_rgb_u8[reference.render(scene, w, h, geometry="exact").object_id >= 0]
    assert np.all(hot[:, 0] == 255)


def test_frame_error_of_a_teapot_uses_the_same_mesh(renderer: Renderer) -> None:
    w, h = 96, 72
    scene = rp.sweep_scene("teapot", 4, Frequency.GOURAUD, SpecularModel.BLINN, 10.0)
    fe = frame_error(scene, renderer.render_image(scene, w, h, dtype="f32"), w, h)
    assert fe.reference.startswith("same mesh")
    assert fe.max_abs > 0 and fe.pixels > 0
    with pytest.raises(ValueError, match="frame"):
        frame_error(scene, np.zeros((h, w + 1, 3), np.float32), w, h)


def _markdown_table(path: Path, heading: str) -> list[list[str]]:
    """The body rows of the first table after `heading`, as cells."""
    lines = path.read_text().splitlines()
    start = lines.index(heading)
    rows: list[list[str]] = []
    for line in lines[start + 1:]:
        if not line.startswith("|"):
            if rows:
                break
            continue
        rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    return rows[2:]  # header and rule
