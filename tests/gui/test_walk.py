"""The teacher's third walk (issue 28) in the real window
(tests/gui/walk_driver.py): what the class sees on the panels and the view."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.gui.runner import run_driver, step

DRIVER = Path(__file__).with_name("walk_driver.py")


@pytest.fixture(scope="module")
def walk(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("walk")
    run = run_driver(display, DRIVER, out, results=out / "walk.json", timeout_s=240)
    assert run["_engine"]["error"] is None, run["_engine"]["error"]
    return run


def test_the_default_scene_opens_without_an_energy_warning(walk: dict[str, Any]) -> None:
    data = step(walk, "start_energy")
    assert data["preset"] == "phong-full" and data["material_shown"]
    assert not data["warning"]


def test_gl_position_is_shown_beside_direction_and_typed_as_the_slide_says(
        walk: dict[str, Any]) -> None:
    data = step(walk, "gl_position")
    # course-init: Direction (-1, -1, -1) is light.c's GL_POSITION {1, 1, 1, 0}.
    before = data["before"]
    assert "GL_POSITION, w = 0" in before
    at = before.index("GL_POSITION, w = 0")
    assert before[:at].rstrip().endswith("{ 1.000 }{ 1.000 }{ 1.000 }") or \
        before.count("1.000") >= 3, before[max(0, at - 200):at]
    assert data["direction"] == [0.0, -1.0, 0.0], "typed {0, 1, 0, 0}: a sun overhead"


def test_the_code_view_at_2x_scrolls_sideways_and_wraps(walk: dict[str, Any]) -> None:
    data = step(walk, "code_view_2x")
    assert data["found"]
    assert data["scroll_max_x"] > 0, "light.c's glOrtho line is wider than the box at 2x"
    assert data["scroll_x_after_wheel"] > 0, "Shift + wheel scrolls it sideways"
    assert data["box_pixels_changed"] > 0.02, "and the class sees the text move"
    assert data["wrapped_scroll_max_x"] == 0, "wrapped, nothing lies beyond the edge"
    # Every character of the code is drawn (in order), the line ends included.
    code = "".join(data["code"].split())
    shown = "".join(data["wrapped_text"].split())
    assert code in shown


def test_the_panel_edge_drags_wider(walk: dict[str, Any]) -> None:
    data = step(walk, "panel_edge")
    assert data["hovered"] == "##panel edge" and data["inside"] == "Controls", \
        "the grip is thin: 12 px inside, the panel's own buttons take the mouse"
    assert data["width_after"] > data["width_before"] + 150
    assert data["view_after"] < data["view_before"] - 150


def _overlap(a: list[float], b: list[float]) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def test_a_lights_marker_never_covers_the_probes_angles(walk: dict[str, Any]) -> None:
    data = step(walk, "marker_and_probe")
    labels = data["labels"]
    angles = [box for text, box in labels if "∠" in text]
    marker = [box for text, box in labels if text == f"light {data['light']}"]
    assert angles and marker, labels
    assert not _overlap(angles[0], marker[0])
    # On screen: no pixel of the magenta marker inside the angles' box.
    view = np.load(Path(walk["_out"]) / "marker-probe.npy").astype(int)
    ox, oy = data["view_origin"]
    x, y, w, h = angles[0]
    region = view[int(y - oy):int(y - oy + h), int(x - ox):int(x - ox + w)]
    magenta = (region[..., 0] > 180) & (region[..., 1] < 90) & (region[..., 2] > 180)
    assert region.size and not magenta.any()
    top = view[:int(y - oy + 3 * h)]  # the band along the top edge (the floor is lit magenta)
    drawn = (top[..., 0] > 180) & (top[..., 1] < 90) & (top[..., 2] > 180)
    assert drawn.sum() > 30, "the marker is drawn, beside the angles"


def test_specular_falloffs_spheres_are_labelled_in_the_view(walk: dict[str, Any]) -> None:
    data = step(walk, "falloff_labels")
    assert [t for t in data["labels"] if t.startswith("n = ")] == ["n = 5", "n = 50", "n = 500"]


def test_a_path_typed_faster_than_the_frames_arrives_whole(
        display: str, tmp_path: Path) -> None:
    """Issue 28: 56 characters typed at 20 ms a key showed ".../presets/toru"
    two seconds later: ImGui took about one key change a frame. Queued in one
    burst, all of it is in the field a frame later; the control, ImGui's
    trickling forced back on, is still short of it frames after."""
    typing = Path(__file__).with_name("typing_driver.py")
    runs = {}
    for mode in ("fixed", "trickle"):
        out = tmp_path / mode
        out.mkdir()
        runs[mode] = run_driver(display, typing, out, *(["trickle"] if mode == "trickle" else []),
                                results=out / "typing.json", timeout_s=120)
    fixed, control = runs["fixed"], runs["trickle"]
    assert fixed["seen"][1] == fixed["typed"], fixed["seen"]
    assert len(control["seen"][-1]) < len(control["typed"]) // 2, control["seen"]
