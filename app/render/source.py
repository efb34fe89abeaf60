"""GLSL source assembly: #include, #define options, #if evaluation and #line bookkeeping.

A stage file must start with `#version`. `#include "file"` pastes a file from
the shaders folder, or a header generated from Python (app.render.features:
"generated/options.glsl", the Variant's options); each file once; an include
cycle or nesting deeper than MAX_INCLUDE_DEPTH is an error. And
`#line` directives keep the compiler's line numbers true to each file, so an
error can be mapped back to "lighting.glsl:42". Python may only set an option
the source declares with a default (`#define NAME value`); setting one that is
not declared is an error, so a misspelt option fails loudly instead of being
silently ignored.

The assembler also evaluates the preprocessor conditionals (`#if`, `#ifdef`,
`#elif`, `#else`, `#endif`) itself and leaves out the inactive branches, so
the text handed to the compiler holds only the code the variant uses: a test
can read the source and see that a scene without spot lights has no spot
code, and a compile log never points into a branch that is not compiled. The
`#define` lines stay in the text: the GLSL preprocessor still expands them in
the code. A condition must be a constant integer expression over macros the
source has defined; a name it has not defined is an error (a uniform in an
`#if` is a mistake, not a zero).

A `Substitution` (the exercises' seam, app/grading) replaces named functions
of the library by another file's: each named definition the assembly meets is
left out, and the other file's text goes in where the first of them stood,
under its own `#line` numbering, so a compile error names that file's lines.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from app.render.features import PLACEHOLDER, constants, generated, glsl_literal
from app.resources import shaders_path

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$')
_DEFINE = re.compile(r"^(\s*#define\s+)([A-Za-z_]\w*)(\s+.*)?$")
_DIRECTIVE = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif|else|endif|define|undef)\b(.*)$")
_LOG_LOCATION = re.compile(r"\b(\d+):(\d+)\((\d+)\)")
_TOKEN = re.compile(r"\s*(?:(\d+)[uU]?|([A-Za-z_]\w*)|(\|\||&&|==|!=|<=|>=|<<|>>|[-+*/%<>!~()]))")
MAX_INCLUDE_DEPTH = 8
_MAX_EXPANSION = 32


class ShaderSourceError(RuntimeError):
    pass


@dataclass(frozen=True)
class Substitution:
    """Function definitions that stand in for the library's own of the same names."""

    names: frozenset[str]
    text: str  # the replacing file: only the definitions of `names`
    file: str  # its name, for the compile log


_FUNCTION_START = re.compile(r"^[A-Za-z_]\w*\s+([A-Za-z_]\w*)\s*\(")


@dataclass
class ShaderSource:
    text: str
    files: list[str] = field(default_factory=list)  # source-string number -> file name

    def explain(self, log: str) -> str:
        """Rewrite the compiler's "N:LINE(COL)" locations as "file:LINE:COL"."""

        def name(m: re.Match[str]) -> str:
            index = int(m.group(1))
            file = self.files[index] if index < len(self.files) else f"<{index}>"
            return f"{file}:{m.group(2)}:{m.group(3)}"

        return _LOG_LOCATION.sub(name, log)


def assemble(stage: str, defines: Mapping[str, int | float], root: Path | None = None,
             substitute: Substitution | None = None) -> ShaderSource:
    """`defines`: the variant's options, each overriding the source's own
    `#define`; ints, or floats (written as GLSL float literals). Python's
    constants (app.render.features) fill in every `#define X FROM_PYTHON`."""
    root = root or shaders_path()
    files: list[str] = []
    unused = set(defines)
    defines = {**constants(), **defines}
    pre = _Preprocessor()
    pre.substitute = substitute
    lines = _expand(root, stage, files, defines, unused, pre, stack=())
    if pre.stack:
        raise ShaderSourceError(f"{stage}: {len(pre.stack)} #if without #endif")
    if not lines or not lines[0].startswith("#version"):
        raise ShaderSourceError(f"{stage}: the first line must be #version")
    if unused:
        raise ShaderSourceError(
            f"{stage}: options set but not declared by the source: {', '.join(sorted(unused))}"
        )
    return ShaderSource("\n".join(lines) + "\n", files)


def read_source(name: str, root: Path | None = None) -> str:
    """One file an assembly may name: a generated header (app.render.features)
    or a file of the shaders folder (`root`)."""
    text = generated(name)
    if text is not None:
        return text
    try:
        return ((root or shaders_path()) / name).read_text(encoding="utf-8")
    except OSError as e:
        raise ShaderSourceError(f"{name}: cannot read the shader file ({e.strerror})") from None


def _expand(
    root: Path,
    name: str,
    files: list[str],
    defines: Mapping[str, int | float],
    unused: set[str],
    pre: _Preprocessor,
    stack: tuple[str, ...],
) -> list[str]:
    if name in stack:
        raise ShaderSourceError(f"include cycle: {' -> '.join((*stack, name))}")
    if len(stack) > MAX_INCLUDE_DEPTH:
        raise ShaderSourceError(f"{name}: includes nested deeper than {MAX_INCLUDE_DEPTH}")
    if name in files:
        return []  # each file once: the library has no include guards to forget
    text = read_source(name, root)
    index = len(files)
    files.append(name)
    out: list[str] = []
    skipped = False  # lines were left out since the last line written: resync #line
    replacing, opened, depth = False, False, 0  # inside a substituted definition
    for number, line in enumerate(text.splitlines(), start=1):
        where = f"{name}:{number}"
        if replacing or pre.replaces(line):
            if not replacing and not pre.substituted:  # the first one: the new text goes here
                out.extend(pre.insert(files))
            code = _strip_comment(line)
            depth += code.count("{") - code.count("}")
            opened = opened or "{" in code
            replacing = not (opened and depth <= 0)
            if not replacing:
                opened, depth = False, 0
            skipped = True
            continue
        directive = _DIRECTIVE.match(line)
        if directive and directive.group(1) not in ("define", "undef"):
            pre.conditional(directive.group(1), directive.group(2), where)
            skipped = True
            continue
        if not pre.active:
            skipped = True
            continue
        if skipped and out:
            out.append(f"#line {number} {index}")
        skipped = False
        include = _INCLUDE.match(line)
        if include:
            out.extend(_expand(root, include.group(1), files, defines, unused, pre,
                               (*stack, name)))
            out.append(f"#line {number + 1} {index}")
            continue
        define = _DEFINE.match(line)
        if define and define.group(2) in defines:
            key = define.group(2)
            unused.discard(key)
            line = f"{define.group(1)}{key} {glsl_literal(defines[key])}"
        elif define and _strip_comment(define.group(3) or "").strip() == PLACEHOLDER:
            raise ShaderSourceError(
                f"{where}: {define.group(2)} is set from Python (app/render/features.py), "
                "which has no value for it")
        if directive:  # after the override: #if sees the variant's value
            redone = _DIRECTIVE.match(line)
            assert redone is not None
            pre.define(redone.group(1), redone.group(2))
        out.append(line)
        if number == 1 and line.startswith("#version"):
            out.append(f"#line 2 {index}")
    if index and out:
        out.insert(0, f"#line 1 {index}")
    return out


class _Preprocessor:
    """Object-like macros and the #if stack: just enough of the C preprocessor
    to decide which lines the compiler gets."""

    def __init__(self) -> None:
        self.macros: dict[str, str | None] = {}  # None: a function-like macro
        # One entry per open #if: (this branch is taken, some branch was taken,
        # the enclosing lines are active).
        self.stack: list[tuple[bool, bool, bool]] = []
        self.substitute: Substitution | None = None
        self.substituted = False

    def replaces(self, line: str) -> bool:
        """`line` starts an active definition of a function being substituted."""
        if self.substitute is None or not self.active:
            return False
        m = _FUNCTION_START.match(line)
        return m is not None and m.group(1) in self.substitute.names

    def insert(self, files: list[str]) -> list[str]:
        """The substituting file's lines, numbered as its own."""
        assert self.substitute is not None
        self.substituted = True
        files.append(self.substitute.file)
        # Split at "\n" alone: the text was read as the grader read it
        # (app.grading.submission.normalise), where nothing else ends a line.
        return [f"#line 1 {len(files) - 1}", *self.substitute.text.split("\n")]

    @property
    def active(self) -> bool:
        return not self.stack or (self.stack[-1][0] and self.stack[-1][2])

    def define(self, kind: str, rest: str) -> None:
        rest = _strip_comment(rest)
        if kind == "undef":
            self.macros.pop(rest.strip(), None)
            return
        m = re.match(r"\s*([A-Za-z_]\w*)(\()?(.*)$", rest)
        if m:
            self.macros[m.group(1)] = None if m.group(2) else m.group(3).strip()

    def conditional(self, kind: str, rest: str, where: str) -> None:
        rest = _strip_comment(rest).strip()
        if kind in ("if", "ifdef", "ifndef"):
            outer = self.active
            taken = outer and self._test(kind, rest, where)
            self.stack.append((taken, taken, outer))
            return
        if not self.stack:
            raise ShaderSourceError(f"{where}: #{kind} without #if")
        _, done, outer = self.stack[-1]
        if kind == "endif":
            self.stack.pop()
        elif kind == "else":
            self.stack[-1] = (not done, True, outer)
        else:  # elif: evaluated only when no earlier branch was taken
            taken = not done and outer and self._test("if", rest, where)
            self.stack[-1] = (taken, done or taken, outer)

    def _test(self, kind: str, rest: str, where: str) -> bool:
        if kind != "if":
            return (rest in self.macros) == (kind == "ifdef")
        try:
            return _Expression(self._tokens(rest, where), where).value() != 0
        except IndexError:
            raise ShaderSourceError(f"{where}: incomplete #if expression {rest!r}") from None

    def _tokens(self, text: str, where: str, depth: int = 0) -> list[str]:
        """The expression's tokens with every macro expanded and defined() resolved."""
        if depth > _MAX_EXPANSION:
            raise ShaderSourceError(f"{where}: macros expand too deeply in {text!r}")
        raw = _tokenize(text, where)
        out: list[str] = []
        i = 0
        while i < len(raw):
            tok = raw[i]
            if tok == "defined":
                paren = i + 1 < len(raw) and raw[i + 1] == "("
                name = raw[i + 2] if paren else raw[i + 1]
                out.append("1" if name in self.macros else "0")
                i += 4 if paren else 2
                continue
            if tok[0].isalpha() or tok[0] == "_":
                if tok not in self.macros:
                    raise ShaderSourceError(f"{where}: #if uses {tok!r}, which is not a macro")
                body = self.macros[tok]
                if body is None:
                    raise ShaderSourceError(f"{where}: #if cannot use the function-like {tok!r}")
                out.extend(self._tokens(body or "0", where, depth + 1))
            else:
                out.append(tok)
            i += 1
        return out


def _strip_comment(text: str) -> str:
    return re.sub(r"/\*.*?\*/", " ", text.split("//", 1)[0])


def _tokenize(text: str, where: str) -> list[str]:
    tokens: list[str] = []
    pos = 0
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise ShaderSourceError(f"{where}: cannot read #if expression at {text[pos:]!r}")
        tokens.append(next(g for g in m.groups() if g is not None))
        pos = m.end()
    return tokens


# Binary operators by C precedence, loosest first.
_BINARY: list[dict[str, Callable[[int, int], int]]] = [
    {"||": lambda a, b: int(bool(a) or bool(b))},
    {"&&": lambda a, b: int(bool(a) and bool(b))},
    {"==": lambda a, b: int(a == b), "!=": lambda a, b: int(a != b)},
    {"<": lambda a, b: int(a < b), ">": lambda a, b: int(a > b),
     "<=": lambda a, b: int(a <= b), ">=": lambda a, b: int(a >= b)},
    {"<<": lambda a, b: a << b, ">>": lambda a, b: a >> b},
    {"+": lambda a, b: a + b, "-": lambda a, b: a - b},
    {"*": lambda a, b: a * b, "/": lambda a, b: int(a / b), "%": lambda a, b: a % b},
]


class _Expression:
    """A recursive-descent evaluator of the integer expressions #if allows."""

    def __init__(self, tokens: list[str], where: str) -> None:
        self.tokens = tokens
        self.pos = 0
        self.where = where

    def value(self) -> int:
        v = self._binary(0)
        if self.pos != len(self.tokens):
            raise ShaderSourceError(f"{self.where}: unexpected {self.tokens[self.pos]!r} in #if")
        return v

    def _binary(self, level: int) -> int:
        if level == len(_BINARY):
            return self._unary()
        ops = _BINARY[level]
        left = self._binary(level + 1)
        while self.pos < len(self.tokens) and self.tokens[self.pos] in ops:
            op = ops[self.tokens[self.pos]]
            self.pos += 1
            right = self._binary(level + 1)
            try:
                left = op(left, right)
            except ZeroDivisionError:
                raise ShaderSourceError(f"{self.where}: division by zero in #if") from None
        return left

    def _unary(self) -> int:
        tok = self.tokens[self.pos]
        self.pos += 1
        if tok == "!":
            return int(not self._unary())
        if tok == "-":
            return -self._unary()
        if tok == "+":
            return self._unary()
        if tok == "~":
            return ~self._unary()
        if tok == "(":
            v = self._binary(0)
            if self.tokens[self.pos] != ")":
                raise ShaderSourceError(f"{self.where}: missing ')' in #if")
            self.pos += 1
            return v
        if tok.isdigit():
            return int(tok)
        raise ShaderSourceError(f"{self.where}: unexpected {tok!r} in #if")
