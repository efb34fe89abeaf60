"""The student's functions as Khronos' reference GLSL front end reads them.

glslangValidator (Debian's glslang-tools) parses the very fragment shader the
grader compiles, with the student's text in place of the lab's functions, and
prints its tree (`-i`). From that tree, not from patterns over the text:

- each function the student defines has the lab's signature: the same mangled
  name (the parameter types), the same return type, and each parameter the
  same direction (`in` and `const in` are the default `in`; `out` and `inout`
  must be as the lab's);
- each call in the student's functions is to one of the exercise's own
  functions or to a lab function the exercise allows (`may_call`): the lab's
  answer (its `light_terms`, its `specular_blinn`) cannot be called;
- no student function calls itself, directly or through another (GLSL has no
  recursion; the compiler would say so only at link time, far from the line).

Every problem is one line located at the student's file and line.
"""

from __future__ import annotations

import functools
import re
import shutil
import subprocess
from collections.abc import Iterable
from dataclasses import dataclass, field

TOOL = "glslangValidator"
INSTALL = "apt-get install glslang-tools"
TIMEOUT_S = 30.0

_LOCATION = re.compile(r"^(\d+|\?):(\d+|\?)( +)(.*)$")
_DEFINITION = re.compile(r"^Function Definition: ([A-Za-z_]\w*)\(([^(]*)\( (.*)\)$")
_CALL = re.compile(r"^Function Call: ([A-Za-z_]\w*)\(")
_PARAMETER = re.compile(r"^'(\w+)' \( (.*)\)$")
_ERROR = re.compile(r"^ERROR: (\d+):(\d+): (.*)$")


class GlslToolMissingError(RuntimeError):
    """glslangValidator is not installed: the lab's environment, not the student."""


@dataclass
class Function:
    name: str
    mangled: str  # "vf3;vf3;f1;": the parameter types
    returns: str  # "global 3-component vector of float"
    string: int  # the source string it is in (the student's, or one of the lab's files)
    line: int
    directions: list[str] = field(default_factory=list)  # "in", "out", "inout" per parameter
    calls: list[tuple[str, int]] = field(default_factory=list)  # (name, line)


@dataclass
class Tree:
    functions: dict[str, Function]
    errors: list[tuple[int, int, str]]  # (string, line, message)


def available() -> bool:
    return shutil.which(TOOL) is not None


def parse(source: str) -> Tree:
    """The tree of one fragment shader's source (with `#line` strings)."""
    return _parse_cached(source)


@functools.lru_cache(maxsize=8)
def _parse_cached(source: str) -> Tree:
    tool = shutil.which(TOOL)
    if tool is None:
        raise GlslToolMissingError(f"grading needs {TOOL}, Khronos' GLSL front end ({INSTALL})")
    run = subprocess.run([tool, "-i", "--stdin", "-S", "frag"], input=source,
                         capture_output=True, text=True, timeout=TIMEOUT_S, check=False)
    return read_tree(run.stdout.splitlines())


def read_tree(lines: Iterable[str]) -> Tree:
    """glslangValidator -i's output: its errors, and each function definition
    with its parameters' directions and the calls in its body."""
    functions: dict[str, Function] = {}
    errors: list[tuple[int, int, str]] = []
    current: Function | None = None
    in_parameters = False
    for raw in lines:
        error = _ERROR.match(raw)
        if error is not None:
            message = _message(error.group(3))
            if message is not None:
                errors.append((int(error.group(1)), int(error.group(2)), message))
            continue
        m = _LOCATION.match(raw)
        if m is None:
            continue
        depth, text = len(m.group(3)), m.group(4).strip()
        line = int(m.group(2)) if m.group(2).isdigit() else 0
        if depth == 2:  # a top-level node of the tree's sequence
            d = _DEFINITION.match(text)
            current = None
            in_parameters = False
            if d is not None:
                current = Function(d.group(1), d.group(2), d.group(3).strip(),
                                   int(m.group(1)) if m.group(1).isdigit() else -1, line)
                functions[current.name] = current
            continue
        if current is None:
            continue
        if depth == 4:
            in_parameters = text.startswith("Function Parameters")
            continue
        if in_parameters and depth == 6:
            p = _PARAMETER.match(text)
            if p is not None:
                current.directions.append(_direction(p.group(2)))
            continue
        call = _CALL.match(text)
        if call is not None:
            current.calls.append((call.group(1), line))
    return Tree(functions, errors)


def _message(text: str) -> str | None:
    """glslang's "'TOKEN' : what" as "error: 'TOKEN': what", as a compiler says it;
    None for its closing "compilation terminated"."""
    token, _, what = text.partition(" : ")
    what = " ".join(what.split())
    if not what or what == "compilation terminated":
        return None
    token = token.strip()
    return f"error: {token}: {what}" if token not in ("", "''") else f"error: {what}"


def _direction(qualifiers: str) -> str:
    """'in 3-component vector', 'const (read only) float', 'out float' -> in/out/inout."""
    word = qualifiers.split()[0] if qualifiers.split() else "in"
    return word if word in ("out", "inout") else "in"


def problems(lab: Tree, student: Tree, student_string: int, names: frozenset[str],
             may_call: frozenset[str], file: str) -> list[str]:
    """Each way the student's functions break the rules, 'file:line: what', in
    the order of the file. `lab`: the tree of the lab's own shader."""
    out: list[str] = []
    mine = {n: f for n, f in student.functions.items() if f.string == student_string}
    for string, line, message in student.errors:
        if string == student_string:
            out.append(f"{file}:{line}: {message}")
    for name in sorted(mine, key=lambda n: mine[n].line):
        f = mine[name]
        want = lab.functions.get(name)
        if want is not None and (f.mangled, f.returns) != (want.mangled, want.returns):
            out.append(f"{file}:{f.line}: {name}() has other types than the exercise's "
                       "(see its signature in the template)")
        elif want is not None and f.directions != want.directions:
            out.append(f"{file}:{f.line}: {name}()'s parameters must be "
                       f"{', '.join(want.directions)} (an `out` is written, an `in` only read)")
        for called, line in f.calls:
            if called in names:
                continue
            if called not in may_call:
                allowed = ", ".join(sorted(may_call)) or "none of the lab's functions"
                out.append(f"{file}:{line}: {called}() is the lab's, and this exercise does not "
                           f"let you call it (you may call: {allowed})")
    cycle = _recursion(mine, names)
    if cycle is not None:
        name, line = cycle
        out.append(f"{file}:{line}: {name}() calls itself (through the exercise's functions); "
                   "GLSL has no recursion")
    return out


def _recursion(mine: dict[str, Function], names: frozenset[str]) -> tuple[str, int] | None:
    """A student function that reaches itself through calls among theirs."""
    graph = {n: [(c, line) for c, line in f.calls if c in names and c in mine]
             for n, f in mine.items()}
    for start in graph:
        seen: set[str] = set()
        todo = [c for c, _ in graph[start]]
        while todo:
            n = todo.pop()
            if n == start:
                return start, mine[start].line
            if n not in seen:
                seen.add(n)
                todo.extend(c for c, _ in graph.get(n, []))
    return None
