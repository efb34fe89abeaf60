"""What the class sees (issue 12's items 4 and 6, issue 17's 6), in the real window:

    python tests/gui/look_driver.py OUT_DIR

- every string the panels draw, at 1x and 2x UI scale, checked against the
  loaded font's glyphs at the size it is drawn at (no fallback character);
- the glyph arrow's width in the view's pixels at 1x and 2x;
- an open combo's list is opaque (its pixels are the popup colour exactly),
  and Esc closes it;
- a light outside the view gets a marker in its colour at the view's edge.

Results go to OUT_DIR/look.json; tests/gui/test_look.py asserts on them.
"""

from __future__ import annotations

import functools
import itertools
import shutil
import sys
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from imgui_bundle import imgui, implot  # noqa: E402
from imgui_bundle.immapp import testing  # noqa: E402
from PIL import Image  # noqa: E402

from app.gui import fonts, shortcuts, tooltips  # noqa: E402
from app.gui.app import PANEL_WINDOW, Lab  # noqa: E402
from app.model.fields import FIELDS  # noqa: E402
from app.model.scene import Camera, Light, LightType, Material, SceneObject  # noqa: E402
from app.state.state import AppState, load_preset  # noqa: E402
from tests.gui.frames import Ctx, view_pixels  # noqa: E402
from tests.gui.steps_loop import run_steps, settle, start_lab  # noqa: E402

WINDOW = (1280, 720)
HEADERS = ("Scene", "Lights", "Objects", "Material", "Shading", "Camera", "View and classroom",
           "Pixel probe", "Plots", "Split and term views", "Energy budget", "Code view",
           "Stats", "Help")
# The calls that draw a caller's text, and which of their arguments are text.
TEXT_CALLS: dict[str, tuple[int, ...]] = {
    "text": (0,), "text_disabled": (0,), "text_colored": (1,), "text_wrapped": (0,),
    "button": (0,), "small_button": (0,), "checkbox": (0,), "radio_button": (0,),
    "selectable": (0,), "begin_combo": (0, 1), "collapsing_header": (0,),
    "tree_node_ex": (0,), "set_tooltip": (0,), "set_item_tooltip": (0,),
    "slider_float": (0, 4), "slider_int": (0, 4), "drag_float": (0, 5), "color_edit3": (0,),
    "input_float": (0,),
    "begin_table": (0,),
}
CUT_CALLS = ("text", "text_disabled", "text_colored", "button", "small_button", "checkbox",
             "radio_button", "begin_combo")
PLOT_CALLS: dict[str, tuple[int, ...]] = {
    "begin_plot": (0,), "setup_axes": (0, 1), "plot_line": (0,), "plot_scatter": (0,),
}


class Recorder:
    """Wraps ImGui's text-drawing calls; each string is checked at the font
    size it is drawn at, on the GUI thread, inside the frame."""

    def __init__(self) -> None:
        self.seen: dict[str, list[str]] = {}
        self.on = False
        self.cut: set[str] = set()  # labels that run past the panel's edge, or out of a combo
        self.log: list[str] | None = None  # every string drawn, while a step collects them

    def check(self, text: str) -> None:
        shown = text.split("##")[0]
        if shown and self.log is not None:
            self.log.append(shown)
        if shown and self.on:
            key = f"{imgui.get_font_size():.0f}px: {shown}"
            if key not in self.seen:
                self.seen[key] = fonts.missing(shown)

    def wrap(self, module: Any, name: str, positions: tuple[int, ...]) -> None:
        original: Callable[..., Any] = getattr(module, name)

        @functools.wraps(original)
        def wrapped(*args: Any, **kwargs: Any) -> Any:
            for i in positions:
                if i < len(args) and isinstance(args[i], str):
                    self.check(args[i])
            result = original(*args, **kwargs)
            if self.on and name in CUT_CALLS and args and isinstance(args[0], str):
                self.check_fits(name, args)
            return result
        setattr(module, name, wrapped)

    def check_fits(self, name: str, args: tuple[Any, ...]) -> None:
        """The item just drawn in the side panel ends inside it; a combo's
        preview fits its box (ImGui clips it, mid-word, otherwise)."""
        window = imgui.internal.get_current_window()
        if window.name != PANEL_WINDOW:
            return
        right = window.work_rect.max.x
        label = str(args[0]).split("##")[0]
        if imgui.get_item_rect_max().x > right + 1.0:
            self.cut.add(f"{imgui.get_font_size():.0f}px: {label}")
        if name == "begin_combo" and len(args) > 1 and isinstance(args[1], str):
            room = imgui.get_item_rect_size().x - imgui.get_frame_height() \
                - 2 * imgui.get_style().frame_padding.x
            if label:  # the label is drawn right of the box: the box is the item width
                room = imgui.calc_item_width() - imgui.get_frame_height() \
                    - 2 * imgui.get_style().frame_padding.x
            if imgui.calc_text_size(args[1]).x > room + 1.0:
                self.cut.add(f"{imgui.get_font_size():.0f}px: combo {label!r} shows {args[1]!r}")

    def install(self) -> None:
        for name, positions in TEXT_CALLS.items():
            self.wrap(imgui, name, positions)
        for name, positions in PLOT_CALLS.items():
            self.wrap(implot, name, positions)
        self.wrap(imgui.ImDrawList, "add_text", (2,))


RECORDER = Recorder()


def in_frame(ctx: Ctx, lab: Lab, fn: Callable[[], Any]) -> Any:
    box: list[Any] = []
    lab.call_in_frame(lambda: box.append(fn()))
    for _ in range(30):
        ctx.yield_()
        if box:
            return box[0]
    raise RuntimeError("the GUI thread did not run the call")


def capture(ctx: Ctx, out: Path, name: str) -> np.ndarray:
    path = out / f"{name}.png"
    testing.capture(ctx, str(path))
    return np.asarray(Image.open(path).convert("RGB"))


# ---------------------------------------------------------------- steps


def step_every_string(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    state = lab.state
    # A bright spot, so the probed pixel clips and its equation shows "→".
    scene = load_preset("warn-spotlight")
    bright = tuple(replace(light, intensity=4.0) for light in scene.lights)
    state.replace_document(replace(scene, lights=bright), preset_name=None, path=None,
                           status="")
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_open(header)
    result: dict[str, Any] = {}
    for scale in (1.0, 2.0):
        state.ui_scale = scale
        settle(ctx, 4)
        px = view_pixels(ctx, lab).astype(int)
        y, x = np.unravel_index(int(np.argmax(px.sum(axis=-1))), px.shape[:2])
        state.probe_pixel = (int(x), int(y))  # the brightest: it clips
        settle(ctx, 6)
        RECORDER.on = True
        settle(ctx, 4)
        RECORDER.on = False
        # Tooltips show only on hover: check their table's every text too,
        # and the help table, at this scale's size.
        extra = [*tooltips.TIPS.values(), *(d.tip for d in FIELDS.values()), tooltips.EQUATION,
                 *(s.keys + " " + s.does for s in shortcuts.TABLE)]
        missing_extra = in_frame(ctx, lab, lambda extra=extra: {
            t: fonts.missing(t) for t in extra if fonts.missing(t)})
        result[f"{scale:g}x"] = {"probed": state.current_probe() is not None,
                                 "font_px": in_frame(ctx, lab, imgui.get_font_size),
                                 "missing_extra": missing_extra}
    state.ui_scale = 1.0
    state.probe_pixel = None
    settle(ctx, 3)
    result["strings"] = len(RECORDER.seen)
    result["missing"] = {k: v for k, v in RECORDER.seen.items() if v}
    result["characters"] = "".join(sorted({ch for k in RECORDER.seen for ch in k}))
    result["sizes"] = sorted({k.split("px")[0] for k in RECORDER.seen})
    result["drawn_2x"] = sorted(k for k in RECORDER.seen if k.startswith("30px: spot")
                                or k.startswith("30px: Left drag"))
    result["cut"] = sorted(RECORDER.cut)
    return result


def _arrow_scene(state: AppState) -> None:
    scene = load_preset("phong-full")
    state.replace_document(replace(
        scene, lights=(Light(type=LightType.DIRECTIONAL, direction=(1.0, 0.0, 0.0),
                             color=(0.0, 1.0, 0.0)),),
        objects=(SceneObject(material=Material(kd=(0.2, 0.2, 0.2))),),
        camera=Camera(eye=(0.0, 0.0, 6.0)), background=(0.0, 0.0, 0.0)),
        preset_name=None, path=None, status="")


def step_glyph_width(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The arrow glyph (a horizontal shaft left of the target) in the view's
    pixels: its thickness per column, at 1x and 2x UI scale."""
    state = lab.state
    _arrow_scene(state)
    result: dict[str, Any] = {}
    for scale in (1.0, 2.0):
        state.ui_scale = scale
        state.show_glyphs = False
        settle(ctx, 4)
        off = view_pixels(ctx, lab).astype(int)
        state.show_glyphs = True
        settle(ctx, 4)
        on = view_pixels(ctx, lab).astype(int)
        green = (on[..., 1] > 100) & (np.abs(on - off).sum(axis=-1) > 60)
        cols = np.nonzero(green.any(axis=0))[0]
        # The shaft: the middle half of the arrow's columns (no head, no tail end).
        span = cols[len(cols) // 4: 3 * len(cols) // 4] if len(cols) else cols
        counts = [int(green[:, c].sum()) for c in span]
        result[f"{scale:g}x"] = {"columns": len(cols),
                                 "median_width": float(np.median(counts)) if counts else 0.0}
    state.ui_scale = 1.0
    settle(ctx, 3)
    return result


def step_popup_opaque(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """An open combo's list over the panel: its empty pixels are the popup
    colour itself, not a blend with what is behind; Esc closes it."""
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_close(header)
    ctx.item_open("Material")
    lab.state.selected_object = 0
    # Red behind the list: any transparency in it would show red.
    style = imgui.get_style()
    c = style.color_(imgui.Col_.window_bg)  # a reference into the style: copy it
    panel_bg = imgui.ImVec4(c.x, c.y, c.z, c.w)
    in_frame(ctx, lab, lambda: style.set_color_(imgui.Col_.window_bg,
                                                imgui.ImVec4(1.0, 0.0, 0.0, 1.0)))
    settle(ctx)
    ctx.item_click("material0/Library")
    settle(ctx, 3)
    popup = in_frame(ctx, lab, lambda: _top_popup())
    shot = capture(ctx, out, "popup-open")
    bg = in_frame(ctx, lab, lambda: tuple(imgui.get_style().color_(imgui.Col_.popup_bg)))
    result: dict[str, Any] = {"popup": popup, "popup_bg": list(bg)}
    if popup is not None:
        x0, y0, x1, y1 = (int(v) for v in popup)
        # A strip right of the names, left of the scroll bar.
        xa = x0 + int(0.6 * (x1 - x0))
        patch = shot[y0 + 6:y1 - 6, xa:xa + 8].reshape(-1, 3).astype(int)
        expected = np.round(np.asarray(bg[:3]) * 255).astype(int)
        diff = np.abs(patch - expected).max(axis=1)
        result["share_exact"] = float((diff <= 1).mean())
    ctx.key_press(imgui.Key.escape)
    settle(ctx, 3)
    in_frame(ctx, lab, lambda: style.set_color_(imgui.Col_.window_bg, panel_bg))
    result["open_after_esc"] = in_frame(ctx, lab, lambda: imgui.is_popup_open(
        "", imgui.PopupFlags_.any_popup_id | imgui.PopupFlags_.any_popup_level))
    return result


def step_picker_inside(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Background colour's picker, opened from the panel's lower half (at
    1x, only Shading open): ImGui would open it below the swatch, past the
    window's bottom edge. At 3x the picker is taller than the window: it
    must still end inside it (and scroll)."""
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_close(header)
    ctx.item_open("Shading")
    result: dict[str, Any] = {}
    for scale in (1.0, 3.0):
        lab.state.ui_scale = scale
        settle(ctx, 4)
        ctx.item_click("Background/##ColorButton")
        settle(ctx, 4)
        rect = in_frame(ctx, lab, lambda: _top_popup("##Popup_"))
        display = in_frame(ctx, lab, lambda: tuple(imgui.get_io().display_size))
        capture(ctx, out, f"picker-{scale:g}x")
        ctx.key_press(imgui.Key.escape)
        settle(ctx, 3)
        open_after = in_frame(ctx, lab, lambda: _top_popup("##Popup_"))
        result[f"{scale:g}x"] = {"picker": rect, "display": list(display),
                                 "open_after_esc": open_after is not None}
    lab.state.ui_scale = 1.0
    settle(ctx, 3)
    ctx.item_close("Shading")
    settle(ctx, 3)
    return {**result["1x"], "scales": result}


def _drawn(ctx: Ctx, frames: int = 3) -> list[str]:
    """The strings the window draws over a few frames."""
    RECORDER.log = []
    settle(ctx, frames)
    drawn, RECORDER.log = RECORDER.log, None
    return drawn


def step_recent_files(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Scene panel's recent files: one gone from the disk is said so and
    dropped; the other opens."""
    from app.state.recent import RecentFiles

    kept, gone = out / "lecture.toml", out / "gone.toml"
    shutil.copyfile(ROOT / "presets" / "course-init.toml", kept)
    lab.recent = RecentFiles([str(gone), str(kept)])
    lab.state.replace_document(load_preset("phong-full"), preset_name="phong-full", path=None,
                               status="")
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_close(header)
    ctx.item_open("Scene")
    result: dict[str, Any] = {"closed": _drawn(ctx)}
    ctx.item_click("##recent")
    result["listed"] = _drawn(ctx)
    capture(ctx, out, "recent-open")
    ctx.item_click("//$FOCUSED/###recent0")
    result["after_gone"] = _drawn(ctx)
    result["status_after_gone"] = lab.state.status
    ctx.item_click("##recent")
    result["listed_after_gone"] = _drawn(ctx)
    ctx.item_click("//$FOCUSED/###recent0")
    settle(ctx, 4)
    result["opened"] = str(lab.state.path)
    result["kept"] = str(kept.resolve())
    result["after_open"] = _drawn(ctx)
    ctx.item_close("Scene")
    return result


def step_glu_sphere_counts(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """course-init's GLU sphere: the Objects panel offers its slices and
    stacks (not the resolution, which it ignores); fewer slices show in the view."""
    state = lab.state
    state.replace_document(load_preset("course-init"), preset_name="course-init", path=None,
                           status="")
    state.selected_object = 0
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_close(header)
    ctx.item_open("Objects")
    result: dict[str, Any] = {"glu": _drawn(ctx)}
    before = view_pixels(ctx, lab).astype(int)
    ctx.item_input_value("object0/Slices", 5)
    settle(ctx, 4)
    after = view_pixels(ctx, lab).astype(int)
    obj = state.scene.objects[0]
    result["counts"] = [obj.slices, obj.stacks]
    result["changed_pixels"] = int((np.abs(after - before).sum(axis=-1) > 30).sum())
    state.replace_document(load_preset("phong-full"), preset_name="phong-full", path=None,
                           status="")
    state.selected_object = 0
    result["plain"] = _drawn(ctx)
    ctx.item_close("Objects")
    return result


def _top_popup(prefix: str = "##Combo_") -> tuple[float, float, float, float] | None:
    g = imgui.get_current_context()
    for window in g.windows:
        if window.active and window.name.startswith(prefix):
            return (window.pos.x, window.pos.y, window.pos.x + window.size.x,
                    window.pos.y + window.size.y)
    return None


def step_plot_legend(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The Plots panel with a probed pixel: the mark's yellow appears both
    as round marks on the curves and as square legend swatches."""
    from app.gui.panel_plots import MARK_COLOUR

    state = lab.state
    state.replace_document(load_preset("phong-full"), preset_name="phong-full", path=None,
                           status="")
    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_close(header)
    ctx.item_open("Plots")
    settle(ctx, 3)
    state.show_glyphs = False  # the bulb's white glyph is no surface to probe
    settle(ctx, 3)
    px = view_pixels(ctx, lab).astype(int)
    state.show_glyphs = True
    y, x = np.unravel_index(int(np.argmax(px[..., 1])), px.shape[:2])  # the highlight
    state.probe_pixel = (int(x), int(y))
    settle(ctx, 8)
    probed = state.current_probe() is not None
    shot = capture(ctx, out, "plots").astype(int)
    w = lab.viewport.size[0] if lab.viewport else 0
    panel = shot[:, w:]
    mark = np.round(np.array([MARK_COLOUR.x, MARK_COLOUR.y, MARK_COLOUR.z]) * 255)
    mask = np.abs(panel - mark).max(axis=-1) <= 2
    squares = _squares(mask)
    state.probe_pixel = None
    return {"probed": probed, "squares": int(squares),
            "plots": len(state.plot_marks)}


def step_plot_axis_hover(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """The mouse over a plot's x axis (its tick labels): the screen there
    against the same with the mouse away. ImPlot's default band was a solid
    bar over the labels; the lab's is faint."""
    from imgui_bundle import implot

    ctx.set_ref(f"//{PANEL_WINDOW}")
    for header in HEADERS:
        ctx.item_close(header)
    ctx.item_open("Plots")
    settle(ctx, 4)
    rects: list[tuple[float, float, float, float]] = []
    real_end = implot.end_plot

    def end_plot() -> None:  # where the first plot's plotting area is, this frame
        pos, size = implot.get_plot_pos(), implot.get_plot_size()
        rects.append((pos.x, pos.y, size.x, size.y))
        real_end()

    implot.end_plot = end_plot  # type: ignore[assignment]
    settle(ctx, 2)
    implot.end_plot = real_end  # type: ignore[assignment]
    if not rects:
        return {"plots": 0}
    x, y, w, h = rects[0]
    axis_y = y + h + imgui.get_font_size() * 0.6  # the tick labels, just below the area
    ctx.mouse_move_to_pos(imgui.ImVec2(x - 40, y - 40))
    away = capture(ctx, out, "axis-away").astype(int)
    ctx.mouse_move_to_pos(imgui.ImVec2(x + w * 0.3, axis_y))
    hovered = capture(ctx, out, "axis-hovered").astype(int)
    band = (slice(int(y + h + 2), int(axis_y + imgui.get_font_size())),
            slice(int(x + 4), int(x + w - 4)))
    diff = np.abs(hovered[band] - away[band]).max(axis=-1)
    return {"plots": len(rects), "band_changed": float((diff > 40).mean()),
            "band_mean_diff": float(diff.mean())}


def _squares(mask: np.ndarray, side: int = 6) -> int:
    """Filled squares in `mask`: the same run of pixels, at least `side` wide,
    on at least `side` rows in a row (a round mark's runs change row to row)."""
    runs: dict[tuple[int, int], list[int]] = {}
    for y in range(mask.shape[0]):
        row = np.concatenate([[0], mask[y].astype(np.int8), [0]])
        edges = np.flatnonzero(np.diff(row))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            if b - a >= side:
                runs.setdefault((int(a), int(b)), []).append(y)
    squares = 0
    for ys in runs.values():
        streak = 1
        for y0, y1 in itertools.pairwise(ys):
            streak = streak + 1 if y1 == y0 + 1 else 1
            squares += streak == side
    return squares


def step_off_view_marker(ctx: Ctx, lab: Lab, out: Path) -> dict[str, Any]:
    """A green point light far left of the view: a green marker at the view's
    left edge, level with the light; none with the glyphs hidden."""
    state = lab.state
    _arrow_scene(state)
    light = Light(type=LightType.POINT, position=(-30.0, 0.0, 0.0), color=(0.0, 1.0, 0.0))
    state.replace_document(replace(state.scene, lights=(light,)), preset_name=None, path=None,
                           status="")
    result: dict[str, Any] = {}
    for glyphs in (True, False):
        state.show_glyphs = glyphs
        settle(ctx, 4)
        shot = capture(ctx, out, f"off-view-{glyphs}").astype(int)
        w, h = lab.viewport.size if lab.viewport else (0, 0)
        band = shot[h // 2 - 40: h // 2 + 40, 0:40]
        right = shot[h // 2 - 40: h // 2 + 40, w - 40:w]
        green = (band[..., 1] > 180) & (band[..., 0] < 80) & (band[..., 2] < 80)
        green_right = (right[..., 1] > 180) & (right[..., 0] < 80) & (right[..., 2] < 80)
        result[str(glyphs)] = {"left_edge": int(green.sum()), "right_edge": int(green_right.sum())}
    state.show_glyphs = True
    return result


STEPS: tuple[tuple[str, Callable[[Ctx, Lab, Path], dict[str, Any]]], ...] = (
    ("every_string", step_every_string),
    ("glyph_width", step_glyph_width),
    ("popup_opaque", step_popup_opaque),
    ("picker_inside", step_picker_inside),
    ("plot_legend", step_plot_legend),
    ("plot_axis_hover", step_plot_axis_hover),
    ("off_view_marker", step_off_view_marker),
    ("recent_files", step_recent_files),
    ("glu_sphere_counts", step_glu_sphere_counts),
)


def main(out: Path) -> int:
    RECORDER.install()
    lab = start_lab(out, "phong-full", warm_up=False)  # keep the two cores for the steps
    return run_steps(lab, STEPS, out, out / "look.json", WINDOW)


if __name__ == "__main__":
    raise SystemExit(main(Path(sys.argv[1]).resolve()))
