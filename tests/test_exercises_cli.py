"""`lightlab exercise` and `lightlab grade` as a user runs them: child
processes, time limits, refusals, exit statuses and the class batch."""

from __future__ import annotations

import csv
import os
import subprocess
import time
from pathlib import Path

import pytest

from app.cli import main
from app.grading import catalogue, runner, submission
from app.grading.grading import heatmap_stem

# Endless for a grader: llvmpipe caps a loop at 65535 rounds, so each round is made heavy.
ENDLESS = ("// lightlab exercise: diffuse\nfloat diffuse(vec3 N, vec3 L) {\n"
           "    float x = dot(N, L);\n"
           "    for (int i = 0; i < 1000000000; ++i) { "
           + "x = x + sin(x) * cos(x + N.x); " * 40 + "}\n    return x;\n}\n")


def solution(name: str) -> str:
    return catalogue.load(name).solution()


def test_list_names_every_exercise(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["exercise", "list"]) == 0
    out = capsys.readouterr().out
    assert [line.split()[0] for line in out.splitlines()] == [
        "ambient", "diffuse", "specular-phong", "blinn", "spotlight", "whole-light"]


def test_new_writes_a_template_that_fails_and_never_replaces_a_students_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "mine.glsl"
    assert main(["exercise", "new", "diffuse", "-o", str(target)]) == 0
    text = target.read_text()
    assert text.startswith("// lightlab exercise: diffuse")
    assert "float diffuse(vec3 N, vec3 L) {" in text and "TODO(lightlab)" in text
    assert "// The course notes (Diffuse component)" in text  # the instructions as comments
    target.write_text(text.replace("return -1.0;", "return max(dot(N, L), 0.0);"))
    edited = target.read_text()
    assert main(["exercise", "new", "diffuse", "-o", str(target)]) == 2
    assert "not replacing" in capsys.readouterr().err
    assert target.read_text() == edited
    # The student's edit is graded from the name in its first line.
    assert main(["grade", str(target)]) == 0


def test_solution_prints_the_teachers_code(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["exercise", "solution", "blinn"]) == 0
    assert "safe_normalize(L + V)" in capsys.readouterr().out
    assert main(["exercise", "solution", "no-such"]) == 2


def test_grade_exit_statuses_and_one_line_errors(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    wrong = tmp_path / "wrong.glsl"
    wrong.write_text("float diffuse(vec3 N, vec3 L) { return dot(N, L); }\n")
    assert main(["grade", str(wrong), "--exercise", "diffuse", "--report",
                 str(tmp_path / "r.md")]) == 1
    out = capsys.readouterr().out
    assert "diffuse      FAIL" in out and "N = (" in out and "expected" in out
    report = (tmp_path / "r.md").read_text()
    assert "| diffuse | shown-2 |" in report and "FAIL" in report
    heatmaps = sorted((tmp_path / "r-heatmaps").glob("*.png"))
    # Named by the file and its whole path: a/x.glsl and b/x.glsl never share one.
    stem = heatmap_stem(str(wrong))
    assert stem.startswith("wrong-") and len(stem) == len("wrong-") + 8
    assert heatmaps and f"{stem}-diffuse-shown-2.png" in [p.name for p in heatmaps]
    forbidden = tmp_path / "forbidden.glsl"
    forbidden.write_text("#extension GL_ARB_foo : enable\n"
                         "float diffuse(vec3 N, vec3 L) { return 1.0; }\n")
    assert main(["grade", str(forbidden), "--exercise", "diffuse"]) == 2
    out = capsys.readouterr().out
    assert "#extension is not allowed" in out
    assert main(["grade", str(wrong), "--exercise", "nope"]) == 2
    assert "no exercise 'nope'" in capsys.readouterr().err
    assert main(["grade", str(wrong)]) == 2  # no exercise named anywhere
    capsys.readouterr()


@pytest.mark.parametrize(("text", "reason"), [
    ("uniform float k;\nfloat diffuse(vec3 N, vec3 L) { return k; }", "'uniform' declarations"),
    ("out vec4 c;", "'out' declarations"),
    ("in vec3 n;", "'in' declarations"),
    ("void main() { }", "a main() is not allowed"),
    ('#include "lighting.glsl"', "#include is not allowed"),
    ("#extension GL_ARB_gpu_shader5 : enable", "#extension is not allowed"),
    ("#define max(a, b) a", "#define is not allowed"),
    ("float helper() { return 1.0; }", "helper() is not part of this exercise"),
    ("float diffuse(vec3 N) { return 1.0; }", "must be float diffuse(vec3 N, vec3 L)"),
    ("struct S { float x; };", "'struct' declarations"),
    ("float g = 1.0;", "only function definitions"),
    ("// nothing", "does not define diffuse()"),
    ("float diffuse(vec3 N, vec3 L) {\n  return 1.0;\x00 }",
     "s.glsl:2:14: a control character (\\x00)"),
])
def test_a_forbidden_construct_is_refused_with_its_reason(text: str, reason: str) -> None:
    with pytest.raises(submission.SubmissionError) as e:
        submission.check(text, "s.glsl", {"diffuse": "float diffuse(vec3 N, vec3 L)"})
    assert reason in str(e.value) and "\n" not in str(e.value)


def test_an_endless_loop_times_out_and_leaves_no_process(tmp_path: Path) -> None:
    path = tmp_path / "loop.glsl"
    path.write_text(ENDLESS)
    limit = 4.0
    children: list[subprocess.Popen[str]] = []
    start = time.monotonic()
    g = runner.grade_text(path.read_text(), str(path), catalogue.load("diffuse"),
                          time_limit=limit, started=children.append)
    elapsed = time.monotonic() - start
    assert g.status == "timed out", g.message
    assert "timed out after 4 s" in g.message and "\n" not in g.message
    # It waited for the limit, and was not left waiting on the child: the
    # bound is generous enough for a loaded machine, and far below "hung".
    assert limit <= elapsed < limit + 60.0
    # The grading child leads its own process group (start_new_session): once
    # the group is empty, the worker and anything it started are gone.
    [child] = children
    assert child.returncode is not None, "the child was reaped"
    assert _group_gone(child.pid, within=30.0), f"process group {child.pid} still has members"


def _group_gone(pgid: int, within: float) -> bool:
    """True once no process is in the group `pgid` (polled: the kernel may take
    a moment to tear a killed group down on a busy machine)."""
    deadline = time.monotonic() + within
    while True:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)


def test_the_class_batch_writes_one_row_per_file(tmp_path: Path) -> None:
    files: dict[str, str | bytes] = {
        "a-right.glsl": solution("diffuse"),
        "b-no-max.glsl": "float diffuse(vec3 N, vec3 L) { return dot(N, L); }",
        "c-typo.glsl": "float diffuse(vec3 N, vec3 L) { return max(dot(N, L), 0.0) }",
        "d-main.glsl": "void main() {}",
        "e-binary.glsl": b"\xff\xfe\x00garbage",
    }
    for name, text in files.items():
        path = tmp_path / name
        path.write_bytes(text if isinstance(text, bytes) else text.encode())
    out = tmp_path / "class.csv"
    paths = [str(tmp_path / n) for n in files] + [str(tmp_path / "f-missing.glsl")]
    assert main(["grade", *paths, "--exercise", "diffuse", "--report", str(out)]) == 1
    rows = list(csv.DictReader(out.open()))
    assert [Path(r["file"]).name for r in rows] == [Path(p).name for p in paths]
    assert [r["status"] for r in rows] == [
        "pass", "fail", "compile error", "refused", "refused", "refused"]
    assert rows[1]["failing"] == "diffuse"
    assert "c-typo.glsl:1: " in rows[2]["message"]
    # Run again: the lab replaces its own report, never someone else's file.
    assert main(["grade", paths[0], "--exercise", "diffuse", "--report", str(out)]) == 0
    foreign = tmp_path / "notes.csv"
    foreign.write_text("my own notes\n")
    assert main(["grade", paths[0], "--exercise", "diffuse", "--report", str(foreign)]) == 2
    assert foreign.read_text() == "my own notes\n"


def test_a_submission_that_cannot_be_read_says_so_and_never_blocks(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from tests.helpers import lightlab

    # Before: the missing, the folder and the oversized file were "the file's first
    # line does not name one" (the read error swallowed), and a FIFO hung the grader.
    big = tmp_path / "big.glsl"
    big.write_bytes(b"// lightlab exercise: diffuse\n" + b" " * (submission.MAX_SUBMISSION_BYTES))
    cases = {tmp_path / "missing.glsl": "no such file", tmp_path: "is a folder; not reading it",
             big: f"is {big.stat().st_size} bytes; at most 64 KiB"}
    for path, reason in cases.items():
        assert main(["grade", str(path)]) == 2
        err = capsys.readouterr().err
        assert f"{path}: cannot read it ({reason})" in err and err.count("\n") == 1, err
    fifo = tmp_path / "pipe.glsl"
    os.mkfifo(fifo)
    run = lightlab("grade", str(fifo), timeout=60)
    assert run.returncode == 2 and "pipe.glsl: cannot read it (is not a regular file" \
        in run.stderr, run.stderr
    run = lightlab("grade", str(fifo), "--exercise", "diffuse", timeout=60)
    assert run.returncode == 2 and "cannot read it (is not a regular file" in run.stdout
    # A FIFO where the report goes is not the lab's report: refused, unread.
    good = tmp_path / "good.glsl"
    good.write_text(solution("diffuse"))
    report = tmp_path / "r.md"
    os.mkfifo(report)
    run = lightlab("grade", str(good), "--report", str(report), timeout=60)
    assert run.returncode == 2 and "r.md: exists and was not written by the lab" in run.stderr


def test_new_never_blocks_on_a_fifo_in_the_way(tmp_path: Path) -> None:
    from tests.helpers import lightlab

    fifo = tmp_path / "t.glsl"
    os.mkfifo(fifo)
    run = lightlab("exercise", "new", "diffuse", "-o", str(fifo), timeout=60)  # before: hung
    assert run.returncode == 2 and "t.glsl: exists; not replacing it" in run.stderr


def test_a_report_that_cannot_be_written_is_refused_before_grading(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    good = tmp_path / "good.glsl"
    good.write_text(solution("diffuse"))
    (tmp_path / "notes.txt").write_text("mine")
    # Before: the class was graded first, then "cannot write here".
    assert main(["grade", str(good), "--report", str(tmp_path / "notes.txt" / "r.md")]) == 2
    captured = capsys.readouterr()
    assert "notes.txt is a file, not a folder" in captured.err and captured.out == ""


@pytest.mark.parametrize("limit", ["0", "-1", "nan", "inf", "1e9"])
def test_a_time_limit_that_is_not_a_duration_is_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], limit: str) -> None:
    # Before: nan and inf were tracebacks, 0 and -1 "timed out after -1 s".
    good = tmp_path / "good.glsl"
    good.write_text(solution("diffuse"))
    assert main(["grade", str(good), "--time-limit", limit]) == 2
    captured = capsys.readouterr()
    assert "--time-limit must be above 0 and at most 3600 seconds" in captured.err
    assert captured.err.count("\n") == 1 and captured.out == ""


def test_heat_maps_that_cannot_be_written_are_refused_before_grading(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    wrong = tmp_path / "wrong.glsl"
    wrong.write_text("// lightlab exercise: diffuse\n"
                     "float diffuse(vec3 N, vec3 L) { return 0.5; }\n")
    # Before: the student's grade was "CRASHED (the grading process failed ...)".
    (tmp_path / "a-heatmaps").write_text("mine")
    assert main(["grade", str(wrong), "--report", str(tmp_path / "a.md")]) == 2
    captured = capsys.readouterr()
    assert "a-heatmaps is a file, not a folder" in captured.err and captured.out == ""
    (tmp_path / "b-heatmaps").mkdir()
    name = f"{heatmap_stem(str(wrong))}-diffuse-shown-1.png"
    mine = tmp_path / "b-heatmaps" / name
    mine.write_bytes(b"my picture")
    assert main(["grade", str(wrong), "--report", str(tmp_path / "b.md")]) == 2
    captured = capsys.readouterr()
    assert f"{name}: exists and was not written by the lab" in captured.err
    assert mine.read_bytes() == b"my picture" and not (tmp_path / "b.md").exists()
