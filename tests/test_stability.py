"""The stability catalogue (app.measure.catalogue), as `lightlab check` runs it,
and the checks that make its verdicts mean something."""

from __future__ import annotations

import dataclasses
import io
import itertools
import math
import re
from pathlib import Path

import moderngl
import numpy as np
import pytest

from app import cli
from app.geometry import meshes
from app.measure import catalogue as cat
from app.measure import check
from app.reference import render as reference
from app.reference import terms
from app.render.features import constants
from app.render.renderer import Renderer
from tests.conftest import ROOT

CATALOGUE = cat.catalogue()
CASES = {c.name: c for c in CATALOGUE.cases}
SWEEPS = {s.name: s for s in CATALOGUE.sweeps}


def test_the_catalogue_holds_the_issue_cases() -> None:
    names = {c.name for c in CATALOGUE.all_cases()}
    assert len(names) == len(CATALOGUE.all_cases()), "case names must be unique"
    for n in cat.SHININESS:
        assert f"shininess {n:g}" in names
    assert {"terminator N·L=+1e-07", "terminator N·L=-1e-07", "point light at 1e+06",
            "spot cutoff 0", "spot cutoff 90", "8 lights at full intensity"} <= names


@pytest.mark.parametrize("name", sorted(CASES))
def test_case(renderer: Renderer, name: str) -> None:
    result = check.measure(check.draw(renderer, CASES[name]))
    assert result.passed, "; ".join(result.problems)
    assert result.nan_inf == 0 and result.speckles == 0


@pytest.mark.parametrize("name", sorted(SWEEPS))
def test_sweep(renderer: Renderer, name: str) -> None:
    sweep = SWEEPS[name]
    frames = [check.draw(renderer, c) for c in sweep.cases]
    for f in frames:
        result = check.measure(f)
        assert result.passed, f"{result.name}: {'; '.join(result.problems)}"
    outcome = check.run_sweep(sweep, frames)
    assert outcome.passed, outcome.problem


def test_overexposure_is_counted(renderer: Renderer) -> None:
    result = check.measure(check.draw(renderer, CASES["8 lights at full intensity"]))
    # Eight lights of 1e6 saturate every compared pixel of the floor.
    assert result.overexposed == round(result.coverage * 96 * 96)
    dark = check.measure(check.draw(renderer, CASES["intensity 1e-8"]))
    assert dark.overexposed == 0


def test_reference_point_light_converges_to_the_sun() -> None:
    """In float64 the difference is the geometry alone: r / D, a decade per decade."""
    sweep = SWEEPS["point -> directional"]
    *points, sun = (reference.render(c.scene, 64, 64) for c in sweep.cases)
    mask = sun.interior()
    diffs = [float(np.abs(p.color - sun.color)[mask].max()) for p in points]
    assert all(b < a / 8 for a, b in itertools.pairwise(diffs)), diffs


# ---------------------------------------------------------------- the checks can fail


def _frame(renderer: Renderer, name: str) -> check.Frame:
    return check.draw(renderer, CASES[name])


def test_a_nan_pixel_fails(renderer: Renderer) -> None:
    frame = _frame(renderer, "every light off")
    frame.gpu[10, 10, 1] = np.nan
    frame.gpu[11, 30, 0] = np.inf
    result = check.measure(frame)
    assert result.nan_inf == 2 and not result.passed


def test_an_isolated_wrong_pixel_is_a_speckle(renderer: Renderer) -> None:
    frame = _frame(renderer, "every light off")
    y, x = np.argwhere(frame.mask)[len(np.argwhere(frame.mask)) // 2]
    frame.gpu[y, x] = 1.0
    result = check.measure(frame)
    assert result.speckles == 1 and not result.passed


def test_the_unguarded_attenuation_is_caught(
    renderer: Renderer, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without the floor, kc = 0 at d = 0 is 1/0 = inf, times kd's zero blue: NaN."""
    monkeypatch.setattr(terms, "ATTENUATION_MIN_DENOMINATOR", 0.0)
    result = check.measure(_frame(renderer, "light on a vertex (d = 0, kc = 0)"))
    assert result.nan_inf > 0 and not result.passed


def test_sweep_expectations_reject_wrong_behaviour() -> None:
    n = cat.SHININESS
    assert cat.shrinks(n, [9, 9, 9, 9, 9, 5, 6, 1]) is not None  # grows once
    assert cat.shrinks(n, [9, 9, 9, 9, 9, 5, 2, 0]) is not None  # vanished
    assert cat.shrinks(n, [9, 9, 9, 9, 9, 5, 2, 2]) is not None  # stopped shrinking
    s = cat.TERMINATOR
    assert cat.continuous_rising(s, [0.0, 0.0, 0.0, 0.5, 0.5, 1.0, 1.0]) is not None  # jump
    assert cat.continuous_rising(s, [0.0, 0.0, 0.0, 0.0, 0.1, 0.05, 1.0]) is not None  # falls
    d = cat.DISTANCES
    assert cat.converges(d, [1e-1, 1e-2, 1e-2, 1e-3, 1e-4, 1e-5]) is not None  # stalls
    assert cat.converges(d, [1e-1, 1e-2, 1e-3, 1e-4, 1e-4, 1e-4]) is not None  # floor too high
    h = cat.HEIGHTS
    assert cat.shrinks_to_nothing(h, [10, 5, 6, 1, 0]) is not None
    assert cat.shrinks_to_nothing(h, [10, 5, 2, 1, 1]) is not None


def test_tolerance_grows_with_the_exponent() -> None:
    assert cat.pow_error(0.0) == 0.0
    u = cat.U32
    per_n = math.log(2.0) * 2.0**-21 + 8.0 * u  # log2's absolute error and x's, times n
    rest = (7.0 + 4.0 / math.log(2.0)) * u / math.e + 10.0 * u
    for n in (1.0, 128.0, 1e4, 1e5):
        assert cat.pow_error(n) == pytest.approx(n * per_n + rest, rel=1e-12)
    assert cat.pow_error(1e5) == pytest.approx(0.0807, abs=1e-4)  # was 0.095 (n·2^-20)
    assert cat.pow_error(1e7) == 1.0  # never more than the term itself


def test_the_pow_bound_cannot_swallow_a_one_percent_change_of_n() -> None:
    """A 1 % change of n moves ln y by 1 % of |ln y|. The bound's own growth
    with |ln y| is at most 32 u per unit (2e-6, 5000 times less: 13 u from t
    and exp2, the rest x's error over a smaller x), while its part that grows
    with n is the same at every value; so from |ln y| = 10 on at n = 1e5 (y
    below 5e-5 of the peak), and sooner at smaller n, the change is larger
    than the whole bound: no tolerance of this form can hide it there."""
    ln_y = -np.geomspace(1e-3, 80.0, 400)
    for n in (128.0, 1e3, 1e4, 1e5):
        rel = cat.pow_relative_error(n, ln_y)
        growth = (rel - cat.pow_relative_error(n, 0.0)) / -ln_y
        assert growth.max() < 32.0 * cat.U32
        shows = 0.01 * -ln_y > rel
        assert shows[-ln_y >= 10.0].all(), n
    # Per pixel (vertex snapping counted too), at n = 1e5: at |ln y| = 20 the
    # 1 % change is 20 % while the bound is about 15 %.
    h = cat.Highlight(1e5, 2e-3)
    y = math.exp(-20.0)
    assert float(cat.highlight_bound(h, y)) < 0.2 * y * 0.8


def test_pow_on_exact_float32_inputs_is_within_the_bound(renderer: Renderer) -> None:
    """The bound's premise, on this GPU: GLSL's pow of a float32 x given
    exactly (no error in x) against float64's x^n of the same x, for y from 1
    down to e^-80; and log2's error near 1 is absolute (2^-21 at most), not
    relative (issue 27 measured 3.1 u absolute, 73 % relative at 1 - 1 ulp)."""
    from app.render.function_probe import evaluate
    from app.render.source import assemble

    vertex = assemble("composite.vert", {}).text
    fragment = """#version 330 core
uniform sampler2D u_inputs;
out vec4 f_value;
void main() {
    vec4 a = texelFetch(u_inputs, ivec2(int(gl_FragCoord.x), 0), 0);
    f_value = vec4(pow(a.x, a.y), log2(a.x), 0.0, 0.0);
}
"""
    rng = np.random.default_rng(27)
    for n in (1.0, 30.0, 1e3, 1e5):
        ln_y = -np.concatenate([rng.uniform(0.0, 80.0, 3000), rng.uniform(0.0, 1e-3, 1000)])
        x = np.exp(ln_y / n).astype(np.float32)
        args = np.zeros((1, x.size, 4), np.float32)
        args[0, :, 0], args[0, :, 1] = x, np.float32(n)
        got = evaluate(renderer.ctx, vertex, fragment, args).astype(np.float64)
        xd = x.astype(np.float64)
        truth = xd ** float(np.float32(n))
        rel = np.abs(got[:, 0] - truth) / truth
        bound = cat.pow_relative_error(n, np.log(truth), x_error=0.0)
        assert (rel <= bound).all(), (n, float((rel / bound).max()))
        near = (xd >= 0.5) & (xd <= 2.0)
        assert np.abs(got[near, 1] - np.log2(xd[near])).max() <= cat.LOG2_ABS_ERROR


def test_one_percent_more_shininess_at_1e5_fails_the_highlight(renderer: Renderer) -> None:
    """Negative control for the per-pixel bound: the n = 1e5 highlight drawn
    with n = 1.01e5 against the reference at 1e5. Its largest error (5e-3) is
    below the honest frame's own (6.6e-3 at the peak, where float32 leaves
    x^n 8 % uncertain), so no scalar tolerance the honest frame passes can
    see it; per pixel, the tail shows it."""
    case = SWEEPS["highlight vs shininess"].cases[-1]
    assert case.highlight is not None and case.highlight.exponent == 1e5
    honest = check.draw(renderer, case)
    assert check.measure(honest).passed
    obj = case.scene.objects[0]
    shinier = dataclasses.replace(case.scene, objects=(dataclasses.replace(
        obj, material=dataclasses.replace(obj.material, shininess=1.01e5)),))
    w, h = case.size
    gpu = renderer.render_image(shinier, w, h, dtype="f32", clamp=case.clamp)
    wrong = dataclasses.replace(honest, gpu=gpu,
                                gpu_u8=renderer.render_image(shinier, w, h, dtype="u8"))
    result = check.measure(wrong)
    assert result.max_error < case.tolerance, "the scalar alone lets it pass"
    beyond = [p for p in result.problems if "pow's float32 bound" in p]
    assert beyond and int(beyond[0].split()[0]) > 1000, result.problems


def _pow_guarded_on_gpu(renderer: Renderer, x: np.ndarray, n: float,
                        tmp: Path) -> np.ndarray:
    """shaders/lighting.glsl's pow_guarded(x, n), evaluated on the GPU."""
    from app.model.scene import Scene
    from app.model.variants import variant_for
    from app.render.function_probe import evaluate
    from app.render.source import assemble
    from app.resources import shaders_path

    (tmp / "lighting.glsl").write_text((shaders_path() / "lighting.glsl").read_text())
    (tmp / "pow_probe.frag").write_text("""#version 330 core
#include "lighting.glsl"
uniform sampler2D u_inputs;
out vec4 f_value;
void main() {
    vec4 a = texelFetch(u_inputs, ivec2(int(gl_FragCoord.x), 0), 0);
    f_value = vec4(pow_guarded(a.x, a.y), 0.0, 0.0, 0.0);
}
""")
    fragment = assemble("pow_probe.frag", variant_for(Scene(), clamp=False).defines(),
                        root=tmp).text
    args = np.zeros((1, x.size, 4), np.float32)
    args[0, :, 0], args[0, :, 1] = x, np.float32(n)
    vertex = assemble("composite.vert", {}).text
    return evaluate(renderer.ctx, vertex, fragment, args)[:, 0].astype(np.float64)


def test_the_gpu_caps_a_cosine_rounded_above_one(renderer: Renderer, tmp_path: Path) -> None:
    """pow_guarded's min(x, 1): a cosine 1 to 64 ulps above 1 is raised as 1
    is, bit for bit (min gives exactly 1.0), so x^n never exceeds 1^n. Without
    the cap, 1 + 1 ulp at n = 1e5 gives 1.012 (mutants #11 and #12, issue 27)."""
    one = np.float32(1.0)
    above = [one]
    for _ in range(64):
        above.append(np.nextafter(above[-1], np.float32(2.0)))
    x = np.array(above, np.float32)
    for n in (1e3, 1e5):
        got = _pow_guarded_on_gpu(renderer, x, n, tmp_path)
        assert (got[1:] == got[0]).all(), (n, got[:4])
        # GLSL allows log2(1) an error of 2^-21, so 1^n itself is within
        # exp2(n·2^-21) of 1; llvmpipe's log2(1) is 0 exactly.
        assert abs(got[0] - 1.0) <= math.expm1(n * cat.LOG2_ABS_ERROR * math.log(2.0))


# ---------------------------------------------------------------- mesh input


def test_broken_normals_are_repaired_with_notes() -> None:
    broken = cat.broken_normals()
    fixed, notes = meshes.repair(broken)
    assert len(notes) == 2 and all(note.startswith("mesh: ") for note in notes)
    length = np.linalg.norm(fixed.normals, axis=1)
    np.testing.assert_allclose(length, 1.0, atol=1e-12)
    # The sphere's smooth normal is its position: the face mean is close to it.
    cosine = np.sum(fixed.normals * fixed.positions, axis=1)
    assert cosine.min() > 0.99
    with pytest.warns(meshes.MeshInputWarning) as record:
        meshes.repaired(broken)
    assert [str(w.message) for w in record] == list(notes)


def test_degenerate_triangles_are_dropped() -> None:
    mesh = cat.with_degenerate_triangles()
    fixed, notes = meshes.repair(mesh)
    assert len(fixed.triangles) == len(mesh.triangles) - 80
    assert "dropped 80 degenerate" in notes[0]


def test_generated_meshes_pass_unchanged() -> None:
    for kind in meshes.MESH_KINDS:
        mesh = meshes.build_mesh(kind, meshes.MIN_RESOLUTION[kind] + 2)
        assert meshes.repair(mesh) == (mesh, ())


def test_non_finite_positions_are_rejected() -> None:
    good = meshes.build_mesh("cube", 1)
    positions = np.array(good.positions)
    positions[3, 1] = np.inf
    with pytest.raises(ValueError, match="1 vertex positions are not finite"):
        meshes.repair(meshes.MeshData(positions, good.normals, good.triangles), "cube")


# ---------------------------------------------------------------- lightlab check


def test_check_is_a_command(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(check, "run_check", lambda *_: 7)
    assert cli.main(["check"]) == 7  # `lightlab check` runs the check, with its status


def test_check_exits_non_zero_on_a_failure(monkeypatch: pytest.MonkeyPatch,
                                           gl_context: moderngl.Context) -> None:
    impossible = dataclasses.replace(CASES["every light off"], name="impossible", tolerance=-1.0)
    monkeypatch.setattr(check, "catalogue", lambda: cat.Catalogue(cases=(impossible,)))
    # The session's context: a second standalone one would become current and
    # leave every later test drawing into it with the first one's objects.
    from app.render import context

    monkeypatch.setattr(context, "headless_context", lambda: gl_context)
    out = io.StringIO()
    assert check.run_check(out) == 1
    table = out.getvalue()
    assert "impossible" in table and "FAIL: max error" in table
    assert table.splitlines()[0].split()[:3] == ["case", "max", "error"]


# ---------------------------------------------------------------- the guards, in both codes


def _glsl_function(name: str) -> str:
    text = (ROOT / "shaders" / "lighting.glsl").read_text()
    match = re.search(rf"^\w+ {name}\(.*?^\}}", text, re.S | re.M)
    assert match, f"{name}() not found in shaders/lighting.glsl"
    return match.group(0)


def test_reference_guards() -> None:
    # kc = 0 at d = 0: finite, and a zero colour channel stays zero (not NaN).
    att = reference.attenuation((0.0, 0.0, 1.0), 0.0)
    assert np.isfinite(att) and att * 0.0 == 0.0
    assert att == 1.0 / reference.ATTENUATION_MIN_DENOMINATOR
    # A cosine rounded above 1 is capped: x^n never exceeds 1.
    assert reference.pow_guarded(1.0 + 1e-7, 1e5) == 1.0
    # A cone of no width, or one whose float32 cosine is 1, lights nothing.
    down = (0.0, -1.0, 0.0)
    up = np.array([0.0, 1.0, 0.0])
    assert reference.spot_warn(down, up, 1.0, 0.0) == 0.0
    assert reference.spot_warn(down, up, math.cos(math.radians(0.01)), 0.0) == 0.0
    assert reference.spot_warn(down, up, math.cos(math.radians(1.0)), 0.0) == 1.0


def test_glsl_has_the_same_guards() -> None:
    """The two codes keep the guards in step: same functions, same constants."""
    # The floor is Python's, injected: the generated code's, not a literal.
    assert "max(denominator, ATTENUATION_MIN_DENOMINATOR)" in _glsl_function("attenuation")
    assert constants()["ATTENUATION_MIN_DENOMINATOR"] == reference.ATTENUATION_MIN_DENOMINATOR
    assert "min(x, 1.0)" in _glsl_function("pow_guarded")
    assert "cos_cutoff >= 1.0" in _glsl_function("spot_warn")
