"""How long one grading takes, for `lightlab bench`: the teacher's solution of
each exercise graded as `lightlab grade` does (a child process, Python start,
context and every scene included), best of a few."""

from __future__ import annotations

import time
from typing import Any

from app.grading import catalogue, runner


def grading_figures(repeats: int = 2) -> dict[str, Any]:
    per_exercise: dict[str, float] = {}
    for ex in catalogue.all_exercises():
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            g = runner.grade_text(ex.solution(), f"{ex.name}.glsl", ex)
            if not g.passed:
                raise RuntimeError(f"bench: the {ex.name} solution did not pass: {g.message}")
            best = min(best, time.perf_counter() - start)
        per_exercise[ex.name] = round(best, 2)
    renders = {ex.name: len(ex.scenes()) * len(ex.checks) for ex in catalogue.all_exercises()}
    return {"one_file_s": per_exercise, "renders_per_file": renders,
            "note": "wall time of one submission in its child process, best of "
                    f"{repeats}; each render is the GPU image and the float64 reference"}
