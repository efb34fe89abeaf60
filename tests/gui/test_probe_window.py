"""The probe stays on its surface point in the real window (tests/gui/probe_driver.py):
through a wheel zoom and an orbit drag the panel shows the same P and N, and
the yellow cross is drawn where that point now projects; after another preset
the panel says "not on this scene"."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.scenefiles import presets
from tests.gui.runner import engine_run, step
from tests.helpers import camera_pixel

DRIVER = Path(__file__).with_name("probe_driver.py")


@pytest.fixture(scope="module")
def run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("probe")
    results = engine_run(display, DRIVER, out, timeout_s=240)
    return results


def _section(text: str, title: str = "Pixel probe") -> list[str]:
    """One collapsing header's lines from a whole frame's log of drawn text."""
    start = text.index(f"### {title} ###")
    end = text.find("###", start + len(title) + 8)
    return [line.strip() for line in text[start:end if end > 0 else None].splitlines()]


def _line(lines: list[str], start: str) -> str:
    """The first line that starts so (the point's own; the light's table repeats N)."""
    found = [line for line in lines if line.startswith(start)]
    assert found, (start, lines)
    return found[0]


def _numbers(line: str) -> list[float]:
    inside = line[line.index("(") + 1:line.index(")")]
    return [float(v) for v in inside.split(",")]


def _yellow(view: np.ndarray) -> np.ndarray:
    """The probe cross's colour (1, 1, 0): nothing else in these scenes is."""
    v = view.astype(int)
    mask: np.ndarray = (v[..., 0] > 200) & (v[..., 1] > 200) & (v[..., 2] < 90)
    return mask


def _cross_at(path: str, at: tuple[float, float]) -> tuple[int, float, int]:
    """(yellow pixels within 12 px of `at`, the distance from `at` to their
    centroid, yellow pixels elsewhere in the view)."""
    mask = _yellow(np.load(path))
    ys, xs = np.nonzero(mask)
    near = (np.abs(xs + 0.5 - at[0]) <= 12) & (np.abs(ys + 0.5 - at[1]) <= 12)
    if not near.any():
        return 0, math.inf, int((~near).sum())
    centroid = (float(xs[near].mean()) + 0.5, float(ys[near].mean()) + 0.5)
    return int(near.sum()), math.dist(centroid, at), int((~near).sum())


def test_the_probe_stays_on_its_point_through_a_wheel_zoom_and_an_orbit_drag(
        run: dict[str, Any]) -> None:
    data = step(run, "probe_follows")
    before, after = data["before"], data["after"]
    assert data["object"] == 0, "the pixel clicked is on the sphere"
    assert before["pixel"] == data["asked"] and before["where"] == "shown"
    w, h = before["size"]
    assert after["size"] == [w, h]
    # The gestures moved the camera: closer (the wheel) and around (the drag).
    cam0 = presets.load(before["scene"]).camera
    cam1 = presets.load(after["scene"]).camera
    d0 = np.subtract(cam0.eye, cam0.target)
    d1 = np.subtract(cam1.eye, cam1.target)
    assert np.linalg.norm(d1) < 0.9 * np.linalg.norm(d0), "zoomed in"
    turned = math.degrees(math.acos(d0 @ d1 / np.linalg.norm(d0) / np.linalg.norm(d1)))
    assert turned > 10.0, f"orbited {turned:.1f} degrees"
    # The probe's point is the same world point, with the same normal ...
    assert after["where"] == "shown"
    p = np.asarray(before["point"])
    assert np.abs(np.subtract(after["point"], p)).max() <= 1e-6
    assert np.abs(np.subtract(after["normal"], before["normal"])).max() <= 1e-9
    # ... and the panel SHOWS the same P and N (ImGui's log of what it drew),
    # which are that point's.
    shown0, shown1 = _section(before["text"]), _section(after["text"])
    for name in ("P = ", "N = "):
        assert _line(shown1, name) == _line(shown0, name), name
    assert np.abs(np.subtract(_numbers(_line(shown1, "P = ")), p)).max() <= 5e-4
    # Its pixel is where the point projects through the camera now (computed
    # here from the camera's basis), not the pixel first clicked.
    sx, sy = camera_pixel(cam1, w, h, p)
    assert after["pixel"] == [math.floor(sx), math.floor(sy)]
    assert _line(shown1, "Pixel (").startswith(f"Pixel ({math.floor(sx)}, {math.floor(sy)})")
    assert math.dist((sx, sy), data["asked"]) > 10, "the point moved on the screen"
    # The cross is drawn on the screen there: yellow pixels centred on it, and
    # none left at the pixel first clicked.
    count, off, elsewhere = _cross_at(after["view"], (sx, sy))
    assert count >= 15 and off <= 1.5 and elsewhere == 0, (count, off, elsewhere)
    count, off, elsewhere = _cross_at(before["view"], (data["asked"][0] + 0.5,
                                                       data["asked"][1] + 0.5))
    assert count >= 15 and off <= 1.5 and elsewhere == 0, "control: the cross as first clicked"


def test_another_preset_is_not_on_this_scene(run: dict[str, Any]) -> None:
    data = step(run, "another_preset")
    assert data["preset"] == "specular-falloff"
    assert data["where"] == "not on this scene" and data["point"] is None
    shown = _section(data["text"])
    assert "not on this scene" in shown, shown
    assert not [line for line in shown if line.startswith(("P = ", "N = ", "Pixel ("))], \
        "no numbers of a stranger"
    assert not _yellow(np.load(data["view"])).any(), "no cross over the new scene"
