"""Starting the lab's window: hello_imgui's runner parameters, the window run
the command line opens (`run`), and the run that an ImGui Test Engine test
drives (`run_with_test`, for tests/gui). The Lab itself is app.gui.app."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path

from imgui_bundle import hello_imgui, imgui, immapp

from app.content.lectures import Lecture
from app.gui import fonts, widgets
from app.gui.app import IDLE_FPS, TITLE, Lab
from app.model.scene import Scene
from app.render.context import NoOpenGLError
from app.state import settings
from app.state.recent import RecentFiles
from app.state.recovery import Recovery
from app.state.state import AppState


def runner_params(lab: Lab, size: tuple[int, int] = (1400, 860), *,
                  fps_idle: float = IDLE_FPS) -> hello_imgui.RunnerParams:
    params = window_params(size, fps_idle=fps_idle)
    params.callbacks.show_gui = lab.gui
    params.callbacks.post_init = lab.post_init
    params.callbacks.before_exit = lab.before_exit
    params.callbacks.after_swap = lab.after_swap
    params.callbacks.confirm_exit = lab.confirm_exit
    lab.runner_params = params
    return params


def window_params(size: tuple[int, int], *,
                  fps_idle: float = IDLE_FPS) -> hello_imgui.RunnerParams:
    """The lab's window without the lab: its size, GL version, no MSAA, its
    fonts and style, no imgui.ini (the GUI's yardstick, app.gui.yardstick,
    starts the same window with nothing in it)."""
    params = hello_imgui.RunnerParams()
    params.app_window_params.window_title = TITLE
    params.app_window_params.window_geometry.size = size
    params.imgui_window_params.default_imgui_window_type = \
        hello_imgui.DefaultImGuiWindowType.no_default_window
    # The lab's layout is computed each frame; an imgui.ini would only fight it.
    params.ini_disable = True
    params.fps_idling.fps_idle = fps_idle
    gl = params.renderer_backend_options.open_gl_options
    gl.major_version, gl.minor_version = 3, 3
    gl.use_core_profile = gl.use_forward_compat = True
    # hello_imgui asks for 8x MSAA on the window by default; on a software
    # rasteriser that alone costs more than half the frame at 1280x720
    # (110 fps without, 41 with, for an empty window here). ImGui antialiases
    # its own shapes and text, and the 3D view is a texture drawn 1:1.
    gl.anti_aliasing_samples = 0
    params.callbacks.load_additional_fonts = fonts.load
    # Tab is the lab's presentation key: keep ImGui's keyboard navigation off.
    params.callbacks.setup_imgui_config = _setup_imgui_config
    params.callbacks.setup_imgui_style = _setup_imgui_style
    return params


def _setup_imgui_style() -> None:
    hello_imgui.imgui_default_settings.setup_default_imgui_style()
    widgets.projector_style()  # opaque popups


def _setup_imgui_config() -> None:
    hello_imgui.imgui_default_settings.setup_default_imgui_config()
    io = imgui.get_io()
    io.config_flags &= ~imgui.ConfigFlags_.nav_enable_keyboard


def run(scene: Scene, *, preset_name: str | None = None, path: Path | None = None,
        size: tuple[int, int] = (1400, 860), lecture: tuple[Path, int] | None = None) -> Lab:
    """Open the lab on `scene` and return when its window closes.

    Raises NoOpenGLError (one line, which the CLI prints) where no window can be
    opened, instead of hello_imgui's assertion."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise NoOpenGLError("the lab needs a display to open its window, and DISPLAY is unset "
                       "(log in graphically, use ssh -X, or run it under xvfb-run, "
                       "from apt-get install xvfb); `lightlab render` works without one")
    state = AppState.from_scene(scene, preset_name=preset_name, path=path)
    state.want_lecture = lecture  # (file, step): the first frame opens it
    lab = Lab(state, recovery=Recovery.for_user())
    lab.settings, problem = settings.load()
    state.ui_scale = lab.settings.ui_scale
    lab.recent = RecentFiles(lab.settings.recent_files)
    if lab.settings.last_folder is not None and Path(lab.settings.last_folder).is_dir():
        lab.dialogs.start_folder = Path(lab.settings.last_folder)
    if problem is not None:
        state.status = problem
    params = runner_params(lab, lab.settings.window_size or size)
    geometry = params.app_window_params.window_geometry
    if lab.settings.window_size is not None:
        geometry.window_size_measure_mode = hello_imgui.WindowSizeMeasureMode.screen_coords
    if lab.settings.window_pos is not None:
        geometry.position_mode = hello_imgui.WindowPositionMode.from_coords
        geometry.position = lab.settings.window_pos
    try:
        # implot for the Plots panel (its context comes with the add-on).
        immapp.run(params, immapp.AddOnsParams(with_implot=True))
    except NoOpenGLError:
        raise  # already the one line (attach_context: OpenGL older than 3.3)
    except RuntimeError as e:
        if lab.frames == 0:  # the window or its context could not be made
            raise NoOpenGLError(f"could not open the lab's window: {e}") from None
        raise
    return lab


def run_lecture(lecture: Lecture, step: int = 1) -> Lab:
    """Open the lab on a lecture at `step` (from 1): `lightlab lecture open`."""
    assert lecture.path is not None
    return run(lecture.steps[step - 1].scene, lecture=(lecture.path, step))


WATCHDOG_S = 600.0


def run_with_test(lab: Lab, test: Callable[..., None], size: tuple[int, int] = (1280, 720),
                  *, speed: object = None) -> None:
    """Run the lab with one ImGui Test Engine test driving it (see tests/gui)."""
    from imgui_bundle.immapp import testing

    def watched(ctx: object) -> None:
        # Each driver is one long engine test. The engine's own watchdog kills
        # a test after 60 s, which two loaded cores can pass while every step
        # is still progressing; the caller's process timeout is the limit.
        engine_io = imgui.test_engine.get_io(hello_imgui.get_imgui_test_engine())
        engine_io.config_watchdog_kill_test = WATCHDOG_S
        test(ctx)

    params = runner_params(lab, size)
    testing.run(test_function=watched, runner_params=params,
                add_ons_params=immapp.AddOnsParams(with_implot=True),
                run_speed=(speed if isinstance(speed, testing.TestRunSpeed)
                           else testing.TestRunSpeed.fast))
