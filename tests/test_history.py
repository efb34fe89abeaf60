"""The undo history (app/state/history.py) on its own: whole scenes on two stacks,
a drag or a burst of notches one step. No window: History needs none."""

from __future__ import annotations

from dataclasses import replace

from app.model.scene import Scene
from app.state.history import MAX_STEPS, History


def _scenes(n: int) -> list[Scene]:
    """n scenes told apart by their title."""
    return [replace(Scene(), title=f"scene {i}") for i in range(n)]


def test_a_new_edit_after_an_undo_drops_the_redo() -> None:
    """Undo, then edit: the undone future is gone (redo would bring back a
    scene the new edit never built on)."""
    a, b, c = _scenes(3)
    h = History()
    h.record(a, None)  # a -> b
    assert h.undo(b) == a and h.redo_stack == [b]
    h.record(a, None)  # a -> c, a new edit from a
    assert h.redo_stack == [] and h.redo(c) is None
    assert h.undo(c) == a


def test_undo_then_redo_then_undo_again_walks_the_same_scenes() -> None:
    a, b, c = _scenes(3)
    h = History()
    h.record(a, None)  # a -> b
    h.record(b, None)  # b -> c
    assert h.undo(c) == b
    assert h.undo(b) == a
    assert h.redo(a) == b
    assert h.redo(b) == c
    assert h.redo(c) is None
    assert h.undo(c) == b, "a redone step can be undone again"
    assert h.undo(b) == a
    assert h.undo(a) is None


def test_the_history_keeps_the_last_max_steps() -> None:
    scenes = _scenes(MAX_STEPS + 5)
    h = History()
    for s in scenes[:-1]:
        h.record(s, None)
    assert len(h.undo_stack) == MAX_STEPS
    assert h.undo_stack[0] == scenes[4], "the oldest steps go first"


def test_a_drag_is_one_step_and_the_next_gesture_another() -> None:
    a, b, c = _scenes(3)
    h = History()
    for s in (a, b, c):  # one widget held: each frame an edit
        h.record(s, "light-0-position")
    assert h.undo_stack == [a]
    h.close()
    h.record(c, "light-0-position")  # released, then dragged again
    assert h.undo_stack == [a, c]


def test_after_an_undo_the_same_widget_starts_a_new_step() -> None:
    """The drag's key stays open while the widget is held; an undo in the
    middle (Ctrl+Z while holding it) must end the gesture, or the next edit of
    that widget would join a step that is no longer on the stack."""
    a, b = _scenes(2)
    h = History()
    h.record(a, "material-kd")
    assert h.undo(b) == a
    h.record(a, "material-kd")
    assert h.undo_stack == [a]
    h = History()
    h.record(a, "material-kd")
    h.undo(b)
    h.redo(a)
    h.record(b, "material-kd")
    assert h.undo_stack == [a, b], "after a redo too"


def test_a_long_burst_of_notches_is_one_step_timed_from_its_last_notch() -> None:
    """Wheel notches 0.5 s apart for 5 s, with a 0.6 s burst: each notch is
    within 0.6 s of the one before, so the whole burst is one step, although
    it lasts far longer than 0.6 s; a pause of 0.7 s starts a new step."""
    scenes = _scenes(12)
    h = History()
    t = 0.0
    for s in scenes[:11]:
        h.record(s, "view-zoom", burst_s=0.6, now=t)
        h.close()
        t += 0.5
    assert h.undo_stack == [scenes[0]]
    h.record(scenes[11], "view-zoom", burst_s=0.6, now=t - 0.5 + 0.7)
    assert h.undo_stack == [scenes[0], scenes[11]]
