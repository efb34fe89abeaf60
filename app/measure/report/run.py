"""`lightlab report`: run the sweep and write its files."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import moderngl

from app import files
from app.geometry.meshes import build_mesh
from app.measure.report.longdouble import (
    ReferenceCheck,
    check_reference,
)
from app.measure.report.output import (
    CSV_NAME,
    MARKDOWN_MARK,
    MARKDOWN_NAME,
    PLOT_NAME,
    write_csv,
    write_markdown,
)
from app.measure.report.plot import (
    plot,
)
from app.measure.report.references import (
    ExactGeometry,
    Reference,
    same_geometry_reference,
)
from app.measure.report.rows import (
    COLUMNS,
    Report,
    Row,
    measure_errors,
)
from app.measure.report.sweep import (
    FULL,
    QUICK,
    Point,
    SweepConfig,
    point_scene,
    sweep_points,
)
from app.measure.report.timing import (
    TimingKey,
    time_interleaved,
    timed_frame,
    timing_key,
)
from app.model.scene import (
    Scene,
)
from app.progress import progress
from app.reference.compare import (
    RegionError,
)
from app.render.renderer import Renderer
from app.render.targets import FrameTimer, Offscreen

DEFAULT_OUTPUT = Path("docs/report")
QUICK_OUTPUT = Path("build/report-quick")  # never over the committed full report


def baseline_renderer(ctx: moderngl.Context) -> Renderer:
    """A Renderer that draws every scene with the all-features (unspecialised)
    program: the baseline the specialised programs are timed against."""
    return Renderer(ctx, specialise=False)


SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "lavapipe")


def choose_clock(clock: str, renderer_name: str) -> str:
    """"auto": timer queries on a GPU, the wall clock on a software rasteriser.

    llvmpipe bins a frame and rasterises it only when something forces it (a
    blit, a read, a flush), and writes a GL_TIME_ELAPSED query's timestamps
    from the tile commands themselves, each thread overwriting its own pair.
    Without MSAA nothing inside the query forces the rasterisation, and the
    query spans anything from a sliver of the work to most of it, depending on
    what else made llvmpipe rasterise (microseconds, for some frames of
    milliseconds).
    With MSAA the resolve blit does, and the query agrees with the wall clock
    within a few per cent. Waiting on the query's result per frame makes the
    wall clock the frame's whole cost there, vertex work and Python's draw
    call included. The CSV keeps both."""
    if clock != "auto":
        return clock
    software = any(name in renderer_name.lower() for name in SOFTWARE_RENDERERS)
    return "wall" if software else "gpu"


def report_plan(config: SweepConfig, output: Path, force: bool = False) -> files.Plan:
    """The report's three files as one batch (app.files.Plan)."""
    plan = files.Plan(force=force)
    plan.add(output / PLOT_NAME, "lightlab report")
    # The first lines the lab writes: an earlier run's files are known by them.
    plan.add(output / CSV_NAME, "lightlab report", ",".join(COLUMNS))
    plan.add(output / MARKDOWN_NAME, "lightlab report", MARKDOWN_MARK)
    return plan


def run_report(config: SweepConfig, output: Path, ctx: moderngl.Context | None = None,
               clock: str = "auto", force: bool = False) -> Report:
    """Run the sweep and write sweep.csv, sweep.md and (with matplotlib) the plot.
    The three targets are checked before the sweep starts (a file the lab did
    not write is replaced only with `force`) and renamed into place together."""
    from app.render.context import headless_context

    plan = report_plan(config, output, force)
    plan.check()
    start = time.perf_counter()
    ctx = headless_context() if ctx is None else ctx
    renderer = Renderer(ctx)
    all_features = baseline_renderer(ctx)
    points = sweep_points(config, baseline=True)
    baseline = (f"`Renderer(ctx, specialise=False)`, on the sphere at "
                f"{config.baseline_resolution} segments, MSAA off: rows with shader "
                "`all-features`, beside the `specialised` rows of the same sphere")
    measured: list[tuple[Point, str, dict[str, RegionError]]] = []
    checks: list[ReferenceCheck] = []
    geometry: dict[tuple[int, int], ExactGeometry] = {}
    frames: dict[TimingKey, Callable[[], None]] = {}
    timed_at: dict[TimingKey, float] = {}
    targets: dict[tuple[int, int, int], Offscreen] = {}
    ref_key: tuple[object, ...] | None = None
    ref: Reference | None = None
    timer = FrameTimer(ctx)
    try:
        # Errors first, one reference at a time (points come grouped by it) ...
        for p in progress(points, len(points), f"report ({config.name}): errors"):
            scene = point_scene(p)
            key = (p.width, p.height, p.mesh, p.model, p.exponent)
            if key != ref_key or ref is None:
                ref_key, ref = key, _reference_for(config, scene, p, geometry)
                checks.append(check_reference(scene, ref, config.check_pixels))
            drawer = all_features if p.shader == "all-features" else renderer
            label, errors = measure_errors(drawer, p, ref)
            measured.append((p, label, errors))
            tkey = timing_key(p)
            if tkey not in frames:
                target = targets.get((p.width, p.height, p.msaa))
                if target is None:
                    target = targets[(p.width, p.height, p.msaa)] = Offscreen(
                        ctx, p.width, p.height, samples=p.msaa)
                frames[tkey] = timed_frame(target, drawer, scene)
                timed_at[tkey] = p.exponent
        # ... then every frame timed in interleaved rounds.
        timings = time_interleaved(timer, frames, config, f"report ({config.name}): timing")
    finally:
        for target in targets.values():
            target.release()
        renderer.release()
        all_features.release()
        renderer_name = str(ctx.info["GL_RENDERER"])
    rows = [Row(p, len(build_mesh(p.mesh, p.resolution).triangles), label,
                timings[timing_key(p)], timed_at[timing_key(p)], errors)
            for p, label, errors in measured]
    report = Report(config, rows, checks, renderer_name, time.perf_counter() - start, baseline,
                    choose_clock(clock, renderer_name))
    with plan:
        report.plot = plot(report, output / PLOT_NAME, plan.write_file)
        write_csv(report, output / CSV_NAME, plan.write_file)
        write_markdown(report, output / MARKDOWN_NAME, plan.write_file)
    return report


def _reference_for(config: SweepConfig, scene: Scene, p: Point,
                   geometry: dict[tuple[int, int], ExactGeometry]) -> Reference:
    if p.mesh == "sphere":
        exact = geometry.get((p.width, p.height))
        if exact is None:
            exact = geometry[(p.width, p.height)] = ExactGeometry(
                scene, p.width, p.height, supersample=any(s > 1 for s in config.msaa))
        return exact.shade(scene)
    return same_geometry_reference(scene, config.reference_level[p.mesh], p.width, p.height)


def run_command(quick: bool, output: Path | None, clock: str = "auto",
                force: bool = False) -> int:
    config = QUICK if quick else FULL
    out = output if output is not None else (QUICK_OUTPUT if quick else DEFAULT_OUTPUT)
    report = run_report(config, out, clock=clock, force=force)
    print(f"{len(report.rows)} points in {report.seconds:.0f} s: "
          f"{files.printable(out / CSV_NAME)}, {files.printable(out / MARKDOWN_NAME)}; "
          f"plot {report.plot}")
    print(f"reference's own error {report.reference_error():.2e}, smallest plotted error "
          f"{report.smallest_plotted_error():.2e}")
    return 0
