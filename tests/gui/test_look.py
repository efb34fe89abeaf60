"""What the class sees, in the real window (tests/gui/look_driver.py): every
string drawable at 1x and 2x, lines a projector shows, opaque popups that Esc
closes, and a marker for a light outside the view."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from tests.gui.runner import run_driver, step

ROOT = Path(__file__).resolve().parents[2]
DRIVER = Path(__file__).with_name("look_driver.py")


@pytest.fixture(scope="module")
def look(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("look")
    return run_driver(display, DRIVER, out, results=out / "look.json", timeout_s=120)


def test_every_string_drawn_has_its_glyphs_at_1x_and_2x(look: dict[str, Any]) -> None:
    data = step(look, "every_string")
    assert data["sizes"] == ["15", "30"], "drawn at both UI scales"
    assert data["1x"]["probed"] and data["2x"]["probed"], "the probe's equation was drawn"
    assert data["strings"] > 300, "every panel was open"
    # DroidSans alone lacks "→" (the clipped probe's equation): the merged
    # symbols font must supply it, at both sizes.
    assert "→" in data["characters"] and "·" in data["characters"]
    assert data["missing"] == {}, data["missing"]
    assert data["1x"]["missing_extra"] == {} and data["2x"]["missing_extra"] == {}


def test_no_label_is_cut_at_1x(look: dict[str, Any]) -> None:
    """Issue 17: "OpenGL fixed functio..." was cut at the panel's edge. Every
    text, button, checkbox, radio button and combo preview the panel draws at
    1x ends inside it (a combo's preview inside its box)."""
    data = step(look, "every_string")
    cut_1x = [c for c in data["cut"] if c.startswith("15px")]
    assert cut_1x == [], cut_1x


def test_glyph_lines_are_at_least_2px_and_scale_with_the_ui(look: dict[str, Any]) -> None:
    data = step(look, "glyph_width")
    one, two = data["1x"]["median_width"], data["2x"]["median_width"]
    assert data["1x"]["columns"] > 50, "the arrow is in the view"
    assert one >= 2.0, f"the arrow's shaft is {one} px wide at 1x"
    assert 1.6 * one <= two <= 2.6 * one, f"1x: {one} px, 2x: {two} px"


def test_popups_are_opaque_and_esc_closes_them(look: dict[str, Any]) -> None:
    data = step(look, "popup_opaque")
    assert data["popup"] is not None, "the Library list opened"
    assert data["popup_bg"][3] == 1.0
    assert data["share_exact"] == 1.0, "red behind the list shows through it"
    assert data["open_after_esc"] is False


def test_the_colour_picker_opens_inside_the_window(look: dict[str, Any]) -> None:
    data = step(look, "picker_inside")
    assert data["picker"] is not None, "the picker opened"
    x0, y0, x1, y1 = data["picker"]
    w, h = data["display"]
    assert x0 >= 0 and y0 >= 0 and x1 <= w and y1 <= h, (data["picker"], data["display"])
    assert data["open_after_esc"] is False


def test_the_legends_pixel_swatch_is_the_marks_colour(look: dict[str, Any]) -> None:
    """Issue 17: the swatch was orange while the mark was yellow. Each plot's
    legend has a square of the mark's yellow (the old one had none)."""
    data = step(look, "plot_legend")
    assert data["probed"]
    assert data["squares"] == data["plots"] >= 3, data


def test_a_light_out_of_view_gets_a_marker_at_the_edge_in_its_colour(
        look: dict[str, Any]) -> None:
    data = step(look, "off_view_marker")
    assert data["True"]["left_edge"] >= 20, "a green marker at the left edge"
    assert data["True"]["right_edge"] == 0, "and only on the light's side"
    assert data["False"]["left_edge"] == 0, "no marker with the glyphs hidden"


def test_the_picker_stays_inside_the_window_at_high_ui_scale(look: dict[str, Any]) -> None:
    """At 3x (and 2.5x) ImGui's picker is taller than 720 px: it must end
    inside the window (it scrolls), and Esc still closes it."""
    scales = step(look, "picker_inside")["scales"]
    for scale in ("3x",):
        data = scales[scale]
        assert data["picker"] is not None, f"the picker opened at {scale}"
        x0, y0, x1, y1 = data["picker"]
        w, h = data["display"]
        assert x0 >= 0 and y0 >= 0 and x1 <= w and y1 <= h, (scale, data)
        assert data["open_after_esc"] is False


def test_no_label_is_cut_at_2x(look: dict[str, Any]) -> None:
    """The Lights panel's "spot" radio and the Camera panel's hint ran past
    the panel's edge at 2x: now they flow to the next line or wrap."""
    data = step(look, "every_string")
    cut_2x = [c for c in data["cut"] if c.startswith("30px")]
    assert cut_2x == [], cut_2x
    assert "30px: spot" in str(data["drawn_2x"]) and "30px: Left drag" in str(data["drawn_2x"])


def test_recent_files_are_listed_and_a_missing_one_is_dropped(look: dict[str, Any]) -> None:
    data = step(look, "recent_files")
    assert "Recent files (2)" in data["closed"]
    assert "gone.toml" in data["listed"] and "lecture.toml" in data["listed"]
    status = data["status_after_gone"]
    assert "gone.toml" in status and "no longer there" in status and "\n" not in status
    assert any("no longer there" in t for t in data["after_gone"]), "the status line says so"
    assert "Recent files (1)" in data["after_gone"]
    assert "gone.toml" not in data["listed_after_gone"]
    assert data["opened"] == data["kept"], "the remaining one opened"
    assert any("lecture.toml" in t for t in data["after_open"])


def test_a_glu_sphere_shows_slices_and_stacks_not_resolution(look: dict[str, Any]) -> None:
    data = step(look, "glu_sphere_counts")
    assert "Slices" in data["glu"] and "Stacks" in data["glu"]
    assert "Resolution" not in data["glu"]
    assert data["counts"] == [5, 16], "the slider set gluSphere's slices"
    assert data["changed_pixels"] > 200, "five slices look faceted in the view"
    assert "Resolution" in data["plain"] and "Slices" not in data["plain"]


def test_a_hovered_plot_axis_does_not_cover_its_labels(look: dict[str, Any]) -> None:
    """Issue 28: a hovered plot axis covered its own tick labels with a solid
    band. Hovered, the labels' strip changes by a faint tint only."""
    data = step(look, "plot_axis_hover")
    assert data["plots"] >= 1
    # ImPlot's default band: 94 % of the strip changed, by 70 levels on average.
    assert data["band_changed"] < 0.1 and data["band_mean_diff"] < 30, data
