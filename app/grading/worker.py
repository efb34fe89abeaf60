"""The child process that grades one submission: JSON in on stdin, JSON out on stdout.

Started by app.grading.runner with a time limit; a student's shader that
loops for ever or compiles for minutes can hang only this process.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from app.files import write_stream
from app.grading import catalogue, grading


def main() -> int:
    job = json.loads(sys.stdin.read())
    start = time.perf_counter()
    exercise = catalogue.load(job["exercise"])
    heatmaps = Path(job["heatmaps"]) if job.get("heatmaps") else None
    pictures: list[grading.Renders] | None = [] if job.get("pictures") else None
    result = grading.grade(exercise, job["text"], job["file"], heatmaps=heatmaps,
                           seed=job.get("seed"), pictures=pictures)
    result.seconds = time.perf_counter() - start
    if pictures:
        save_pictures(Path(job["pictures"]), pictures)
    sys.stdout.write(json.dumps(result.to_json()))
    return 0


def save_pictures(path: Path, pictures: list[grading.Renders]) -> None:
    """The shown scenes' student and reference images, for the GUI (one .npz)."""
    arrays: dict[str, np.ndarray] = {}
    for i, r in enumerate(pictures):
        arrays[f"student{i}"] = r.student.astype(np.float32)
        arrays[f"expected{i}"] = r.expected.astype(np.float32)
        arrays[f"covered{i}"] = r.covered
    save: Any = np.savez  # its stub types **kwds as its own options
    write_stream(path, lambda f: save(f, **arrays))


if __name__ == "__main__":
    raise SystemExit(main())
