"""Compiled shader programs, one per Variant, built once and reused.

The cache is bounded (least recently used out): the variant space runs into
thousands of combinations (light counts by type, frequency, sides, terms...),
and a long session that wandered through many of them must not keep every
program (and its llvmpipe JIT code) for ever. A program evicted is simply
compiled again the next time it is needed.

`reload()` re-reads the shader files for live editing (the GUI's F5): every
cached variant is compiled from the fresh source, and the new programs are
swapped in only when all of them compiled, so a typo keeps the last good
programs drawing and returns the compiler's log, located by file and line.
"""

from __future__ import annotations

import re
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import moderngl

from app.model.scene import Frequency
from app.model.variants import Variant
from app.render.source import ShaderSource, ShaderSourceError, Substitution, assemble
from app.render.uniforms import UniformWriter

# Enough for the variants a classroom session moves between (the GUI's
# warm-up alone compiles about 15 neighbours of the current scene). Each one
# holds about 1.8 MB of driver memory on llvmpipe (measured: 18 programs,
# +32 MB resident), so the bound matters; an evicted variant costs one more
# compile (about 60 ms) if it comes back.
MAX_PROGRAMS = 32


FILE_STRIDE = 100_000  # line numbers per file in the locating compile (see _locate)
_LOG_LOCATION = re.compile(r"\b(\d+):(\d+)\((\d+)\)")
_LINE_DIRECTIVE = re.compile(r"^#line (\d+) (\d+)$", re.MULTILINE)


class ShaderCompileError(RuntimeError):
    """The GLSL compiler's log, with locations named by file and line."""


@dataclass
class CompiledProgram:
    program: moderngl.Program
    vertex: ShaderSource
    fragment: ShaderSource
    compile_seconds: float
    # Strict by name: the uniforms the assembled source declares.
    uniforms: UniformWriter = field(init=False)

    def __post_init__(self) -> None:
        self.uniforms = UniformWriter(self.program, (self.vertex.text, self.fragment.text))


class ProgramCache:
    def __init__(self, ctx: moderngl.Context, vertex: str = "mesh.vert",
                 fragment: str = "mesh.frag", *, root: Path | None = None,
                 max_programs: int = MAX_PROGRAMS,
                 on_release: Callable[[CompiledProgram], None] | None = None) -> None:
        self.ctx = ctx
        self.stages = (vertex, fragment)
        self.root = root  # the shaders folder; None: the lab's own
        # Functions of the library replaced by another file's (app/grading:
        # a student's); set before the first draw, or release() after changing it.
        self.substitute: Substitution | None = None
        self.max_programs = max_programs
        self._programs: OrderedDict[Variant, CompiledProgram] = OrderedDict()
        # Told before a program is released, while its GL name still means
        # it: whoever keyed vertex arrays by that name drops them (the name is
        # reused by the next program compiled, with other attribute locations).
        self.on_release = on_release

    def __len__(self) -> int:
        return len(self._programs)

    def __contains__(self, variant: object) -> bool:
        """Compiled and still cached (the GUI's warm-up asks, app.state.warmup)."""
        return variant in self._programs

    def programs(self) -> list[CompiledProgram]:
        return list(self._programs.values())

    def get(self, variant: Variant) -> CompiledProgram:
        compiled = self._programs.get(variant)
        if compiled is None:
            compiled = self._programs[variant] = self._compile(variant)
            while len(self._programs) > self.max_programs:
                _, oldest = self._programs.popitem(last=False)
                self._release(oldest)
        else:
            self._programs.move_to_end(variant)
        return compiled

    def reload(self) -> str | None:
        """Compile every cached variant from the shader files as they are now.

        All compiled: the new programs replace the old ones (and their vertex
        arrays), None is returned. One failed: nothing changes, the log is
        returned ("mesh.frag:12:3: error: ..."), the old programs keep drawing.
        With nothing cached yet, the baseline is compiled as a check, so a
        broken file is reported at once rather than at the next draw.
        """
        variants = list(self._programs) or [Variant.baseline(Frequency.PHONG)]
        fresh: dict[Variant, CompiledProgram] = {}
        try:
            for variant in variants:
                fresh[variant] = self._compile(variant)
        except ShaderCompileError as e:
            for compiled in fresh.values():
                compiled.program.release()  # never handed out: nobody keyed anything by it
            return str(e)
        if not self._programs:  # only a check: keep nothing that was not asked for
            for compiled in fresh.values():
                compiled.program.release()
            return None
        for compiled in self._programs.values():
            self._release(compiled)
        self._programs = OrderedDict(fresh)
        return None

    def _compile(self, variant: Variant) -> CompiledProgram:
        defines = variant.defines()
        try:
            vs = assemble(self.stages[0], defines, self.root, self.substitute)
            fs = assemble(self.stages[1], defines, self.root, self.substitute)
        except ShaderSourceError as e:
            # A file mid-edit (a lost #version, an #include cycle) is the
            # same kind of failure as a compile error, to the CLI and the GUI.
            raise ShaderCompileError(str(e)) from None
        start = time.perf_counter()
        try:
            program = self.ctx.program(vertex_shader=vs.text, fragment_shader=fs.text)
        except moderngl.Error as e:
            raise ShaderCompileError(self._locate(vs, fs, str(e))) from None
        return CompiledProgram(program, vs, fs, time.perf_counter() - start)

    def _locate(self, vs: ShaderSource, fs: ShaderSource, log: str) -> str:
        """The log with "file:LINE:COL" locations.

        Mesa (22.x, llvmpipe) honours `#line LINE` but reports every error in
        source string 0, whatever `#line LINE SOURCE` said, so "0:216(2)" may
        be mesh.vert's line 216 or lighting.glsl's. Only on failure, the same
        text is compiled once more with each file's lines numbered from
        FILE_STRIDE * its index, so the line number alone says the file."""
        try:
            self.ctx.program(vertex_shader=_strided(vs.text), fragment_shader=_strided(fs.text))
        except moderngl.Error as e:
            strided = str(e)
        else:  # compiles now? Then the numbering is not what broke: say what we know
            where = fs if "fragment_shader" in log else vs
            return where.explain(log)
        where = fs if "fragment_shader" in strided else vs

        def name(m: re.Match[str]) -> str:
            source, line = int(m.group(1)), int(m.group(2))
            index = source or line // FILE_STRIDE
            file = where.files[index] if index < len(where.files) else f"<{index}>"
            return f"{file}:{line % FILE_STRIDE}:{m.group(3)}"

        return _LOG_LOCATION.sub(name, strided)

    def release(self) -> None:
        for compiled in self._programs.values():
            self._release(compiled)
        self._programs.clear()

    def _release(self, compiled: CompiledProgram) -> None:
        if self.on_release is not None:
            self.on_release(compiled)
        compiled.program.release()


def _strided(text: str) -> str:
    """`#line L S` (the assembler's form) as `#line S*FILE_STRIDE+L`."""
    return _LINE_DIRECTIVE.sub(
        lambda m: f"#line {int(m.group(2)) * FILE_STRIDE + int(m.group(1))}", text)
