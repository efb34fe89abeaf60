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
"""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import hello_imgui, imgui

SYMBOLS = Path(__file__).with_name("symbols.ttf")
MAIN = "fonts/DroidSans.ttf"  # in imgui_bundle's assets
FONT_SIZE = 15.0  # hello_imgui's default size for its default font


def load() -> None:
    """hello_imgui's load_additional_fonts callback: the main font, then the symbols."""
    hello_imgui.load_font(MAIN, FONT_SIZE)
    if SYMBOLS.is_file():
        params = hello_imgui.FontLoadingParams(merge_to_last_font=True, inside_assets=False)
        hello_imgui.load_font(str(SYMBOLS), FONT_SIZE, params)


def missing(text: str, size: float | None = None) -> list[str]:
    """The characters of `text` the current font cannot draw at `size` (its
    current size by default): each would show as the fallback glyph."""
    font = imgui.get_font()
    baked = font.get_font_baked(size if size is not None else imgui.get_font_size())
    return sorted({ch for ch in text if ch >= " " and ch != "\n"
                   and baked.find_glyph_no_fallback(ord(ch)) is None})
