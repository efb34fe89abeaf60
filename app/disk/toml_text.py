"""The lab's TOML, read and written in one place.

Reading. A user's TOML, parsed the one way every reader does (settings, presets and
so autosaves and recovery files, lectures, exercises, a --set value).

`parse(text)`: tomllib.loads, after a cheap scan that refuses arrays and
inline tables nested deeper than any lab file needs (MAX_DEPTH), before
parsing; then any exception while parsing is a TomlError with one line. Before,
each reader caught its own list: the settings file nesting arrays 5,000 deep
was tomllib's RecursionError, which settings did not catch (the lab did not
start), and an integer of 6,000 digits is int()'s ValueError inside tomllib.
A TomlSyntaxError is tomllib's own complaint about the text; the reader says
each in its own words (set aside, refused, a bare word for --set).

Writing. `dumps(data)`: the lab's TOML as a person reads it, tomli_w's text
with each array of plain values on one line.

tomli_w writes every array one item per line, so a colour or a position takes
five lines (`show`, a saved preset, a lecture). The values themselves come from
tomli_w (its quoting and number formatting are the format's), only the line
breaks of an array of scalars are folded; an array of tables or of arrays is
left as tomli_w wrote it.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from typing import Any

import tomli_w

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


# ---------------------------------------------------------------- writing

# How wide a folded array may grow before it stays one item per line.
MAX_LINE = 100


def dumps(data: Mapping[str, Any]) -> str:
    return "\n".join(_fold(tomli_w.dumps(data).split("\n")))


def _fold(lines: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.endswith(" = ["):
            end, items = i + 1, []
            # tomli_w writes one item per line, each ending in a comma, then
            # a lone "]"; strings are written without literal newlines.
            while end < len(lines) and lines[end].endswith(",") and _scalar(lines[end]):
                items.append(lines[end].strip()[:-1])
                end += 1
            closing = lines[end].strip() if end < len(lines) else ""
            folded = f"{line[:-1]}[{', '.join(items)}]"
            if items and closing == "]" and len(folded) <= MAX_LINE:
                out.append(folded)
                i = end + 1
                continue
        out.append(line)
        i += 1
    return out


def _scalar(line: str) -> bool:
    item = line.strip()
    return not item.startswith(("[", "{"))
