"""The Viewport's public seams (invalidate, drawn_scene, warm_up_done) that
the GUI's F5, its bench and the recovery driver use instead of its privates;
headless: the view's frame is drawn without a window."""

from __future__ import annotations

from dataclasses import replace

import moderngl
import numpy as np

from app.gui.viewport import Viewport
from app.state.state import AppState, load_preset, preset_names


def test_invalidate_redraws_and_drawn_scene_follows(gl_context: moderngl.Context) -> None:
    scene = load_preset(preset_names()[0])
    state = AppState(scene=scene, saved_scene=scene, origin_scene=scene)
    view = Viewport(gl_context)
    try:
        assert view.drawn_scene is None
        view.render(state, 40, 30, full=True)
        assert view.drawn_scene == scene and view.stats.redraws == 1
        first = view.read_pixels()
        view.render(state, 40, 30, full=True)  # nothing changed: not drawn again
        assert view.stats.redraws == 1
        view.invalidate()
        assert view.drawn_scene is None
        view.render(state, 40, 30, full=True)
        assert view.stats.redraws == 2 and view.drawn_scene == scene
        assert np.array_equal(view.read_pixels(), first) and first.std() > 0
        moved = replace(scene, background=(1.0, 0.0, 0.0))
        state.scene = moved
        view.render(state, 40, 30, full=True)
        assert view.drawn_scene == moved
        # The warm-up has not begun for the scene on show.
        assert not view.warm_up_done(state)
    finally:
        view.release()
    assert gl_context.error == "GL_NO_ERROR"
