"""The sizes a request may ask for, checked from the request itself before
anything is allocated: the command line, the Python API and the grader ask
here (the GL driver's own limits are app.render.gl_limits', which asks the
context). Each refusal is one PresetError line naming what was asked."""

from __future__ import annotations

import math

from app.model.errors import PresetError

MAX_SIDE = 8192  # pixels on a side, for any picture the lab draws
# The float64 reference holds about 240 bytes per pixel at its peak (its rays,
# hits, normals and terms: 2 GiB measured at 3000x3000), so a budget of
# 512 MiB is about 2.2 million pixels, 1448 x 1448.
REFERENCE_BYTES_PER_PIXEL = 240
REFERENCE_BUDGET = 512 << 20
MAX_DIGITS = 30  # an integer with more is beyond every count and size the lab takes


def check_size(width: object, height: object, what: str) -> tuple[int, int]:
    """Whole numbers, 1 ... MAX_SIDE each: the sides of a picture."""
    for name, side in (("width", width), ("height", height)):
        if isinstance(side, bool) or not isinstance(side, int):
            raise PresetError(what, name, f"expected a whole number of pixels, got {side!r}")
        if not 1 <= side <= MAX_SIDE:
            raise PresetError(what, name, f"expected 1 ... {MAX_SIDE} pixels, got {side}")
    assert isinstance(width, int) and isinstance(height, int)
    return width, height


def check_reference_size(width: object, height: object, what: str = "reference") -> None:
    """The reference's picture: check_size, and its memory within REFERENCE_BUDGET."""
    w, h = check_size(width, height, what)
    need = w * h * REFERENCE_BYTES_PER_PIXEL
    if need > REFERENCE_BUDGET:
        most = REFERENCE_BUDGET // REFERENCE_BYTES_PER_PIXEL
        raise PresetError(what, f"{w}x{h}", f"needs about {need / (1 << 30):.1f} GiB; the "
                          f"float64 reference draws at most {most:,} pixels "
                          f"(about {math.isqrt(most)} x {math.isqrt(most)})")


def whole_number(text: str, what: str, key: str) -> int:
    """ASCII digits only (str.isdigit() takes '²' and '٣'), at most MAX_DIGITS of them."""
    if not (text.isascii() and text.isdigit()):
        raise PresetError(what, key, f"expected a whole number, got {text!r}")
    if len(text) > MAX_DIGITS:
        raise PresetError(what, key, f"expected a whole number of at most {MAX_DIGITS} digits, "
                          f"got {len(text)}")
    return int(text)
