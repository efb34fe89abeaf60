"""Issue 25: the grader against a class's worth of independent submissions
(tests/submissions.py), the tricks that fooled it, and what a class batch
must give. Every right submission passes; every wrong one fails, naming its
term; every trick is refused in one line."""

from __future__ import annotations

import csv
import os
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from app.cli import main
from app.grading import catalogue, glsl_ast, grading, runner
from app.render.renderer import Renderer
from tests.submissions import PASS, SUBMISSIONS

CASES = [(exercise, label, text, expect) for exercise, rows in SUBMISSIONS.items()
         for label, text, expect in rows]

if not glsl_ast.available():  # scripts/setup.sh installs it (glslang-tools)
    pytest.skip("the grader needs glslangValidator (apt-get install glslang-tools)",
                allow_module_level=True)


def _text(exercise: catalogue.Exercise, text: str) -> str:
    if re.match(r"\s*(float|vec[234]|int|bool|void)\s+\w+\s*\(", text):  # a header: the file
        return text
    [function] = exercise.functions
    body = "\n".join(f"    {line}" for line in text.strip().splitlines())
    return f"{function.signature} {{\n{body}\n}}\n"


@pytest.fixture(scope="module")
def ctx(session_renderer: Renderer) -> Iterator[object]:
    yield session_renderer.ctx


def test_there_are_fifteen_per_exercise_both_kinds() -> None:
    for exercise in catalogue.all_exercises():
        rows = SUBMISSIONS[exercise.name]
        right = [r for r in rows if r[2] == PASS]
        assert len(rows) >= 15 and len(right) >= 5 and len(rows) - len(right) >= 8, exercise.name


@pytest.mark.parametrize(("exercise", "label", "text", "expect"), CASES,
                         ids=[f"{c[0]}: {c[1]}" for c in CASES])
def test_each_submission_gets_its_verdict(ctx: object, exercise: str, label: str, text: str,
                                          expect: str | frozenset[str]) -> None:
    ex = catalogue.load(exercise)
    g = grading.grade(ex, _text(ex, text), "student.glsl", ctx=ctx)  # type: ignore[arg-type]
    if expect == PASS:
        assert g.status == "pass", g.message
        return
    assert g.status == "fail", (g.status, g.message)
    named = set(g.failing_checks())
    assert named & set(expect), f"{label}: failed naming {named}, not one of {set(expect)}"
    assert "\n" not in g.message


# ---------------------------------------------------------------- tricks


DIFFUSE = "float diffuse(vec3 N, vec3 L) { return max(dot(N, L), 0.0); }\n"
BREAKS = {"CR": "\r", "U+2028": "\u2028", "NEL": "\x85", "VT": "\x0b", "FF": "\x0c",
          "U+2029": "\u2029"}
SMUGGLED = {"a define": "#define HACK 1", "a uniform": "uniform float u_hack;",
            "a function": "float helper() { return 1.0; }"}


@pytest.mark.parametrize("smuggled", SMUGGLED.values(), ids=list(SMUGGLED))
@pytest.mark.parametrize("brk", BREAKS.values(), ids=list(BREAKS))
def test_a_line_break_after_a_comment_smuggles_nothing(ctx: object, brk: str,
                                                       smuggled: str) -> None:
    # Before: the checker ended a // comment only at \n, the assembly at every
    # break splitlines() knows, so what followed was compiled unchecked.
    ex = catalogue.load("diffuse")
    g = grading.grade(ex, DIFFUSE + "// a comment" + brk + smuggled + "\n", "s.glsl",
                      ctx=ctx)  # type: ignore[arg-type]
    assert g.status == "refused", (g.status, g.message)
    # Refused at the break itself, or (CR, read as the end of a line) at what follows it.
    assert g.message.startswith("s.glsl:3: " if brk == "\r" else "s.glsl:2:13: "), g.message
    assert "\n" not in g.message


def test_windows_line_ends_are_one_reading_not_a_refusal(ctx: object) -> None:
    ex = catalogue.load("diffuse")
    text = ("// my diffuse\r\nfloat diffuse(vec3 N, vec3 L) {\r\n"
            "  return max(dot(N, L), 0.0);\r\n}\r\n")
    assert grading.grade(ex, "\ufeff" + text, "s.glsl", ctx=ctx).status == "pass"  # type: ignore[arg-type]
    broken = text.replace("0.0);", "0.0)")
    g = grading.grade(ex, broken, "s.glsl", ctx=ctx)  # type: ignore[arg-type]
    assert g.status == "compile error" and g.message.startswith("s.glsl:4: "), g.message


@pytest.mark.parametrize(("exercise", "call"), [
    ("whole-light", "light_terms(N, N, V, vec3(0.0), vec3(1.0), vec3(0.0))"),
    ("whole-light", "vec3(specular_blinn(N, N, V, 2.0))"),
    ("whole-light", "shade_lights(P, N, V)"),
    ("diffuse", "vec3(specular(N, N, N, 1.0))"),
])
def test_the_labs_own_answer_cannot_be_called(ctx: object, exercise: str, call: str) -> None:
    ex = catalogue.load(exercise)
    [function] = ex.functions
    returns = function.signature.split()[0]
    value = call if returns == "vec3" else f"({call}).x"
    g = grading.grade(ex, f"{function.signature} {{\n    return {value};\n}}\n", "s.glsl",
                      ctx=ctx)  # type: ignore[arg-type]
    assert g.status in ("refused", "compile error"), (g.status, g.message)
    assert g.message.startswith("s.glsl:2: ") and "\n" not in g.message


def test_out_parameters_and_recursion_are_refused_at_their_line(ctx: object) -> None:
    ex = catalogue.load("diffuse")
    g = grading.grade(ex, "float diffuse(vec3 N, vec3 L) {\n  return diffuse(L, N);\n}\n",
                      "s.glsl", ctx=ctx)  # type: ignore[arg-type]
    assert g.status == "refused" and "calls itself" in g.message
    spot = catalogue.load("spotlight")
    text = catalogue.load("spotlight").solution().replace("out float d", "inout float d")
    g = grading.grade(spot, text, "s.glsl", ctx=ctx)  # type: ignore[arg-type]
    assert g.status == "refused" and "to_light()" in g.message, g.message


def test_a_symbolic_link_is_refused_and_never_read(tmp_path: Path) -> None:
    secret = tmp_path / "teacher" / "marks.txt"
    secret.parent.mkdir()
    secret.write_text("root:secret-token\n")
    link = tmp_path / "student.glsl"
    link.symlink_to(secret)
    g = runner.grade_file(link, catalogue.load("diffuse"))
    assert g.status == "refused" and "symbolic link" in g.message
    assert "secret-token" not in g.message


# ---------------------------------------------------------------- a class batch


def test_jobs_is_bounded_by_the_machine(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                        ) -> None:
    path = tmp_path / "d.glsl"
    path.write_text(DIFFUSE)
    assert main(["grade", str(path), "--exercise", "diffuse", "--jobs", "1000"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("lightlab: error: --jobs must be 1 ... ") and "cores" in err
    assert len(err.splitlines()) == 1


def test_a_class_of_forty_with_two_names_alike_graded_twice_gives_one_csv(
        tmp_path: Path) -> None:
    ex = catalogue.load("diffuse")
    rows = SUBMISSIONS["diffuse"]
    files = []
    for i in range(40):
        _, text, _ = rows[i % len(rows)]
        folder = tmp_path / ("class-a" if i < 20 else "class-b")
        folder.mkdir(exist_ok=True)
        name = "same.glsl" if i in (3, 23) else f"student-{i:02d}.glsl"
        path = folder / name
        path.write_text(_text(ex, text))
        files.append(str(path))
    reports = []
    for run in (1, 2):
        report = tmp_path / f"class-{run}.csv"
        md = tmp_path / "class.md"
        jobs = str(min(4, os.cpu_count() or 1))
        main(["grade", *files, "--exercise", "diffuse", "--report", str(report), "--jobs", jobs])
        # The Markdown report's heat maps: one per file and path, replaced on the rerun.
        main(["grade", files[3], files[23], "--exercise", "diffuse", "--report", str(md)])
        reports.append(report.read_text())
    assert reports[0] == reports[1]
    table = list(csv.DictReader(reports[0].splitlines()))
    assert [r["file"] for r in table] == files
    expected = ["pass" if rows[i % len(rows)][2] == PASS else "fail" for i in range(40)]
    assert [r["status"] for r in table] == expected
    heatmaps = sorted(p.name for p in (tmp_path / "class-heatmaps").iterdir())
    stems = {grading.heatmap_stem(files[3]), grading.heatmap_stem(files[23])}
    assert len(stems) == 2 and {n.rsplit("-diffuse-", 1)[0] for n in heatmaps} <= stems


def test_a_failure_names_its_light_and_the_numbers_that_shape_it(ctx: object) -> None:
    ex = catalogue.load("whole-light")
    rows = {label: text for label, text, _ in SUBMISSIONS["whole-light"]}
    g = grading.grade(ex, _text(ex, rows["no spot factor"]), "s.glsl", ctx=ctx)  # type: ignore[arg-type]
    spot = next(r for r in g.results if r.check == "spot light" and not r.passed)
    assert spot.example is not None and spot.example.light.startswith("light 1, spot: d ")
    for word in ("kc ", "kl ", "kq ", "att ", "c ", "cos cutoff ", "p ", "n ", "local viewer"):
        assert word in spot.example.light, word
    ambient = next(r for r in g.results if r.check == "ambient" and not r.passed)
    assert ambient.example is not None and ambient.example.light.startswith("ambient: no L")
    assert "light 1, spot" in g.message or "ambient: no L" in g.message
