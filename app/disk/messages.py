"""One line is one line: a user's text quoted safely in a message.

`printable(text)` escapes control characters (C0, DEL, C1), line and
paragraph separators, bidirectional overrides and lone surrogates (bytes of
a file name or an argument that were not UTF-8), so a file name, key or
value can neither split a one-line message nor drive or reorder the
terminal. Every PresetError, FileWriteError, the CLI's error line and the
GUI's status lines about files go through it.
"""

from __future__ import annotations

import unicodedata

__all__ = ["has_control", "printable"]


def printable(text: object) -> str:
    """`text` with control characters escaped (newline, CR, ESC, DEL, C1, line
    and paragraph separators, bidirectional overrides, and lone surrogates from
    undecodable names), so a user's file name or value can neither split a
    one-line message nor drive the terminal or reorder what it shows."""
    return "".join(_escape(ch) if _is_control(ch) else ch for ch in str(text))


def has_control(text: str) -> bool:
    """Whether `text` holds a character printable() would escape."""
    return any(_is_control(ch) for ch in text)


_BIDI = frozenset(range(0x202A, 0x202F)) | frozenset(range(0x2066, 0x206A)) | {0x200E, 0x200F}


def _is_control(ch: str) -> bool:
    return unicodedata.category(ch) in ("Cc", "Cs", "Zl", "Zp") or ord(ch) in _BIDI


def _escape(ch: str) -> str:
    code = ord(ch)
    return repr(ch)[1:-1] if code < 0x100 else f"\\u{code:04x}"  # \n, \x1b; \u2028


