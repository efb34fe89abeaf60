"""The lab's TOML as a person reads it: tomli_w's text with each array of
plain values on one line.

tomli_w writes every array one item per line, so a colour or a position takes
five lines (`show`, a saved preset, a lecture). The values themselves come from
tomli_w (its quoting and number formatting are the format's), only the line
breaks of an array of scalars are folded; an array of tables or of arrays is
left as tomli_w wrote it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import tomli_w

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
