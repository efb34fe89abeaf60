"""The child process that grades one submission: JSON in on stdin, JSON out on stdout.

Started by app.grading.runner with a time limit; a student's shader that
loops for ever or compiles for minutes can hang only this process.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from app.grading import catalogue, grading


def main() -> int:
    job = json.loads(sys.stdin.read())
    start = time.perf_counter()
    exercise = catalogue.load(job["exercise"])
    heatmaps = Path(job["heatmaps"]) if job.get("heatmaps") else None
    result = grading.grade(exercise, job["text"], job["file"], heatmaps=heatmaps,
                           seed=job.get("seed"))
    result.seconds = time.perf_counter() - start
    sys.stdout.write(json.dumps(result.to_json()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
