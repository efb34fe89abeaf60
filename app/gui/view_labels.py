"""What the 3D view draws over its picture with ImGui's draw list: the probe's
cross and labels (each on a dark backing box, readable on a highlight), the
split line, the term views' colour key, and a marker at the view's edge for
each light whose glyph lies outside the view, pointing towards it in its
colour. Widths follow the UI scale (app.gui.widgets.ui_thickness)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from imgui_bundle import imgui

from app.content.slides import label_anchors, shown_labels
from app.gui import widgets
from app.memo import last_result
from app.model.scene import Camera, LightType, Scene
from app.model.transforms import projection_matrix, view_matrix
from app.render.glyphs import ARROW_DISTANCE, ARROW_LENGTH, display_colour
from app.state import instruments, picking
from app.state.instruments import SplitMode, TermMode
from app.state.state import AppState
from app.teaching.termviews import COOLWARM

BACKING = imgui.ImVec4(0.0, 0.0, 0.0, 0.72)
PROBE_COLOUR = imgui.ImVec4(1.0, 1.0, 0.0, 1.0)
LABEL_SCALE = 1.4  # a lecture's object labels, in UI font heights
Box = tuple[float, float, float, float]  # x, y, width, height
TERM_NAMES = {TermMode.N_DOT_L: "N·L", TermMode.R_DOT_V: "R·V", TermMode.N_DOT_H: "N·H"}


def draw(state: AppState, ox: float, oy: float, width: int, height: int) -> None:
    draw_list = imgui.get_window_draw_list()
    scale = imgui.get_font_size() / 15.0
    # Every text's box drawn this frame: the light markers, drawn last, slide
    # along the view's edge clear of them (they covered the probe's angles).
    taken: list[Box] = []
    _probe(state, draw_list, ox, oy, width, height, scale, taken)
    _split(state, draw_list, ox, oy, width, height, taken)
    taken += _term_key(state, draw_list, ox, oy, height, scale)
    _object_labels(state, draw_list, ox, oy, width, height, taken)
    if state.show_glyphs:
        for light_index, (x, y), colour in off_view_markers(state.scene, width, height):
            _edge_marker(draw_list, ox, oy, width, height, x, y, colour, scale, light_index,
                         taken)


@last_result
def _anchors(scene: Scene, width: int, height: int) -> list[tuple[float, float] | None]:
    return label_anchors(scene, width, height)  # the meshes' bounds: once per scene and size


def _object_labels(state: AppState, draw_list: imgui.ImDrawList, ox: float, oy: float,
                   width: int, height: int, taken: list[Box]) -> None:
    """A lecture's labels or the scene's own ("n = 5"), each under its object,
    in the type the slides use (app.content.slides draws the same labels into
    their pictures)."""
    texts = shown_labels(state.scene, state.labels)
    if not state.show_labels or not any(texts):
        return
    imgui.push_font(None, imgui.get_style().font_size_base * LABEL_SCALE)
    white = imgui.get_color_u32(imgui.ImVec4(1.0, 1.0, 1.0, 1.0))
    view = (ox, oy, ox + width, oy + height)
    for text, at in zip(texts, _anchors(state.scene, width, height), strict=False):
        if text and at is not None:
            half = imgui.calc_text_size(text).x / 2.0
            taken.append(label(draw_list, ox + at[0] - half, oy + at[1], white, text,
                               inside=view))
    imgui.pop_font()


def _rgba(rgb: Sequence[float]) -> imgui.ImVec4:
    return imgui.ImVec4(float(rgb[0]), float(rgb[1]), float(rgb[2]), 1.0)


def label(draw_list: imgui.ImDrawList, x: float, y: float, colour: int, text: str,
          inside: tuple[float, float, float, float] | None = None) -> Box:
    """Text at (x, y) on a dark box a little larger than it; moved inside the
    rectangle `inside` (x0, y0, x1, y1: the view) where it would run out.
    Returns the box drawn (x, y, width, height)."""
    pad = max(2.0, imgui.get_font_size() * 0.15)
    size = imgui.calc_text_size(text)
    if inside is not None:
        x = max(min(x, inside[2] - size.x - pad), inside[0] + pad)
        y = max(min(y, inside[3] - size.y - pad), inside[1] + pad)
    draw_list.add_rect_filled(imgui.ImVec2(x - pad, y - pad * 0.5),
                              imgui.ImVec2(x + size.x + pad, y + size.y + pad * 0.5),
                              imgui.get_color_u32(BACKING), pad)
    draw_list.add_text(imgui.ImVec2(x, y), colour, text)
    return (x - pad, y - pad * 0.5, size.x + 2 * pad, size.y + pad)



def spread(wanted: Sequence[Box], inside: tuple[float, float, float, float]) -> list[Box]:
    """Each box at its wanted place, moved inside `inside` (x0, y0, x1, y1),
    and where it would cover a box placed before it, moved down or up by
    whole box heights to the nearest free place (it stays by its arrow)."""
    placed: list[Box] = []
    for x, y, w, h in wanted:
        x = max(min(x, inside[2] - w), inside[0])
        candidates = [y + k * h for k in (0, 1, -1, 2, -2, 3, -3, 4, -4)]
        fits = [max(min(c, inside[3] - h), inside[1]) for c in candidates]
        free = [c for c in fits if not any(_overlap((x, c, w, h), b) for b in placed)]
        placed.append((x, free[0] if free else fits[0], w, h))
    return placed


def _overlap(a: Box, b: Box) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def _probe(state: AppState, draw_list: imgui.ImDrawList, ox: float, oy: float, width: int,
           height: int, scale: float, taken: list[Box]) -> None:
    result = state.current_probe()
    if result is None or state.probe_pixel is None:
        return
    # On the point itself, where it projects in this view (within its pixel).
    place = state.probe_place
    px, py = (place.screen if place is not None and place.screen is not None
              else (state.probe_pixel[0] + 0.5, state.probe_pixel[1] + 0.5))
    cross = imgui.get_color_u32(PROBE_COLOUR)
    thick = widgets.ui_thickness()
    c = imgui.ImVec2(ox + px, oy + py)
    arm = 7.0 * scale
    dark = imgui.get_color_u32(BACKING)
    for colour, w in ((dark, thick + 2.0), (cross, thick)):
        draw_list.add_line(imgui.ImVec2(c.x - arm, c.y), imgui.ImVec2(c.x + arm, c.y), colour, w)
        draw_list.add_line(imgui.ImVec2(c.x, c.y - arm), imgui.ImVec2(c.x, c.y + arm), colour, w)
    if not state.show_vectors:
        return
    origin = np.asarray(result.at_pixel.point)
    half = imgui.get_font_size() / 2.0
    pad = max(2.0, imgui.get_font_size() * 0.15)
    names: list[tuple[str, int]] = []
    wanted: list[Box] = []
    for name, d, rgb in instruments.probe_vectors(result, state.selected_light):
        tip = origin + instruments.ARROW_LENGTH * 1.1 * np.asarray(d)
        at = picking.screen_position(state.scene, width, height,
                                     (float(tip[0]), float(tip[1]), float(tip[2])))
        if at is not None:
            size = imgui.calc_text_size(name)
            names.append((name, imgui.get_color_u32(_rgba(rgb))))
            wanted.append((ox + at[0] - half * 0.5 - pad, oy + at[1] - half - pad * 0.5,
                           size.x + 2 * pad, size.y + pad))
    # Vectors that point the same way on screen (N and V both at the viewer)
    # put their tips together: the labels must not print over each other.
    for (name, col), (x, y, _, _) in zip(names, spread(wanted, (ox, oy, ox + width, oy + height)),
                                         strict=True):
        taken.append(label(draw_list, x + pad, y + pad * 0.5, col, name))
    # The angles in the view's top left corner (below the split line's
    # names), where they cover no arrow.
    pad = imgui.get_font_size() * 0.6
    top = oy + pad + (imgui.get_font_size() * 1.6 if state.split_mode is not SplitMode.OFF
                      else 0.0)
    taken.append(label(draw_list, ox + pad, top, cross,
                       instruments.angle_label(result, state.selected_light),
                       (ox, oy, ox + width, oy + height)))


def _split(state: AppState, draw_list: imgui.ImDrawList, ox: float, oy: float, width: int,
           height: int, taken: list[Box]) -> None:
    if state.split_mode is SplitMode.OFF or state.split_difference:
        return
    x = ox + state.split_x * width
    thick = widgets.ui_thickness()
    white = imgui.get_color_u32(imgui.ImVec4(1.0, 1.0, 1.0, 0.95))
    dark = imgui.get_color_u32(BACKING)
    draw_list.add_line(imgui.ImVec2(x, oy), imgui.ImVec2(x, oy + height), dark, thick + 2.0)
    draw_list.add_line(imgui.ImVec2(x, oy), imgui.ImVec2(x, oy + height), white, thick)
    a, b = str(state.split_mode.value).split(" | ")
    gap = imgui.get_font_size() * 0.6
    taken.append(label(draw_list, x - gap - imgui.calc_text_size(a).x, oy + gap, white, a))
    taken.append(label(draw_list, x + gap, oy + gap, white, b))


def _term_key(state: AppState, draw_list: imgui.ImDrawList, ox: float, oy: float,
              height: int, scale: float) -> list[Box]:
    """The false colours' key in a corner of the view, so the class can read
    a term view without the panel (presentation mode). Returns its box."""
    font = imgui.get_font_size()
    pad = font * 0.5
    x0, y1 = ox + pad, oy + height - pad
    white = imgui.get_color_u32(imgui.ImVec4(1.0, 1.0, 1.0, 1.0))
    if state.term_mode in TERM_NAMES:
        bar_w, bar_h = 12.0 * font, font
        title = f"{TERM_NAMES[state.term_mode]} of light {state.term_light}"
        top = y1 - 2 * font - bar_h - pad
        draw_list.add_rect_filled(imgui.ImVec2(x0 - pad * 0.5, top - pad * 0.5),
                                  imgui.ImVec2(x0 + bar_w + pad * 0.5, y1 + pad * 0.5),
                                  imgui.get_color_u32(BACKING), pad * 0.5)
        box = (x0 - pad * 0.5, top - pad * 0.5, bar_w + pad, y1 - top + pad)
        draw_list.add_text(imgui.ImVec2(x0, top), white, title)
        bar_top = top + font * 1.1
        step = bar_w / (len(COOLWARM) - 1)
        for i in range(len(COOLWARM) - 1):
            left = imgui.get_color_u32(_rgba(COOLWARM[i]))
            right = imgui.get_color_u32(_rgba(COOLWARM[i + 1]))
            draw_list.add_rect_filled_multi_color(
                imgui.ImVec2(x0 + i * step, bar_top), imgui.ImVec2(x0 + (i + 1) * step,
                                                                   bar_top + bar_h),
                left, right, right, left)
        ticks_y = bar_top + bar_h + font * 0.1
        for text, at in (("-1", 0.0), ("0", 0.5), ("+1", 1.0)):
            w = imgui.calc_text_size(text).x
            draw_list.add_text(imgui.ImVec2(x0 + at * bar_w - at * w, ticks_y), white, text)
    elif state.term_mode is TermMode.OVEREXPOSURE:
        text = "clipped: sum above 1 before clamping"
        swatch = font
        w = imgui.calc_text_size(text).x
        top = y1 - font
        draw_list.add_rect_filled(imgui.ImVec2(x0 - pad * 0.5, top - pad * 0.5),
                                  imgui.ImVec2(x0 + swatch + pad + w + pad * 0.5,
                                               y1 + pad * 0.5),
                                  imgui.get_color_u32(BACKING), pad * 0.5)
        box = (x0 - pad * 0.5, top - pad * 0.5, swatch + pad + w + pad, y1 - top + pad)
        draw_list.add_rect_filled(imgui.ImVec2(x0, top), imgui.ImVec2(x0 + swatch, top + swatch),
                                  imgui.get_color_u32(_rgba(state.marker_colour)))
        draw_list.add_text(imgui.ImVec2(x0 + swatch + pad, top), white, text)
    else:
        return []
    return [box]


# ---------------------------------------------------------------- lights out of view


def glyph_points(scene: Scene) -> list[tuple[int, np.ndarray]]:
    """Where each drawn light glyph is in the world: a point or spot light's
    sphere, a directional light's arrow (its middle), as app.render.glyphs draws."""
    out = []
    target = np.asarray(scene.camera.target, dtype=np.float64)
    for i, light in enumerate(scene.lights):
        if not light.enabled or light.type is LightType.AMBIENT:
            continue
        if light.type is LightType.DIRECTIONAL:
            d = np.asarray(light.direction, dtype=np.float64)
            d = d / max(float(np.linalg.norm(d)), 1e-12)
            out.append((i, target - d * (ARROW_DISTANCE + 0.5 * ARROW_LENGTH)))
        else:
            out.append((i, np.asarray(light.position, dtype=np.float64)))
    return out


@last_result
def _view_projection(cam: Camera, width: int, height: int) -> np.ndarray:
    # Once per camera: an orbiting light changes the scene every frame, not the camera.
    matrix: np.ndarray = projection_matrix(cam, width / max(height, 1)) @ view_matrix(cam)
    return matrix


@last_result
def off_view_markers(scene: Scene, width: int, height: int
                     ) -> tuple[tuple[int, tuple[float, float], tuple[float, float, float]], ...]:
    """(light, the direction from the view's centre towards its glyph on the
    screen (unit, y down), its display colour) for each glyph outside the view.
    Once per scene and size: the view and projection matrices (pyrr) took a
    millisecond of every frame, with nothing changing."""
    view_proj = _view_projection(scene.camera, width, height)
    out = []
    for i, point in glyph_points(scene):
        clip = view_proj @ np.array([*point, 1.0])
        w = float(clip[3])
        if w > 1e-6:
            nx, ny = clip[0] / w, clip[1] / w
            if abs(nx) <= 1.0 and abs(ny) <= 1.0:
                continue  # in view
            dx, dy = float(nx), float(-ny)
        else:
            # Behind the camera: the screen direction is mirrored.
            dx, dy = float(-clip[0]), float(clip[1])
            if math.hypot(dx, dy) < 1e-9:
                dx, dy = 0.0, 1.0
        dx *= width / 2.0
        dy *= height / 2.0
        n = math.hypot(dx, dy)
        out.append((i, (dx / n, dy / n), display_colour(scene.lights[i])))
    return tuple(out)


def _edge_marker(draw_list: imgui.ImDrawList, ox: float, oy: float, width: int, height: int,
                 dx: float, dy: float, colour: tuple[float, float, float], scale: float,
                 light_index: int, taken: list[Box]) -> None:
    """A triangle just inside the view's edge, pointing out towards the light,
    with its name; both slid along the edge, clear of every text in `taken`
    (the probe's angles, another marker's name), which they join."""
    size = 14.0 * scale
    margin = size * 1.3
    cx, cy = width / 2.0, height / 2.0
    # From the centre along (dx, dy) to the rectangle shrunk by the margin.
    tx = (cx - margin) / abs(dx) if abs(dx) > 1e-9 else math.inf
    ty = (cy - margin) / abs(dy) if abs(dy) > 1e-9 else math.inf
    t = max(min(tx, ty), 0.0)
    x, y = ox + cx + dx * t, oy + cy + dy * t
    text = f"light {light_index}"
    tw = imgui.calc_text_size(text)
    # The name beside the triangle, on its inner side, clear of it.
    away = size * 0.6 + abs(dx) * tw.x / 2 + abs(dy) * tw.y / 2 + size * 0.3
    view = (ox, oy, ox + width, oy + height)
    x, y = _clear_spot(x, y, dx, dy, size, away, tw, view, taken)
    px, py = -dy, dx
    tip = imgui.ImVec2(x + dx * size, y + dy * size)
    left = imgui.ImVec2(x - dx * size * 0.3 + px * size * 0.6,
                        y - dy * size * 0.3 + py * size * 0.6)
    right = imgui.ImVec2(x - dx * size * 0.3 - px * size * 0.6,
                         y - dy * size * 0.3 - py * size * 0.6)
    col = imgui.get_color_u32(_rgba(colour))
    dark = imgui.get_color_u32(BACKING)
    draw_list.add_triangle_filled(tip, left, right, col)
    draw_list.add_triangle(tip, left, right, dark, max(1.0, scale))
    taken.append(_marker_boxes(x, y, dx, dy, size, away, tw)[0])
    taken.append(label(draw_list, *_name_at(x, y, dx, dy, away, tw), col, text, view))


def _name_at(x: float, y: float, dx: float, dy: float, away: float,
             tw: imgui.ImVec2) -> tuple[float, float]:
    """Where a marker's name starts: beside the triangle at (x, y), on its inner side."""
    return x - dx * away - tw.x / 2, y - dy * away - tw.y / 2


def _marker_boxes(x: float, y: float, dx: float, dy: float, size: float, away: float,
                  tw: imgui.ImVec2) -> list[Box]:
    """The triangle's and its name's boxes for a marker at (x, y)."""
    pad = max(2.0, imgui.get_font_size() * 0.15)
    lx, ly = _name_at(x, y, dx, dy, away, tw)
    return [(x - size, y - size, 2 * size, 2 * size),
            (lx - pad, ly - pad, tw.x + 2 * pad, tw.y + 2 * pad)]


def _clear_spot(x: float, y: float, dx: float, dy: float, size: float, away: float,
                tw: imgui.ImVec2, view: tuple[float, float, float, float],
                taken: list[Box]) -> tuple[float, float]:
    """(x, y), or the nearest place along the view's edge from it, in steps of
    a marker's size, where neither the triangle nor its name covers a text."""
    margin = size * 1.3
    # Along the edge the marker sits on: vertical on a side, horizontal on top or bottom.
    on_side = abs(x - view[0] - margin) < 1.0 or abs(view[2] - margin - x) < 1.0
    ex, ey = (0.0, 1.0) if on_side else (1.0, 0.0)
    step = size * 1.2
    for k in (0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6, -6, 8, -8, 10, -10):
        cx = min(max(x + ex * k * step, view[0] + margin), view[2] - margin)
        cy = min(max(y + ey * k * step, view[1] + margin), view[3] - margin)
        if not any(_overlap(a, b) for a in _marker_boxes(cx, cy, dx, dy, size, away, tw)
                   for b in taken):
            return cx, cy
    return x, y  # a view too crowded: where it points, as before

