"""The package structure docs/architecture.md describes, read from app/ with ast.

Every import counts, the module-level ones and the lazy ones inside functions
(a lazy import is still a dependency; it only moves the time it is paid). The
layer table below is the one docs/architecture.md draws: a unit imports only
from its own layer or a lower one, so the flow is one way and no two packages
can need each other."""
from __future__ import annotations

import ast
import itertools
import re
from collections.abc import Iterator
from pathlib import Path

APP = Path(__file__).resolve().parent.parent / "app"

# Top to bottom. A unit is a package under app/ or, for the modules at the app/
# root, the name given here. Units in one layer may import each other; the
# cycle test below still forbids two units that need each other.
LAYERS: list[tuple[str, ...]] = [
    ("entry",),        # __main__, cli, api, content_cli: the command line and the script API
    ("gui",),          # the window: imgui, glfw, panels, viewport, the GUI bench
    ("state",),        # the lab's state without ImGui: AppState, undo, documents, recovery...
    ("measure",),      # bench, soak, check, report
    ("grading",),      # exercises, submissions, grades
    ("content",),      # sweeps and animations
    ("teaching",),     # probe, equation text, term views, curves, code view
    ("render",),       # every GL object
    ("reference",),    # the float64 equation and images
    ("scenefiles",),   # presets, PNGs with their scene, user presets
    ("geometry",),     # meshes, primitives, mesh files, light placement
    ("model",),        # the scene as data
    ("files",),        # the one write path (app/files.py)
    ("disk",),         # safe reads, PNG chunks, messages, file kinds
    ("base",),         # arrays, resources, progress, version, memo
]
ROOT_UNITS = {
    "__init__": "base", "__main__": "entry", "cli": "entry", "api": "entry",
    "content_cli": "entry", "lecture_cli": "entry", "cli_args": "entry", "files": "files",
    "arrays": "base",
    "resources": "base", "progress": "base", "version": "base", "memo": "base",
}
MAX_LINES = 500
# ModernGL constructors: whoever calls one owns a GL object, and only app/render may.
GL_CONSTRUCTORS = {"framebuffer", "simple_framebuffer", "texture", "texture_array",
                   "texture_cube", "texture3d", "depth_texture", "renderbuffer",
                   "depth_renderbuffer", "buffer", "program", "vertex_array", "query",
                   "sampler", "scope", "compute_shader"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(APP.rglob("*.py")):
        parts = ("app", *path.relative_to(APP).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()
TREES = {name: ast.parse(path.read_text(encoding="utf-8")) for name, path in MODULES.items()}


def unit_of(module: str) -> str:
    parts = module.split(".")
    if len(parts) == 1:
        return "base"  # `app` itself: its __init__
    if len(parts) == 2 and f"app.{parts[1]}" in MODULES and MODULES[module].name != "__init__.py":
        return ROOT_UNITS[parts[1]]
    return parts[1]


def imports(module: str) -> Iterator[tuple[int, str, ast.ImportFrom | ast.Import]]:
    """(line, imported module, node) for every app import in module, lazy ones too."""
    for node in ast.walk(TREES[module]):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "app":
                    yield node.lineno, alias.name, node
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module \
                and node.module.split(".")[0] == "app":
            for alias in node.names:
                full = f"{node.module}.{alias.name}"
                yield node.lineno, full if full in MODULES else node.module, node


def unit_graph() -> dict[str, dict[str, str]]:
    """unit -> {imported unit: one place that imports it}."""
    graph: dict[str, dict[str, str]] = {}
    for module in MODULES:
        src = unit_of(module)
        for line, target, _ in imports(module):
            dst = unit_of(target)
            if dst != src:
                graph.setdefault(src, {}).setdefault(dst, f"{module}:{line} -> {target}")
    return graph


def test_every_unit_is_in_the_layer_table() -> None:
    named = {u for layer in LAYERS for u in layer}
    units = {unit_of(m) for m in MODULES}
    assert units <= named, f"add to LAYERS (and docs/architecture.md): {sorted(units - named)}"
    roots = {m.split(".")[1] for m in MODULES if m.count(".") == 1
             and MODULES[m].name != "__init__.py"}
    missing = sorted(roots - set(ROOT_UNITS))
    assert not missing, f"give a layer in ROOT_UNITS: {missing}"


def test_imports_only_go_down_the_layers() -> None:
    rank = {u: i for i, layer in enumerate(LAYERS) for u in layer}
    upward = [f"{where} ({src} imports {dst}, a higher layer)"
              for src, deps in unit_graph().items() for dst, where in deps.items()
              if rank[dst] < rank[src]]
    assert not upward, "\n".join(upward)


def test_no_import_cycle_between_packages() -> None:
    graph = unit_graph()
    cycles = []
    state: dict[str, int] = {}  # 1: on the stack, 2: done

    def visit(unit: str, stack: list[str]) -> None:
        state[unit] = 1
        for dst in graph.get(unit, {}):
            if state.get(dst) == 1:
                loop = [*stack[stack.index(dst):], dst] if dst in stack else [unit, dst]
                cycles.append(" -> ".join(loop) + ": " + "; ".join(
                    graph[a][b] for a, b in itertools.pairwise(loop)))
            elif dst not in state:
                visit(dst, [*stack, dst])
        state[unit] = 2

    for unit in sorted(graph):
        if unit not in state:
            visit(unit, [unit])
    assert not cycles, "\n".join(cycles)


def module_graph() -> dict[str, set[str]]:
    """module -> the app modules it imports (lazy and TYPE_CHECKING ones too)."""
    graph: dict[str, set[str]] = {}
    for module in MODULES:
        deps = set()
        for _, imported, _ in imports(module):
            parts = imported.split(".")
            while parts and ".".join(parts) not in MODULES:
                parts.pop()  # `from app.x import name`: the module is app.x
            if parts and ".".join(parts) != module:
                deps.add(".".join(parts))
        graph[module] = deps
    return graph


def module_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Each strongly connected group of more than one module (Tarjan's)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return out


def test_no_import_circle_between_any_two_modules() -> None:
    """Inside a package too: two modules that need each other are one module
    in two files (the mesh readers, the CLI and its argument helpers, the
    probe and its equation text each were, issue 24)."""
    assert module_cycles(module_graph()) == []


def test_the_circle_test_sees_a_circle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert module_cycles(graph) == [["a", "b", "c"]]


def test_imgui_is_imported_only_under_gui() -> None:
    offenders = []
    for module in MODULES:
        if module.startswith("app.gui"):
            continue
        for node in ast.walk(TREES[module]):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            offenders += [f"{module}:{node.lineno}" for n in names
                          if n.split(".")[0] in ("imgui_bundle", "glfw")]
    assert offenders == []


IMGUI_ROOTS = ("imgui_bundle", "glfw")


def gui_imports(tree: ast.AST) -> list[tuple[int, str]]:
    """(line, name) for each import of app.gui or of ImGui (imgui_bundle,
    glfw) in tree, at module level or inside a function."""
    found = []
    for node in ast.walk(tree):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                 else [node.module or ""] if isinstance(node, ast.ImportFrom)
                 and node.level == 0 else [])
        found += [(node.lineno, n) for n in names
                  if n == "app.gui" or n.startswith("app.gui.") or n.split(".")[0] in IMGUI_ROOTS]
    return sorted(found)


def test_state_never_imports_the_gui() -> None:
    """app/state is the lab without its window: a test, the soak or a lecture
    runner drives it headless, so nothing there reaches app.gui or ImGui,
    not even lazily inside a function (issue 24)."""
    offenders = [f"{module}:{line} imports {name}" for module, tree in TREES.items()
                 if unit_of(module) == "state" for line, name in gui_imports(tree)]
    assert any(unit_of(m) == "state" for m in MODULES), "app/state is where the state lives"
    assert offenders == [], "\n".join(offenders)


def test_the_state_rule_sees_a_gui_import() -> None:
    code = ("from app.model import paths\nimport app.gui.widgets\n"
            "def draw():\n    from imgui_bundle import imgui\n    from app.gui import tooltips\n"
            "from app.state import history\nimport glfw\n")
    assert gui_imports(ast.parse(code)) == [
        (2, "app.gui.widgets"), (4, "imgui_bundle"), (5, "app.gui"), (7, "glfw")]


def test_the_layer_test_sees_a_violation() -> None:
    """The graph is not empty and knows real edges, so the tests above can fail."""
    graph = unit_graph()
    assert "render" in graph.get("gui", {}) and "model" in graph.get("render", {})
    assert "reference" in graph.get("teaching", {})
    assert "state" in graph.get("gui", {}) and "model" in graph.get("state", {})


def test_no_module_is_over_500_lines() -> None:
    long = {str(p.relative_to(APP.parent)): n for p in MODULES.values()
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"split by responsibility: {long}"


def test_gl_objects_are_made_only_in_render() -> None:
    found = []
    for module, tree in TREES.items():
        if unit_of(module) == "render":
            continue
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
                continue
            attr, owner = node.func.attr, node.func.value
            context = (attr.startswith("create_") and isinstance(owner, ast.Name)
                       and owner.id == "moderngl")
            if attr in GL_CONSTRUCTORS or context:
                found.append(f"{module}:{node.lineno} {ast.unparse(node.func)}")
    assert not found, "\n".join(found)


def test_no_private_name_is_imported_across_modules() -> None:
    found = [f"{module}:{line} from {node.module} import {alias.name}"
             for module in MODULES for line, _, node in imports(module)
             if isinstance(node, ast.ImportFrom) and node.module != module
             for alias in node.names
             if alias.name.startswith("_") and not alias.name.startswith("__")]
    assert not found, "\n".join(sorted(set(found)))


TESTS = APP.parent / "tests"
# Underscored names of the standard library's own public API.
PUBLIC_UNDERSCORED = {"_replace", "_asdict", "_fields", "_make", "_repr_png_"}
_PRIVATE_PATH = re.compile(r"^app(\.\w+)*\._[A-Za-z]\w*")


def private_uses(tree: ast.AST) -> Iterator[tuple[int, str]]:
    """Where code reaches a private name of another object or module: `x._y`
    (not self's or cls's), `from app... import _y`, or a dotted string
    `"app.m._y"` (monkeypatch.setattr's form)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_") \
                and not node.attr.startswith("__") and node.attr not in PUBLIC_UNDERSCORED \
                and not (isinstance(node.value, ast.Name) and node.value.id in ("self", "cls")):
            yield node.lineno, ast.unparse(node)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("app"):
            yield from ((node.lineno, f"import {a.name}") for a in node.names
                        if a.name.startswith("_") and not a.name.startswith("__"))
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and _PRIVATE_PATH.match(node.value):
            yield node.lineno, repr(node.value)


def test_no_test_reaches_a_private_name() -> None:
    """Where a test needs a way in, app gives it a public seam."""
    found = [f"{path.relative_to(TESTS.parent)}:{line} {what}"
             for path in sorted(TESTS.rglob("*.py"))
             for line, what in private_uses(ast.parse(path.read_text(encoding="utf-8")))]
    assert not found, "\n".join(found)


def test_the_private_use_check_sees_each_form() -> None:
    code = ('import app.cli as cli\nfrom app.render.context import _SHARED\n'
            'cli._cmd_check\nself._fine\nrow._replace(a=1)\n'
            'monkeypatch.setattr("app.render.context._SHARED", [])\n')
    assert sorted(private_uses(ast.parse(code))) == [
        (2, "import _SHARED"), (3, "cli._cmd_check"), (6, "'app.render.context._SHARED'")]


def test_last_result_answers_again_only_for_the_same_arguments() -> None:
    """app.memo.last_result: the GUI's per-frame questions of one frozen
    scene, answered once; a new (even equal) scene object is asked afresh."""
    from app.memo import last_result

    calls: list[object] = []

    @last_result
    def area(box: tuple[int, int], scale: float) -> float:
        calls.append(box)
        return box[0] * box[1] * scale

    box = (3, 4)
    assert area(box, 2.0) == area(box, 2.0) == 24.0 and len(calls) == 1
    assert area(box, 3.0) == 36.0 and len(calls) == 2, "another number is another question"
    other = tuple([3, 4])
    assert other is not box and area(other, 3.0) == 36.0 and len(calls) == 3
