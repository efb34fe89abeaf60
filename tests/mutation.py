"""Mutation testing of the lighting equation (issue 18) and of the Python side
(issue 27): does the suite notice when the maths, or the code around it, is
wrong?

    python -m tests.mutation                 # every mutant, all three targets
    python -m tests.mutation --list          # the mutants only, nothing run
    python -m tests.mutation --target glsl --limit 10
    python -m tests.mutation --target python --jobs 2
    python -m tests.mutation --markdown out.md

Not part of the default suite (pytest collects test_*.py only). It copies the
tree to a temporary folder (the working files are never touched), and for each
mutant writes one changed file into that copy and runs the fast tests that
should catch it there (PYTHONPATH pointing at the copy):

  glsl       shaders/lighting.glsl: the code of every GLSL function, found by
             its signature, so new functions are mutated too;
  reference  app/reference/terms.py, app/reference/light_geometry.py and
             app/reference/shading.py: every
             function named like a GLSL function (the same equation in
             float64), plus the functions that sum the terms (ambient,
             shade_terms, names with light or term in them, and _finish);
  python     tests/mutation_python.py's hand-written mutants, each a plausible
             bug of app/files.py, app/disk, app/scenefiles, app/geometry,
             app/grading, app/model, app/render/gl_limits.py, app/content
             and the undo history, run against its own test files.

The mutation operators: swapped arithmetic (+ -, * /), shifted comparisons
(< <=, > >=, == !=), max(x, 0) -> abs(x) and back, dropped clamps (max, min,
clamp, np.maximum, np.minimum -> their first argument), changed constants
(c -> 1.1 c, 0 -> 0.1), dropped negations, and L and V swapped. A mutant is
killed when a test fails (a GLSL mutant that does not compile is counted
apart: the compiler, not a test, caught it; a mutant whose tests did not run,
pytest's status 4 or 5, is an error, not a kill).
"""

from __future__ import annotations

import argparse
import ast
import copy
import os
import queue
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GLSL = "shaders/lighting.glsl"
# The reference's equation: the term functions (held beside lighting.glsl),
# the per-light geometry (L, the side flips, attenuation and spot) and the sum
# over lights.
REFERENCE = ("app/reference/terms.py", "app/reference/light_geometry.py",
             "app/reference/shading.py")
# Fastest and sharpest first: pytest stops at the first failure (-x).
EDGES = "tests/test_properties.py::test_the_equations_edges_match_the_reference"
# The all-features program drawing a scene that leaves a light group empty
# after one that filled it (issue 27: kills the loops run one past the count).
STALE = "tests/test_baseline.py::test_a_group_left_empty_by_the_scene_before_draws_nothing"
# pow_guarded on cosines 1 to 64 ulps above 1, evaluated on the GPU.
CAP = "tests/test_stability.py::test_the_gpu_caps_a_cosine_rounded_above_one"
# The reference's guards called directly (a cosine above 1, d = 0, a cone of no width).
REFERENCE_GUARDS = "tests/test_stability.py::test_reference_guards"
TESTS = {
    "glsl": [EDGES, STALE, CAP, "tests/test_gpu_vs_reference.py"],
    "reference": [REFERENCE_GUARDS, EDGES, "tests/test_terms.py", "tests/test_reference.py",
                  "tests/test_reference_images.py", "tests/test_gpu_vs_reference.py"],
}
TARGETS = ("glsl", "reference", "python")
TIMEOUT_S = 300
IGNORE = shutil.ignore_patterns(".git", ".venv", "__pycache__", "*.pyc", ".pytest_cache",
                                ".hypothesis", ".mypy_cache", ".ruff_cache", "build", "dist")


@dataclass(frozen=True)
class Mutant:
    target: str  # "glsl", "reference" or "python"
    path: str  # relative to the tree
    where: str  # function and line
    what: str  # the change, one line
    text: str  # the whole mutated file
    tests: tuple[str, ...] = ()  # its own tests (python); else TESTS[target]

    def test_args(self) -> list[str]:
        return list(self.tests) or TESTS[self.target]


# ---------------------------------------------------------------- GLSL

_SIGNATURE = re.compile(r"^(?:float|vec[234]|bool|int|void)\s+(\w+)\s*\(.*\)\s*\{\s*$")
_FLOAT = re.compile(r"(?<![\w.])(\d+\.\d*(?:e[-+]?\d+)?|\d+e[-+]?\d+)(?![\w.])")
_SWAPS = ((" + ", " - "), (" - ", " + "), (" * ", " / "), (" / ", " * "), ("+=", "-="),
          ("*=", "/="), (" < ", " <= "), (" <= ", " < "), (" > ", " >= "), (" >= ", " > "),
          (" == ", " != "))


def _call_spans(code: str, name: str) -> Iterator[tuple[int, int, list[str]]]:
    """(start, end, top-level arguments) of each call `name(...)` in a line."""
    for m in re.finditer(rf"(?<![\w.]){re.escape(name)}\(", code):
        depth, args, start = 0, [], m.end()
        for i in range(m.end() - 1, len(code)):
            ch = code[i]
            if ch == "(":
                depth += 1
            elif ch == ")":
                depth -= 1
                if depth == 0:
                    args.append(code[start:i].strip())
                    yield m.start(), i + 1, args
                    break
            elif ch == "," and depth == 1:
                args.append(code[start:i].strip())
                start = i + 1


def _line_mutations(code: str) -> Iterator[tuple[str, str]]:
    """(description, mutated code) for one line of GLSL code (no comment)."""
    for old, new in _SWAPS:
        for m in re.finditer(re.escape(old), code):
            yield f"{old.strip()} -> {new.strip()}", code[:m.start()] + new + code[m.end():]
    for name in ("max", "min", "clamp"):
        for start, end, args in _call_spans(code, name):
            yield (f"{name}(...) -> its first argument",
                   code[:start] + f"({args[0]})" + code[end:])
            if name == "max" and len(args) == 2 and args[1] in ("0.0", "0"):
                yield "max(x, 0) -> abs(x)", code[:start] + f"abs({args[0]})" + code[end:]
    for start, end, args in _call_spans(code, "abs"):
        yield "abs(x) -> max(x, 0)", code[:start] + f"max({args[0]}, 0.0)" + code[end:]
    for m in _FLOAT.finditer(code):
        value = float(m.group(1))
        new = "0.1" if value == 0.0 else repr(value * 1.1)
        yield f"constant {m.group(1)} -> {new}", code[:m.start()] + new + code[m.end():]
    for m in re.finditer(r"(?<![\w)\]])-(?=[A-Za-z_(])", code):
        yield "negation dropped", code[:m.start()] + code[m.end():]
    if re.search(r"\bL\b", code) and re.search(r"\bV\b", code):
        swapped = re.sub(r"\b[LV]\b", lambda t: "V" if t.group(0) == "L" else "L", code)
        yield "L and V swapped", swapped


def glsl_mutants(text: str) -> Iterator[Mutant]:
    lines = text.split("\n")
    function = None
    for i, line in enumerate(lines):
        m = _SIGNATURE.match(line)
        if m:
            function = m.group(1)
            continue
        if line.startswith("}"):
            function = None
            continue
        if function is None or line.lstrip().startswith("#"):
            continue
        code, sep, comment = line.partition("//")
        for what, mutated in _line_mutations(code):
            new_lines = [*lines[:i], mutated + sep + comment, *lines[i + 1:]]
            yield Mutant("glsl", GLSL, f"{function}, line {i + 1}", what, "\n".join(new_lines))


# ---------------------------------------------------------------- the reference

_L_NAMES = {"l", "L", "to_light", "towards"}
_V_NAMES = {"v", "V"}


class _Mutator(ast.NodeTransformer):
    """Numbers each possible mutation in visiting order; applies number `target`."""

    def __init__(self, target: int) -> None:
        self.target, self.count, self.what, self.line = target, 0, "", 0

    def _hit(self, node: ast.AST, what: str) -> bool:
        hit = self.count == self.target
        if hit:
            self.what, self.line = what, getattr(node, "lineno", 0)
        self.count += 1
        return hit

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        swaps = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult}
        new = swaps.get(type(node.op))
        if new is not None and self._hit(node, f"{type(node.op).__name__} -> {new.__name__}"):
            node.op = new()
        return node

    def visit_Compare(self, node: ast.Compare) -> ast.AST:
        self.generic_visit(node)
        swaps = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt,
                 ast.Eq: ast.NotEq}
        for i, op in enumerate(node.ops):
            new = swaps.get(type(op))
            if new is not None and self._hit(node, f"{type(op).__name__} -> {new.__name__}"):
                node.ops[i] = new()
        return node

    def visit_UnaryOp(self, node: ast.UnaryOp) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, ast.USub) and not isinstance(node.operand, ast.Constant) \
                and self._hit(node, "negation dropped"):
            return node.operand
        return node

    def visit_Constant(self, node: ast.Constant) -> ast.AST:
        if isinstance(node.value, float) and self._hit(node, f"constant {node.value!r}"):
            new = 0.1 if node.value == 0.0 else node.value * 1.1
            self.what += f" -> {new!r}"
            return ast.copy_location(ast.Constant(new), node)
        return node

    def visit_Call(self, node: ast.Call) -> ast.AST:
        self.generic_visit(node)
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else ""
        if name in ("maximum", "minimum", "clip") and node.args:
            if self._hit(node, f"np.{name}(...) -> its first argument"):
                return node.args[0]
            if name == "maximum" and len(node.args) == 2 \
                    and isinstance(node.args[1], ast.Constant) and node.args[1].value == 0.0 \
                    and self._hit(node, "np.maximum(x, 0) -> np.abs(x)"):
                return ast.copy_location(ast.Call(
                    func=ast.Attribute(value=ast.Name("np", ast.Load()), attr="abs",
                                       ctx=ast.Load()), args=[node.args[0]], keywords=[]), node)
        if name == "abs" and node.args and self._hit(node, "abs(x) -> np.maximum(x, 0)"):
            return ast.copy_location(ast.Call(
                func=ast.Attribute(value=ast.Name("np", ast.Load()), attr="maximum",
                                   ctx=ast.Load()),
                args=[node.args[0], ast.Constant(0.0)], keywords=[]), node)
        if name == "where" and len(node.args) == 3 and self._hit(node, "np.where -> its 'then'"):
            return node.args[1]
        names = [a.id if isinstance(a, ast.Name) else None for a in node.args]
        li = next((i for i, n in enumerate(names) if n in _L_NAMES), None)
        vi = next((i for i, n in enumerate(names) if n in _V_NAMES), None)
        if li is not None and vi is not None and self._hit(node, "L and V swapped"):
            node.args[li], node.args[vi] = node.args[vi], node.args[li]
        return node


def _reference_functions(tree: ast.Module, glsl_names: set[str]) -> list[ast.FunctionDef]:
    chosen = []
    for node in tree.body:
        if not isinstance(node, ast.FunctionDef):
            continue
        name = node.name.lstrip("_")
        if name in glsl_names or name in ("finish", "ambient", "shade_terms") \
                or any(k in name for k in ("light", "term")):
            chosen.append(node)
    return chosen


def reference_mutants(text: str, glsl_text: str, path: str) -> Iterator[Mutant]:
    glsl_names = {m.group(1) for line in glsl_text.split("\n")
                  if (m := _SIGNATURE.match(line))}
    tree = ast.parse(text)
    lines = text.split("\n")
    for fn in _reference_functions(tree, glsl_names):
        body = copy.deepcopy(fn)
        body.body = [s for s in body.body if not (isinstance(s, ast.Expr)
                                                  and isinstance(s.value, ast.Constant))]
        original = ast.unparse(body)
        counter = _Mutator(-1)
        counter.visit(copy.deepcopy(body))
        start = (fn.decorator_list[0].lineno if fn.decorator_list else fn.lineno) - 1
        assert fn.end_lineno is not None
        for k in range(counter.count):
            mutator = _Mutator(k)
            mutated = ast.fix_missing_locations(mutator.visit(copy.deepcopy(body)))
            source = ast.unparse(mutated)
            if source == original:
                continue
            new_lines = [*lines[:start], *source.split("\n"), *lines[fn.end_lineno:]]
            yield Mutant("reference", path, f"{fn.name}, line {mutator.line}",
                         mutator.what, "\n".join(new_lines))


# ---------------------------------------------------------------- running


def python_mutants(tree: Path) -> Iterator[Mutant]:
    """tests/mutation_python.py's hand-written mutants of the Python side."""
    from tests.mutation_python import MUTANTS, apply

    for hand in MUTANTS:
        text = (tree / hand.path).read_text()
        line = text[:text.index(hand.old)].count("\n") + 1
        yield Mutant("python", hand.path, f"{hand.path.removeprefix('app/')}:{line}", hand.what,
                     apply(text, hand), hand.tests)


def all_mutants(tree: Path, targets: list[str]) -> list[Mutant]:
    glsl = (tree / GLSL).read_text()
    out: list[Mutant] = []
    if "glsl" in targets:
        out += glsl_mutants(glsl)
    if "reference" in targets:
        for path in REFERENCE:
            out += reference_mutants((tree / path).read_text(), glsl, path)
    if "python" in targets:
        out += python_mutants(tree)
    return out


def run_tests(tree: Path, tests: list[str]) -> tuple[str, str]:
    """("killed" | "survived" | "stillborn" | "timeout", the first failure's line)."""
    env = {**os.environ, "PYTHONPATH": str(tree), "PYTHONDONTWRITEBYTECODE": "1"}
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
             "--no-header", "-p", "no:randomly", *tests],
            cwd=tree, env=env, capture_output=True, text=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return "timeout", ""
    if proc.returncode == 0:
        return "survived", ""
    out = proc.stdout + proc.stderr
    if proc.returncode in (4, 5):  # a test named that does not exist, or nothing collected
        return "error", (out.strip().splitlines() or [""])[-1]
    failed = next((ln for ln in out.splitlines() if ln.startswith(("FAILED", "ERROR"))), "")
    if "ShaderCompileError" in out:
        return "stillborn", failed
    return "killed", failed


def write_text(path: Path, text: str) -> None:
    from app.files import write_file  # the one write path (app/files.py)

    write_file(path, text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.mutation", description=__doc__.split(
        "\n\n")[0])
    ap.add_argument("--target", choices=("glsl", "reference", "python", "all"), default="all")
    ap.add_argument("--list", action="store_true", help="list the mutants, run nothing")
    ap.add_argument("--limit", type=int, default=0, help="run only the first N mutants")
    ap.add_argument("--only", default="", help="run only mutants whose 'where' contains this")
    ap.add_argument("--ids", default="", help="run only these mutants (numbers from --list)")
    ap.add_argument("--jobs", type=int, default=1, help="mutants run at once (one tree each)")
    ap.add_argument("--markdown", type=Path, help="write the report as Markdown here")
    args = ap.parse_args(argv)
    targets = list(TARGETS) if args.target == "all" else [args.target]
    with tempfile.TemporaryDirectory(prefix="lightlab-mutants-") as tmp:
        trees = [Path(tmp) / f"tree{j}" for j in range(max(args.jobs, 1))]
        for tree in trees:
            shutil.copytree(ROOT, tree, ignore=IGNORE)
        numbered = list(enumerate(all_mutants(trees[0], targets), 1))
        wanted = {int(i) for i in args.ids.split(",") if i.strip()}
        mutants = [m for i, m in numbered if args.only in m.where and (not wanted or i in wanted)]
        ids = {id(m): i for i, m in numbered}
        if args.limit:
            mutants = mutants[:args.limit]
        if args.list:
            for m in mutants:
                print(f"#{ids[id(m)]:<4d} {m.target:9s} {m.where:32s} {m.what}")
            print(f"{len(mutants)} mutants")
            return 0
        originals = {p: (trees[0] / p).read_text()
                     for p in {GLSL, *REFERENCE, *(m.path for m in mutants)}}
        for target in targets:  # the unmutated tree must pass, or nothing is measured
            chosen = [m for m in mutants if m.target == target]
            if not chosen:
                continue
            tests = list(dict.fromkeys(t for m in chosen for t in m.test_args()))
            status, failed = run_tests(trees[0], tests)
            if status != "survived":
                print(f"the unmutated tree fails its {target} tests: {failed}", file=sys.stderr)
                return 1
        start = time.monotonic()
        free: queue.Queue[Path] = queue.Queue()
        for tree in trees:
            free.put(tree)
        done = [0]
        lock = threading.Lock()

        def one(m: Mutant) -> tuple[Mutant, str, str]:
            tree = free.get()
            try:
                write_text(tree / m.path, m.text)
                try:
                    status, failed = run_tests(tree, m.test_args())
                finally:
                    write_text(tree / m.path, originals[m.path])
            finally:
                free.put(tree)
            with lock:
                done[0] += 1
                print(f"[{done[0]}/{len(mutants)}] #{ids[id(m)]:<4d} {status:9s} {m.target:9s} "
                      f"{m.where:32s} {m.what}" + (f"\n      by {failed}" if failed else ""),
                      flush=True)
            return m, status, failed

        with ThreadPoolExecutor(len(trees)) as pool:
            results = list(pool.map(one, mutants))
    report = _report(results, time.monotonic() - start)
    print(report)
    if args.markdown:
        write_text(args.markdown, report)
    return 0


def _report(results: list[tuple[Mutant, str, str]], seconds: float) -> str:
    lines = ["| target | mutants | did not compile | killed | survived | kill rate |",
             "|---|---|---|---|---|---|"]
    for target in TARGETS:
        rows = [r for r in results if r[0].target == target]
        if not rows:
            continue
        n = {s: sum(1 for r in rows if r[1] == s)
             for s in ("stillborn", "killed", "survived", "timeout", "error")}
        live = len(rows) - n["stillborn"] - n["error"]
        rate = (n["killed"] + n["timeout"]) / live if live else 1.0
        lines.append(f"| {target} | {len(rows)} | {n['stillborn']} | {n['killed']} | "
                     f"{n['survived']} | {rate:.1%} |")
    errors = [r for r in results if r[1] == "error"]
    if errors:
        lines += ["", f"Not measured, their tests did not run ({len(errors)}):"]
        lines += [f"- {m.target} `{m.where}`: {m.what} ({failed})" for m, _, failed in errors]
    survivors = [r for r in results if r[1] == "survived"]
    lines += ["", f"Survivors ({len(survivors)}):" if survivors else "No survivors."]
    lines += [f"- {m.target} `{m.where}`: {m.what}" for m, _, _ in survivors]
    lines += ["", f"({len(results)} mutants in {seconds / 60:.1f} min)"]
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
