"""What the Exercise window shows besides the editor: the instructions reflowed
for a wrapping text widget, and the student's picture against the reference
(split at a draggable divide, or the difference), drawn with ImGui's draw list
so that no panel makes a GL call."""

from __future__ import annotations

import numpy as np
from imgui_bundle import imgui


def reflow(markdown: str) -> str:
    """The instructions for a wrapping text widget: each paragraph's lines
    joined (the TOML keeps them short), indented lines and list items kept
    as lines, and the Markdown emphasis marks dropped."""
    out: list[str] = []
    for line in markdown.strip().replace("**", "").splitlines():
        item_goes_on = out and out[-1].startswith("- ") and line.startswith("  ")
        joins = item_goes_on or (out and out[-1] and line.strip()
                                 and not line.startswith((" ", "-"))
                                 and not out[-1].startswith(" "))
        if joins:
            out[-1] += " " + line.strip()
        else:
            out.append(line.rstrip())
    return "\n".join(out)


def split_rgb(student: np.ndarray, expected: np.ndarray, split: float) -> np.ndarray:
    """The student's picture left of the divide, the reference right of it (8-bit)."""
    w = student.shape[1]
    cut = round(split * w)
    out = np.concatenate([student[:, :cut], expected[:, cut:]], axis=1)
    rgb: np.ndarray = np.rint(255.0 * np.clip(np.nan_to_num(out, nan=1.0), 0.0, 1.0))
    return rgb.astype(np.uint8)


def difference_rgb(student: np.ndarray, expected: np.ndarray, covered: np.ndarray,
                   tolerance: float) -> np.ndarray:
    """Black where the two agree within the tolerance; red to yellow above it
    (yellow: ten times the tolerance or more, NaN included)."""
    with np.errstate(invalid="ignore"):
        err = np.abs(student.astype(np.float64) - expected).max(axis=-1) * 255.0
    err = np.where(np.isfinite(err), err, np.inf)
    over = covered & (err > tolerance)
    level = np.clip(np.log10(np.where(over, err, 1.0) / tolerance), 0.0, 1.0)
    out = np.zeros((*err.shape, 3))
    out[..., 0] = np.where(over, 1.0, np.where(covered, 0.15, 0.0))
    out[..., 1] = np.where(over, level, np.where(covered, 0.15, 0.0))
    out[..., 2] = np.where(covered & ~over, 0.15, 0.0)
    return np.rint(255.0 * out).astype(np.uint8)


def draw_picture(rgb: np.ndarray, side: float, split: float | None) -> tuple[int, int] | None:
    """`rgb` (H, W, 3 uint8) as a side x side square of filled rectangles (no
    texture: panels make no GL calls); the pixel clicked, if any."""
    h, w = rgb.shape[:2]
    origin = imgui.get_cursor_screen_pos()
    imgui.invisible_button("##picture", imgui.ImVec2(side, side))
    draw = imgui.get_window_draw_list()
    sx, sy = side / w, side / h
    for y in range(h):
        row = rgb[y]
        x0 = 0
        # Runs of one colour as one rectangle: far fewer for the flat background.
        for x in range(1, w + 1):
            if x < w and np.array_equal(row[x], row[x0]):
                continue
            r, g, b = (int(c) for c in row[x0])
            colour = 0xFF000000 | (b << 16) | (g << 8) | r
            # Whole screen pixels: fractional edges would leave seams between rows.
            draw.add_rect_filled(imgui.ImVec2(round(origin.x + x0 * sx), round(origin.y + y * sy)),
                                 imgui.ImVec2(round(origin.x + x * sx),
                                              round(origin.y + (y + 1) * sy)), colour)
            x0 = x
    if split is not None:
        x = origin.x + round(split * w) * sx
        draw.add_line(imgui.ImVec2(x, origin.y), imgui.ImVec2(x, origin.y + side), 0xFFFFFFFF, 2.0)
    if imgui.is_item_clicked():
        m = imgui.get_mouse_pos()
        px, py = int((m.x - origin.x) / sx), int((m.y - origin.y) / sy)
        if 0 <= px < w and 0 <= py < h:
            return px, py
    return None
