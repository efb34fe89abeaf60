"""The soak's session: a seeded script of what a class does in the lab, played
against `AppState` (the object the GUI's panels edit), without a window.

Slider drags (one undo step per drag, as in the GUI), lights added, removed and
switched off, shading frequency changes, preset switches, undo and redo,
screenshots. Every edit is recorded as data (an Op) so that it can be replayed
on a fresh AppState; app.measure.soak draws and judges the frames, and is
handed a ScriptedSession by the CLI (measure sits below the GUI).
"""

from __future__ import annotations

import math
import random
from dataclasses import replace
from typing import Any

from app.model.scene import Frequency, Light, LightType, Scene
from app.state import camera_control, documents
from app.state.state import AppState, load_preset, preset_names

SHOT_SIZES = ((256, 192), (256, 192), (256, 192), (1920, 1080), (3840, 2160))
START_PRESET = "phong-full"
# Lights the script adds up to (presets may bring more). Each distinct shader
# variant ever compiled leaves Mesa about 0.04 MB that it keeps (measured:
# 144 distinct variants compiled and released, +34 MB, the same 144 again,
# +0.0 MB); a random walk to 8 lights of 4 types reaches thousands of variants
# no class would, so the script stays near a lesson's 1 ... 4.
MAX_SOAK_LIGHTS = 4

# An op is plain data: (kind, *arguments). `apply` turns it into the same
# AppState calls the GUI's panels make.
Op = tuple[Any, ...]


class ScriptedSession:
    """The script on one AppState: `step` picks the next op and applies it."""

    def __init__(self, start: str = START_PRESET) -> None:
        self.start = start
        self.names = preset_names()
        self.state = AppState.from_scene(load_preset(start), preset_name=start)
        self.ops: list[Op] = []

    @property
    def scene(self) -> Scene:
        return self.state.scene

    def step(self, rng: random.Random) -> Op:
        op = next_op(rng, self.state, self.names)
        self.ops.append(op)
        apply(self.state, op)
        return op

    def replay_equal(self) -> bool:
        """Every op replayed on a fresh AppState gives this state."""
        return same_state(self.state, replay(self.ops, self.start))


def next_op(rng: random.Random, state: AppState, names: list[str]) -> Op:
    """What a student does next, given what the scene is now."""
    scene = state.scene
    r = rng.random()
    if r < 0.50:
        return _slider(rng, scene)
    if r < 0.58:
        return ("close",)  # the mouse is released: the next drag is a new undo step
    if r < 0.63 and len(scene.lights) < MAX_SOAK_LIGHTS:
        kind = rng.choice([LightType.POINT, LightType.SPOT, LightType.DIRECTIONAL,
                           LightType.AMBIENT])
        return ("add_light", kind.value, _vec(rng, -3.0, 3.0))
    if r < 0.68 and len(scene.lights) > 1:
        return ("remove_light", rng.randrange(len(scene.lights)))
    if r < 0.71 and scene.lights:
        return ("toggle_light", rng.randrange(len(scene.lights)))
    if r < 0.74:
        return ("frequency", rng.choice(list(Frequency)).value)
    if r < 0.76:
        return ("preset", rng.choice(names))
    if r < 0.82:
        return ("undo",)
    if r < 0.86:
        return ("redo",)
    if r < 0.87:
        return ("screenshot", *rng.choice(SHOT_SIZES))
    return _slider(rng, scene)


def _slider(rng: random.Random, scene: Scene) -> Op:
    choice = rng.randrange(7)
    obj = rng.randrange(len(scene.objects))
    if choice == 0:
        return ("shininess", obj, 10 ** rng.uniform(0.0, 3.5))
    if choice == 1:
        return ("kd", obj, _vec(rng, 0.0, 1.0))
    if choice == 2:
        return ("orbit", rng.uniform(-20.0, 20.0), rng.uniform(-10.0, 10.0))
    if choice == 3:
        return ("background", _vec(rng, 0.0, 0.3))
    if not scene.lights:
        return ("orbit", rng.uniform(-20.0, 20.0), 0.0)
    light = rng.randrange(len(scene.lights))
    if choice == 4:
        return ("intensity", light, rng.uniform(0.0, 3.0))
    if choice == 5:
        return ("light_position", light, _vec(rng, -3.0, 3.0))
    return ("cutoff", light, rng.uniform(5.0, 90.0))


def _vec(rng: random.Random, low: float, high: float) -> tuple[float, float, float]:
    return (rng.uniform(low, high), rng.uniform(low, high), rng.uniform(low, high))


def apply(state: AppState, op: Op) -> None:
    """Carry out one op as the GUI would; screenshots do not touch the state."""
    kind, args = op[0], op[1:]
    scene = state.scene
    if kind == "close":
        state.history.close()
    elif kind == "undo":
        state.undo()
    elif kind == "redo":
        state.redo()
    elif kind == "preset":
        documents.open_preset(state, args[0])
    elif kind == "screenshot":
        return
    elif kind in ("shininess", "kd"):
        index, value = args
        obj = scene.objects[index]
        material = replace(obj.material, **{kind: value})
        objects = list(scene.objects)
        objects[index] = replace(obj, material=material)
        state.edit(replace(scene, objects=tuple(objects)), key=f"{kind}{index}")
    elif kind == "orbit":
        cam = camera_control.orbit(scene.camera, args[0], args[1])
        state.edit(replace(scene, camera=cam), key="view-orbit")
    elif kind == "background":
        state.edit(replace(scene, background=args[0]), key="background")
    elif kind in ("intensity", "light_position", "cutoff", "toggle_light"):
        index = args[0]
        light = scene.lights[index]
        if kind == "intensity":
            light = replace(light, intensity=args[1])
        elif kind == "light_position":
            light = replace(light, position=args[1])
        elif kind == "cutoff":
            light = replace(light, spot_cutoff=args[1])
        else:
            light = replace(light, enabled=not light.enabled)
        lights = list(scene.lights)
        lights[index] = light
        key = None if kind == "toggle_light" else f"{kind}{index}"
        state.edit(replace(scene, lights=tuple(lights)), key=key)
    elif kind == "add_light":
        light = Light(type=LightType(args[0]), position=args[1],
                      direction=_nonzero(args[1]), intensity=0.5)
        state.edit(replace(scene, lights=(*scene.lights, light)))
        state.selected_light = len(state.scene.lights) - 1
    elif kind == "remove_light":
        lights = list(scene.lights)
        del lights[args[0]]
        state.edit(replace(scene, lights=tuple(lights)))
    elif kind == "frequency":
        shading = replace(scene.shading, frequency=Frequency(args[0]))
        state.edit(replace(scene, shading=shading))
    else:
        raise ValueError(f"unknown soak op {kind!r}")


def _nonzero(v: tuple[float, float, float]) -> tuple[float, float, float]:
    return v if math.hypot(*v) > 1e-3 else (0.0, 0.0, -1.0)


def replay(ops: list[Op], start: str = START_PRESET) -> AppState:
    state = AppState.from_scene(load_preset(start), preset_name=start)
    for op in ops:
        apply(state, op)
    return state


def same_state(a: AppState, b: AppState) -> bool:
    return (a.scene == b.scene and a.saved_scene == b.saved_scene
            and a.history.undo_stack == b.history.undo_stack
            and a.history.redo_stack == b.history.redo_stack
            and (a.preset_name, a.path, a.dirty) == (b.preset_name, b.path, b.dirty))
