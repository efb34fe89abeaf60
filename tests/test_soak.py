"""A shorter soak than `lightlab soak` (10,000 frames): the same script, the
same checks (app/measure/soak.py, the script in app/state/soak_driver.py).
(Bad input, one file or value at a time, is tests/test_robustness.py's.)"""

from __future__ import annotations

import random

import moderngl
import pytest

from app.measure import soak
from app.state import soak_driver
from app.state.state import AppState, load_preset, preset_names

FRAMES = 500


@pytest.fixture(scope="module")
def result(gl_context: moderngl.Context) -> soak.SoakResult:
    assert gl_context.error == "GL_NO_ERROR"
    return soak.run_soak(gl_context, soak_driver.ScriptedSession(), frames=FRAMES, seed=1,
                         warmup=FRAMES // 2)


def test_no_gl_error_and_no_nan(result: soak.SoakResult) -> None:
    assert result.gl_errors == []
    assert result.nan_frames == []
    assert result.invalid_scenes == []


def test_the_script_did_everything(result: soak.SoakResult) -> None:
    for kind in ("add_light", "remove_light", "preset", "screenshot", "undo", "redo",
                 "shininess", "orbit", "frequency"):
        assert result.ops.get(kind, 0) > 0, f"no {kind} in {FRAMES} frames"
    assert result.variants_seen > 5


def test_memory_and_gl_objects_come_back(result: soak.SoakResult) -> None:
    assert result.growth_mb <= soak.GROWTH_LIMIT_MB, soak.format_result(result)
    if result.gl_live_start is not None:
        assert result.gl_live_end == result.gl_live_start, "GL objects were not released"
    held = result.gl_objects_max
    from app.render import programs, renderer

    assert held["programs"] <= programs.MAX_PROGRAMS
    assert held["meshes"] <= renderer.MAX_MESHES
    assert held["targets"] <= renderer.MAX_TARGETS
    assert held["target_bytes"] <= renderer.MAX_TARGET_BYTES


def test_the_final_state_equals_the_replayed_edits(result: soak.SoakResult) -> None:
    assert result.replay_equal
    assert result.ok, soak.format_result(result)


def test_replay_detects_a_difference() -> None:
    """The comparison is not vacuous: one op left out changes the outcome."""
    rng = random.Random(3)
    names = preset_names()
    start = soak_driver.START_PRESET
    state = AppState.from_scene(load_preset(start), preset_name=start)
    ops = []
    for _ in range(200):
        op = soak_driver.next_op(rng, state, names)
        soak_driver.apply(state, op)
        ops.append(op)
    assert soak_driver.same_state(state, soak_driver.replay(ops))
    edits = [i for i, op in enumerate(ops) if op[0] == "shininess"]
    shortened = ops[:edits[-1]] + ops[edits[-1] + 1:]
    assert not soak_driver.same_state(state, soak_driver.replay(shortened))


def test_lightlab_soak_command(capsys: pytest.CaptureFixture[str], gl_context: moderngl.Context,
                               monkeypatch: pytest.MonkeyPatch) -> None:
    import json

    from app import cli
    from app.render import context

    # The session's context: a second one made current here would leave the
    # later tests drawing into it.
    monkeypatch.setattr(context, "headless_context", lambda: gl_context)
    assert cli.main(["soak", "--frames", "40", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] and out["frames"] == 40 and out["gl_errors"] == []
