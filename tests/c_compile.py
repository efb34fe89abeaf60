"""Compiling C for the tests: the code view's C (tests/test_codegen.py,
tests/test_mesh_files.py) and the course's light.c (tests/test_fixed_function_random.py),
strict C99 with every warning an error, linked against Mesa's GL where it is drawn."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from tests.conftest import ROOT

CC = shutil.which("cc") or shutil.which("gcc")
NO_CC = "no C compiler (apt-get install gcc)"
needs_cc = pytest.mark.skipif(CC is None, reason=NO_CC)
# The original GLUT's glutSolidSphere (gluSphere): freeglut's draws another mesh.
GLUT_SPHERE = ROOT / "tests" / "glut_sphere.c"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror"]


def compile_library(sources: list[Path], library: Path) -> Path:
    """`sources` and GLUT's sphere as one shared library drawing through libGL."""
    assert CC is not None, NO_CC
    run = subprocess.run([CC, *STRICT, "-shared", "-fPIC", *map(str, sources), str(GLUT_SPHERE),
                          "-o", str(library), "-lGL", "-lGLU"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return library


def compile_c(source: str, folder: Path, name: str, shared: bool) -> Path:
    """`source` written to folder/name.c and compiled: an object file, or with
    `shared` a library (as compile_library) that tests/fixed_function.py can load."""
    c = folder / f"{name}.c"
    c.write_text(source)
    if shared:
        return compile_library([c], folder / f"lib{name}.so")
    assert CC is not None, NO_CC
    out = folder / f"{name}.o"
    run = subprocess.run([CC, *STRICT, "-c", str(c), "-o", str(out)],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return out
