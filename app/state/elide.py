"""One line of text made to fit a width by leaving out its middle: the start
says what happened, the end names the file (a status line's saved path)."""

from __future__ import annotations

from collections.abc import Callable

MARK = "..."


def middle(text: str, fits: Callable[[str], bool]) -> str:
    """`text` itself when it fits, else the longest start + MARK + end that
    does (the end kept a little longer than the start); MARK alone at worst."""
    if fits(text):
        return text
    lo, hi = 0, len(text)  # characters kept: lo fits, hi does not
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if fits(_keep(text, mid)):
            lo = mid
        else:
            hi = mid
    return _keep(text, lo)


def _keep(text: str, n: int) -> str:
    head = n * 2 // 5
    tail = n - head
    return text[:head] + MARK + (text[len(text) - tail:] if tail else "")
