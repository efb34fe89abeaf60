"""What the REAL window showed (tests/gui/window_steps.py, read from the X
server after the frame was presented) against independent renders: the
headless Renderer of the same scene at the same size (the path `lightlab
render` takes, in its own GL context), and frame_error's heat map of that
frame against the float64 reference. One run of the lab of its own
(tests/gui/window_driver.py), started once for this module.

The comparisons leave out only the mouse pointer's box (Xvfb draws the
pointer into the capture); everything else in the view must agree within
1/255. Overlays drawn over the view (labels, markers) are kept off in these
steps, so the looks of the panels and glyphs cannot move these checks.
"""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from app.reference.compare import frame_error
from app.render.renderer import Renderer
from app.scenefiles import presets
from tests.conftest import PRESETS
from tests.gui.runner import run_driver, step

ROOT = Path(__file__).resolve().parents[2]
DRIVER = Path(__file__).with_name("window_driver.py")
RUN_TIMEOUT_S = 120
POINTER = (16, 24)  # the X pointer's box, from its hot spot (Xvfb's default arrow: 12 x 19)


@pytest.fixture(scope="module")
def run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("window")
    results = run_driver(display, DRIVER, out, results=out / "results.json",
                         timeout_s=RUN_TIMEOUT_S)
    assert results["_engine"]["error"] is None, results["_log"]
    return results


def _shot(run: dict[str, Any], step_name: str, name: str) -> dict[str, Any]:
    shot = dict(step(run, step_name)["shots"][name])
    shot["image"] = np.load(shot["pixels"]).astype(int)
    shot["scene_"] = presets.load(Path(shot["scene"]))
    return shot


def _view(shot: dict[str, Any]) -> np.ndarray:
    """The view's rectangle of a capture (a view capture already is one)."""
    x, y, w, h = shot["rect"]
    image = shot["image"]
    return image if image.shape[:2] == (h, w) else image[y:y + h, x:x + w]


def _not_pointer(shot: dict[str, Any], shape: tuple[int, ...],
                 origin: tuple[int, int] = (0, 0)) -> np.ndarray:
    keep = np.ones(shape[:2], bool)
    cx, cy = shot["cursor"][0] - origin[0], shot["cursor"][1] - origin[1]
    keep[max(cy - 2, 0):max(cy + POINTER[1], 0), max(cx - 2, 0):max(cx + POINTER[0], 0)] = False
    return keep


def _off(a: np.ndarray, b: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """|a - b| per pixel (the worst channel), over the kept pixels."""
    return np.abs(a - b).max(axis=-1)[keep]


def _matches(shot: dict[str, Any], expected: np.ndarray) -> tuple[int, float]:
    """(worst difference in levels, share of pixels more than one level off)."""
    view = _view(shot)
    assert view.shape == expected.shape, (view.shape, expected.shape)
    x, y, _, _ = shot["rect"]
    off = _off(view, expected, _not_pointer(shot, view.shape, (x, y)))
    assert off.size > 0.95 * view.shape[0] * view.shape[1]
    return int(off.max()), float((off > 1).mean())


def _render(renderer: Renderer, shot: dict[str, Any]) -> np.ndarray:
    _, _, w, h = shot["rect"]
    return renderer.render_image(shot["scene_"], w, h).astype(int)


def test_the_window_shows_the_view_as_rendered_headless(run: dict[str, Any],
                                                        renderer: Renderer) -> None:
    shot = _shot(run, "window_view", "view")
    expected = _render(renderer, shot)
    worst, share = _matches(shot, expected)
    assert worst <= 1, f"the window's view is {worst}/255 off ({share:.2%} of pixels)"
    # Negative control: the texture blitted with v flipped must fail this check.
    flipped = _shot(run, "window_view", "flipped")
    worst, share = _matches(flipped, expected)
    assert worst > 100 and share > 0.2, "the check cannot see an upside-down view"


def test_the_window_shows_the_heat_map_of_the_frame(run: dict[str, Any],
                                                    renderer: Renderer) -> None:
    data = step(run, "window_view")
    assert data["heatmap_shown"]
    shot = _shot(run, "window_view", "heatmap")
    _, _, w, h = shot["rect"]
    scene = shot["scene_"]
    expected = frame_error(scene, renderer.render_image(scene, w, h, dtype="f32"),
                           w, h).heatmap_rgb_u8.astype(int)
    worst, share = _matches(shot, expected)
    assert worst <= 1, f"the heat map on screen is {worst}/255 off ({share:.2%} of pixels)"
    _, share = _matches(shot, _render(renderer, shot))
    assert share > 0.5, "the window shows the frame, not its heat map"
    worst, share = _matches(_shot(run, "window_view", "heatmap_flipped"), expected)
    assert worst > 100 and share > 0.1, "the check cannot see an upside-down heat map"


def test_a_preset_picked_in_the_panel_is_what_the_window_shows(
        run: dict[str, Any], renderer: Renderer) -> None:
    """The picture on screen is the preset FILE's scene (read here, not the
    lab's state), and not the scene it replaced."""
    shot = _shot(run, "window_gestures", "preset")
    assert shot["preset"] == "specular-falloff"
    _, _, w, h = shot["rect"]
    from_file = presets.load(PRESETS / "specular-falloff.toml")
    worst, share = _matches(shot, renderer.render_image(from_file, w, h).astype(int))
    assert worst <= 1, f"the window is {worst}/255 off the preset file ({share:.2%})"
    before = _shot(run, "window_gestures", "before")
    assert _matches(shot, _render(renderer, before))[1] > 0.05, "the old scene still shows"


def test_orbit_and_zoom_change_what_the_window_shows(run: dict[str, Any],
                                                     renderer: Renderer) -> None:
    before = _shot(run, "window_gestures", "before")
    assert _matches(before, _render(renderer, before))[0] <= 1
    for name in ("orbited", "zoomed"):
        shot = _shot(run, "window_gestures", name)
        assert shot["scene_"].camera != before["scene_"].camera, f"{name}: the camera kept"
        worst, share = _matches(shot, _render(renderer, shot))
        assert worst <= 1, f"{name}: the window is {worst}/255 off its scene ({share:.2%})"
        _, moved = _matches(shot, _view(before))
        assert moved > 0.05, f"{name}: the window's picture did not change ({moved:.2%})"

    def red(shot: dict[str, Any]) -> int:
        v = _view(shot)
        return int(((v[..., 0] > 60) & (v[..., 0] > 2 * v[..., 1] + 20)).sum())

    zoomed = _shot(run, "window_gestures", "zoomed")
    assert red(zoomed) > 1.1 * red(before), "zooming in shows the sphere larger"


def test_tab_shows_the_view_over_the_whole_window(run: dict[str, Any],
                                                  renderer: Renderer) -> None:
    panels = _shot(run, "window_gestures", "panels")
    presenting = _shot(run, "window_gestures", "presenting")
    height, width = presenting["image"].shape[:2]
    assert presenting["rect"] == [0, 0, width, height], "the view fills the window"
    worst, share = _matches(presenting, _render(renderer, presenting))
    assert worst <= 1, f"presenting: {worst}/255 off ({share:.2%})"
    # With the panels, the view is narrower and the rest of the window is not the view.
    x, _, w, _ = panels["rect"]
    assert w < width and _matches(panels, _render(renderer, panels))[0] <= 1
    full = renderer.render_image(panels["scene_"], width, height).astype(int)
    beside = _off(panels["image"][:, x + w:], full[:, x + w:],
                  _not_pointer(panels, panels["image"][:, x + w:].shape, (x + w, 0)))
    assert (beside > 1).mean() > 0.5, "the panels are drawn beside the view"


def test_f11_fills_the_screen_with_the_lab(run: dict[str, Any], renderer: Renderer) -> None:
    shot = _shot(run, "window_gestures", "full_screen")
    height, width = shot["image"].shape[:2]
    assert [width, height] == shot["screen"], "the window covers the whole screen"
    panels = _shot(run, "window_gestures", "panels")
    assert shot["rect"][2] > panels["rect"][2] and shot["rect"][3] > panels["rect"][3]
    worst, share = _matches(shot, _render(renderer, shot))
    assert worst <= 1, f"full screen: {worst}/255 off ({share:.2%})"


def test_the_moving_frame_on_screen_is_the_scene_at_that_moment(
        run: dict[str, Any], renderer: Renderer) -> None:
    """While the light orbits the view may show a reduced frame, stretched: it
    must still be this scene, upright (close to its full render on average,
    far from the upside-down one); reduced, it is not the full frame itself."""
    shot = _shot(run, "window_gestures", "moving")
    before = _shot(run, "window_gestures", "before")
    assert shot["scene_"].lights[0].position != before["scene_"].lights[0].position
    expected = _render(renderer, shot)
    view = _view(shot)
    keep = _not_pointer(shot, view.shape)
    mean = np.abs(view - expected)[keep].mean()
    assert mean < 2.0, f"{mean:.2f} levels from the scene's render on average"
    assert np.abs(view - expected[::-1])[keep].mean() > 20 * max(mean, 0.5)
    if shot["reduced"]:
        assert shot["shown_size"][0] < shot["rect"][2]
        assert (_off(view, expected, keep) > 1).mean() > 0.001, "a reduced frame is coarser"
    else:
        # Full size while the light moves: the frame captured may be one
        # animation step from the scene recorded beside it, so the bound is on
        # how much of it differs (measured: a few pixels at 5 levels), not on
        # the largest difference.
        assert (_off(view, expected, keep) > 1).mean() < 0.02


def test_the_plots_draw_their_marks_for_the_probed_pixel(run: dict[str, Any]) -> None:
    marked = _shot(run, "window_plot_marks", "plots_marked")
    unmarked = _shot(run, "window_plot_marks", "plots_unmarked")
    assert marked["probe"], "the Ctrl+click probed a pixel"
    x, y, w, h = marked["panel"]
    a, b = marked["image"][y:y + h, x:x + w], unmarked["image"][y:y + h, x:x + w]
    changed = np.abs(a - b).max(axis=-1) > 40
    # The marks (a point on each curve, a line at the probed value) and no
    # more: a shifted or scrolled panel would change most of it.
    assert 30 < changed.sum() < 0.1 * changed.size, f"{changed.sum()} panel pixels changed"


def test_f12_while_presenting_shows_its_news_and_saves_the_view_alone(
        run: dict[str, Any], renderer: Renderer) -> None:
    """With the panels hidden there is no status bar: the news of a screenshot
    shows in a box over the view's lower-left corner, and only for a while.
    The file saved is the view alone, without the box."""
    news = _shot(run, "window_news", "news")
    height, width = news["image"].shape[:2]
    assert news["rect"] == [0, 0, width, height], "presenting: the view fills the window"
    assert news["file"] and news["file"] in news["status"]
    expected = _render(renderer, news)
    off = np.abs(news["image"] - expected).max(axis=-1) > 1
    off &= _not_pointer(news, off.shape)
    rows, cols = np.nonzero(off)
    assert rows.size > 500, f"no news box on screen ({rows.size} pixels differ)"
    assert rows.min() > 0.8 * height and cols.min() < 0.05 * width, \
        f"the box is not in the lower-left corner (rows {rows.min()}..{rows.max()})"
    gone = _shot(run, "window_news", "news_gone")
    worst, share = _matches(gone, _render(renderer, gone))
    assert worst <= 1, f"the box stays: the window is {worst}/255 off ({share:.2%})"
    saved = np.asarray(Image.open(news["file"]).convert("RGB")).astype(int)
    assert saved.shape == expected.shape
    assert int(np.abs(saved - expected).max()) <= 1, "the screenshot file is not the view alone"


def test_flat_keeps_the_shading_panel_and_a_long_tooltip_fits_the_window_at_2x(
        run: dict[str, Any]) -> None:
    """Flat shows its flat-normal row (a missing tooltip key broke the panel
    there); a long tooltip at 2x is wrapped inside the window, its right edge
    on screen, instead of one line cut off at the window's edge mid-word."""
    data = step(run, "window_tooltip")
    assert "Flat normal" in data["panel_text"] and "Face (textbook)" in data["panel_text"]
    assert data["tooltip_shown"], "no tooltip over Gouraud"
    shot = _shot(run, "window_tooltip", "tooltip")
    x, y, w, h = shot["tip"]
    width = shot["image"].shape[1]
    assert x >= 0 and x + w <= width, f"the tooltip spans x {x}..{x + w}, the window {width}"
    # Its background is on screen up to its own right edge, and its text wrapped
    # onto more than one line (taller than two lines of text at 2x).
    inside = shot["image"][y + 4:y + h - 4, x + w - 6]
    assert (np.abs(inside - np.asarray(shot["tip_bg"])).max(axis=-1) <= 12).mean() > 0.8
    assert h > 3 * 26, f"the tooltip is {h} px tall: one line"


def test_the_section_after_stats_starts_on_its_own_line(run: dict[str, Any]) -> None:
    """Before the first Measure the button stood alone on its line with a
    same_line() after it, and the Exercise header was drawn beside it."""
    shot = _shot(run, "window_stats_layout", "stats")
    mx0, my0, mx1, my1 = shot["measure"]
    ex0, ey0, _, _ = shot["exercise"]
    assert ey0 >= my1 and abs(ex0 - mx0) < 8, (shot["measure"], shot["exercise"])
    # On screen: right of the button, along its middle, only the panel's background.
    row = shot["image"][round((my0 + my1) / 2), round(mx1) + 8:round(mx1) + 150]
    assert int(np.ptp(row, axis=0).max()) <= 12, "something drawn beside Measure"


def test_a_dialog_title_bar_hides_what_lies_behind_it(run: dict[str, Any]) -> None:
    """The path dialog lies over the 3D view and the side panel. Its title
    bar, right of the title's text, is one colour: the theme's active title
    was half-transparent, and the panel's controls read through it."""
    shot = _shot(run, "window_dialog_title", "dialog")
    x, y, w, h = shot["title"]
    panel_x = shot["rect"][2]  # the view ends where the panel begins
    assert x < panel_x < x + w, "the dialog spans the view and the panel"
    band = shot["image"][y + 2:y + h - 2, x + w // 2:x + w - 4]
    spread = int(np.ptp(band.reshape(-1, 3), axis=0).max())
    assert spread <= 4, f"the title bar shows what is behind it ({spread} levels apart)"


def test_a_status_line_too_long_at_2x_keeps_its_start_and_its_file_name(
        run: dict[str, Any]) -> None:
    """At 2x in a small window a saved file's path ran off the status bar's
    right edge, its file name cut; now the middle is left out, shown as '...'."""
    data = step(run, "window_tooltip")
    text = data["status_text"]
    drawn = text[text.rindex("Screenshot 1280x720 saved"):].splitlines()[0].strip()
    assert "..." in drawn and drawn.endswith("lightlab-20261215-070722-001.png"), drawn
    assert len(drawn) < len(data["long_status"])


def test_typing_in_the_path_dialog_replaces_what_it_shows(run: dict[str, Any]) -> None:
    """Open... after a Save As showed the path just saved with the caret at
    its end: typed, a file name was appended to it ("first.tomlother.toml")."""
    data = step(run, "window_dialog_title")
    assert data["saved_as"].endswith("first.toml")
    assert data["typed_in_open"] == "other.toml"


def test_a_section_clicked_open_at_2x_is_scrolled_into_view(run: dict[str, Any]) -> None:
    """At 2x a header near the panel's bottom opened out of sight: clicked,
    Stats showed nothing until the panel was scrolled by hand."""
    s = step(run, "window_section_scroll")
    assert s["stats"] is not None, s
    shown_whole = s["exercise"] is not None and s["exercise"] <= s["height"] - s["header"] / 2
    header_on_top = s["stats"] <= s["header"]
    assert shown_whole or header_on_top, f"Stats opened out of sight: {s}"


def _rows(run: dict[str, Any], scale: str) -> dict[str, Any]:
    return _shot(run, "window_narrow_rows", f"rows-{scale}")


@pytest.mark.parametrize("scale", ["1x", "2x"])
def test_every_colour_number_drawn_has_room_for_three_decimals(
        run: dict[str, Any], scale: str) -> None:
    """At 2x in a 960x540 window the colour fields' three numbers were cut
    from "0.000" to "0.0". A number field drawn is at least as wide as
    "0.000" needs; each colour field, drawn or swatch alone, lies inside the
    panel's visible part."""
    shot = _rows(run, scale)
    left, _, right, _ = shot["panel"]
    for label, parts in shot["fields"].items():
        swatch = parts["##ColorButton"]
        assert swatch is not None, f"{label}: no swatch at {scale}"
        assert left - 1 <= swatch[0] and swatch[2] <= right + 1, (label, swatch, shot["panel"])
        for axis in ("##X", "##Y", "##Z"):
            if (field := parts[axis]) is not None:
                width = field[2] - field[0]
                assert width >= shot["number_w"] - 0.5, \
                    f"{label} {axis} is {width:.0f} px at {scale}, '0.000' needs " \
                    f"{shot['number_w']:.0f}"
                assert left - 1 <= field[0] and field[2] <= right + 1, (label, axis, field)


def test_the_colour_numbers_stay_where_they_fit_and_the_swatch_shows_the_colour(
        run: dict[str, Any]) -> None:
    """At 1x the numbers are there; at 2x in the small window, the swatch
    alone, and on screen it is the material's colour (its picker shows the
    numbers)."""
    wide, narrow = _rows(run, "1x"), _rows(run, "2x")
    assert all(p["##X"] is not None for p in wide["fields"].values()), wide["fields"]
    assert all(p["##X"] is None for p in narrow["fields"].values()), narrow["fields"]
    material = narrow["scene_"].objects[0].material
    for label, name in (("ka (ambient)", "ka"), ("kd (diffuse)", "kd"), ("ks (specular)", "ks"),
                        ("ke (emission)", "emission")):
        x0, y0, x1, y1 = narrow["fields"][label]["##ColorButton"]
        inner = narrow["image"][round(y0) + 6:round(y1) - 6, round(x0) + 6:round(x1) - 6]
        expected = np.round(255 * np.clip(np.asarray(getattr(material, name)), 0, 1))
        off = np.abs(inner.reshape(-1, 3) - expected).max(axis=-1)
        assert (off <= 1).mean() > 0.9, f"{label}'s swatch is not {expected}: {inner[0, 0]}"


@pytest.mark.parametrize("scale", ["1x", "2x"])
def test_the_scene_buttons_share_their_rows_inside_the_panel(
        run: dict[str, Any], scale: str) -> None:
    """At 2x in a small window "Save As..." ran past the panel's edge. Open,
    Save and Save As share one row, and Reset, Undo and Redo the next, none
    overlapping another, all inside the panel's visible part."""
    shot = _rows(run, scale)
    left, _, right, _ = shot["panel"]
    b = shot["buttons"]
    assert all(r is not None for r in b.values()), b
    for row in (("Open...", "Save", "Save As..."), ("###reset", "Undo", "Redo")):
        rects = [b[name] for name in row]
        assert len({round(r[1]) for r in rects}) == 1, f"{row} are not one row: {rects}"
        for a, c in itertools.pairwise(rects):
            assert a[2] <= c[0], f"{row} overlap: {rects}"
        assert left - 1 <= rects[0][0] and rects[-1][2] <= right + 1, (row, rects, shot["panel"])


def test_a_drag_during_record_is_drawn_as_the_mouse_moves_and_stops_with_it(
        run: dict[str, Any], renderer: Renderer) -> None:
    """Record with its encoder stalled behind a full queue: the drag still
    orbits the view on screen, frame by frame, and after the button is up the
    window holds the released camera's picture (it once kept playing the drag
    out, the GUI thread waiting for ffmpeg). The clip is saved afterwards."""
    data = step(run, "window_drag_while_recording")
    assert data["stalled"], "the encoder's queue never filled: the test did not stall it"
    assert data["drag_frames"] >= 12, data["drag_frames"]
    before = _shot(run, "window_drag_while_recording", "before")
    released = _shot(run, "window_drag_while_recording", "released")
    later = _shot(run, "window_drag_while_recording", "later")
    assert released["scene_"].camera != before["scene_"].camera, "the drag did not orbit"
    assert released["camera"] == later["camera"], "the camera moved after the release"
    for shot in (released, later):
        worst, share = _matches(shot, _render(renderer, shot))
        assert worst <= 1, f"not the released camera's view: {worst}/255 ({share:.2%})"
    assert data["clip"] is not None and "Recorded" in data["status"], data["status"]
    assert data["taken"] > 1, "the encoder never went on"
