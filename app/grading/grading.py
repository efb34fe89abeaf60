"""One submission graded: its functions in the lab's shaders, every scene of
the exercise rendered in float32 and held against the float64 reference.

Runs in the child process (app.grading.worker) with its own GL context: a
student's endless loop can only hang that process, which the parent kills.
The result is plain data (JSON), per check (a term or a light) and per scene:
the largest error and the RMSE in 8-bit levels, the share of covered pixels
over the tolerance, pass or fail, and for a failure an example pixel with
its inputs (N, L, V, expected and actual) from app.teaching.probe.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

from app.arrays import vec_text
from app.grading import submission
from app.grading.catalogue import Check, Exercise
from app.model.scene import Scene
from app.reference import render as reference
from app.render.programs import ShaderCompileError
from app.render.source import Substitution

PICTURE_SCALE = 1.5  # the GUI's pictures, relative to the graded renders
LEVELS = 255.0  # errors are in 8-bit levels: 1 = one step of the 8-bit frame


@dataclass
class Example:
    """A pixel that fails, with what went into it."""

    x: int
    y: int
    N: list[float]
    L: list[float]
    V: list[float]
    expected: list[float]
    actual: list[float]
    # Whose L it is, and the numbers that shape its light there: "light 1, spot:
    # d 2.31, kc 1, kl 0.2, kq 0.1, att 0.41; c 0.93, cos cutoff 0.91, p 4; n 16, local viewer".
    light: str = ""


@dataclass
class SceneResult:
    check: str
    scene: str
    max_error: float  # 8-bit levels; inf for NaN or infinity
    rmse: float
    share_over: float  # of the covered pixels
    passed: bool
    example: Example | None = None
    heatmap: str | None = None
    detail: str | None = None  # a direct probe's call, what came back and what was expected


@dataclass
class Grade:
    """What `lightlab grade` reports for one file and one exercise."""

    file: str
    exercise: str
    status: str  # "pass", "fail", "refused", "compile error", "timed out", "crashed"
    message: str = ""  # one line: why refused / the first compile error / the wrong term
    errors: list[str] = field(default_factory=list)  # compile errors, one line each
    results: list[SceneResult] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        return self.status == "pass"

    def failing_checks(self) -> list[str]:
        out: list[str] = []
        for r in self.results:
            if not r.passed and r.check not in out:
                out.append(r.check)
        return out

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Grade:
        results = []
        for r in data.get("results", []):
            example = Example(**r["example"]) if r.get("example") else None
            results.append(SceneResult(**{**r, "example": example}))
        return cls(**{**data, "results": results})


@dataclass
class Renders:
    """One scene of one check: the student's picture and the reference (unclamped)."""

    scene: Scene
    student: np.ndarray  # (H, W, 3) float32 from the GPU
    expected: np.ndarray  # (H, W, 3) float64
    covered: np.ndarray  # (H, W) pixels both renderers agree are inside one object


def grade(exercise: Exercise, text: str, file: str, *, heatmaps: Path | None = None,
          seed: int | None = None, keep: list[Renders] | None = None,
          ctx: moderngl.Context | None = None, pictures: list[Renders] | None = None) -> Grade:
    """Grade `text` (the file's contents, named `file` in messages) in this
    process, on `ctx` or a headless context of its own. In-process grading
    trusts the text: untrusted files go through app.grading.runner.
    `pictures` receives each shown scene whole (every term), for the GUI."""
    expected = {f.name: f.signature for f in exercise.functions}
    try:
        text = submission.normalise(text, file)  # the one reading every step below uses
        submission.check(text, file, expected)
    except submission.SubmissionError as e:
        return Grade(file, exercise.name, "refused", str(e))
    verdict = read_functions(exercise, text, file)
    if verdict is not None:
        return verdict
    from app.render.context import headless_context
    from app.render.renderer import Renderer

    renderer = Renderer(ctx or headless_context())
    renderer.programs.substitute = Substitution(exercise.names, text, file)
    out = Grade(file, exercise.name, "pass")
    try:
        graded = _grade_scenes(renderer, exercise, out, file, heatmaps, seed, keep)
        if pictures is not None and graded.status in ("pass", "fail"):
            for _, scene in exercise.scenes(generated=0):
                pictures.append(render_pair(renderer, exercise, scene, PICTURE_SCALE))
        return graded
    finally:
        renderer.release()


def read_functions(exercise: Exercise, text: str, file: str) -> Grade | None:
    """The student's functions read by the reference GLSL front end, in the
    shader the grader compiles (app.grading.glsl_ast): a compile error located
    at their line, or a refusal (a signature, a call the exercise does not
    allow, recursion); None when every rule holds."""
    from app.grading import glsl_ast
    from app.model.variants import variant_for
    from app.render.source import ShaderSourceError, assemble

    defines = variant_for(exercise.scene, clamp=False).defines()
    try:
        lab = assemble("mesh.frag", defines)
        theirs = assemble("mesh.frag", defines,
                          substitute=Substitution(exercise.names, text, file))
        lab_tree, their_tree = glsl_ast.parse(lab.text), glsl_ast.parse(theirs.text)
    except glsl_ast.GlslToolMissingError as e:
        return Grade(file, exercise.name, "crashed", str(e))
    except ShaderSourceError as e:
        return Grade(file, exercise.name, "refused", f"{file}: {e}")
    string = len(theirs.files) - 1 - theirs.files[::-1].index(file)
    errors = [f"{file}:{line}: {message}" for s, line, message in their_tree.errors
              if s == string]
    if errors:
        return Grade(file, exercise.name, "compile error", errors[0], errors=errors)
    found = glsl_ast.problems(lab_tree, their_tree, string, exercise.names, exercise.callable,
                              file)
    if found:
        return Grade(file, exercise.name, "refused", found[0], errors=found)
    return None


def _grade_scenes(renderer: Any, exercise: Exercise, out: Grade, file: str,
                  heatmaps: Path | None, seed: int | None, keep: list[Renders] | None) -> Grade:
    try:
        for scene_name, base in exercise.scenes(seed=seed):
            for check in exercise.checks:
                renders = render_pair(renderer, exercise, exercise.check_scene(base, check))
                if keep is not None:
                    keep.append(renders)
                out.results.append(measure(exercise, check, scene_name, renders, heatmaps,
                                           heatmap_stem(file)))
    except ShaderCompileError as e:
        out.status = "compile error"
        out.errors = compile_errors(str(e), file)
        out.message = out.errors[0] if out.errors else str(e).splitlines()[0]
        out.results = []
        return out
    # Every picture right: what no picture can show is probed directly (a wrong
    # picture already names its term, with an example pixel).
    if not out.failing_checks():
        for miss in probe_misses(renderer, exercise, file):
            out.results.append(SceneResult(f"{miss.function}()", f"probe: {miss.case.condition}",
                                           math.inf, math.inf, 1.0, False, detail=miss.text()))
    failing = out.failing_checks()
    if failing:
        out.status = "fail"
        out.message = describe_failure(out)
    return out


def heatmap_stem(file: str) -> str:
    """The start of a submission's heat maps' names: its name, and a hash of its
    whole path, so a/x.glsl and b/x.glsl in one class never share a picture,
    and a rerun writes the same names (replacing its own)."""
    import hashlib
    import os

    digest = hashlib.sha1(os.path.abspath(file).encode("utf-8", "replace")).hexdigest()[:8]
    return f"{Path(file).stem}-{digest}"


def probe_misses(renderer: Any, exercise: Exercise, file: str) -> list[Any]:
    """The student's functions on app.grading.probes' chosen inputs, on the GPU
    (shaders/probe.frag), against the reference's functions: each case missed."""
    from app.grading import probes
    from app.model.variants import variant_for
    from app.render.function_probe import evaluate
    from app.render.source import assemble

    substitute = renderer.programs.substitute
    defines = variant_for(exercise.scene, clamp=False).defines()
    vertex = assemble("composite.vert", {}).text
    uniforms = {"u_shininess": float(exercise.scene.objects[0].material.shininess)}
    misses: list[Any] = []
    for name, probe in probes.probes_for(exercise).items():
        fragment = assemble("probe.frag", {**defines, "PROBE": probe.code},
                            substitute=substitute).text
        got = evaluate(renderer.ctx, vertex, fragment, probes.pack(probe.cases), uniforms)
        misses += probes.compare(name, probe, got)
    return misses


def render_pair(renderer: Any, exercise: Exercise, scene: Scene, scale: float = 1.0) -> Renders:
    size = round(exercise.size * scale)
    student = renderer.render_image(scene, size, size, dtype="f32", clamp=False)
    ref = reference.render(scene, size, size, clamp=False)
    return Renders(scene, student, ref.color, ref.interior(1))


def measure(exercise: Exercise, check: Check, scene_name: str, r: Renders,
            heatmaps: Path | None, stem: str = "submission") -> SceneResult:
    with np.errstate(invalid="ignore", over="ignore"):
        diff = np.abs(r.student.astype(np.float64) - r.expected) * LEVELS
    diff = np.where(np.isfinite(diff), diff, np.inf)  # NaN: as wrong as can be
    per_pixel = diff.max(axis=-1)[r.covered]
    if per_pixel.size == 0:
        return SceneResult(check.name, scene_name, 0.0, 0.0, 0.0, True)
    over = per_pixel > exercise.tolerance
    share = float(over.mean())
    finite = np.where(np.isfinite(per_pixel), per_pixel, 1e6)
    result = SceneResult(
        check=check.name, scene=scene_name, max_error=float(per_pixel.max()),
        rmse=float(math.sqrt(float(np.mean(finite ** 2)))), share_over=share,
        passed=share <= exercise.max_share)
    if not result.passed:
        result.example = example_pixel(r, diff, check)
        if heatmaps is not None:
            name = f"{stem}-{check.name.replace(' ', '-')}-{scene_name}.png"
            result.heatmap = str(write_heatmap(heatmaps / name, exercise, r, diff))
    return result


def example_pixel(r: Renders, diff: np.ndarray, check: Check | None = None) -> Example | None:
    """The worst covered pixel, with its N, L, V from the reference's probe, and
    the light of the check that failed, named, with its parameters."""
    from app.teaching.probe import probe

    worst = np.where(r.covered, diff.max(axis=-1), -1.0)
    y, x = np.unravel_index(int(np.argmax(worst)), worst.shape)
    h, w = worst.shape
    p = probe(r.scene, w, h, x + 0.5, y + 0.5)
    light_n = light_l = view = [math.nan] * 3
    named = ""
    if p is not None:
        view = list(p.at_pixel.view)
        light_n = list(p.at_pixel.normal)
        # The check's own light: the others are dark in it (intensity 0). A
        # check of the ambient term alone has no light to point at.
        lit = [lp for lp in p.at_pixel.lights if r.scene.lights[lp.index].intensity > 0.0]
        only_ambient = check is not None and set(check.terms) == {"ambient"}
        if lit and not only_ambient:
            light_l = list(lit[0].L)
            named = _light_words(r.scene, lit[0])
        elif only_ambient:
            named = "ambient: no L (ka Ia, and each light's ka La times its attenuation)"
    return Example(int(x), int(y), _round(light_n), _round(light_l), _round(view),
                   _round(r.expected[y, x]), _round(r.student[y, x]), named)


def _light_words(scene: Scene, lp: Any) -> str:
    """'light 1, spot: d 2.31, kc 1, kl 0.2, kq 0.1, att 0.41, c 0.93, cos cutoff 0.91,
    p 4; n 16, local viewer': what the student needs to redo that pixel by hand."""
    light = scene.lights[lp.index]
    parts = []
    if lp.distance is not None:
        kc, kl, kq = light.attenuation
        parts.append(f"d {lp.distance:.3g}, kc {kc:.3g}, kl {kl:.3g}, kq {kq:.3g}, "
                     f"att {lp.attenuation:.3g}")
    if lp.spot_angle is not None:
        c, cutoff = (math.cos(math.radians(a)) for a in (lp.spot_angle, light.spot_cutoff))
        parts.append(f"c {c:.4g}, cos cutoff {cutoff:.4g}, p {light.spot_exponent:.3g}")
    shininess = scene.objects[0].material.shininess if scene.objects else 0.0
    viewer = "local viewer" if scene.shading.local_viewer else "infinite viewer"
    head = f"light {lp.index}, {light.type.value}"
    return f"{head}: {'; '.join(parts)}; n {shininess:.3g}, {viewer}" if parts else \
        f"{head}; n {shininess:.3g}, {viewer}"


def write_heatmap(path: Path, exercise: Exercise, r: Renders, diff: np.ndarray) -> Path:
    """The reference dimmed to grey, the pixels over tolerance from red (just over)
    to yellow (ten times over), enlarged so a pixel can be seen."""
    from PIL import Image

    from app.files import png_bytes, write_file

    grey = np.clip(r.expected, 0.0, 1.0).mean(axis=-1) * 0.5
    img = np.repeat(grey[..., None], 3, axis=-1)
    err = diff.max(axis=-1)
    over = r.covered & (err > exercise.tolerance)
    level = np.clip(np.log10(np.where(over, err, 1.0) / exercise.tolerance), 0.0, 1.0)
    img[over] = np.stack([np.ones_like(level[over]), level[over], np.zeros_like(level[over])], -1)
    pixels = (img * 255).astype(np.uint8)
    image = Image.fromarray(pixels, "RGB").resize(
        (pixels.shape[1] * 4, pixels.shape[0] * 4), Image.Resampling.NEAREST)
    # The lab's mark (a lightlab- text chunk): a rerun knows the picture as its own.
    write_file(path, png_bytes(np.asarray(image), {"lightlab-file": f"heat map: {path.name}"}))
    return path


def compile_errors(log: str, file: str) -> list[str]:
    """The compiler's errors, one line each: 'file:line: message'."""
    out: list[str] = []
    for line in log.splitlines():
        line = line.strip()
        if "error" not in line.lower():
            continue
        parts = line.split(":", 3)
        # "file:LINE:COL: error: message" after the program cache located it.
        if len(parts) == 4 and parts[1].isdigit() and parts[2].strip().isdigit():
            line = f"{parts[0]}:{parts[1]}: {parts[3].strip()}"
        if line not in out:
            out.append(line)
    mine = [line for line in out if line.startswith(f"{file}:")]
    return mine or out[:5]


def describe_failure(g: Grade) -> str:
    """One line: which terms are wrong, with the worst example pixel's numbers."""
    failing = g.failing_checks()
    worst = max((r for r in g.results if not r.passed), key=lambda r: r.share_over)
    text = f"wrong: {', '.join(failing)}"
    if worst.detail is not None:
        text += f" ({worst.detail})"
    elif worst.example is not None:
        e = worst.example
        whose = f", {e.light}" if e.light else ""
        text += (f" (e.g. {worst.scene} pixel {e.x},{e.y}{whose}: N={vec_text(e.N)} "
                 f"L={vec_text(e.L)} V={vec_text(e.V)} expected {vec_text(e.expected)} "
                 f"got {vec_text(e.actual)})")
    return text


def _round(v: Any) -> list[float]:
    return [round(float(c), 4) if math.isfinite(float(c)) else float(c) for c in v]
