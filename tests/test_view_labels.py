"""Where the 3D view puts the probe's vector labels (app.gui.view_labels.spread):
each by its arrow's tip, none over another, all inside the view."""

from __future__ import annotations

import itertools

from app.gui.view_labels import Box, spread

VIEW = (0.0, 0.0, 400.0, 300.0)


def _overlap(a: Box, b: Box) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def test_labels_far_apart_stay_where_they_were_wanted() -> None:
    wanted = [(10.0, 10.0, 20.0, 16.0), (200.0, 100.0, 20.0, 16.0)]
    assert spread(wanted, VIEW) == wanted


def test_tips_on_one_spot_give_labels_one_above_another() -> None:
    """N, V and H all towards the viewer: their tips project to one point."""
    wanted = [(150.0, 120.0, 22.0, 18.0)] * 4
    placed = spread(wanted, VIEW)
    assert placed[0] == wanted[0]
    for a, b in itertools.combinations(placed, 2):
        assert not _overlap(a, b), (a, b)
    for x, y, _, h in placed:
        assert x == 150.0 and abs(y - 120.0) <= 2 * h  # still by the tip


def test_labels_at_the_edge_are_moved_inside_and_apart() -> None:
    wanted = [(395.0, 295.0, 30.0, 18.0), (390.0, 299.0, 30.0, 18.0)]
    placed = spread(wanted, VIEW)
    for x, y, w, h in placed:
        assert x >= 0.0 and x + w <= 400.0 and y >= 0.0 and y + h <= 300.0
    assert not _overlap(*placed)
