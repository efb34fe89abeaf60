"""lightlab check: the stability catalogue drawn on the GPU and held to the reference.

For each case: the float32 frame's largest error against the float64 reference
over the compared pixels (the interior of each object; for flat shading also
away from triangle edges, as tests/test_gpu_vs_reference.py does), the number
of NaN or Inf pixels, of speckles (isolated pixels far from their neighbours
and from the reference), of 8-bit pixels further from the reference than the
tolerance allows, and of overexposed pixels (clamped at 255). Each sweep then
checks its behaviour along its parameter. The exit status is 0 only when
every row passes.
"""

from __future__ import annotations

import math
import sys
import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TextIO

import numpy as np
import numpy.typing as npt

from app.arrays import BoolArray
from app.geometry import meshes
from app.measure.catalogue import (
    SPECKLE_LEVEL,
    Case,
    Catalogue,
    Sweep,
    catalogue,
    highlight_bound,
)
from app.model.scene import Frequency, SceneObject
from app.reference import render as reference
from app.render.renderer import Renderer

F32 = npt.NDArray[np.float32]


@dataclass
class Frame:
    """One case drawn both ways."""

    case: Case
    gpu: F32  # (H, W, 3) float32, clamped unless the case says otherwise
    gpu_u8: npt.NDArray[np.uint8]
    ref: reference.ReferenceImage
    mask: BoolArray  # the pixels compared


@dataclass(frozen=True)
class CaseResult:
    name: str
    max_error: float
    tolerance: float
    nan_inf: int  # GPU pixels with a NaN or Inf channel (float32 frame), plus the reference's
    speckles: int
    u8_off: int  # compared 8-bit pixels further off than 1 level + 255 · tolerance
    overexposed: int  # compared pixels with some channel at 255
    coverage: float
    problems: tuple[str, ...]

    @property
    def passed(self) -> bool:
        return not self.problems


@dataclass(frozen=True)
class SweepResult:
    name: str
    quantity: str
    values: tuple[float, ...]
    measured: tuple[float, ...]
    expectation: str
    problem: str | None

    @property
    def passed(self) -> bool:
        return self.problem is None


def draw(renderer: Renderer, case: Case) -> Frame:
    w, h = case.size
    scene = case.scene
    if case.mesh is not None:
        given = _given_mesh_renderer(renderer, case.mesh)
        gpu = given.render_image(scene, w, h, dtype="f32", clamp=case.clamp)
        gpu_u8 = given.render_image(scene, w, h, dtype="u8")
    else:
        gpu = renderer.render_image(scene, w, h, dtype="f32", clamp=case.clamp)
        gpu_u8 = renderer.render_image(scene, w, h, dtype="u8")
    with np.errstate(all="ignore"):  # an unguarded case may divide by zero: counted below
        ref = reference.render(scene, w, h, clamp=case.clamp, mesh=case.mesh)
    mask = ref.interior(margin=1)
    if scene.shading.frequency is Frequency.FLAT:
        # Vertex snapping may hand a pixel within 1/100 pixel of an edge to
        # the neighbouring triangle (tests/test_gpu_vs_reference.py).
        mask &= ref.edge_distance > 1e-2
    return Frame(case, gpu, gpu_u8, ref, mask)


class _GivenMesh:
    """The mesh every object of a mesh-input case is drawn with (the renderer
    only generates well-formed meshes; these cases need broken ones)."""

    def __init__(self, mesh: meshes.MeshData) -> None:
        self.mesh = mesh

    def __call__(self, obj: SceneObject, flat: bool) -> meshes.MeshData:
        return self.mesh


# One per base renderer (so per context), kept for the renderer's life; its
# programs and framebuffers serve every given mesh.
_GIVEN: weakref.WeakKeyDictionary[Renderer, tuple[Renderer, _GivenMesh]] = \
    weakref.WeakKeyDictionary()


def _given_mesh_renderer(renderer: Renderer, mesh: meshes.MeshData) -> Renderer:
    given = _GIVEN.get(renderer)
    if given is None:
        source = _GivenMesh(mesh)
        given = _GIVEN[renderer] = (Renderer(renderer.ctx, mesh_source=source), source)
    given[1].mesh = mesh
    return given[0]


def measure(frame: Frame) -> CaseResult:
    case, gpu, ref, mask = frame.case, frame.gpu.astype(np.float64), frame.ref, frame.mask
    problems: list[str] = []
    bad_gpu = ~np.isfinite(gpu).all(axis=-1)
    bad_ref = ~np.isfinite(ref.color).all(axis=-1)
    nan_inf = int(bad_gpu.sum() + bad_ref.sum())
    if nan_inf:
        problems.append(f"{int(bad_gpu.sum())} NaN/Inf GPU pixels, {int(bad_ref.sum())} reference")
    coverage = float(mask.mean())
    if coverage < case.min_coverage:
        problems.append(f"only {coverage:.1%} of the frame compared")

    clean = np.where(np.isfinite(gpu), gpu, 0.0)
    truth = np.where(np.isfinite(ref.color), ref.color, 0.0)
    diff = np.abs(clean - truth)
    if not case.clamp:
        diff = diff / np.maximum(1.0, np.abs(truth))  # relative where I > 1
    diff[bad_gpu | bad_ref] = np.inf
    err = diff.max(axis=-1)[mask]
    max_error = float(err.max()) if err.size else 0.0
    if max_error > case.tolerance:
        problems.append(f"max error {max_error:.2e} > {case.tolerance:.2e}")
    if case.highlight is not None:
        # Per pixel, at each one's own value: a scalar set by the peak would
        # let the tail (where a wrong n shows most) be off by the peak's error.
        beyond = (np.abs(clean - truth) > highlight_bound(case.highlight, truth)).any(axis=-1)
        beyond_pow = int((beyond & ~(bad_gpu | bad_ref))[mask].sum())
        if beyond_pow:
            problems.append(f"{beyond_pow} pixels beyond pow's float32 bound at their value")

    # Unclamped frames are compared relative to max(1, I), speckles too.
    scale = np.ones_like(truth) if case.clamp else np.maximum(1.0, np.abs(truth))
    level = max(SPECKLE_LEVEL, 2.0 * case.tolerance)
    speckles = int(_speckles(clean / scale, truth / scale, mask, level).sum())
    if speckles:
        problems.append(f"{speckles} speckles")

    u8_off, overexposed = 0, 0
    if case.clamp:
        allowed = 1 + math.floor(255.0 * case.tolerance)
        with np.errstate(invalid="ignore"):  # a NaN reference pixel: counted above
            ref_u8 = ref.to_u8()
        off = np.abs(frame.gpu_u8.astype(int) - ref_u8.astype(int)).max(axis=-1)
        u8_off = int((off[mask] > allowed).sum())
        if u8_off:
            problems.append(f"{u8_off} 8-bit pixels off by more than {allowed}")
        overexposed = int((frame.gpu_u8 == 255).any(axis=-1)[mask].sum())
    return CaseResult(case.name, max_error, case.tolerance, nan_inf, speckles, u8_off,
                      overexposed, coverage, tuple(problems))


def _speckles(gpu: np.ndarray, ref: np.ndarray, mask: BoolArray, level: float) -> BoolArray:
    """Compared pixels far (in some channel) from the median of their 3x3
    neighbourhood and from the reference: an isolated wrong pixel. A real
    one-pixel highlight is near the reference and is not counted."""
    h, w, _ = gpu.shape
    padded = np.pad(gpu, ((1, 1), (1, 1), (0, 0)), mode="edge")
    stack = np.stack([padded[dy : dy + h, dx : dx + w] for dy in range(3) for dx in range(3)])
    median = np.median(stack, axis=0)
    isolated = (np.abs(gpu - median) > level).any(axis=-1)
    wrong = (np.abs(gpu - ref) > level).any(axis=-1)
    speckle: BoolArray = isolated & wrong & mask
    return speckle


def run_sweep(sweep: Sweep, frames: Sequence[Frame]) -> SweepResult:
    measured = tuple(sweep.measure(frames))
    return SweepResult(sweep.name, sweep.quantity, sweep.values, measured, sweep.expectation,
                       sweep.expect(sweep.values, measured))


@dataclass(frozen=True)
class Report:
    cases: tuple[CaseResult, ...]
    sweeps: tuple[SweepResult, ...]

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.cases) and all(s.passed for s in self.sweeps)


def run_catalogue(renderer: Renderer, cat: Catalogue | None = None) -> Report:
    cat = cat or catalogue()
    cases = [measure(draw(renderer, c)) for c in cat.cases]
    sweeps = []
    for sweep in cat.sweeps:
        frames = [draw(renderer, c) for c in sweep.cases]
        cases.extend(measure(f) for f in frames)
        sweeps.append(run_sweep(sweep, frames))
    return Report(tuple(cases), tuple(sweeps))


def format_report(report: Report) -> str:
    name_w = max(len(c.name) for c in report.cases)
    head = (f"{'case':<{name_w}}  {'max error':>9}  {'tolerance':>9}  {'NaN/Inf':>7}  "
            f"{'speckles':>8}  {'u8 off':>6}  {'overexp':>7}  verdict")
    lines = [head, "-" * len(head)]
    for c in report.cases:
        verdict = "pass" if c.passed else "FAIL: " + "; ".join(c.problems)
        lines.append(
            f"{c.name:<{name_w}}  {c.max_error:9.2e}  {c.tolerance:9.2e}  {c.nan_inf:7d}  "
            f"{c.speckles:8d}  {c.u8_off:6d}  {c.overexposed:7d}  {verdict}"
        )
    lines.append("")
    for s in report.sweeps:
        pairs = ", ".join(f"{v:g}: {m:.3g}" for v, m in zip(s.values, s.measured, strict=False))
        verdict = "pass" if s.passed else f"FAIL: {s.problem}"
        lines.append(f"sweep {s.name}: {s.quantity} {s.expectation}")
        lines.append(f"  {pairs}")
        lines.append(f"  {verdict}")
    failed = sum(not c.passed for c in report.cases) + sum(not s.passed for s in report.sweeps)
    total = len(report.cases) + len(report.sweeps)
    lines.append("")
    lines.append(f"{total - failed} of {total} pass" + ("" if not failed else f"; {failed} FAIL"))
    return "\n".join(lines)


def run_check(out: TextIO = sys.stdout) -> int:
    from app.render.context import headless_context

    # Released with the process, with the renderer _given_mesh_renderer made.
    report = run_catalogue(Renderer(headless_context()))
    print(format_report(report), file=out)
    return 0 if report.passed else 1
