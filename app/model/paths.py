"""The scene path language: `objects[1].material.kd`, `light.position`,
`camera.eye`, `shading.terms.specular`. One parser and one walk over the
scene's dataclasses, used by --set and --vary, the API's `set`, a lecture's
`set`, the GUI's edits (whose undo steps are keyed by the path), the tooltips
and the limits (app.model.fields declares each field once).

    parse("objects[1].material.kd")   -> ("objects", 1, "material", "kd")
    canonical("material.kd")          -> "objects[0].material.kd"
    field_of("lights[2].position")    -> ("Light", "position")
    get(scene, "camera.eye")          -> (0.0, 0.0, 3.5)
    replaced(scene, "lights[0].intensity", 0.5) -> the scene with it changed

`material.` is short for the first object's material (presets list their
subject first) and `light.` for the first light.
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from collections.abc import Iterator
from typing import Any

from app.model.errors import PresetError
from app.model.scene import Scene

Part = str | int
# An index with more digits than this is out of range of every list (and
# int() refuses past 4300 digits): said before any conversion.
MAX_INDEX_DIGITS = 30
EXAMPLE = "objects[0].material.kd"


def canonical(path: str) -> str:
    """The path with its shorthand spelt out: what undo keys and messages use."""
    if path.startswith("material."):
        return "objects[0]." + path
    if path.startswith("light."):
        return "lights[0]." + path[len("light."):]
    return path


def parse(path: str, source: str = "--set") -> tuple[Part, ...]:
    """The path's names and list indexes, shorthand spelt out; a malformed
    path is a PresetError naming it."""
    return tuple(_parts(canonical(path), source))


def _parts(path: str, source: str) -> Iterator[Part]:
    for part in path.split("."):
        name, _, rest = part.partition("[")
        if not name:
            raise PresetError(source, path, f"expected a key path like {EXAMPLE}")
        yield name
        while rest:
            index, _, rest = rest.partition("]")
            # ASCII digits only: str.isdigit() also takes "²" and "٣".
            if not (index.isascii() and index.isdigit()):
                raise PresetError(source, path, f"expected a list index, got [{index}]")
            if len(index) > MAX_INDEX_DIGITS:  # 5000 nines: int() refuses past 4300 digits
                raise PresetError(source, path, "list index out of range")
            yield int(index)
            rest = rest.removeprefix("[")


def text(parts: tuple[Part, ...]) -> str:
    """The path spelt from its parts: ("lights", 0, "color") -> "lights[0].color"."""
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


@functools.lru_cache(maxsize=512)
def field_of(path: str, source: str = "--set") -> tuple[str, str]:
    """(dataclass name, field name) of the field at `path`, from the scene's
    types alone: no scene is needed, so a tooltip or a limit can be found for
    a path before any object exists. A path to something other than a field
    (a list, a whole light) or to nothing is a PresetError."""
    owner: Any = Scene
    name = ""
    parts = parse(path, source)
    for i, p in enumerate(parts):
        if isinstance(p, int):
            continue  # the list's item type was taken with its name
        fields = _fields(owner)
        if p not in fields:
            raise PresetError(source, path, f"no such key ({p!r} not found)")
        name, tp = p, fields[p]
        if i + 1 < len(parts):
            tp = _item_type(tp) if isinstance(parts[i + 1], int) else tp
            owner = tp
        else:
            owner_name = str(owner.__name__)
            if _fields(tp) or _item_type(tp) is not tp:
                raise PresetError(source, path, "names a group of fields, not one field")
            return owner_name, name
    if parts and isinstance(parts[-1], int):  # lights[0]: a whole light
        raise PresetError(source, path, "names a group of fields, not one field")
    raise PresetError(source, path, f"expected a key path like {EXAMPLE}")


def _fields(cls: Any) -> dict[str, Any]:
    """A dataclass's field names and their resolved types; {} for anything else."""
    return _dataclass_fields(cls) if isinstance(cls, type) and dataclasses.is_dataclass(cls) \
        else {}


@functools.cache
def _dataclass_fields(cls: type) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in dataclasses.fields(cls)}


def _item_type(tp: Any) -> Any:
    """A tuple[X, ...] field's X; any other type as it is."""
    if typing.get_origin(tp) is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return args[0]
    return tp


def get(scene: Scene, path: str, source: str = "--set") -> Any:
    node: Any = scene
    for p in parse(path, source):
        node = _step(node, p, path, source)
    return node


def replaced(scene: Scene, path: str, value: Any, source: str = "--set") -> Scene:
    """The scene with the field at `path` set to `value` (a value of the
    field's own type: the GUI's edits; text and TOML values go through
    app.scenefiles.presets.apply_value, which converts and validates them)."""
    parts = parse(path, source)
    out: Scene = _replace(scene, parts, value, path, source)
    return out


def _replace(node: Any, parts: tuple[Part, ...], value: Any, path: str, source: str) -> Any:
    if not parts:
        return value
    head, rest = parts[0], parts[1:]
    inner = _replace(_step(node, head, path, source), rest, value, path, source)
    if isinstance(head, int):
        items = list(node)
        items[head] = inner
        return tuple(items)
    return dataclasses.replace(node, **{head: inner})


def _step(node: Any, p: Part, path: str, source: str) -> Any:
    if isinstance(p, int):
        if not isinstance(node, tuple) or p >= len(node):
            raise PresetError(source, path, "list index out of range")
        return node[p]
    if p not in _fields(type(node)):
        raise PresetError(source, path, f"no such key ({p!r} not found)")
    return getattr(node, p)
