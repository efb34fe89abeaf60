"""Mechanism 8, closed pipes: `lightlab render presets -o out 2>&1 | head -1`
finishes the batch and says nothing more, with no traceback."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from tests.conftest import PRESETS, ROOT


def test_a_reader_that_goes_away_does_not_stop_the_batch(tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen([sys.executable, "-m", "app", "render", str(PRESETS), "-o",
                             str(tmp_path / "out"), "--size", "8x8"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
    assert proc.stdout is not None
    first = proc.stdout.readline()  # what `head -1` reads ...
    proc.stdout.close()  # ... before it exits
    assert proc.wait(timeout=120) == 0, "no traceback, no 'Exception ignored' at exit"
    assert first.startswith(b"render [")
    written = sorted(p.stem for p in (tmp_path / "out").glob("*.png"))
    assert written == sorted(p.stem for p in PRESETS.glob("*.toml"))


def test_the_shell_pipeline_of_the_issue(tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run(f"{sys.executable} -m app render {PRESETS} -o {tmp_path / 'out'} "
                         "--size 8x8 2>&1 | head -1; echo \"status ${PIPESTATUS[0]}\"",
                         shell=True, executable="/bin/bash", capture_output=True, text=True,
                         env=env, cwd=ROOT, timeout=120)
    lines = run.stdout.splitlines()
    assert len(lines) == 2 and lines[0].startswith("render [") and lines[1] == "status 0", run
    assert "Traceback" not in run.stdout + run.stderr
