"""The one uniform writer every program of the lab writes through.

Strict by name: a uniform the program's source does not declare is a
`KeyError` (a typo, or a renamed uniform, fails at once instead of drawing
with a stale value). A uniform the source declares but the compiler dropped
(unused in this variant, or under an `#if` that is off) is skipped: that is
the GLSL compiler's business, not a mistake. The assembler leaves inactive
`#if` branches out of the source, so a variant without a feature does not
declare its uniforms at all: a caller that draws one set of values through
programs that legitimately declare different parts of it (the term views,
the benchmark's yardsticks) says so with `write_declared`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

import moderngl
import numpy as np

_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.DOTALL)
# `uniform [precision] type name[, name...];` (arrays as name[N]).
_UNIFORM = re.compile(r"\buniform\s+(?:(?:lowp|mediump|highp)\s+)?\w+\s+([^;{]+);")
_NAME = re.compile(r"^\s*(\w+)\s*(?:\[[^\]]*\])?\s*$")


def declared_uniforms(sources: Iterable[str]) -> frozenset[str]:
    """The uniform names the GLSL texts declare (an assembled text has no
    inactive `#if` branch left; a raw file's are counted too)."""
    names: set[str] = set()
    for text in sources:
        for match in _UNIFORM.finditer(_COMMENT.sub("", text)):
            for part in match.group(1).split(","):
                name = _NAME.match(part)
                if name is None:
                    raise ValueError(f"cannot read the uniform declaration {match.group(0)!r}")
                names.add(name.group(1))
    return frozenset(names)


class UniformWriter:
    def __init__(self, program: moderngl.Program, sources: Iterable[str]) -> None:
        self.program = program
        self.declared = declared_uniforms(sources)

    def _active(self, name: str) -> moderngl.Uniform | None:
        if name not in self.declared:
            raise KeyError(f"uniform {name!r} is not declared by the program's source")
        uniform = self.program.get(name, None)
        return uniform if isinstance(uniform, moderngl.Uniform) else None

    def write(self, name: str, value: object) -> None:
        """Floats, vectors, matrices (already in GL's column order) and arrays
        of them; an array shorter than the uniform's slots is zero-filled (the
        baseline's arrays have MAX_LIGHTS slots, the shader reads no further
        than the light count)."""
        uniform = self._active(name)
        if uniform is None:
            return
        data = np.ascontiguousarray(value, dtype="f4").tobytes()
        if uniform.array_length > 1:
            size = uniform.array_length * uniform.dimension * 4
            data = data[:size].ljust(size, b"\0")
        uniform.write(data)

    def write_int(self, name: str, value: int) -> None:
        """An int, bool or sampler unit."""
        uniform = self._active(name)
        if uniform is not None:
            uniform.value = int(value)

    def write_declared(self, values: Mapping[str, object]) -> None:
        """The deliberate "if present": write each of `values` that this
        program's source declares (ints through `write_int`), for a set of
        values that programs legitimately declare in part (which of the term
        views' uniforms exist depends on the frequency and the view; the
        yardsticks' floor declares none of the lighting's)."""
        for name, value in values.items():
            if name not in self.declared:
                continue
            if isinstance(value, int):
                self.write_int(name, value)
            else:
                self.write(name, value)

    def write_matrix(self, name: str, m: np.ndarray) -> None:
        # numpy stores rows together, GL columns: the transpose has GL's layout.
        self.write(name, np.asarray(m).T)
