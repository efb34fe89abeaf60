"""A user's TOML, parsed the one way every reader does (settings, presets and
so autosaves and recovery files, lectures, exercises, a --set value).

`parse(text)`: tomllib.loads, after a cheap scan that refuses arrays and
inline tables nested deeper than any lab file needs (MAX_DEPTH), before
parsing; then any exception while parsing is a TomlError with one line. Before,
each reader caught its own list: the settings file nesting arrays 5,000 deep
was tomllib's RecursionError, which settings did not catch (the lab did not
start), and an integer of 6,000 digits is int()'s ValueError inside tomllib.
A TomlSyntaxError is tomllib's own complaint about the text; the reader says
each in its own words (set aside, refused, a bare word for --set).
"""

from __future__ import annotations

import re
import tomllib
from typing import Any

# The lab's deepest file nests a few levels (a lecture step's `set` of arrays,
# a preset's [[objects]] with their material's colour); tomllib recurses once a
# level and Python stops at about 1,000.
MAX_DEPTH = 16

# What a bracket inside does not nest: strings (multi-line ones first) and comments.
_NOT_NESTING = re.compile(r'"""(?:\\.|[^\\])*?"""|\'\'\'.*?\'\'\'|"(?:\\.|[^"\\\n])*"'
                          r"|'[^'\n]*'|#[^\n]*", re.DOTALL)
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
_INNERMOST = re.compile(r"\[\]|\{\}")


class TomlError(ValueError):
    """Why a user's TOML text was not read, in one line (the reader names the file)."""


class TomlSyntaxError(TomlError):
    """tomllib's own complaint: the text is not TOML."""


def parse(text: str, max_depth: int = MAX_DEPTH) -> dict[str, Any]:
    if too_deep(text, max_depth):
        raise TomlError(f"arrays or tables nested more than {max_depth} deep")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise TomlSyntaxError(str(e)) from None
    except Exception as e:  # whatever tomllib (or int() in it) raises: a bad file all the same
        first = (str(e).strip().splitlines() or [""])[0].split(";")[0][:120]
        raise TomlError(f"{type(e).__name__}{': ' + first if first else ''}") from None


def too_deep(text: str, max_depth: int = MAX_DEPTH) -> bool:
    """Whether brackets or braces outside strings and comments nest deeper
    than `max_depth`: the innermost pairs are taken away a level at a time,
    so the scan costs at most max_depth + 1 passes over the brackets alone."""
    brackets = _NOT_BRACKET.sub("", _NOT_NESTING.sub("", text))
    for _ in range(max_depth):
        brackets, removed = _INNERMOST.subn("", brackets)
        if not removed:
            return False
    return _INNERMOST.search(brackets) is not None
