"""One way to run a GUI driver: the lab in its own process under the test
display, its results read back from the JSON file it writes.

Each driver (driver.py, journeys_driver.py, look_driver.py, window_driver.py,
content_driver.py, recovery_driver.py, probe_driver.py, test_exercise_panel.py) is
one long ImGui Test Engine run; its module's fixture runs it once with `run_driver` and
the tests read each step's record with `step`.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
LOG_CHARS = 4000  # of stdout and of stderr, kept for the failure messages


def run_driver(display: str, driver: Path, *args: str | Path, results: Path,
               timeout_s: float, env: dict[str, str] | None = None) -> dict[str, Any]:
    """Run `driver` with `args`, wait for it, and return the JSON it wrote to
    `results`, with "_out" (the results' folder, as text) and "_log" (the tail of
    its output) added. Asserts, with that log, that the results were written."""
    full_env = {**os.environ, "DISPLAY": display, "PYTHONPATH": str(ROOT), **(env or {})}
    proc = subprocess.run([sys.executable, str(driver), *map(str, args)], env=full_env,
                          cwd=ROOT, capture_output=True, text=True, timeout=timeout_s)
    log = proc.stdout[-LOG_CHARS:] + "\n" + proc.stderr[-LOG_CHARS:]
    assert results.exists(), f"the lab did not finish:\n{log}"
    data: dict[str, Any] = json.loads(results.read_text())
    data["_out"] = str(results.parent)
    data["_log"] = log
    return dict(data)


def step(run: dict[str, Any], name: str) -> dict[str, Any]:
    """One step's record: it ran, raised nothing, and the engine saw no error."""
    assert name in run, f"step {name} did not run (an earlier step failed):\n{run['_log']}"
    data: dict[str, Any] = run[name]
    assert "exception" not in data, data["exception"]
    assert not data["engine_error"], f"the test engine failed in {name}:\n{run['_log']}"
    return dict(data)


def engine_run(display: str, driver: Path, out: Path, timeout_s: float) -> dict[str, Any]:
    """`driver OUT` run once, its results in OUT/results.json, the engine's run
    asserted clean (a failed step of its own is the step's record)."""
    results = run_driver(display, driver, out, results=out / "results.json",
                         timeout_s=timeout_s)
    assert results["_engine"]["error"] is None, results["_engine"]["error"]
    return results
