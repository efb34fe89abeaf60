"""app.state.elide: a status line too long for its window keeps its start and
its end (the file name), and says it left something out."""

from __future__ import annotations

from app.state.elide import MARK, middle


def test_a_line_that_fits_is_left_alone() -> None:
    assert middle("Saved /tmp/x.toml", lambda s: len(s) <= 40) == "Saved /tmp/x.toml"


def test_a_long_path_loses_its_middle_and_keeps_the_file_name() -> None:
    line = ("Screenshot 1280x720 saved to /home/teacher/.local/share/lightlab/"
            "screenshots/lightlab-20261215-070722-001.png")
    for width in (30, 50, 80):
        shown = middle(line, lambda s, w=width: len(s) <= w)
        assert len(shown) == width, (width, shown)  # as much as fits, no less
        assert MARK in shown and shown.startswith("Screen") and shown.endswith("001.png")
        head, tail = shown.split(MARK)
        assert line.startswith(head) and line.endswith(tail)


def test_nothing_fits_but_the_mark() -> None:
    assert middle("abcdef", lambda s: len(s) <= 3) == MARK
