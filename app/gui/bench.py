"""Frames per second of the whole app (GUI included) and cold start to first frame.

`measure()` starts the lab in a fresh subprocess (a private Xvfb when there is
no DISPLAY), so the cold start includes the interpreter, the imports, window
and context creation, shader compilation and the first swap, as a user sees it.
The frame rate is taken with idling off, twice: with the light orbiting, so the
scene is really redrawn every frame ("fps"), and with nothing changing, where the
lab reuses the 3D view's texture and only the GUI is redrawn ("fps_cached_scene").

    python -m app.gui.bench            # prints the JSON
    python -m app.gui.bench clicks     # click to frame alone, in words

`measure_clicks()` times each structural click (light type, frequency,
specular model, adding a light) from the frame that handles it to that
frame's buffer swap, after the idle pause in which the lab precompiles what
is one click away (app.state.warmup).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from app.model.scene import Light, LightType, Scene

WARMUP_S = 1.0
TIMEOUT_MARGIN_S = 60.0  # startup, two warm-ups, slack on a loaded machine


def with_lights(scene: Scene, count: int) -> Scene:
    """The scene with exactly `count` lights: its own first, then point lights
    spread around it (the bench's fixed workload)."""
    lights = list(scene.lights[:count])
    k = 0
    while len(lights) < count:
        x = (-2.0, 2.0, 0.0, -1.5, 1.5, -2.5, 2.5, 0.0)[k % 8]
        lights.append(Light(type=LightType.POINT, position=(x, 2.5, 2.0 + 0.3 * k),
                            intensity=0.5, attenuation=(1.0, 0.02, 0.01)))
        k += 1
    return replace(scene, lights=tuple(lights))


def measure(preset: str = "phong-full", lights: int = 4, size: tuple[int, int] = (1280, 720),
            seconds: float = 5.0) -> dict[str, Any]:
    from app.gui.xvfb import some_display

    root = Path(__file__).resolve().parents[2]
    args = json.dumps({"preset": preset, "lights": lights, "size": list(size),
                       "seconds": seconds})
    with some_display() as display:
        env = {**os.environ, "DISPLAY": display,
               "PYTHONPATH": os.pathsep.join(filter(None, [str(root),
                                                            os.environ.get("PYTHONPATH")]))}
        # The yardstick before and after the lab, its faster run kept: the
        # machine's pace drifts, and both sides of the lab's run see it.
        yard = [_yardstick(env, preset, size, seconds)]
        started = time.time()
        proc = subprocess.run([sys.executable, "-m", "app.gui.bench", "--child", args],
                              env=env, capture_output=True, text=True,
                              timeout=3 * seconds + TIMEOUT_MARGIN_S)
        yard.append(_yardstick(env, preset, size, seconds))
    lines = [line for line in proc.stdout.splitlines() if line.startswith("{")]
    if proc.returncode != 0 or not lines:
        raise RuntimeError(f"the bench's lab failed (exit {proc.returncode}): "
                           f"{proc.stderr.strip()[-2000:]}")
    child = json.loads(lines[-1])
    return {
        # The scene redrawn every frame (the light orbits), the view at the
        # motion resolution the lab picks to hold 60 fps.
        "fps": child["fps"],
        # Idling still off, nothing changing: the GUI redraws, the 3D view's
        # texture is reused.
        # The same, with the view held at full resolution while it moves.
        "fps_full_resolution": child["fps_full_resolution"],
        "fps_cached_scene": child["fps_cached_scene"],
        # A bare window with the lab's fonts drawing the same view texture
        # (app.gui.yardstick): the frame before the lab adds its panels.
        "fps_yardstick": max(yard),
        "cold_start_s": child["first_frame_wall"] - started,
        "preset": preset, "lights": lights, "size": list(size),
        "variant": child["variant"], "renderer": child["renderer"],
        "scene_gpu_ms": child["scene_gpu_ms"],
        # A click never waits for a compiler (issue 12): click to frame.
        "click_to_frame": measure_clicks(preset, lights, size),
    }


def _yardstick(env: dict[str, str], preset: str, size: tuple[int, int],
               seconds: float) -> float:
    args = json.dumps({"preset": preset, "size": list(size), "seconds": seconds})
    proc = subprocess.run([sys.executable, "-m", "app.gui.yardstick", args], env=env,
                          capture_output=True, text=True, timeout=2 * seconds + TIMEOUT_MARGIN_S)
    lines = [line for line in proc.stdout.splitlines() if line.startswith("{")]
    if proc.returncode != 0 or not lines:
        raise RuntimeError(f"the GUI's yardstick failed (exit {proc.returncode}): "
                           f"{proc.stderr.strip()[-2000:]}")
    return float(json.loads(lines[-1])["fps"])


# Click to frame (issue 12): each structural click, after the lab has had
# the idle time a teacher's pause gives it to precompile what is one click away.
CLICK_ROUNDS = 4
CLICK_IDLE_MAX_S = 15.0  # waiting for the warm-up to finish, at most
CLICK_TARGET_P95_MS = 50.0


def measure_clicks(preset: str = "phong-full", lights: int = 4,
                   size: tuple[int, int] = (1280, 720)) -> dict[str, Any]:
    """Milliseconds from a structural click (light type, shading frequency,
    specular model, adding or removing a light) to the end of the frame that
    shows it (its buffer swap), in a fresh lab with its warm-up on."""
    from app.gui.xvfb import some_display

    root = Path(__file__).resolve().parents[2]
    args = json.dumps({"preset": preset, "lights": lights, "size": list(size)})
    with some_display() as display:
        env = {**os.environ, "DISPLAY": display,
               "PYTHONPATH": os.pathsep.join(filter(None, [str(root),
                                                            os.environ.get("PYTHONPATH")]))}
        proc = subprocess.run([sys.executable, "-m", "app.gui.bench", "--clicks", args],
                              env=env, capture_output=True, text=True, timeout=300)
    lines = [line for line in proc.stdout.splitlines() if line.startswith("{")]
    if proc.returncode != 0 or not lines:
        raise RuntimeError(f"the click bench's lab failed (exit {proc.returncode}): "
                           f"{proc.stderr.strip()[-2000:]}")
    clicks: list[dict[str, Any]] = json.loads(lines[-1])["clicks"]
    times = sorted(c["ms"] for c in clicks)
    p95 = times[min(len(times) - 1, round(0.95 * (len(times) - 1)))]
    by_kind: dict[str, list[float]] = {}
    for c in clicks:
        by_kind.setdefault(c["kind"], []).append(c["ms"])
    before = sorted(c["frame_before_ms"] for c in clicks)
    return {"clicks": len(times), "p50_ms": times[len(times) // 2], "p95_ms": p95,
            # The frame before each click, nothing changing in it: the machine's
            # own pace at the time, for reading the figures above.
            "frame_before_p50_ms": before[len(before) // 2],
            "max_ms": times[-1], "target_p95_ms": CLICK_TARGET_P95_MS,
            "cold_variants": sum(1 for c in clicks if not c["warm"]),
            "by_kind_max_ms": {k: max(v) for k, v in by_kind.items()},
            "preset": preset, "lights": lights, "size": list(size)}


def format_clicks(c: dict[str, Any]) -> list[str]:
    met = "met" if c["p95_ms"] <= c["target_p95_ms"] else "MISSED"
    worst = ", ".join(f"{k} {v:.0f}" for k, v in c["by_kind_max_ms"].items())
    return [f"  click to frame (structural)  p50 {c['p50_ms']:.1f} ms, p95 {c['p95_ms']:.1f} ms "
            f"(target <= {c['target_p95_ms']:.0f}: {met}), max {c['max_ms']:.1f} ms over "
            f"{c['clicks']} clicks, {c['cold_variants']} found their variant uncompiled",
            f"    worst by kind (ms): {worst}; a frame with no change took "
            f"{c['frame_before_p50_ms']:.1f} ms (p50) meanwhile"]


def _clicks_child(args: dict[str, Any]) -> None:
    from imgui_bundle import immapp

    from app.gui import panel_lights
    from app.gui.app import Lab
    from app.gui.runner import runner_params
    from app.model.scene import Frequency, SpecularModel
    from app.model.variants import variant_for
    from app.state.state import AppState, load_preset

    scene = with_lights(load_preset(args["preset"]), int(args["lights"]))
    state = AppState.from_scene(scene, preset_name=args["preset"])
    lab = Lab(state)
    lab.idling_allowed = False
    params = runner_params(lab, tuple(args["size"]))
    params.fps_idling.enable_idling = False
    params.fps_idling.vsync_to_monitor = False

    def shading(**changes: Any) -> Any:
        return lambda: state.edit(replace(state.scene,
                                          shading=replace(state.scene.shading, **changes)))

    def light_type(kind: LightType) -> Any:
        # The editor's radio buttons are the selected light's.
        return lambda: panel_lights.change_light_type(state, state.selected_light, kind)

    def remove_last() -> None:
        state.edit(replace(state.scene, lights=state.scene.lights[:-1]))

    # The same calls the panels make, in an order that returns to the start.
    script: list[tuple[str, Any]] = [
        ("light type", light_type(LightType.SPOT)),
        ("light type", light_type(LightType.DIRECTIONAL)),
        ("light type", light_type(LightType.POINT)),
        ("frequency", shading(frequency=Frequency.FLAT)),
        ("frequency", shading(frequency=Frequency.GOURAUD)),
        ("frequency", shading(frequency=Frequency.PHONG)),
        ("specular model", shading(specular=SpecularModel.PHONG)),
        ("specular model", shading(specular=SpecularModel.BLINN)),
        ("add light", lambda: panel_lights.add_light(state)), ("remove light", remove_last),
    ] * CLICK_ROUNDS
    clicks: list[dict[str, Any]] = []
    pending: dict[str, Any] = {}
    idle_since = [0.0]
    inner_gui = lab.gui

    def warm_done() -> bool:
        viewport = lab.viewport
        return viewport is not None and viewport.warm_up_done(state)

    def gui() -> None:
        now = time.perf_counter()
        if lab.first_frame_at is not None and not pending and script:
            if not idle_since[0]:
                idle_since[0] = now
            if (warm_done() and now - idle_since[0] > 0.3) or now - idle_since[0] > \
                    CLICK_IDLE_MAX_S:
                kind, click = script.pop(0)
                click()
                assert lab.viewport is not None
                warm = variant_for(state.scene) in lab.viewport.renderer.programs
                pending.update(kind=kind, start=now, warm=warm, scene=state.scene,
                               frame_before_ms=lab.frame_ms)
                idle_since[0] = 0.0
        inner_gui()
        if not script and not pending:
            params.app_shall_exit = True

    def after_swap() -> None:
        inner_after()
        if pending:
            viewport = lab.viewport
            shown = viewport is not None and viewport.drawn_scene == pending["scene"]
            if shown:
                clicks.append({"kind": pending["kind"], "warm": pending["warm"],
                               "ms": (time.perf_counter() - pending["start"]) * 1e3,
                               "frame_before_ms": pending["frame_before_ms"],
                               "draw_ms": viewport.stats.cpu_draw_ms if viewport else 0.0})
                pending.clear()

    inner_after = lab.after_swap
    params.callbacks.show_gui = gui
    params.callbacks.after_swap = after_swap
    immapp.run(params, immapp.AddOnsParams(with_implot=True))
    print(json.dumps({"clicks": clicks}))


def _child(args: dict[str, Any]) -> None:
    # Imported here, after the clock started in the parent: they are part of the cold start.
    from imgui_bundle import immapp

    from app.gui.app import Lab
    from app.gui.runner import runner_params
    from app.state.state import AppState, load_preset

    scene = with_lights(load_preset(args["preset"]), int(args["lights"]))
    state = AppState.from_scene(scene, preset_name=args["preset"])
    state.animate_light = True  # phase 1: the scene changes, so it is redrawn every frame
    lab = Lab(state)
    lab.idling_allowed = False
    # The one-off precompilation of neighbouring variants is not a frame cost.
    lab.warm_up = False
    params = runner_params(lab, tuple(args["size"]))
    params.fps_idling.enable_idling = False
    # No vsync: count what the machine can do, not the monitor's rate.
    params.fps_idling.vsync_to_monitor = False
    seconds = float(args["seconds"])
    # (phase, start time, start frame) -> frames per second of each phase
    phases: list[tuple[str, float, int]] = []
    fps: dict[str, float] = {}
    seen: dict[str, Any] = {}
    inner_gui = lab.gui

    def gui() -> None:
        inner_gui()
        now = time.perf_counter()
        if lab.first_frame_at is None:
            return
        if not phases:
            phases.append(("warmup", now, lab.frames))
            return
        name, since, frame0 = phases[-1]
        limit = WARMUP_S if name in ("warmup", "settle") else seconds
        if now - since < limit:
            return
        if name in ("redrawn", "full", "cached"):
            fps[name] = (lab.frames - frame0) / (now - since)
        if name == "full" and lab.viewport is not None:
            seen["stats"] = lab.viewport.stats
        following = {"warmup": "redrawn", "redrawn": "full", "full": "settle",
                     "settle": "cached"}.get(name)
        if following is None:
            params.app_shall_exit = True
            return
        if following == "full":
            # Phase 2: still redrawn every frame, but always at full resolution.
            state.motion_resolution = False
        if following == "settle":
            state.animate_light = False  # phase 3: the view's texture is reused
        phases.append((following, now, lab.frames))

    params.callbacks.show_gui = gui
    immapp.run(params, immapp.AddOnsParams(with_implot=True))  # as the lab itself runs
    stats = seen.get("stats")
    print(json.dumps({
        "fps": fps.get("redrawn"),
        "fps_full_resolution": fps.get("full"),
        "fps_cached_scene": fps.get("cached"),
        "first_frame_wall": lab.first_frame_at,
        "variant": stats.variant if stats else "",
        "renderer": lab.gl_renderer,
        "scene_gpu_ms": stats.gpu_ms if stats else None,
    }))


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--child":
        _child(json.loads(sys.argv[2]))
    elif len(sys.argv) == 3 and sys.argv[1] == "--clicks":
        _clicks_child(json.loads(sys.argv[2]))
    elif len(sys.argv) == 2 and sys.argv[1] == "clicks":
        print("\n".join(format_clicks(measure_clicks())))
    else:
        print(json.dumps(measure(), indent=2))
