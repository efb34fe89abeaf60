"""TOML presets <-> Scene, validated once at the edge.

A preset lists only what differs from the defaults (OpenGL's). Every error a
user can make ends in one PresetError whose message names the file, the key
path and what was expected: "presets/x.toml: lights[0].direction: expected a
non-zero vector, got [0, 0, 0]".
"""

from __future__ import annotations

import dataclasses
import math
import os
import typing
from enum import StrEnum
from pathlib import Path
from types import NoneType, UnionType
from typing import Any

import numpy as np

from app.disk import toml_text
from app.files import FileReadError, read_limited
from app.model import limits, paths
from app.model.errors import PresetError as PresetError  # its home is below geometry
from app.model.limits import COLOUR_FIELDS, DIRECTION_FIELDS, MIN_SCALE, range_of
from app.model.scene import MAX_LIGHTS, Camera, LightType, Projection, Scene, SceneObject

MAX_OBJECTS = 64
MAX_LABEL = 40  # an object's label is printed under it in the view: a few words
MAX_PRESET_BYTES = 1 << 20
# Lists whose length is checked before any item is converted.
MAX_ITEMS = {"lights": MAX_LIGHTS, "objects": MAX_OBJECTS}
# An integer with more digits than this is beyond every range in app.model.limits
# (and beyond the float range long before Python's 4300-digit str limit).
MAX_INT_DIGITS = 30
# The largest entry of projection x view that the float32 shaders can use.
MAX_MATRIX_ENTRY = 1e30


# ---------------------------------------------------------------- reading


def load(path: str | Path) -> Scene:
    """Read a preset file into a validated Scene."""
    source = str(path)
    try:
        # The size is checked before a byte is read; FIFOs and devices are refused.
        raw = read_limited(Path(path), MAX_PRESET_BYTES)
    except FileReadError as e:
        raise PresetError(source, "", e.reason.replace("at most", "a preset is at most")
                          .replace("is a folder, not a file", "is a folder, not a preset file")
                          ) from None
    from app.geometry.mesh_files import resolved

    return resolved(loads(raw, source), Path(path).parent)  # mesh paths: relative to the preset


def loads(raw: bytes | str, source: str = "<preset>") -> Scene:
    try:
        text = raw.decode("utf-8") if isinstance(raw, bytes) else raw
    except UnicodeDecodeError as e:
        raise PresetError(source, "", f"is not UTF-8 text (byte {e.start})") from None
    if len(text) > MAX_PRESET_BYTES:
        raise PresetError(source, "", f"is {len(text)} characters; a preset is at most 1 MiB")
    text = text.removeprefix("\ufeff")  # a byte-order mark, as some editors write
    if not _is_utf8(text):
        raise PresetError(source, "", "is not UTF-8 text (an undecodable byte)")
    try:
        data = toml_text.parse(text)
    except toml_text.TomlSyntaxError as e:
        raise PresetError(source, "", f"is not valid TOML: {e}") from None
    except toml_text.TomlError as e:  # nested too deeply; int() beyond its digit limit in tomllib
        raise PresetError(source, "", f"is not valid TOML: {e}") from None
    return from_dict(data, source)


def from_dict(data: dict[str, Any], source: str = "<preset>") -> Scene:
    scene = _convert(Scene, data, source, "", "Scene")
    assert isinstance(scene, Scene)
    check(scene, source)
    return scene


def check(scene: Scene, source: str) -> None:
    """Rules that involve more than one field."""
    if len(scene.lights) > MAX_LIGHTS:
        raise PresetError(source, "lights", f"at most {MAX_LIGHTS} lights, got {len(scene.lights)}")
    if not scene.objects:
        raise PresetError(source, "objects", "expected at least one object")
    if len(scene.objects) > MAX_OBJECTS:
        raise PresetError(source, "objects", f"at most {MAX_OBJECTS} objects")
    for i, obj in enumerate(scene.objects):
        key = f"objects[{i}]"
        if len(obj.label) > MAX_LABEL or not obj.label.isprintable():
            why = "a control character" if not obj.label.isprintable() else \
                f"{len(obj.label)} characters"
            raise PresetError(source, f"{key}.label",
                              f"expected one line of at most {MAX_LABEL} characters, got {why}")
        for k, s in enumerate(obj.transform.scale):
            if s < MIN_SCALE:
                raise PresetError(
                    source, f"{key}.transform.scale[{k}]",
                    f"expected at least {MIN_SCALE:g} (the normal matrix divides by it), "
                    f"got {s:g}",
                )
        if obj.mesh == "file":
            if not obj.path:
                raise PresetError(source, f"{key}.path",
                                  'expected the mesh file\'s path (mesh = "file")')
            continue
        if obj.mesh not in limits.MESH_KINDS:
            raise PresetError(
                source, f"{key}.mesh",
                f"expected one of {', '.join(limits.MESH_KINDS)}, file, got {obj.mesh!r}",
            )
        low, high = limits.MIN_RESOLUTION[obj.mesh], limits.MAX_RESOLUTION_OF[obj.mesh]
        if obj.resolution != 0 and not low <= obj.resolution <= high:
            raise PresetError(
                source,
                f"{key}.resolution",
                f"expected 0 (the default) or {low} ... {high} "
                f"for a {obj.mesh}, got {obj.resolution}",
            )
        _check_glu_counts(obj, key, source)
    for i, light in enumerate(scene.lights):
        if light.type in (LightType.POINT, LightType.SPOT) and sum(light.attenuation) <= 0.0:
            raise PresetError(
                source, f"lights[{i}].attenuation",
                "expected at least one of kc, kl, kq to be positive, got [0, 0, 0]",
            )
    _check_camera(scene.camera, source)


def _check_glu_counts(obj: SceneObject, key: str, source: str) -> None:
    """slices and stacks: GLU's sphere, so on a sphere only, both or neither."""
    if (obj.slices or obj.stacks) and obj.mesh != "sphere":
        raise PresetError(source, f"{key}.slices",
                          f"slices and stacks are gluSphere's: a sphere only, not a {obj.mesh}")
    problem = limits.check_glu_counts(obj.slices, obj.stacks)
    if problem is not None:
        raise PresetError(source, f"{key}.{problem[0]}", problem[1])


def _check_camera(cam: Camera, source: str) -> None:
    forward = [t - e for t, e in zip(cam.target, cam.eye, strict=True)]
    if _norm(forward) <= 1e-12:
        raise PresetError(source, "camera.target", "expected a point other than camera.eye")
    cross = [
        forward[1] * cam.up[2] - forward[2] * cam.up[1],
        forward[2] * cam.up[0] - forward[0] * cam.up[2],
        forward[0] * cam.up[1] - forward[1] * cam.up[0],
    ]
    if _norm(cross) <= 1e-9 * _norm(forward) * _norm(cam.up):
        raise PresetError(source, "camera.up", "expected a direction not parallel to the view")
    if cam.far <= cam.near:
        raise PresetError(source, "camera.far", f"expected more than near ({cam.near:g})")
    # The shaders get the matrices in float32: an entry beyond MAX_MATRIX_ENTRY
    # (a tiny ortho_height, a near and far a few ulps apart) would overflow or
    # leave no precision, so such a camera is refused rather than drawn wrong.
    from app.model.transforms import projection_matrix, view_matrix

    with np.errstate(all="ignore"):
        largest = float(np.abs(projection_matrix(cam, 1.0) @ view_matrix(cam)).max())
    if not largest < MAX_MATRIX_ENTRY:
        key = ("camera.ortho_height" if cam.projection is Projection.ORTHOGRAPHIC
               else "camera.near")
        raise PresetError(source, key, f"makes the projection degenerate (a matrix entry of "
                          f"{largest:.3g}; at most {MAX_MATRIX_ENTRY:g} in float32)")


def _norm(v: list[float] | tuple[float, ...]) -> float:
    return math.sqrt(sum(x * x for x in v))


def _convert(tp: Any, value: Any, source: str, key: str, owner: str) -> Any:
    """Turn a TOML value into the type `tp`, or raise PresetError naming `key`."""
    name = key.rsplit(".", 1)[-1].split("[")[0]
    if dataclasses.is_dataclass(tp):
        return _convert_dataclass(tp, value, source, key)
    origin = typing.get_origin(tp)
    if origin is UnionType or origin is typing.Union:
        # `Vec3 | None`: None is the absence of the key, which TOML cannot spell.
        inner = [a for a in typing.get_args(tp) if a is not NoneType]
        return _convert(inner[0], value, source, key, owner)
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            if not isinstance(value, list):
                raise PresetError(source, key, f"expected a list of tables, got {quoted(value)}")
            limit = MAX_ITEMS.get(key)
            if limit is not None and len(value) > limit:
                raise PresetError(source, key, f"at most {limit} {key}, got {len(value)}")
            return tuple(
                _convert(args[0], item, source, f"{key}[{i}]", owner)
                for i, item in enumerate(value)
            )
        return _convert_vec3(value, source, key, owner, name)
    if tp is bool:
        if not isinstance(value, bool):
            raise PresetError(source, key, f"expected true or false, got {quoted(value)}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise PresetError(source, key, f"expected a whole number, got {quoted(value)}")
        _check_range(_as_float(value, source, key, owner, name), source, key, owner, name)
        return value
    if tp is float:
        return _convert_number(value, source, key, owner, name)
    if isinstance(tp, type) and issubclass(tp, StrEnum):
        choices = [m.value for m in tp]
        if not isinstance(value, str) or value not in choices:
            raise PresetError(
                source, key, f"expected one of {', '.join(map(repr, choices))}, got {quoted(value)}"
            )
        return tp(value)
    if tp is str:
        if not isinstance(value, str):
            raise PresetError(source, key, f"expected a string, got {quoted(value)}")
        if not _is_utf8(value):
            raise PresetError(source, key, "expected UTF-8 text, got an undecodable byte")
        return value
    raise TypeError(f"no converter for {tp!r} at {key}")  # a bug in the lab, not the user's


def _convert_dataclass(tp: Any, value: Any, source: str, key: str) -> Any:
    if not isinstance(value, dict):
        raise PresetError(source, key or "(top level)", f"expected a table, got {quoted(value)}")
    hints = typing.get_type_hints(tp)
    fields = {f.name for f in dataclasses.fields(tp)}
    kwargs: dict[str, Any] = {}
    for k, v in value.items():
        sub = f"{key}.{k}" if key else k
        if k not in fields:
            raise PresetError(
                source, sub, f"unknown key (expected one of: {', '.join(sorted(fields))})"
            )
        kwargs[k] = _convert(hints[k], v, source, sub, tp.__name__)
    return tp(**kwargs)


def _convert_number(value: Any, source: str, key: str, owner: str, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PresetError(source, key, f"expected a number, got {quoted(value)}")
    x = _as_float(value, source, key, owner, name)
    if not math.isfinite(x):
        raise PresetError(source, key, f"expected a finite number, got {value}")
    _check_range(x, source, key, owner, name)
    return x


def _as_float(value: int | float, source: str, key: str, owner: str, name: str) -> float:
    """An integer of any length as a float, or the one-line error (a float
    holds integers up to about 1.8e308; beyond, float() would raise)."""
    if isinstance(value, int) and _digits(value) > MAX_INT_DIGITS:
        raise PresetError(source, key, f"expected {range_of(owner, name).describe()}, "
                          f"got {quoted(value)}")
    return float(value)


def _digits(n: int) -> int:
    """Decimal digits of |n|, from its bit length (never a str() of a huge int)."""
    return max(1, math.floor(abs(n).bit_length() * math.log10(2)) + 1)


def _is_utf8(text: str) -> bool:
    """False for lone surrogates: bytes that were not UTF-8 (argv, file names)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def _check_range(x: float, source: str, key: str, owner: str, name: str) -> None:
    rng = range_of(owner, name)
    if not rng.contains(x):
        raise PresetError(source, key, f"expected {rng.describe()}, got {x:g}")


def _convert_vec3(value: Any, source: str, key: str, owner: str, name: str) -> tuple[float, ...]:
    if name in COLOUR_FIELDS and isinstance(value, int | float) and not isinstance(value, bool):
        value = [value, value, value]  # a single number is a grey
    if not isinstance(value, list) or len(value) != 3:
        what = "an RGB colour [r, g, b] or a number" if name in COLOUR_FIELDS else "[x, y, z]"
        raise PresetError(source, key, f"expected {what}, got {quoted(value)}")
    out = tuple(
        _convert_number(c, source, f"{key}[{i}]", owner, name) for i, c in enumerate(value)
    )
    if (owner, name) in DIRECTION_FIELDS and _norm(out) <= 1e-12:
        raise PresetError(source, key, f"expected a non-zero vector, got {quoted(value)}")
    return out


def quoted(value: Any) -> str:
    """A value as an error line quotes it: short, TOML-spelt, never a huge integer."""
    if isinstance(value, int) and not isinstance(value, bool) and _digits(value) > 20:
        return f"{'-' if value < 0 else ''}a {_digits(value)}-digit integer"
    if isinstance(value, list | dict) and len(value) > 8:
        return f"a {'list' if isinstance(value, list) else 'table'} of {len(value)} items"
    try:
        text = repr(value) if not isinstance(value, list | dict) else str(value)
    except ValueError:  # a huge integer nested in a list
        text = "a list holding a huge integer"
    text = text.replace("True", "true").replace("False", "false")
    return text if len(text) <= 60 else text[:57] + "..."


# ---------------------------------------------------------------- overrides


def apply_override(scene: Scene, assignment: str, source: str = "--set") -> Scene:
    """`key.path=value` on a Scene, the value spelt as in TOML (a bare word is a
    string: an enum value or a title)."""
    if "=" not in assignment:
        raise PresetError(source, assignment, "expected key.path=value")
    path, text = (s.strip() for s in assignment.split("=", 1))
    if not _is_utf8(assignment):
        raise PresetError(source, path, "expected UTF-8 text, got an undecodable byte")
    try:
        value = toml_text.parse(f"v = {text}")["v"]
    except toml_text.TomlSyntaxError:
        value = text  # a bare word: an enum value or a title
    except toml_text.TomlError:  # beyond int()'s digit limit; nested too deeply
        raise PresetError(source, paths.canonical(path), "expected a value a preset can hold"
                          ) from None
    return apply_value(scene, path, value, source)


def apply_value(scene: Scene, path: str, value: Any, source: str = "--set") -> Scene:
    """The scene with the field at `path` set to `value` (as a preset holds it),
    validated as a preset is. `material.` is short for the first object's
    material (presets list the subject first) and `light.` for the first light.
    --set, the lectures' `set` tables and the API's set() all come here."""
    path = paths.canonical(path)
    data = to_dict(scene)
    parts: list[str | int] = list(paths.parse(path, source))  # the scene path language
    _assign(data, parts, value, source, path)
    if parts[-1] == "path" and len(parts) > 1:  # a mesh file's path: draw that file
        _assign(data, [*parts[:-1], "mesh"], "file", source, path)
    return from_dict(data, source)


def differences(base: Scene, scene: Scene, *, words: bool = True) -> dict[str, Any]:
    """Key paths and values that turn `base` into `scene` through apply_value:
    the fields that differ, as deep as the two agree in shape (a list of
    another length is given whole). Without `words`, only what the picture
    changes: the title and description are left out."""
    out: dict[str, Any] = {}
    _differ(to_dict(base), to_dict(scene), "", out)
    if not words:
        out.pop("title", None)
        out.pop("description", None)
    return out


def _differ(a: Any, b: Any, path: str, out: dict[str, Any]) -> None:
    if isinstance(a, dict) and isinstance(b, dict) and a.keys() == b.keys():
        for key in b:
            _differ(a[key], b[key], f"{path}.{key}" if path else key, out)
    elif (isinstance(a, list) and isinstance(b, list) and len(a) == len(b) and b
          and all(isinstance(v, dict) for v in a + b)):
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _differ(x, y, f"{path}[{i}]", out)
    elif a != b:
        out[path] = b


def _assign(data: Any, parts: list[str | int], value: Any, source: str, path: str) -> None:
    *head, last = parts
    node = data
    for p in head:
        try:
            node = node[p]
        except (KeyError, IndexError, TypeError):
            raise PresetError(source, path, f"no such key ({p!r} not found)") from None
    if isinstance(last, int):
        if not isinstance(node, list) or last >= len(node):
            raise PresetError(source, path, "list index out of range")
    elif not isinstance(node, dict):
        raise PresetError(source, path, "no such key")
    node[last] = value


# ---------------------------------------------------------------- writing


def to_dict(scene: Scene) -> dict[str, Any]:
    """Every field, defaults filled in; None (an unset GL colour) is left out."""
    plain: dict[str, Any] = _plain(scene)
    return plain


def dumps(scene: Scene) -> str:
    return toml_text.dumps(to_dict(scene))


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {
            f.name: _plain(getattr(value, f.name))
            for f in dataclasses.fields(value)
            if getattr(value, f.name) is not None
        }
    if isinstance(value, StrEnum):
        return value.value
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


# ---------------------------------------------------------------- finding presets


def preset_dir() -> Path:
    from app.resources import presets_path

    return presets_path()


def names() -> list[str]:
    """The teaching presets' names, sorted (the picker's and `lightlab presets`' list)."""
    return sorted(p.stem for p in preset_dir().glob("*.toml"))


def find(name: str) -> Path:
    """A preset by path, or by name in the lab's presets folder. A name with a
    suffix (.toml, .png, ...) or a folder in it is a path, the file the user
    named, whether it exists or not; a bare word is a preset's name."""
    p = Path(name)
    if p.exists() or p.suffix or "/" in name or os.sep in name:
        return p
    return preset_dir() / f"{name}.toml"


def expand(names: list[str]) -> list[Path]:
    """Preset names, files and folders (every *.toml inside, sorted)."""
    out: list[Path] = []
    for name in names:
        p = find(name)
        if p.is_dir():
            out.extend(sorted(p.glob("*.toml")))
        else:
            out.append(p)
    return out
