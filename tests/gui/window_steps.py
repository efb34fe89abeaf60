"""Steps for tests/gui/driver.py that read the REAL window (issue 18): the
pixels the X server holds for the lab's window after the frame was presented,
not the view's offscreen framebuffer. tests/gui/test_window_pixels.py compares
them with independent renders (the headless Renderer, frame_error's heat map).

The capture is the X server's copy of the window (Pillow's XCB grab of the
lab's client area): what a person at the screen sees, after ImGui drew the
view's texture into the default framebuffer and the buffers were swapped.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from imgui_bundle import imgui

from app.gui.app import Lab
from app.scenefiles import presets
from tests.gui.frames import Ctx
from tests.gui.instrument_steps import clean_scene
from tests.gui.screen import (
    SETTLE,
    cursor_at,
    flipped_blit,
    view_on_screen,
    view_rect,
    window_pixels,
)


def _measure(ctx: Ctx, lab: Lab) -> None:
    ctx.set_ref("//Controls")
    ctx.item_open("Stats")
    ctx.item_click("**/Measure")
    for _ in range(600):  # the reference takes about a second; the lab stays live
        ctx.yield_()
        if lab.measurer.result is not None and not lab.measurer.busy \
                and lab.measurer.result.scene == lab.state.scene:
            break


class Shots:
    """Captures saved for the pytest side, each with the scene it should show,
    where the view lay and where the cursor was."""

    def __init__(self, out: Path, lab: Lab) -> None:
        self.out, self.lab = out, lab
        self.saved: dict[str, dict[str, Any]] = {}

    def keep(self, name: str, pixels: np.ndarray, **extra: Any) -> None:
        path = self.out / f"window-{name}.npy"
        np.save(path, pixels)
        scene = self.out / f"window-{name}.toml"
        scene.write_text(presets.dumps(self.lab.state.scene))
        self.saved[name] = {"pixels": str(path), "scene": str(scene),
                            "rect": list(view_rect(self.lab)),
                            "cursor": list(cursor_at(self.lab)), **extra}


def _everyday_sections_open(ctx: Ctx) -> None:
    """The side panel as the other steps expect it: the everyday sections
    open, scrolled to the top."""
    ctx.set_ref("//Controls")
    for section in ("Scene", "Lights", "Objects", "Material", "Shading"):
        ctx.item_open(section)
    ctx.scroll_to_top("//Controls")
    ctx.yield_(3)


def _off_the_panels(ctx: Ctx, lab: Lab) -> None:
    """The mouse to the view's top-left corner: no tooltip over the view, no hover."""
    x, y, _, _ = view_rect(lab)
    ctx.mouse_move_to_pos(imgui.ImVec2(x + 4, y + 4))


def step_window_view(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The view on screen with the heat map off and on, and with a flipped blit."""
    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    _off_the_panels(ctx, lab)
    shots.keep("view", view_on_screen(ctx, lab))
    with flipped_blit():
        shots.keep("flipped", view_on_screen(ctx, lab))
    _measure(ctx, lab)
    ctx.item_check("**/Show the error heat map")
    shown = lab.state.show_heatmap
    _off_the_panels(ctx, lab)
    shots.keep("heatmap", view_on_screen(ctx, lab))
    with flipped_blit():
        shots.keep("heatmap_flipped", view_on_screen(ctx, lab))
    ctx.item_uncheck("//Controls/**/Show the error heat map")
    ctx.item_close("//Controls/Stats")
    return {"shots": shots.saved, "heatmap_shown": shown}


def step_window_gestures(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """Orbit, zoom, Tab, F11 and the light's animation, each read off the
    screen together with the scene it should show."""
    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    ctx.set_ref("//Controls")
    ctx.item_open("Scene")
    ctx.combo_click("##preset/###specular-falloff")
    _off_the_panels(ctx, lab)
    shots.keep("preset", view_on_screen(ctx, lab), preset=lab.state.preset_name)
    clean_scene(ctx, lab)
    _off_the_panels(ctx, lab)
    shots.keep("before", view_on_screen(ctx, lab))
    x, y, w, h = view_rect(lab)
    ctx.mouse_move_to_pos(imgui.ImVec2(x + 0.3 * w, y + 0.4 * h))
    ctx.mouse_down(0)
    ctx.mouse_move_to_pos(imgui.ImVec2(x + 0.3 * w + 80, y + 0.4 * h + 20))
    ctx.mouse_up(0)
    shots.keep("orbited", view_on_screen(ctx, lab))
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    ctx.mouse_move_to_pos(imgui.ImVec2(x + 0.4 * w, y + 0.4 * h))
    ctx.mouse_wheel_y(2)
    shots.keep("zoomed", view_on_screen(ctx, lab))
    ctx.key_press(imgui.Key.mod_ctrl | imgui.Key.z)
    _off_the_panels(ctx, lab)
    shots.keep("panels", window_pixels(ctx, lab))
    ctx.key_press(imgui.Key.tab)
    shots.keep("presenting", window_pixels(ctx, lab))
    ctx.key_press(imgui.Key.tab)
    ctx.key_press(imgui.Key.f11)
    shots.keep("full_screen", window_pixels(ctx, lab, 12), screen=list(_screen_size()))
    ctx.key_press(imgui.Key.f11)
    ctx.yield_(12)
    # The light's orbit: the frame on screen while it moves (reduced or not).
    ctx.set_ref("//Controls")
    ctx.item_open("View and classroom")
    ctx.item_check("**/Orbit the light")
    _off_the_panels(ctx, lab)
    ctx.yield_(10)
    viewport = lab.viewport
    shown = viewport.shown_texture if viewport else None
    shots.keep("moving", view_on_screen(ctx, lab, 0),
               reduced=bool(viewport and viewport.reduced),
               shown_size=list(shown.size) if shown is not None else None)
    ctx.item_uncheck("**/Orbit the light")
    ctx.item_close("View and classroom")
    ctx.yield_(3)
    return {"shots": shots.saved}


def step_window_plot_marks(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Plots panel with and without a probed pixel: its marks are drawn."""
    from app.gui.app import PANEL_WINDOW
    from tests.gui.instrument_steps import ctrl_click, highlight_pixel

    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    x, y = highlight_pixel(lab)
    vx, vy, _, _ = view_rect(lab)
    ctrl_click(ctx, vx + x, vy + y)
    probe = list(lab.state.probe_pixel or ())
    ctx.set_ref("//Controls")
    # Room for the plots: the sections above them closed, the panel at its end.
    for section in ("Scene", "Lights", "Objects", "Material", "Shading", "Pixel probe"):
        ctx.item_close(section)
    ctx.item_open("Plots")
    ctx.scroll_to_bottom("//Controls")
    _off_the_panels(ctx, lab)
    panel = imgui.internal.find_window_by_name(PANEL_WINDOW)
    rect = [round(panel.pos.x), round(panel.pos.y), round(panel.size.x), round(panel.size.y)]
    shots.keep("plots_marked", window_pixels(ctx, lab), panel=rect, probe=probe)
    # The same panel, the same scroll, no probed pixel: no marks.
    lab.state.probe_pixel = None
    shots.keep("plots_unmarked", window_pixels(ctx, lab), panel=rect)
    ctx.item_close("Plots")
    _everyday_sections_open(ctx)
    return {"shots": shots.saved}


def step_window_news(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """F12 while presenting: the window shows the news for a few seconds (the
    status bar is hidden with the panels); the file it saved is the view alone."""
    import time

    from app.gui import news

    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    _off_the_panels(ctx, lab)
    ctx.key_press(imgui.Key.tab)
    ctx.yield_(SETTLE)
    ctx.key_press(imgui.Key.f12)
    saved = lab.last_screenshot
    shots.keep("news", window_pixels(ctx, lab), status=lab.state.status,
               file=str(saved) if saved is not None else None)
    while time.monotonic() - lab.state.status_at < news.SECONDS + 0.3:
        ctx.yield_()
    shots.keep("news_gone", window_pixels(ctx, lab))
    ctx.key_press(imgui.Key.tab)
    ctx.yield_(3)
    return {"shots": shots.saved}


def step_window_tooltip(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """At 2x: Flat chosen in the Shading panel (its flat-normal row once broke
    the panel), then a long tooltip hovered, read off the window's pixels."""
    import time

    from tests.gui.screen import shown_text

    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    lab.state.ui_scale = 2.0
    ctx.yield_(3)
    ctx.set_ref("//Controls")
    ctx.item_open("Shading")
    ctx.item_click("**/Flat")
    panel_text = shown_text(ctx)
    ctx.mouse_move("**/Gouraud")
    tip = None
    for _ in range(240):  # the tooltip waits for the mouse to rest a moment
        ctx.yield_()
        tip = _shown_tooltip()
        if tip is not None:
            break
    found = tip is not None
    rect = [round(tip.pos.x), round(tip.pos.y), round(tip.size.x), round(tip.size.y)] \
        if tip is not None else None
    bg = [round(255 * c) for c in imgui.get_style_color_vec4(imgui.Col_.popup_bg)][:3]
    shots.keep("tooltip", window_pixels(ctx, lab, frames=2), tip=rect, tip_bg=bg)
    _off_the_panels(ctx, lab)
    # A status line longer than the window at 2x (a screenshot's path).
    long_status = ("Screenshot 1280x720 saved to /home/teacher/.local/share/lightlab/"
                   "screenshots/lightlab-20261215-070722-001.png")
    lab.state.status, lab.state.status_at = long_status, time.monotonic()
    ctx.yield_(2)
    status_text = shown_text(ctx)
    lab.state.ui_scale = 1.0
    ctx.yield_(3)
    return {"shots": shots.saved, "panel_text": panel_text, "tooltip_shown": found,
            "long_status": long_status, "status_text": status_text}


def step_window_stats_layout(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Stats panel before anything was measured: the Measure button, and
    the Exercise header below it (not beside it)."""
    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    measured, lab.measurer.result = lab.measurer.result, None  # as at start-up
    ctx.set_ref("//Controls")
    for section in ("Scene", "Lights", "Objects", "Material", "Shading"):
        ctx.item_close(section)
    ctx.item_open("Stats")
    ctx.item_close("Exercise")
    ctx.scroll_to_bottom("//Controls")
    _off_the_panels(ctx, lab)
    ctx.yield_(3)

    def rect(ref: str) -> list[float]:
        r = ctx.item_info(ref).rect_full
        return [r.min.x, r.min.y, r.max.x, r.max.y]

    shots.keep("stats", window_pixels(ctx, lab), measure=rect("**/Measure"),
               exercise=rect("Exercise"))
    lab.measurer.result = measured
    ctx.item_close("Stats")
    _everyday_sections_open(ctx)
    return {"shots": shots.saved}


def step_window_dialog_title(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """Save As's path dialog, over the view and the side panel both: its title
    bar, read off the window's pixels, must hide what lies behind it."""
    from app.gui.dialogs import PATH_POPUP

    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    ctx.set_ref("//Controls")
    ctx.item_click("**/Save As...")
    ctx.yield_(SETTLE)
    popup = imgui.internal.find_window_by_name(PATH_POPUP)
    rect = [round(popup.pos.x), round(popup.pos.y), round(popup.size.x),
            round(popup.title_bar_height)] if popup is not None else None
    shots.keep("dialog", window_pixels(ctx, lab, frames=2), title=rect)
    ctx.key_chars(str(out / "first.toml"))  # typed over the proposed path
    ctx.key_press(imgui.Key.enter)
    ctx.yield_(3)
    # Open... next: the field shows the path just typed, and typing replaces it.
    ctx.set_ref("//Controls")
    ctx.item_click("**/Open...")
    ctx.yield_(3)
    ctx.key_chars("other.toml")
    ctx.yield_(2)
    typed = lab.dialogs.path_text
    ctx.item_click(f"//{PATH_POPUP}/Cancel")
    ctx.yield_(3)
    return {"shots": shots.saved, "saved_as": str(lab.state.path), "typed_in_open": typed}


def step_window_section_scroll(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """At 2x, every section closed, the panel at its top: Stats clicked open
    near the bottom. Where its contents lie against the panel's visible part."""
    from app.gui.app import PANEL_WINDOW

    clean_scene(ctx, lab)
    lab.state.ui_scale = 2.0
    ctx.yield_(3)
    ctx.set_ref("//Controls")
    for section in ("Scene", "Lights", "Objects", "Material", "Shading", "Camera",
                    "View and classroom", "Pixel probe", "Stats", "Exercise"):
        ctx.item_close(section)
    ctx.scroll_to_top("//Controls")
    ctx.yield_(3)
    ctx.item_click("Stats")  # the header, as a click opens it
    ctx.yield_(4)
    panel = imgui.internal.find_window_by_name(PANEL_WINDOW)
    # Where the engine finds the Stats header and the next one (Exercise), in
    # the panel's own pixels from its top edge; a header out of sight has no rect.
    def header_y(name: str) -> float | None:
        info = ctx.item_info(name)
        if info is None or not info.id_:
            return None
        return float(info.rect_full.min.y - panel.pos.y)

    seen = {"stats": header_y("Stats"), "exercise": header_y("Exercise"),
            "height": panel.size.y, "header": imgui.get_frame_height_with_spacing()}
    ctx.item_close("Stats")
    lab.state.ui_scale = 1.0
    _everyday_sections_open(ctx)
    return seen


COLOUR_FIELDS = ("ka (ambient)", "kd (diffuse)", "ks (specular)", "ke (emission)")


def step_window_narrow_rows(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """At 1x and 2x in the small window: where the Material panel's colour
    fields and the Scene panel's button rows lie, as the Test Engine finds
    them (a number field that is not drawn has no item), with the panel's
    visible width and the width "0.000" needs in a field at that scale."""
    from app.gui.app import PANEL_WINDOW

    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    quiet = imgui.test_engine.TestOpFlags_.no_error  # an absent field is an answer

    def rect(ref: str) -> list[float] | None:
        info = ctx.item_info(ref, quiet)
        if info is None or not info.id_:
            return None
        r = info.rect_full
        return [r.min.x, r.min.y, r.max.x, r.max.y]

    for scale in (1.0, 2.0):
        lab.state.ui_scale = scale
        ctx.yield_(3)
        _everyday_sections_open(ctx)
        _off_the_panels(ctx, lab)
        ctx.yield_(2)
        buttons = {name: rect(f"**/{name}") for name in
                   ("Open...", "Save", "Save As...", "###reset", "Undo", "Redo")}
        base = "//Controls/material0/"
        ctx.scroll_to_item(base + COLOUR_FIELDS[0] + "/##ColorButton", imgui.internal.Axis.y,
                           quiet)
        ctx.yield_(3)
        fields = {label: {part: rect(f"{base}{label}/{part}")
                          for part in ("##X", "##Y", "##Z", "##ColorButton")}
                  for label in COLOUR_FIELDS}
        panel = imgui.internal.find_window_by_name(PANEL_WINDOW)
        clip = panel.inner_clip_rect
        style = imgui.get_style()
        name = f"rows-{scale:g}x"
        shots.keep(name, window_pixels(ctx, lab), fields=fields, buttons=buttons,
                   panel=[clip.min.x, clip.min.y, clip.max.x, clip.max.y],
                   number_w=imgui.calc_text_size("0.000").x + 2 * style.frame_padding.x)
    lab.state.ui_scale = 1.0
    _everyday_sections_open(ctx)
    return {"shots": shots.saved}


def step_window_drag_while_recording(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """Record started, its encoder stalled (ffmpeg that takes one picture and
    then waits, as a loaded machine's did): an orbit drag is drawn on screen
    as the mouse moves, and once the button is up the view holds still. A
    GUI that waited for the encoder would stop drawing here and the run would
    time out. Then the encoder goes on, and Stop saves the clip."""
    import threading

    from app.content import animate

    clean_scene(ctx, lab)
    shots = Shots(out, lab)
    go_on, taken = threading.Event(), []
    real_encode = animate.encode

    def stalled(path: Path, frames: Any, size: tuple[int, int], fps: float) -> int:
        def held() -> Any:
            for i, frame in enumerate(frames):
                taken.append(i)
                if i == 0:
                    go_on.wait()  # set after the drag: a GUI that waits deadlocks
                yield frame
        return real_encode(path, held(), size, fps)

    animate.encode = stalled
    try:
        ctx.set_ref("//Controls")
        ctx.item_open("Sweep and record")
        ctx.item_click("**/Record")
        _off_the_panels(ctx, lab)
        shots.keep("before", view_on_screen(ctx, lab))
        x, y, w, h = view_rect(lab)
        frames_at = lab.frames
        ctx.mouse_move_to_pos(imgui.ImVec2(x + 0.3 * w, y + 0.5 * h))
        ctx.mouse_down(0)
        for step in range(1, 7):  # the drag: six moves, frames drawn between them
            ctx.mouse_move_to_pos(imgui.ImVec2(x + 0.3 * w + 25 * step, y + 0.5 * h))
            ctx.yield_(2)
        stalled_queue = lab.recorder.held_back > 0  # the queue is full: frames wait
        ctx.mouse_up(0)
        drag_frames = lab.frames - frames_at
        shots.keep("released", view_on_screen(ctx, lab, 2), camera=list(lab.state.scene.camera.eye))
        shots.keep("later", view_on_screen(ctx, lab, 10), camera=list(lab.state.scene.camera.eye))
        go_on.set()
        ctx.set_ref("//Controls")
        ctx.item_click("**/Stop")
        ctx.yield_(3)
    finally:
        go_on.set()
        animate.encode = real_encode
    ctx.item_close("Sweep and record")
    clips = sorted((out / "screenshots").glob("*.mp4"))
    return {"shots": shots.saved, "stalled": stalled_queue, "drag_frames": drag_frames,
            "taken": len(taken), "status": lab.state.status,
            "clip": str(clips[-1]) if clips else None}


def _shown_tooltip() -> Any:
    """The tooltip window drawn this frame (ImGui numbers them ##Tooltip_00, _01...)."""
    for i in range(16):
        window = imgui.internal.find_window_by_name(f"##Tooltip_{i:02d}")
        if window is not None and window.active and window.size.x > 64:
            return window
    return None


def _screen_size() -> tuple[int, int]:
    import glfw

    mode = glfw.get_video_mode(glfw.get_primary_monitor())
    return (mode.size.width, mode.size.height)


STEPS: tuple[tuple[str, Callable[[Ctx, Lab, Path], dict[str, Any]]], ...] = (
    ("window_view", step_window_view),
    ("window_gestures", step_window_gestures),
    ("window_plot_marks", step_window_plot_marks),
    ("window_news", step_window_news),
    ("window_tooltip", step_window_tooltip),
    ("window_stats_layout", step_window_stats_layout),
    ("window_dialog_title", step_window_dialog_title),
    ("window_section_scroll", step_window_section_scroll),
    ("window_narrow_rows", step_window_narrow_rows),
    ("window_drag_while_recording", step_window_drag_while_recording),
)
