"""Issue 23: the shipped lecture given in the real window (tests/gui/lecture_driver.py).

On every step, forward to the end and back to the start, the 3D view's pixels
are held against a headless render of the scene the step showed in that frame
(its split or term view composed the same way from the headless renderer), the
caption is in ImGui's log of the text drawn, and in presentation mode the
speaker notes are not."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.content import lectures
from app.render.renderer import Renderer
from app.scenefiles import presets
from app.state.instruments import SplitMode, TermMode, split_scenes, term_view
from tests.gui.runner import engine_run, step

DRIVER = Path(__file__).with_name("lecture_driver.py")
RUN_TIMEOUT_S = 300
# Steps that draw lines into the view (the probe's vectors, the mesh's normals):
# the rest of the picture must still be the render.
DRAWN_OVER_SHARE = 0.95


@pytest.fixture(scope="module")
def run(display: str, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    results = engine_run(display, DRIVER, tmp_path_factory.mktemp("lecture"), RUN_TIMEOUT_S)
    return results


@pytest.fixture(scope="module")
def lecture() -> lectures.Lecture:
    return lectures.load(lectures.find("lighting"))


def _expected(renderer: Renderer, record: dict[str, Any], scene_path: Path) -> np.ndarray:
    """What the view should show: the headless render of the frame's scene, as
    the step's split or term view composes it."""
    scene = presets.load(scene_path)
    w, h = record["size"]
    split = SplitMode(record["split"])
    if split is not SplitMode.OFF:
        a, b = split_scenes(scene, split, "phong-full")
        left, right = renderer.render_image(a, w, h), renderer.render_image(b, w, h)
        columns = np.arange(w) + 0.5 < record["split_x"] * w
        return np.where(columns[None, :, None], left, right)
    term = term_view(scene, TermMode(record["term"]), record["term_light"],
                     tuple(record["marker"]))  # type: ignore[arg-type]
    return renderer.render_image(scene, w, h, term=term)


def _records(run: dict[str, Any], phase: str) -> list[tuple[str, dict[str, Any]]]:
    data = step(run, phase)
    return [(f"{phase}-{k}", v) for k, v in sorted(data.items())
            if isinstance(v, dict) and "step" in v and k != "past_end"]


def test_the_lecture_steps_forward_to_the_end_and_back(run: dict[str, Any],
                                                      lecture: lectures.Lecture) -> None:
    opened = step(run, "open")
    assert opened["opened"] and opened["presentation"] and opened["step"] == 1
    forward = [r["step"] for _, r in _records(run, "forward")]
    back = [r["step"] for _, r in _records(run, "back")]
    count = len(lecture.steps)
    assert 15 <= count <= 30
    assert forward == list(range(2, count + 1))
    assert back == list(range(1, count))
    assert step(run, "forward")["past_end"]["step"] == count  # PageDown at the end stays


@pytest.mark.parametrize("phase", ["forward", "back"])
def test_every_step_shows_its_scene_and_its_caption_but_never_its_notes(
        run: dict[str, Any], renderer: Renderer, phase: str) -> None:
    out = Path(run["_out"])
    records = _records(run, phase)
    if phase == "forward":
        records = [("forward-01", step(run, "open")), *records]
    for name, record in records:
        view = np.load(out / f"{name}.npy").astype(int)
        expected = _expected(renderer, record, out / f"{name}.toml").astype(int)
        close = np.abs(view - expected).max(axis=-1) <= 1
        where = f"step {record['step']} ({record['heading']})"
        if record["normals"] or record["probe_pixel"] is not None:
            assert close.mean() >= DRAWN_OVER_SHARE, f"{where}: {close.mean():.3f}"
        else:
            assert close.all(), f"{where}: {(~close).sum()} pixels differ from the render"
        text = record["text"]
        assert record["heading"] in text, where
        for line in record["caption"].splitlines():
            assert _words(line) in _words(text), f"{where}: caption line not drawn: {line!r}"
        assert record["presentation"]
        assert record["notes"] and record["notes"] not in text, f"{where}: notes on screen"


def test_at_2x_every_caption_is_drawn_whole_inside_its_band(run: dict[str, Any],
                                                            lecture: lectures.Lecture) -> None:
    """At 2x in a 1280x720 window the caption band beside a step's instruments
    is narrow, and it may take at most 40% of the window's height: a long
    caption in full-size type ran past the band's bottom and was cut
    mid-sentence. The type now shrinks until heading and caption fit."""
    steps = step(run, "at_2x")["steps"]
    assert [r["step"] for _, r in sorted(steps.items())] == list(range(1, len(lecture.steps) + 1))
    for _, r in sorted(steps.items()):
        _, y, _, h = r["band"]
        assert h > 0, f"step {r['step']}: no caption band"
        assert r["text_bottom"] <= y + h + 1, \
            f"step {r['step']} ({r['heading']}): the caption runs {r['text_bottom'] - y - h:.0f} " \
            f"px past its band"


def _words(text: str) -> str:
    """Text as words, however it was wrapped: rows joined, no-break spaces as spaces."""
    return " ".join(text.replace(lectures.NO_BREAK, " ").split())


def test_at_2x_no_caption_row_breaks_an_equation_at_its_equals_sign(
        run: dict[str, Any]) -> None:
    """At 2x the band's rows read "... like a mirror: I" over "= Ip ks (R·V)^n":
    each "=" is held to its neighbours now. Read in ImGui's log of the text
    drawn, where each row of the band is a line: every caption is there whole,
    and no row of it starts or ends with "="."""
    broken_anywhere = 0
    for _, r in sorted(step(run, "at_2x")["steps"].items()):
        caption = _words(r["caption"])
        whole = {_words(line) for line in r["caption"].splitlines()}
        assert caption in _words(r["text"]), f"step {r['step']}: the caption is not drawn whole"
        rows = [_words(row) for row in r["text"].splitlines()]
        ours = [row for row in rows if len(row) > 2 and row in caption]
        for row in ours:
            assert not row.startswith("=") and not row.endswith("="), \
                f"step {r['step']} ({r['heading']}): a row breaks its equation: {row!r}"
        broken_anywhere += sum(row not in whole for row in ours)
    assert broken_anywhere, "no caption wrapped at 2x: the check saw nothing"
    # Narrower bands than this window's: the rows the band would draw, in its
    # type at 2x, at every width from 12 to 60 em.
    for width, at in step(run, "at_2x")["rows_by_width"].items():
        for row in at:
            assert not row.startswith("=") and not row.endswith("="), \
                f"a band {width} px wide breaks an equation: {row!r}"


def test_at_2x_a_step_that_shows_code_shows_whole_lines(run: dict[str, Any]) -> None:
    """At 2x the code view beside "The OpenGL steps" cut light.c's lines at
    the panel's edge ("{ 1.0, 1.0,"), to be read only by scrolling sideways,
    which a projector cannot. A step that shows code wraps its lines: the
    code box has nothing past its right edge."""
    shown = [r for _, r in sorted(step(run, "at_2x")["steps"].items()) if "code_past_edge" in r]
    assert len(shown) >= 2, "no step showed its code"
    for r in shown:
        assert r["code_past_edge"] == 0.0, \
            f"step {r['step']} ({r['heading']}): the code runs {r['code_past_edge']} px past"


def test_a_wrapped_numbered_line_continues_past_its_number(run: dict[str, Any]) -> None:
    """light.c's lines 12 to 28, numbered ("NNN  code") and wrapped at 2x:
    a continuation started under the number's column, as if the number were
    the code's indentation. In the window, the two columns between a number
    and its code hold no text on any row: every continuation starts further in."""
    boxes = [r["numbered_box"] for _, r in sorted(step(run, "at_2x")["steps"].items())
             if "numbered_box" in r]
    assert boxes, "no step showed numbered lines"
    for box in boxes:
        image = np.load(box["pixels"]).astype(int)
        x0, y0, x1, y1 = (round(v) for v in box["inner"])
        left = x0 + box["padding"]
        text_cols = image[y0:y1, round(left + 0.1 * box["char"]):round(left + 2.9 * box["char"])]
        gap = image[y0:y1, round(left + 3.1 * box["char"]):round(left + 4.9 * box["char"])]
        background = np.median(image[y0:y1, x0:x1].reshape(-1, 3), axis=0)
        assert _inked_rows(text_cols, background) > 0, "no line numbers found in the box"
        inked = _inked_rows(gap, background)
        assert inked == 0, f"{inked} pixel rows of text between the numbers and the code: " \
            "a continuation under the number"


def _inked_rows(strip: np.ndarray, background: np.ndarray) -> int:
    """Rows of `strip` with a pixel well off the box's background: text."""
    return int((np.abs(strip - background).max(axis=(1, 2)) > 48).sum())


def test_the_steps_instruments_labels_and_motion_are_on_show(
        run: dict[str, Any], lecture: lectures.Lecture) -> None:
    records = {r["step"]: r for _, r in _records(run, "forward")}
    for s in lecture.steps[1:]:
        record = records[s.number]
        assert record["split"] == s.show.split.value
        assert record["term"] == s.show.false_colour.value
        assert record["normals"] == s.show.normals
        assert record["labels"] == list(s.labels)
        assert (record["probe_pixel"] is not None) == (s.show.probe is not None)
        assert record["motion"] == (s.motion is not None)


def test_black_screen_detour_and_return(run: dict[str, Any]) -> None:
    from PIL import Image

    keys = step(run, "keys")
    assert keys["end"] > 1 and keys["home"] == 1
    black = np.asarray(Image.open(Path(run["_out"]) / "black.png").convert("RGB"))
    # Everything black but the pointer Xvfb draws into the capture.
    assert (black.max(axis=-1) == 0).mean() > 0.995
    assert keys["black"]["black"] and not keys["unblack"]
    assert keys["detour"]["detour"] and not keys["restored"]["detour"]
    assert keys["restored"]["step"] == 1


def test_a_step_opens_its_exercise_and_the_panel_shows_the_notes(
        run: dict[str, Any], lecture: lectures.Lecture) -> None:
    data = step(run, "exercise")
    assert data["want"] == lecture.steps[-1].exercise == data["exercise"] == "diffuse"
    assert not data["presentation"]
    assert lecture.steps[-1].notes in data["text"], "the teacher's panel shows the notes"


def test_a_section_a_step_opens_at_2x_is_scrolled_in_whole(run: dict[str, Any],
                                                          lecture: lectures.Lecture) -> None:
    """At 2x, stepping to the exercise's step opens the Exercise section at the
    panel's bottom: its buttons' row lies inside the panel's visible part. (In
    a 1400x860 window the text above settled a line longer a frame after the
    section opened, and the buttons were cut off; in this window the layout
    settles at once, so tests/test_section_scroll.py holds that mechanism.)"""
    data = step(run, "exercise_at_2x")
    assert data["step"] == len(lecture.steps)
    assert data["row"] is not None, "the Exercise section's buttons were not drawn"
    top, bottom = data["visible"]
    assert top - 1 <= data["row"][0] and data["row"][1] <= bottom + 1, data


def test_close_and_open_again_from_the_scene_panels_list(run: dict[str, Any],
                                                        lecture: lectures.Lecture) -> None:
    data = step(run, "pick")
    assert data["closed"] and data["reopened"] and data["step"] == 1
    assert data["label"] == f"Lighting, step 1 of {len(lecture.steps)}"

