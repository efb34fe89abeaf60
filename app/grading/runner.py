"""Grading with a time limit, one child process per submission, and the reports.

`grade_file` never raises for a student's mistake and never hangs: a file
that cannot be read, a refused construct, a compile error, a wrong term, a
child that runs past its limit (killed with its whole process group: an
endless loop on llvmpipe may sit in a driver thread) or dies, each ends in
a Grade with its status and a one-line message, so one broken submission
never stops a class's batch.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from app.arrays import vec_text
from app.disk.messages import printable
from app.grading.catalogue import DEFAULT_TIME_LIMIT, Exercise
from app.grading.grading import Grade, SceneResult
from app.grading.submission import MAX_SUBMISSION_BYTES

MAX_PICTURE_BYTES = 64 << 20


def read_submission(path: Path) -> str:
    """The file's text; OSError or ValueError with a one-line reason (read_error).
    Through files.read_limited: a FIFO, a device or a folder is refused without
    blocking, and the size is checked before a byte is read."""
    from app.files import read_limited

    # A student's file is read with the grader's rights: a symbolic link could
    # name anything the teacher may read (/etc/shadow), so it is never followed.
    if path.is_symlink():
        raise ValueError("a symbolic link; a submission is a plain file (copy it in)")
    raw = read_limited(path, MAX_SUBMISSION_BYTES)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(f"not UTF-8 text (byte {e.start})") from None


def read_error(error: OSError | ValueError) -> str:
    """Why read_submission failed, without the path (the caller names it)."""
    from app.files import FileReadError

    if isinstance(error, FileReadError):
        return error.reason
    if isinstance(error, OSError) and error.strerror:
        return error.strerror
    return str(error)


def grade_file(path: Path, exercise: Exercise, *, time_limit: float = DEFAULT_TIME_LIMIT,
               heatmaps: Path | None = None, seed: int | None = None) -> Grade:
    try:
        text = read_submission(path)
    except (OSError, ValueError) as e:
        return Grade(str(path), exercise.name, "refused",
                     f"{printable(path)}: cannot read it ({read_error(e)})")
    return grade_text(text, str(path), exercise, time_limit=time_limit, heatmaps=heatmaps,
                      seed=seed)


def grade_text(text: str, file: str, exercise: Exercise, *,
               time_limit: float = DEFAULT_TIME_LIMIT, heatmaps: Path | None = None,
               seed: int | None = None, pictures: Path | None = None,
               started: Callable[[subprocess.Popen[str]], None] | None = None) -> Grade:
    """Grade in a child process, killed after `time_limit` seconds; `pictures`:
    an .npz the child writes the shown scenes' images to (app.grading.worker);
    `started` is handed the child (the GUI stops it when the window closes)."""
    job = json.dumps({"exercise": exercise.name, "file": file, "text": text, "seed": seed,
                      "heatmaps": str(heatmaps) if heatmaps else None,
                      "pictures": str(pictures) if pictures else None})
    start = time.perf_counter()
    child = subprocess.Popen(
        [sys.executable, "-m", "app.grading.worker"], stdin=subprocess.PIPE,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    if started is not None:
        started(child)
    try:
        out, err = child.communicate(job, timeout=time_limit)
    except subprocess.TimeoutExpired:
        _kill(child)
        return Grade(file, exercise.name, "timed out",
                     f"{file}: timed out after {time_limit:g} s (an endless loop, or a shader "
                     "too slow to compile or draw); the lab stopped it",
                     seconds=time.perf_counter() - start)
    if child.returncode != 0 or not out.strip():
        last = (err.strip().splitlines() or ["no output"])[-1]
        return Grade(file, exercise.name, "crashed",
                     f"{file}: the grading process failed ({last})",
                     seconds=time.perf_counter() - start)
    grade = Grade.from_json(json.loads(out))
    grade.seconds = time.perf_counter() - start
    return grade


def load_pictures(path: Path, count: int) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(student, expected, covered) per shown scene from the child's .npz,
    checked: `count` of each, (H, W, 3) float images and an (H, W) mask."""
    if path.stat().st_size > MAX_PICTURE_BYTES:
        raise ValueError(f"{path}: larger than {MAX_PICTURE_BYTES} bytes")
    out = []
    with np.load(path, allow_pickle=False) as data:
        for i in range(count):
            student, expected, covered = (data[f"{k}{i}"] for k in ("student", "expected",
                                                                      "covered"))
            h, w = covered.shape
            if student.shape != (h, w, 3) or expected.shape != (h, w, 3) or h * w > 1 << 20:
                raise ValueError(f"{path}: picture {i} has inconsistent shapes")
            out.append((student, expected, covered))
    return out


def stop(child: subprocess.Popen[str]) -> None:
    """End a grading child and its process group, if it still runs."""
    if child.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(child.pid, signal.SIGKILL)


def _kill(child: subprocess.Popen[str]) -> None:
    with contextlib.suppress(ProcessLookupError):  # already gone
        os.killpg(child.pid, signal.SIGKILL)
    child.kill()
    child.communicate()


# ---------------------------------------------------------------- reports


def text_report(g: Grade) -> str:
    """What the terminal shows for one file."""
    lines = [f"{printable(g.file)}: {g.exercise}: {g.status.upper()}"]
    if g.status in ("refused", "timed out", "crashed"):
        lines.append(f"  {g.message}")
        return "\n".join(lines)
    if g.status == "compile error":
        lines += [f"  {e}" for e in g.errors]
        return "\n".join(lines)
    for check, rows in _by_check(g.results).items():
        ok = all(r.passed for r in rows)
        worst = max(r.max_error for r in rows)
        lines.append(f"  {check:<12} {'pass' if ok else 'FAIL'}  max {_num(worst)} levels, "
                     f"{sum(not r.passed for r in rows)}/{len(rows)} scenes fail")
        for r in rows:
            if not r.passed:
                lines.append(f"    {r.scene}: max {_num(r.max_error)}, rmse {_num(r.rmse)}, "
                             f"{100 * r.share_over:.1f}% of pixels over tolerance")
    failing = [r for r in g.results if not r.passed and r.example is not None]
    if failing:
        r = max(failing, key=lambda r: r.share_over)
        e = r.example
        assert e is not None
        lines += [f"  example ({r.check}, {r.scene}, pixel {e.x},{e.y}):",
                  *([f"    {e.light}"] if e.light else []),
                  f"    N = {vec_text(e.N)}  L = {vec_text(e.L)}  V = {vec_text(e.V)}",
                  f"    expected {vec_text(e.expected)}  got {vec_text(e.actual)}"]
    return "\n".join(lines)


def markdown_report(grades: list[Grade], exercise: Exercise) -> str:
    lines = [f"# Grading: {exercise.title}", "",
             f"Exercise `{exercise.name}`, tolerance {exercise.tolerance:g} levels of 255, "
             f"at most {100 * exercise.max_share:g}% of pixels over it.", ""]
    for g in grades:
        lines += [f"## {g.file}: {g.status}", ""]
        if g.message:
            lines += [g.message, ""]
        lines += [f"- {e}" for e in g.errors]
        if g.results:
            lines += ["| check | scene | max | RMSE | over tolerance | result | heat map |",
                      "|---|---|---|---|---|---|---|"]
            for r in g.results:
                heat = f"![heat map]({_relative(r.heatmap)})" if r.heatmap else ""
                lines.append(f"| {r.check} | {r.scene} | {_num(r.max_error)} | {_num(r.rmse)} "
                             f"| {100 * r.share_over:.1f}% | {'pass' if r.passed else 'FAIL'} "
                             f"| {heat} |")
            lines.append("")
    return "\n".join(lines) + "\n"


# No run time here: a class graded twice gives the same report (the time is in
# the JSON and the terminal's lines).
CSV_FIELDS = ("file", "exercise", "status", "failing", "max_error", "message")
# The columns before, with the run time: a report from then is still the lab's own.
OLD_CSV_FIELDS = ("file", "exercise", "status", "failing", "max_error", "seconds", "message")


def csv_report(grades: list[Grade]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CSV_FIELDS)
    for g in grades:
        worst = max((r.max_error for r in g.results), default=None)
        writer.writerow([g.file, g.exercise, g.status, ";".join(g.failing_checks()),
                         "" if worst is None else _num(worst), g.message])
    return buf.getvalue()


def _by_check(results: list[SceneResult]) -> dict[str, list[SceneResult]]:
    out: dict[str, list[SceneResult]] = {}
    for r in results:
        out.setdefault(r.check, []).append(r)
    return out


def _relative(path: str) -> str:
    return Path(path).parent.name + "/" + Path(path).name


def _num(x: float) -> str:
    return "inf" if x == float("inf") else f"{x:.3g}"
