"""What a student's file may contain: the exercise's function definitions, nothing else.

A submission is untrusted text that goes into the lab's shader assembly, so
before anything compiles it is read with a small tokenizer (comments
stripped, strings of the C family have no place in GLSL) and every top-level
declaration is checked: each must be the definition of one of the
exercise's functions, with the exercise's return type and parameter types.
Uniforms, inputs and outputs, global variables, structs, a `main`, other
functions and any preprocessor line (#include, #extension, #define, ...) are
refused with the reason, naming the line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

MAX_SUBMISSION_BYTES = 64 << 10

_TOKEN = re.compile(r"\s*(?:([A-Za-z_]\w*)|(\d[\w.]*|\.\d[\w.]*)|(\S))")
_STORAGE = {"uniform", "in", "out", "inout", "attribute", "varying", "buffer", "shared",
            "layout", "const", "struct", "precision", "flat", "smooth", "noperspective",
            "invariant", "centroid", "sample", "patch", "subroutine"}
_RESERVED_NAMES = {"main"}
_SAME_TYPE = {"in", "const", "highp", "mediump", "lowp", "precise"}
# After normalise(): only tab and newline of the C0 controls are text.
_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f]")
# Line breaks that Python's splitlines() (and so the assembly) breaks at, but a
# `//` comment does not end at: each would let what follows a comment escape it.
_OTHER_BREAKS = {"\x0b": "a vertical tab", "\x0c": "a form feed", "\x1c": "a file separator",
                 "\x1d": "a group separator", "\x1e": "a record separator",
                 "\x85": "a next-line character (U+0085)", "\u2028": "a line separator (U+2028)",
                 "\u2029": "a paragraph separator (U+2029)"}


class SubmissionError(ValueError):
    """Why a submission is refused, in one line: 'file:line: reason'."""


@dataclass(frozen=True)
class Definition:
    name: str
    signature: tuple[str, ...]  # return type, then each parameter's qualifiers and type
    line: int


def normalise(text: str, file: str) -> str:
    """The one reading of a submission that the checker, the parser and the
    shader assembly all use: a byte-order mark dropped, Windows and old Mac line
    ends made `\n`; any other line break, and any control character but tab,
    refused with its line and column. What comes back splits into lines the
    same way for every reader."""
    text = text.removeprefix("\ufeff").replace("\r\n", "\n").replace("\r", "\n")
    for i, c in enumerate(text):
        if c in _OTHER_BREAKS:
            why = f"{_OTHER_BREAKS[c]} is not a GLSL line end (a newline alone ends a line)"
        elif _CONTROL.match(c):
            why = f"a control character (\\x{ord(c):02x}) is not GLSL text"
        else:
            continue
        line = text.count("\n", 0, i) + 1
        column = i - (text.rfind("\n", 0, i) + 1) + 1
        raise SubmissionError(f"{file}:{line}:{column}: {why}")
    return text


def strip_comments(text: str) -> str:
    """Comments blanked out, newlines kept, so line numbers stay true."""

    def blank(m: re.Match[str]) -> str:
        return re.sub(r"[^\n]", " ", m.group(0))

    return re.sub(r"/\*.*?(\*/|\Z)|//[^\n]*", blank, text, flags=re.DOTALL)


def signature_of(text: str) -> tuple[str, ...]:
    """'float diffuse(vec3 N, vec3 L)' -> ('float', 'vec3', 'vec3'): the types
    that must match; parameter names are the student's own."""
    head, _, params = text.partition("(")
    out = [head.split()[0]]
    for param in params.rsplit(")", 1)[0].split(","):
        # `in` is GLSL's default and `const` or a precision changes no type:
        # `const in vec3 N` is `vec3 N`; `out` and `inout` stay.
        words = [w for w in param.split() if w not in _SAME_TYPE]
        if words and words != ["void"]:
            out.append(" ".join(words[:-1]) if len(words) > 1 else words[0])
    return tuple(out)


def check(text: str, file: str, expected: dict[str, str]) -> list[Definition]:
    """The definitions in `text`, or SubmissionError naming the first thing
    that is not allowed. `expected`: function name -> the exercise's signature."""
    if len(text.encode("utf-8")) > MAX_SUBMISSION_BYTES:
        raise SubmissionError(f"{file}: larger than {MAX_SUBMISSION_BYTES // 1024} KiB")
    # A NUL would end the driver's C string early; other breaks would end a
    # comment for the assembly but not for this checker: one reading for all.
    text = normalise(text, file)
    code = strip_comments(text)
    for number, text_line in enumerate(code.split("\n"), start=1):
        stripped = text_line.strip()
        if stripped.startswith("#"):
            word = re.match(r"#\s*(\w*)", stripped)
            what = f"#{word.group(1)}" if word and word.group(1) else "#"
            raise SubmissionError(f"{file}:{number}: {what} is not allowed: a submission holds "
                                  "only the exercise's functions (the lab adds the rest)")
    tokens = _tokens(code)
    found: list[Definition] = []
    i = 0
    while i < len(tokens):
        line, tok = tokens[i]
        if tok in _STORAGE:
            raise SubmissionError(f"{file}:{line}: '{tok}' declarations are not allowed: a "
                                  "submission may only define the exercise's functions")
        if tok == ";":
            i += 1
            continue
        # A definition: TYPE NAME ( ... ) { ... }
        if i + 2 >= len(tokens) or tokens[i + 2][1] != "(" or not _is_word(tokens[i + 1][1]):
            raise SubmissionError(f"{file}:{line}: only function definitions are allowed "
                                  f"here, found {tok!r}")
        name = tokens[i + 1][1]
        if name in _RESERVED_NAMES:
            raise SubmissionError(f"{file}:{line}: a main() is not allowed: the lab's shader "
                                  "has its own")
        if name not in expected:
            raise SubmissionError(f"{file}:{line}: function {name}() is not part of this "
                                  f"exercise (it asks for {', '.join(sorted(expected))})")
        close = _matching(tokens, i + 2, "(", ")", file)
        if close + 1 >= len(tokens) or tokens[close + 1][1] != "{":
            raise SubmissionError(f"{file}:{line}: {name}() needs a body {{ ... }}")
        end = _matching(tokens, close + 1, "{", "}", file)
        header = " ".join(t for _, t in tokens[i:close + 1])
        got = signature_of(header)
        want = signature_of(expected[name])
        if got != want:
            raise SubmissionError(f"{file}:{line}: {name}() must be {expected[name]}")
        if any(d.name == name for d in found):
            raise SubmissionError(f"{file}:{line}: {name}() is defined twice")
        found.append(Definition(name, got, line))
        i = end + 1
    missing = sorted(set(expected) - {d.name for d in found})
    if missing:
        raise SubmissionError(f"{file}: does not define {', '.join(m + '()' for m in missing)}")
    return found


def _tokens(code: str) -> list[tuple[int, str]]:
    out: list[tuple[int, str]] = []
    for number, line in enumerate(code.split("\n"), start=1):
        pos = 0
        while pos < len(line):
            m = _TOKEN.match(line, pos)
            if m is None:  # only trailing blanks are left
                break
            out.append((number, m.group(m.lastindex or 0)))
            pos = m.end()
    return out


def _is_word(tok: str) -> bool:
    return bool(re.fullmatch(r"[A-Za-z_]\w*", tok))


def _matching(tokens: list[tuple[int, str]], start: int, opening: str, closing: str,
              file: str) -> int:
    depth = 0
    for j in range(start, len(tokens)):
        if tokens[j][1] == opening:
            depth += 1
        elif tokens[j][1] == closing:
            depth -= 1
            if depth == 0:
                return j
    raise SubmissionError(f"{file}:{tokens[start][0]}: '{opening}' is never closed")
