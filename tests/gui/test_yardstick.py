"""The GUI's yardstick (app.gui.yardstick) that `lightlab bench` sets beside
the lab's frame: it opens the lab's window with only the view's picture in it,
draws frames, and the bench prints the GUI's cost against it. Speed is never
asserted here (the bench reports it); only that it runs and what it draws."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from app.measure.bench import format_gui

ROOT = Path(__file__).resolve().parents[2]


def test_the_yardstick_draws_frames_in_the_labs_window(display: str) -> None:
    args = json.dumps({"preset": "phong-full", "size": [640, 360], "seconds": 0.3})
    run = subprocess.run([sys.executable, "-m", "app.gui.yardstick", args], cwd=ROOT,
                         env={**os.environ, "DISPLAY": display, "PYTHONPATH": str(ROOT)},
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    assert json.loads(run.stdout.strip().splitlines()[-1])["fps"] > 0


def test_bench_prints_the_guis_cost_against_the_yardstick() -> None:
    g = {"preset": "phong-full", "lights": 4, "size": [1280, 720], "fps": 60.0,
         "fps_full_resolution": 30.0, "fps_cached_scene": 80.0, "fps_yardstick": 100.0,
         "cold_start_s": 1.0}
    lines = format_gui(g)
    cost = [line for line in lines if "the GUI's own cost" in line]
    assert cost and "2.50 ms/frame" in cost[0] and "12.50 against 10.00" in cost[0]
