"""Issue 26: every budget checked from the request, before the work, and the
Python API keeping the command line's promises: each attack is one line of
PresetError (a ValueError), never a moderngl, numpy or Python traceback."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest

from app import api
from app.content import animate, sweep
from app.gui import settings
from app.model import budgets
from app.scenefiles import presets
from app.scenefiles.presets import PresetError


def _one_line(e: pytest.ExceptionInfo[BaseException]) -> str:
    text = str(e.value)
    assert "\n" not in text and len(text) < 300, text
    return text


@pytest.mark.parametrize(("width", "height", "words"), [
    (0, 0, "expected 1 ... 8192 pixels, got 0"),
    (-5, 10, "got -5"),
    (100_000, 100_000, "got 100000"),
    (10.5, 10, "expected a whole number of pixels"),
    (True, 10, "expected a whole number of pixels"),
])
def test_the_api_checks_a_pictures_size_as_the_command_line_does(
        width: object, height: object, words: str) -> None:
    scene = api.load("course-init")
    for draw in (scene.render, scene.reference):
        with pytest.raises(PresetError) as e:
            draw(width, height)  # type: ignore[arg-type]
        assert words in _one_line(e)


def test_a_reference_too_big_is_refused_before_a_byte_is_allocated(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from app.reference import render as reference

    def never(*_: object, **__: object) -> None:
        raise AssertionError("the reference was started")

    monkeypatch.setattr(reference, "render", never)
    with pytest.raises(PresetError) as e:
        api.load("course-init").reference(8000, 8000)
    assert "the float64 reference draws at most" in _one_line(e)
    with pytest.raises(PresetError):
        api.load("course-init").reference(20000, 20000)
    # Within the budget it is drawn (here: the stand-in says so).
    with pytest.raises(AssertionError, match="started"):
        api.load("course-init").reference(1024, 1024)
    assert budgets.REFERENCE_BUDGET // budgets.REFERENCE_BYTES_PER_PIXEL >= 1024 * 1024


def test_save_writes_only_a_png(tmp_path: Path) -> None:
    with pytest.raises(PresetError) as e:
        api.load("course-init").save(tmp_path / "pic.jpg", 8, 8)
    assert "a lab picture is a .png file" in _one_line(e)
    assert list(tmp_path.iterdir()) == []


def test_set_with_a_value_no_preset_holds_is_one_line() -> None:
    for value in (None, object(), {1: 2}):
        with pytest.raises(PresetError) as e:
            api.load("course-init").set("material.shininess", value)
        assert "expected a value a preset can hold" in _one_line(e)


def test_rendering_from_another_thread_says_which_thread_draws() -> None:
    scene = api.load("course-init")
    assert scene.render(4, 4).shape == (4, 4, 3)  # this thread draws first
    caught: list[BaseException] = []

    def elsewhere() -> None:
        try:
            scene.render(4, 4)
        except BaseException as e:
            caught.append(e)

    worker = threading.Thread(target=elsewhere)
    worker.start()
    worker.join()
    assert len(caught) == 1 and isinstance(caught[0], PresetError), caught
    assert "the API draws on the thread that first drew" in str(caught[0])
    assert scene.render(4, 4).shape == (4, 4, 3)  # and this thread still can


@pytest.mark.parametrize(("seconds", "fps"), [(1e308, 240.0), (1e6, 240.0), (float("inf"), 1.0)])
def test_frames_are_counted_as_numbers_before_any_integer(seconds: float, fps: float) -> None:
    with pytest.raises(PresetError) as e:
        animate.frame_count(seconds, fps)
    _one_line(e)


@pytest.mark.parametrize(("text", "words"), [
    ("material.shininess=1:1000:²", "expected a whole number"),
    ("material.shininess=1:1000:٣", "expected a whole number"),
    ("material.shininess=1:1000:" + "9" * 40, "at most 30 digits"),
    ("material.shininess=1e308:-1e308:3", "beyond the float range"),
])
def test_vary_counts_and_ranges(text: str, words: str) -> None:
    with pytest.raises(PresetError) as e:
        sweep.parse_vary(text)
    assert words in _one_line(e)


def test_an_index_of_five_thousand_digits_is_out_of_range() -> None:
    scene = presets.load(presets.find("course-init"))
    with pytest.raises(PresetError) as e:
        presets.apply_override(scene, f"objects[{'9' * 5000}].material.kd=[1, 0, 0]")
    assert "list index out of range" in _one_line(e)


def test_settings_nested_five_thousand_deep_are_a_bad_file() -> None:
    raw = ("ui_scale = " + "[" * 5000 + "]" * 5000 + "\n").encode()
    with pytest.raises(settings.SettingsError) as e:
        settings.parse(raw)
    assert "not a settings file" in _one_line(e)


def test_whole_number_takes_ascii_digits_only() -> None:
    assert budgets.whole_number("042", "x", "n") == 42
    for text in ("", "-1", "1.5", "²", " 1"):
        with pytest.raises(PresetError):
            budgets.whole_number(text, "x", "n")
