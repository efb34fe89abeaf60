"""Parameter sweeps: one scene rendered across a range of values, as a contact sheet.

`--vary key.path=START:STOP[:N][:log]` names any scene value `--set` can set
(app.scenefiles.presets.apply_override: `material.` is the first object's material,
`light.` the first light). One `--vary` gives a row of tiles, two give a grid
(the first across, the second down). Each tile is labelled with its value(s);
every tile can also be kept as a lab PNG, which reopens as its own scene.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from app.model.budgets import whole_number
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.presets import PresetError

if TYPE_CHECKING:
    from app.files import Plan

DEFAULT_STEPS = 5
MAX_STEPS = 64
MAX_TILES = 400
LABEL_COLOUR = (235, 235, 235)
BAND_COLOUR = (24, 24, 24)


@dataclass(frozen=True)
class Vary:
    """A scene value and the values it takes."""

    path: str  # as --set spells it
    values: tuple[float, ...]
    log: bool = False

    @property
    def name(self) -> str:
        """The label's short name: the last key of the path."""
        return self.path.rsplit(".", 1)[-1]


def parse_vary(text: str, *, default_steps: int = DEFAULT_STEPS,
               source: str = "--vary") -> Vary:
    """`key.path=START:STOP[:N][:log]`, or a PresetError naming what was wrong."""
    if "=" not in text:
        raise PresetError(source, text, "expected key.path=START:STOP[:N][:log]")
    path, spec = (s.strip() for s in text.split("=", 1))
    parts = [p.strip() for p in spec.split(":")]
    log = bool(parts) and parts[-1].lower() == "log"
    if log:
        parts = parts[:-1]
    if len(parts) not in (2, 3):
        raise PresetError(source, text, "expected START:STOP, START:STOP:N or START:STOP:N:log")
    try:
        start, stop = float(parts[0]), float(parts[1])
    except ValueError:
        raise PresetError(source, text, "START and STOP must be numbers") from None
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise PresetError(source, text, "START and STOP must be finite numbers")
    steps = default_steps
    if len(parts) == 3:
        steps = whole_number(parts[2], source, text)  # ASCII digits only: "²" is no N
    if not 1 <= steps <= MAX_STEPS:
        raise PresetError(source, text, f"N must be 1 ... {MAX_STEPS}, got {steps}")
    if log and (start <= 0.0 or stop <= 0.0):
        raise PresetError(source, text, "a log sweep needs START and STOP above 0")
    if not math.isfinite(stop - start):  # 1e308:-1e308: the steps between would be nan
        raise PresetError(source, text, "START to STOP is beyond the float range")
    return Vary(path, tuple(float(v) for v in spaced(start, stop, steps, log)), log)


def spaced(start: float, stop: float, steps: int, log: bool) -> np.ndarray:
    """`steps` values from start to stop, both ends included: even, or even in log."""
    if steps == 1:
        return np.array([start])
    if log:
        return np.geomspace(start, stop, steps)
    return np.linspace(start, stop, steps)


def with_value(scene: Scene, path: str, value: float, source: str = "--vary") -> Scene:
    """The scene with `path` set to `value` through --set's own rules; a value
    for a whole-number field (a mesh's resolution) is rounded to one."""
    try:
        return presets.apply_override(scene, f"{path}={value!r}", source)
    except PresetError as e:
        if "whole number" not in e.message:
            raise
    return presets.apply_override(scene, f"{path}={round(value)}", source)


def label(value: float) -> str:
    return f"{value:.4g}"


@dataclass(frozen=True)
class Tile:
    scene: Scene
    column: int
    row: int
    caption: tuple[str, ...]  # one line per varied value
    stem: str  # a file name for the tile, without suffix


def tiles(scene: Scene, varies: Sequence[Vary]) -> list[Tile]:
    """Every tile of the sheet, row by row; all validated before any is drawn."""
    if not 1 <= len(varies) <= 2:
        raise PresetError("--vary", "", f"expected one or two --vary, got {len(varies)}")
    across = varies[0]
    down = varies[1] if len(varies) == 2 else None
    if down is not None and overlap(across.path, down.path):
        # The second would overwrite the first in every tile: a grid of repeats.
        raise PresetError("--vary", down.path, f"varies what {across.path} already varies; "
                          "a grid needs two different values")
    rows = down.values if down is not None else (None,)
    if len(across.values) * len(rows) > MAX_TILES:
        raise PresetError("--vary", "", f"at most {MAX_TILES} tiles, got "
                          f"{len(across.values) * len(rows)}")
    out = []
    for r, down_value in enumerate(rows):
        row_scene = scene if down is None or down_value is None else \
            with_value(scene, down.path, down_value)
        for c, value in enumerate(across.values):
            tile_scene = with_value(row_scene, across.path, value)
            caption = [f"{across.name} = {label(value)}"]
            stem = f"{r * len(across.values) + c:03d}-{across.name}-{label(value)}"
            if down is not None and down_value is not None:
                caption.append(f"{down.name} = {label(down_value)}")
                stem += f"-{down.name}-{label(down_value)}"
            out.append(Tile(tile_scene, c, r, tuple(caption), stem))
    return out


def overlap(a: str, b: str) -> bool:
    """Whether two --set paths name the same value, or one holds the other
    (`light.position` and `lights[0].position[1]`)."""
    def parts(path: str) -> list[str]:
        path = path.strip()
        if path.startswith("material."):
            path = "objects[0]." + path
        elif path.startswith("light."):
            path = "lights[0]." + path[len("light."):]
        # lights[01] is lights[1]; each index its own part.
        return re.sub(r"\[0*(\d)", r".[\1", path).split(".")

    x, y = parts(a), parts(b)
    return x[:len(y)] == y[:len(x)]


def font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """A legible scalable font: Pillow's own (>= 10.1 ships one), DejaVu as a fallback."""
    try:
        return ImageFont.load_default(size=size)
    except (TypeError, OSError):
        return ImageFont.truetype("DejaVuSans.ttf", size)


def contact_sheet(images: Sequence[np.ndarray], layout: Sequence[Tile],
                  ui_scale: float = 1.0) -> np.ndarray:
    """The tiles in their grid, each with its caption in a band beneath it."""
    height, width = images[0].shape[:2]
    columns = max(t.column for t in layout) + 1
    rows = max(t.row for t in layout) + 1
    lines = max(len(t.caption) for t in layout)
    size = max(12, round(min(width, 256) / 12 * ui_scale))
    longest = max((line for t in layout for line in t.caption), key=len)
    face = font(size)
    # Smaller type for narrow tiles, so neighbouring captions never run together.
    while size > 8 and face.getlength(longest) > 0.94 * width:
        size -= 1
        face = font(size)
    band = lines * round(size * 1.3) + round(size * 0.6)
    gap = max(2, width // 64)
    sheet = Image.new("RGB", (columns * width + (columns + 1) * gap,
                              rows * (height + band) + (rows + 1) * gap), BAND_COLOUR)
    draw = ImageDraw.Draw(sheet)
    for pixels, tile in zip(images, layout, strict=True):
        x = gap + tile.column * (width + gap)
        y = gap + tile.row * (height + band + gap)
        sheet.paste(Image.fromarray(np.ascontiguousarray(pixels), mode="RGB"), (x, y))
        for k, line in enumerate(tile.caption):
            draw.text((x + width / 2, y + height + round(size * 0.3) + k * round(size * 1.3)),
                      line, fill=LABEL_COLOUR, font=face, anchor="ma")
    return np.asarray(sheet)


def check_size(layout: Sequence[Tile], size: tuple[int, int]) -> None:
    """The sheet fits before a tile is drawn: every tile is kept in memory and
    pasted into the sheet, so both count against MEMORY_BUDGET, and each side
    stays within what the lab's PNG reader opens (a sheet reopens as its scene).
    Before: 400 tiles of 4096x4096 went past 14 GiB of memory and kept growing."""
    from app.disk.pngfile import MAX_SIDE
    from app.render.gl_limits import MEMORY_BUDGET

    width, height = size
    columns = max(t.column for t in layout) + 1
    rows = max(t.row for t in layout) + 1
    need = 2 * len(layout) * width * height * 3  # the tiles, then the sheet
    wide, tall = columns * width, rows * height
    if need > MEMORY_BUDGET or max(wide, tall) > MAX_SIDE:
        raise PresetError("--size", f"{width}x{height}",
                          f"{len(layout)} tiles make a sheet over {wide}x{tall} pixels "
                          f"({need / (1 << 20):,.0f} MiB with its tiles); at most "
                          f"{MEMORY_BUDGET >> 20} MiB and {MAX_SIDE} pixels a side "
                          "(smaller tiles or fewer steps)")


def run_sweep(scene: Scene, varies: Sequence[Vary], size: tuple[int, int],
              render: Callable[[Scene, int, int], np.ndarray],
              progress_label: str | None = "sweep") -> tuple[np.ndarray, list[Tile],
                                                            list[np.ndarray]]:
    """Render every tile (with a progress bar when `progress_label` is given)
    and lay out the sheet: (sheet, tiles, tile images)."""
    from app.progress import progress

    layout = tiles(scene, varies)
    check_size(layout, size)
    for tile in layout:
        _check_files(tile.scene)
    width, height = size
    steps = progress(layout, len(layout), progress_label) if progress_label else layout
    images = [render(tile.scene, width, height) for tile in steps]
    return contact_sheet(images, layout), layout, images


def _check_files(scene: Scene) -> None:
    from app.geometry.mesh_files import check_files

    check_files(scene)


def plan(sheet_path: Path, layout: Sequence[Tile], tiles_dir: Path | None = None, *,
         force: bool = False) -> Plan:
    """Every file the sweep will write, checked (foreign files in the way,
    folders that cannot be written) before a tile is drawn: a sweep that
    cannot finish writes nothing and replaces nothing."""
    from app.files import Plan

    batch = Plan(force=force)
    batch.add(sheet_path, source="the sheet")
    if tiles_dir is not None:
        for tile in layout:
            batch.add(tiles_dir / f"{tile.stem}.png", source=f"tile {tile.stem}")
    batch.check()
    return batch


def write(sheet_path: Path, sheet: np.ndarray, base: Scene, layout: Sequence[Tile],
          images: Sequence[np.ndarray], tiles_dir: Path | None = None, *,
          force: bool = False, checked: Plan | None = None) -> None:
    """The sheet as a lab PNG carrying the base scene, and each tile as its own,
    as one batch (app.files.Plan): if any write fails, no file that existed is
    replaced. `checked`: the plan made (and checked) before the work."""
    from app.scenefiles.images import png_data

    batch = checked if checked is not None else plan(sheet_path, layout, tiles_dir, force=force)
    with batch:
        batch.write_file(sheet_path, png_data(sheet, base))
        if tiles_dir is not None:
            for tile, pixels in zip(layout, images, strict=True):
                batch.write_file(tiles_dir / f"{tile.stem}.png", png_data(pixels, tile.scene))
