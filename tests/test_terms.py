"""app.reference.terms is the file a reader holds beside shaders/lighting.glsl: the
same functions, in the same order, and nothing else."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from app.reference import shading, terms

ROOT = Path(__file__).resolve().parents[1]

# The sum over lights is app.reference.shading.shade (it walks the scene, which app.reference.terms
# does not); GLSL's built-in dot is terms.dot.
ELSEWHERE = {"shade"}
BUILT_IN = {"dot"}


def _glsl_functions() -> list[str]:
    source = (ROOT / "shaders" / "lighting.glsl").read_text()
    return re.findall(r"^(?:vec3|float|bool|int)\s+(\w+)\s*\(", source, flags=re.MULTILINE)


def _python_functions() -> list[str]:
    tree = ast.parse(Path(terms.__file__).read_text())
    return [n.name for n in tree.body if isinstance(n, ast.FunctionDef)
            and not n.name.startswith("_")]


def test_terms_has_lighting_glsl_functions_in_its_order() -> None:
    glsl = _glsl_functions()
    assert {"safe_normalize", "light_terms", "to_light", "shade"} <= set(glsl)  # the regex works
    python = [name for name in _python_functions() if name not in BUILT_IN]
    assert python == [name for name in glsl if name not in ELSEWHERE]
    assert callable(shading.shade)


def test_terms_stays_small() -> None:
    assert len(Path(terms.__file__).read_text().splitlines()) <= 150


def test_safe_normalize_gives_zero_for_zero_and_units_otherwise() -> None:
    """The guard's contract (docs/lighting-model.md): a zero-length vector, as
    H = L + V is with the light straight behind the viewer, normalises to the
    zero vector, so it adds nothing, not a direction made up from nothing."""
    import numpy as np

    out = terms.safe_normalize(np.array([[0.0, 0.0, 0.0], [3e-100, 0.0, 4e-100],
                                         [0.0, -2.0, 0.0]]))
    assert out[0].tolist() == [0.0, 0.0, 0.0]
    assert np.allclose(out[1], [0.6, 0.0, 0.8]) and np.allclose(out[2], [0.0, -1.0, 0.0])
