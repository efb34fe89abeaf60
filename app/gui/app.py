"""The lab's window: hello_imgui's runner with moderngl attached to its context.

Why this integration (see docs/gui.md): hello_imgui brings the ImGui Test Engine
(the GUI tests drive the real app with it), idling when nothing happens, DPI
handling and a clean exit sequence; moderngl attaches to the context it made
(`moderngl.create_context()` in post_init), and the 3D view is a moderngl
texture shown with imgui.image.

Layout: the 3D view fills the window left of a side panel of collapsible
sections, with a status line along the bottom; Tab hides both.
"""

from __future__ import annotations

import functools
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import moderngl
from imgui_bundle import hello_imgui, imgui

from app.gui import (
    news,
    panel_edge,
    panel_exercise,
    panel_lecture,
    panel_shader_log,
    panel_sweep,
    shortcuts,
    titles,
    tooltips,
    widgets,
)
from app.gui.dialogs import Dialogs
from app.gui.lecture_desk import LectureDesk
from app.gui.panels import PANELS, PanelContext
from app.gui.recovery_prompt import RecoveryPrompt
from app.gui.section_scroll import SectionScroll
from app.gui.viewport import Viewport
from app.model import paths
from app.render.context import GL_REQUIRED, NoOpenGLError, window_context
from app.state import documents, elide, screenshots, settings
from app.state.camera_control import orbit_light
from app.state.measure import Measurement, Measurer
from app.state.recent import RecentFiles
from app.state.recorder import Recorder
from app.state.recovery import Recovery, leftovers
from app.state.state import AppState

TITLE = "Lighting Lab"
PANEL_EM = 27.0  # the side panel's width in font heights
CAPTION_SHARE = 0.4  # a lecture caption's band takes at most this share of the window's height
VIEW_WINDOW = "3D view"
PANEL_WINDOW = "Controls"
STATUS_WINDOW = "Status"
# Frames per second with nothing happening. hello_imgui wakes at once on any
# input, so this only paces the idle redraws; each costs a whole window on a
# software rasteriser, so keep it low (measured: ~22% of a core at 9, see docs).
IDLE_FPS = 3.0
FIXED = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
         | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings
         | imgui.WindowFlags_.no_bring_to_front_on_focus)
NO_DECORATION = FIXED | imgui.WindowFlags_.no_title_bar | imgui.WindowFlags_.no_scrollbar \
    | imgui.WindowFlags_.no_scroll_with_mouse


class Lab:
    """Everything the frame loop needs; created before the window, GL parts in post_init."""

    def __init__(self, state: AppState, screenshot_dir: Path = screenshots.FOLDER, *,
                 recovery: Recovery | None = None) -> None:
        self.state = state
        # Autosave and crash recovery (app/state/recovery.py): `run` gives the
        # user's; tests give their own folder, or none.
        self.recovery = recovery
        self.recovery_prompt = (RecoveryPrompt(recovery, leftovers(recovery.folder, recovery.pid))
                                if recovery is not None else None)
        self.shader_log = panel_shader_log.ShaderLog()
        self.news = news.News()  # the status line's news while presenting (app/gui/news.py)
        self.sections = SectionScroll()  # a section opened is scrolled into view
        self.exercise = panel_exercise.ExercisePanel()  # docs/exercises.md
        self.dialogs = Dialogs()
        self.screenshot_dir = screenshot_dir
        self.viewport: Viewport | None = None
        self.gl_renderer = ""
        self.idling_allowed = True  # the bench turns idling off for good
        self.warm_up = True  # precompile the variants one click away (app.state.warmup)
        self.strict = False  # tests: a panel's exception fails the run instead of a status
        self.window: object | None = None
        self.frames = 0
        self.first_frame_at: float | None = None
        self._last_frame = time.perf_counter()
        self.frame_ms = 0.0
        self.work_ms: float | None = None  # the last frame's cost, start to swap
        self._frame_started = self._last_frame
        self.last_screenshot: Path | None = None
        self._applied_scale = 0.0
        self.runner_params: hello_imgui.RunnerParams | None = None
        # Work that needs the GL context, queued from elsewhere (the test
        # engine runs test functions on another thread, where no GL context is
        # current): run at the end of the next frame, on the GUI thread.
        self._in_frame: list[Callable[[], None]] = []
        self.measurer = Measurer()
        self._heatmap_of: Measurement | None = None
        # The user's remembered settings (app/state/settings.py): `run` loads
        # them and they are saved at exit; tests leave them None.
        self.settings: settings.Settings | None = None
        self.recorder = Recorder()  # Record (app/state/recorder.py)
        self.recent = RecentFiles()  # the Scene panel's list, seeded from the settings
        self.desk = LectureDesk()  # a lecture being given (docs/lectures.md)

    def _measure(self) -> None:
        """Start a requested measurement; show its heat map once it is in."""
        state, viewport = self.state, self.viewport
        if viewport is None:
            return
        if state.want_measure and not self.measurer.busy and viewport.size[0] > 0:
            state.want_measure = False
            frame = viewport.measure_pixels(state.scene, *viewport.size)
            self.measurer.start(state.scene, frame)
            state.status = "Measuring the frame against the float64 reference..."
        result = self.measurer.result
        if result is not None and result is not self._heatmap_of:
            self._heatmap_of = result
            viewport.set_heatmap(result.error.heatmap_rgb_u8)
            e = result.error
            state.status = (f"Measured: max error {e.max_abs:.2e}, RMSE {e.rmse:.2e}, "
                            f"{e.share_over_1_255:.2%} of pixels off by more than 1/255")
        if state.show_heatmap and (result is None
                                   or not result.is_for(state.scene, viewport.size)):
            state.show_heatmap = False  # a stale map would show the wrong frame's error

    def call_in_frame(self, fn: Callable[[], None]) -> None:
        self._in_frame.append(fn)

    # ------------------------------------------------------------ callbacks

    def post_init(self) -> None:
        widgets.plot_style()
        ctx = attach_context()
        self.gl_renderer = f"{ctx.info['GL_RENDERER']}, GL {ctx.info['GL_VERSION']}"
        self.viewport = Viewport(ctx)
        try:
            from app.gui.window import GlfwWindow

            window = GlfwWindow()
            window.on_drop(self._dropped)
            self.window = window
        except Exception as e:  # no pyglfw or another backend: no drops, no F11
            self.state.status = f"(file drops and full screen unavailable: {e})"

    def before_exit(self) -> None:
        self._save_settings()
        if self.recorder.active:  # a clip being recorded is finished, not lost
            self.recorder.stop()
        # A clean exit: the recovery file has nothing left to recover.
        if self.recovery is not None:
            self.recovery.finish()
        if self.viewport is not None:
            self.viewport.release()
            self.viewport = None

    def _save_settings(self) -> None:
        if self.settings is None:
            return
        remembered = replace(self.settings, ui_scale=self.state.ui_scale)
        geometry = getattr(self.window, "geometry", lambda: None)()
        if geometry is not None:
            remembered = replace(remembered, window_size=geometry[0], window_pos=geometry[1])
        self.recent.note(self.state.path)
        remembered = replace(remembered, recent_files=self.recent.names())
        if self.state.path is not None:
            remembered = remembered.with_file(self.state.path)
        try:
            said = settings.save(remembered)
            if said:
                print(f"lightlab: {said}", file=sys.stderr)
        except OSError as e:
            print(f"lightlab: settings not saved: {e}", file=sys.stderr)

    def confirm_exit(self) -> bool:
        # Called outside the ImGui frame: only raise a flag, the frame asks.
        if self.exercise.dirty:  # an unsaved answer: the Exercise window asks about it
            self.exercise.window_open = self.exercise.asking_close = True
            return False
        if not self.state.unsaved_work:  # a camera moved is not work to lose
            return True
        self.state.want_exit_dialog = True
        return False

    def _dropped(self, paths: list[Path]) -> None:
        if paths:
            path = paths[0]
            # Opening replaces the scene, but the old one stays on the undo stack.
            documents.open_path(self.state, path)

    # ------------------------------------------------------------ the frame

    def gui(self) -> None:
        now = time.perf_counter()
        dt = now - self._last_frame
        self.frame_ms, self._last_frame = dt * 1e3, now
        self._frame_started = now
        state = self.state
        self._apply_ui_scale()
        widgets.typing_takes_the_queue()
        self.desk.requests(state, self.exercise, self.recent)
        self._shortcuts()
        self._animate(dt)
        if state.want_exit_dialog:
            state.want_exit_dialog = False
            self.dialogs.confirm_discard(state, self.request_exit)
        if state.want_fullscreen_toggle:
            state.want_fullscreen_toggle = False
            self._toggle_fullscreen()

        display = imgui.get_io().display_size
        status_h = 0.0 if state.presentation else imgui.get_frame_height_with_spacing()
        # Presenting, the panel shows only what a lecture step's instruments need.
        presented = self.desk.presented_sections() if state.presentation else ()
        panel_w = 0.0 if state.presentation and not presented else min(
            hello_imgui.em_size(state.panel_em or PANEL_EM),
            display.x * (panel_edge.MAX_PANEL_SHARE if state.panel_em else 0.5))
        # A lecture's caption has a band of its own under the view: never over the object.
        caption_h, caption_type = panel_lecture.caption_fit(
            self.desk.player, display.x - panel_w, display.y * CAPTION_SHARE)
        view_w, view_h = display.x - panel_w, display.y - status_h - caption_h
        # Panels first, then the view: a slider moved in this frame is drawn
        # in this frame's picture, not the next one. The probe follows its
        # point first, so that its panel shows it where the view draws it.
        if self.viewport is not None:
            state.follow_probe(*self.viewport.size)
        if not state.presentation or presented:
            self._panel_window(view_w, panel_w, view_h + caption_h, presented)
        self.desk.probe(state, self.viewport.size if self.viewport is not None else (0, 0))
        self._view_window(view_w, view_h)
        if panel_w > 0.0:
            panel_edge.draw(state, view_w, view_h + caption_h, display.x)
        self.desk.caption_window(view_h, view_w, caption_h, caption_type)
        if not state.presentation:
            self._status_window(display.y - status_h, display.x, status_h)
        self.news.draw(state, bottom=caption_h, quiet=self.desk.step_news())
        self.dialogs.draw(state)
        panel_shader_log.draw(self.shader_log)
        self._guarded("Exercise window", lambda: self.exercise.draw_window(self.state))
        if self.recovery_prompt is not None:
            self.recovery_prompt.draw(state)
        self._measure()
        titles.show_in_window(self.window, state)
        panel_sweep.tick(self)  # the Sweep... dialog and Record
        if state.want_screenshot:
            state.want_screenshot = False
            self.take_screenshot()
        self.desk.black_screen(display)
        if not imgui.is_any_item_active() and not imgui.is_mouse_down(imgui.MouseButton_.left) \
                and not imgui.is_mouse_down(imgui.MouseButton_.middle):
            state.history.close()
        if self.viewport is not None and self.warm_up and not state.animate_light \
                and not imgui.is_any_item_active() and not imgui.is_mouse_down(0) \
                and not imgui.is_mouse_down(2):
            self.viewport.warm_up_one(state)
        while self._in_frame:
            self._in_frame.pop(0)()
        # Not while the restore question is open: its answer decides the scene.
        if self.recovery is not None and not (self.recovery_prompt is not None
                                              and self.recovery_prompt.pending):
            self.recovery.tick(state)
        self.frames += 1

    def after_swap(self) -> None:
        # Wall-clock time, comparable across processes (the cold-start bench).
        self.work_ms = (time.perf_counter() - self._frame_started) * 1e3
        if self.first_frame_at is None:
            self.first_frame_at = time.time()

    def _view_window(self, w: float, h: float) -> None:
        imgui.set_next_window_pos(imgui.ImVec2(0, 0))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        imgui.push_style_var(imgui.StyleVar_.window_padding, imgui.ImVec2(0, 0))
        imgui.push_style_var(imgui.StyleVar_.window_border_size, 0.0)
        imgui.begin(VIEW_WINDOW, None, NO_DECORATION)
        self.state.view_aspect = max(w, 1.0) / max(h, 1.0)  # new lights are placed in view
        if self.viewport is not None:
            self.viewport.show(self.state, max(int(w), 1), max(int(h), 1), self.frame_ms)
        imgui.end()
        imgui.pop_style_var(2)

    def _panel_window(self, x: float, w: float, h: float, only: tuple[str, ...] = ()) -> None:
        """The side panel's sections; with `only`, just those, held open."""
        imgui.set_next_window_pos(imgui.ImVec2(x, 0))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        imgui.begin(PANEL_WINDOW, None, FIXED | imgui.WindowFlags_.no_title_bar)
        imgui.push_item_width(-hello_imgui.em_size(8.5))
        ctx = PanelContext(self.state, self.dialogs, self.recent, self.desk, self.exercise,
                           self.viewport, self.measurer, self.frame_ms, self.work_ms, self)
        opening = self.desk.player.open_sections if self.desk.player is not None else set()
        for panel in PANELS:  # app/gui/panels.py: one record each, in order
            name = panel.title
            if only and name not in only:
                continue
            if name in opening or only:  # a lecture step's instrument: its section opens
                imgui.set_next_item_open(True)
                opening.discard(name)
            top = self.sections.before()
            self._guarded(name, functools.partial(panel.show, ctx))
            self.sections.after(name, top)
        self.sections.end_frame()
        imgui.pop_item_width()
        imgui.end()

    def _status_window(self, y: float, w: float, h: float) -> None:
        imgui.set_next_window_pos(imgui.ImVec2(0, y))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        imgui.push_style_var(imgui.StyleVar_.window_padding,
                             imgui.ImVec2(imgui.get_style().item_spacing.x, 2))
        imgui.begin(STATUS_WINDOW, None, NO_DECORATION)
        mark = "* " if self.state.unsaved_work else ""
        line = f"{mark}{self.state.status_line()}"
        # A long line (a saved file's path at 2x) loses its middle, not its
        # end, and shows whole on hover.
        room = imgui.get_content_region_avail().x
        shown = elide.middle(line, lambda s: imgui.calc_text_size(s).x <= room)
        imgui.text(shown)
        if shown != line:
            tooltips.show(line)
        imgui.end()
        imgui.pop_style_var()

    def _guarded(self, name: str, draw: Callable[[], None]) -> None:
        """A bug in one panel must not close the window and lose the scene:
        report it, and put ImGui's stacks (IDs, groups, item widths) back
        as they were before the panel, so the frame can finish."""
        saved = imgui.internal.ErrorRecoveryState()
        imgui.internal.error_recovery_store_state(saved)
        try:
            draw()
        except Exception as e:
            if self.strict:
                raise
            traceback.print_exc()
            self.state.status = f"Internal error in the {name} panel ({type(e).__name__}: {e})"
            io = imgui.get_io()
            asserting = io.config_error_recovery_enable_assert
            io.config_error_recovery_enable_assert = False
            try:
                imgui.internal.error_recovery_try_to_recover_window_state(saved)
            finally:
                io.config_error_recovery_enable_assert = asserting

    # ------------------------------------------------------------ actions

    def take_screenshot(self) -> Path | None:
        """The 3D view without glyphs into a new file (app.state.screenshots.take)."""
        if self.viewport is None:
            return None
        path = screenshots.take(self.state, self.viewport, self.screenshot_dir)
        self.last_screenshot = path or self.last_screenshot
        return path

    def reload_shaders(self) -> bool:
        """F5: re-read the shader files and recompile the programs in use; a
        failure opens the compiler's log and keeps the last good programs."""
        if self.viewport is None:
            return False
        error = self.viewport.renderer.reload_shaders()
        self.shader_log.record(error)
        if error is not None:
            self.state.status = ("Shaders not reloaded, the last good ones are drawing: "
                                 f"{self.shader_log.headline()}")
            return False
        # Draw again with the new programs (the scene itself did not change).
        self.viewport.invalidate()
        count = len(self.viewport.renderer.programs)
        self.state.status = f"Shaders reloaded: {count} program{'s' * (count != 1)} recompiled"
        return True

    def request_exit(self) -> None:
        if self.runner_params is not None:
            self.runner_params.app_shall_exit = True

    def _toggle_fullscreen(self) -> None:
        toggle = getattr(self.window, "toggle_fullscreen", None)
        if toggle is None:
            self.state.status = "Full screen is not available here"
            return
        toggle()

    def _apply_ui_scale(self) -> None:
        # ImGui 1.92's dynamic font atlas rasterises glyphs at the scaled size,
        # so a projector's 2x stays sharp; spacing follows via scale_all_sizes.
        scale = self.state.ui_scale
        if scale == self._applied_scale:
            return
        style = imgui.get_style()
        style.font_scale_main = scale
        if self._applied_scale:
            style.scale_all_sizes(scale / self._applied_scale)
        self._applied_scale = scale

    def _animate(self, dt: float) -> None:
        state = self.state
        params = self.runner_params
        if params is not None:
            # Idle at a few frames per second when nothing moves; never while animating.
            params.fps_idling.enable_idling = self.idling_allowed and not state.animate_light \
                and not self.recorder.active and not self.desk.moving()
        if not state.animate_light or not state.scene.lights:
            return
        index = min(state.selected_light, len(state.scene.lights) - 1)
        light = state.scene.lights[index]
        turned = orbit_light(light, state.scene.camera.target,
                             state.animation_speed * min(dt, 0.1))
        # One undo step for the whole animation run.
        state.edit(paths.replaced(state.scene, f"lights[{index}]", turned), key="animation")

    def _shortcuts(self) -> None:
        """The keys of app.gui.shortcuts' table (the Help panel lists the same)."""
        io = imgui.get_io()
        if io.want_text_input:
            return
        shortcut = shortcuts.pressed(io)
        if shortcut is None:
            return
        state = self.state
        actions: dict[str, Callable[[], object]] = {
            "undo": state.undo, "redo": state.redo,
            "save": lambda: self.dialogs.save(state),
            "open": lambda: self.dialogs.ask_open(state),
            "quit": lambda: self.dialogs.confirm_discard(state, self.request_exit),
            "screenshot": lambda: setattr(state, "want_screenshot", True),
            "presentation": self._toggle_presentation,
            "fullscreen": lambda: setattr(state, "want_fullscreen_toggle", True),
            "reload": self.reload_shaders,
            # Keyboard navigation is off (Tab is ours), so ImGui itself does
            # not close popups on Esc; a modal question keeps its own buttons.
            "close-popups": imgui.internal.close_popups_except_modals,
        }
        if shortcut.action.startswith("lecture-"):
            self.desk.key(state, shortcut.action)
            return
        actions[shortcut.action]()

    def _toggle_presentation(self) -> None:
        if not imgui.is_any_item_active():
            self.state.presentation = not self.state.presentation


def attach_context() -> moderngl.Context:
    """moderngl on the window's context; below OpenGL 3.3, one line saying so."""
    ctx = window_context()
    if ctx.version_code < GL_REQUIRED:
        info = ctx.info
        raise NoOpenGLError(
            f"the lab needs OpenGL 3.3, and this display offers {info.get('GL_VERSION', '?')} "
            f"({info.get('GL_RENDERER', 'unknown renderer')}); update the graphics driver, "
            "or use Mesa's: apt-get install libgl1-mesa-dri")
    return ctx
