"""One name for each scene field (issue 24): every field of the model is
declared once (app.model.fields), reached by one path language
(app.model.paths), and its declaration is what --set, --vary, the API, the
GUI's limits, its tooltips and its undo steps use. The tests walk every
declared field, so a field added to the model with its one declaration is
held to all of it with no other code (and one added without a declaration
fails the first test)."""

from __future__ import annotations

import dataclasses
import typing
from typing import Any

import pytest

import lightlab
from app.content import sweep
from app.gui import tooltips
from app.model import limits, paths
from app.model.errors import PresetError
from app.model.fields import FIELDS
from app.model.scene import Light, LightType, Scene, SceneObject
from app.scenefiles import presets
from app.state.state import AppState

# Where each dataclass sits in a scene, as a path.
OWNER_PATH = {"Material": "objects[0].material.", "Transform": "objects[0].transform.",
              "SceneObject": "objects[0].", "Light": "lights[0].", "Camera": "camera.",
              "Shading": "shading.", "Terms": "shading.terms.", "Scene": ""}
# GLU's sphere (slices and stacks go together), under a point light.
SCENE = Scene(objects=(SceneObject(slices=20, stacks=16),), lights=(Light(type=LightType.POINT),))


def _leaves(cls: type, seen: set[type] | None = None) -> set[tuple[str, str]]:
    """(owner, field) of every field of the model that is not itself a dataclass
    or a list of them: what a path ends at."""
    seen = set() if seen is None else seen
    seen.add(cls)
    out = set()
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        tp = hints[f.name]
        args = typing.get_args(tp)
        inner = args[0] if typing.get_origin(tp) is tuple and args[-1:] == (Ellipsis,) else tp
        if dataclasses.is_dataclass(inner):
            if inner not in seen:
                out |= _leaves(inner, seen)  # type: ignore[arg-type]
        else:
            out.add((cls.__name__, f.name))
    return out


def test_every_field_of_the_model_is_declared_once_and_reached_by_its_path() -> None:
    leaves = _leaves(Scene)
    assert leaves == set(FIELDS), {"undeclared": leaves - set(FIELDS),
                                   "declared but no field": set(FIELDS) - leaves}
    for owner, name in FIELDS:
        assert paths.field_of(OWNER_PATH[owner] + name) == (owner, name)
        assert FIELDS[(owner, name)].tip, (owner, name)


def _numbers() -> list[tuple[str, str]]:
    return [key for key, d in FIELDS.items() if d.range is not None]


def _sample(value: Any, x: float) -> Any:
    """A value shaped as the field's (a vector's components all x)."""
    if isinstance(value, tuple):
        return tuple(type(v)(x) if not isinstance(v, bool) else v for v in value)
    return type(value)(x)


@pytest.mark.parametrize("key", _numbers(), ids=lambda k: ".".join(k))
def test_a_numbers_declared_range_is_what_every_door_holds_it_to(key: tuple[str, str]) -> None:
    owner, name = key
    declared = FIELDS[key]
    assert declared.range is not None
    path = OWNER_PATH[owner] + name
    current = paths.get(SCENE, path)
    if current is None:  # a light's Ld and Ls follow colour x intensity unless given
        current = (1.0, 1.0, 1.0)
    # The GUI's sliders span the declared range ...
    low, high = limits.control_range(owner, name)
    assert high == declared.range.high and low >= declared.range.low
    # ... and a value past it is refused, in the range's own words, by --set,
    # the API's set and --vary.
    beyond = declared.range.high * 2 + 1 if declared.range.high < 1e9 else 1e12
    literal = presets.quoted(list(_sample(current, beyond))) if isinstance(current, tuple) \
        else repr(_sample(current, beyond))
    with pytest.raises(PresetError, match=r"expected (at most|a number in|a whole number)"):
        presets.apply_override(SCENE, f"{path}={literal}")
    with pytest.raises(PresetError, match=r"expected (at most|a number in|a whole number)"):
        lightlab.build(*SCENE.objects, lights=list(SCENE.lights)).set(
            path, list(_sample(current, beyond)) if isinstance(current, tuple)
            else _sample(current, beyond))
    if not isinstance(current, tuple):
        with pytest.raises(PresetError):
            sweep.with_value(SCENE, path, beyond)
    # A value inside it is taken, by --set and by the GUI's edit alike.
    inside = (max(declared.range.low, 0.0) + min(declared.range.high, 10.0)) / 2
    if declared.range.low_open or inside == declared.range.low:
        inside = min(declared.range.high, declared.range.low + 0.5)
    literal = presets.quoted(list(_sample(current, inside))) if isinstance(current, tuple) \
        else repr(_sample(current, inside))
    by_set = presets.apply_override(SCENE, f"{path}={literal}")
    state = AppState.from_scene(SCENE)
    state.edit_field(path, _sample(current, inside))
    assert paths.get(state.scene, path) == paths.get(by_set, path)


@pytest.mark.parametrize("key", list(FIELDS), ids=lambda k: ".".join(k))
def test_a_fields_tooltip_is_its_declaration(key: tuple[str, str]) -> None:
    owner, name = key
    assert tooltips.text(OWNER_PATH[owner] + name) == FIELDS[key].tip


def test_undo_steps_are_keyed_by_the_fields_path() -> None:
    """A drag is many edits of one field: one undo step. Another field, or the
    same field of another light, is a step of its own."""
    scene = dataclasses.replace(SCENE, lights=(Light(type=LightType.POINT),) * 2)
    state = AppState.from_scene(scene)
    for x in (0.1, 0.2, 0.3):  # one drag of lights[0].intensity
        state.edit_field("lights[0].intensity", x)
    state.edit_field("lights[1].intensity", 0.7)
    state.edit_field("light.position", (1.0, 2.0, 3.0))  # the shorthand: lights[0]
    assert state.scene.lights[0].position == (1.0, 2.0, 3.0)
    state.undo()
    assert state.scene.lights[0].position == scene.lights[0].position
    state.undo()
    assert state.scene.lights[1].intensity == scene.lights[1].intensity
    assert state.scene.lights[0].intensity == 0.3
    state.undo()
    assert state.scene == scene, "the whole drag was one step"


def test_a_path_to_no_field_says_so_in_one_line() -> None:
    for bad, said in (("lights[0]", "names a group of fields"),
                      ("objects", "names a group of fields"),
                      ("camera.zoom", "no such key ('zoom' not found)"),
                      ("material.kd.x", "no such key ('x' not found)"),
                      ("lights[²].color", "expected a list index")):
        with pytest.raises(PresetError, match=said.replace("(", r"\(").replace(")", r"\)")):
            paths.field_of(bad)
