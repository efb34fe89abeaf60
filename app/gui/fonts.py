"""The lab's font: imgui_bundle's DroidSans, with the symbols it lacks merged in.

DroidSans has no "→", "∘", "ᵀ", "ₖ" or "⁻", which the probe's equation and
the help texts use; without them ImGui draws "?" or a box. symbols.ttf beside
this module is a subset of DejaVu Sans (its licence: symbols-LICENSE.txt) holding
whole Unicode blocks, so any symbol a later string uses is there too:

    pyftsubset DejaVuSans.ttf --output-file=app/gui/symbols.ttf \
        --unicodes="U+00A0-00FF,U+0370-03FF,U+1D00-1DBF,U+2000-206F,U+2070-209F,\
U+2190-21FF,U+2200-22FF" --layout-features='' --no-hinting --desubroutinize

ImGui 1.92's dynamic atlas rasterises each glyph at the size it is drawn at,
so one load covers every UI scale (the tests check 1x and 2x).

Code (the exercise editor, the code view) is drawn in imgui_bundle's
Inconsolata, a monospace face: the editor lays text out on a fixed advance,
and a student lining up `vec3` arguments needs the columns to line up too.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from imgui_bundle import hello_imgui, imgui

SYMBOLS = Path(__file__).with_name("symbols.ttf")
MAIN = "fonts/DroidSans.ttf"  # in imgui_bundle's assets
MONO = "fonts/Inconsolata-Medium.ttf"  # in imgui_bundle's assets
FONT_SIZE = 15.0  # hello_imgui's default size for its default font

_loaded: dict[str, imgui.ImFont] = {}


def load() -> None:
    """hello_imgui's load_additional_fonts callback: the main font (the first
    loaded is ImGui's default), then the monospace one, each with the symbols."""
    for name in (MAIN, MONO):
        _loaded[name] = hello_imgui.load_font(name, FONT_SIZE)
        if SYMBOLS.is_file():
            params = hello_imgui.FontLoadingParams(merge_to_last_font=True, inside_assets=False)
            hello_imgui.load_font(str(SYMBOLS), FONT_SIZE, params)


@contextmanager
def monospace() -> Iterator[None]:
    """Draw what the block draws in the monospace font, at the current size
    (so the UI scale applies). Without it loaded (a bare test context) the
    block draws in the current font."""
    font = _loaded.get(MONO)
    imgui.push_font(font, 0.0)
    try:
        yield
    finally:
        imgui.pop_font()


def missing(text: str, size: float | None = None) -> list[str]:
    """The characters of `text` the current font cannot draw at `size` (its
    current size by default): each would show as the fallback glyph."""
    font = imgui.get_font()
    baked = font.get_font_baked(size if size is not None else imgui.get_font_size())
    return sorted({ch for ch in text if ch >= " " and ch != "\n"
                   and baked.find_glyph_no_fallback(ord(ch)) is None})
