"""`lightlab bench`: frame times and their ratios, measured in one run.

Never a timed test: these machines are shared and noisy, so the bench takes
interleaved rounds and reports the minimum of each candidate, and every
target is a ratio of two figures from the same run.

Figures: the core (the lab against hand-written yardsticks), the variants
(each scene's specialised program against the all-features baseline, and the
first compile of each program), the `lightlab render` wall time, and the
soak (app/measure/soak.py: 10,000 scripted frames, GL errors, NaN, memory).
"""

from __future__ import annotations

import functools
import json
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import moderngl

from app.measure.timing import interleaved_minimum
from app.model.scene import (
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    SpecularModel,
    Transform,
)
from app.model.variants import variant_for
from app.render.context import headless_context
from app.render.renderer import Renderer
from app.render.targets import Offscreen
from app.render.yardstick import Yardstick

if TYPE_CHECKING:
    from app.measure.soak import Session

BENCH_SIZE = (1280, 720)
VARIANT_LIGHT_COUNTS = (1, 2, 4, 8)
SPEEDUP_ONE_LIGHT_TARGET = 1.5  # specialised vs all-features, one-light Phong scene
SPEEDUP_FLOOR_TARGET = 1.0  # never slower than the all-features shader
FIRST_COMPILE_TARGET_S = 0.050
COMPILE_TRIES = 3  # fresh compiles per program; the minimum is reported


def bench_scene(frequency: Frequency) -> Scene:
    """The default sphere with one light, as the course draws it, with a
    highlight so that every term is computed."""
    return Scene(
        shading=Shading(frequency=frequency, specular=SpecularModel.PHONG),
        lights=(Light(direction=(-1.0, -1.0, -1.0)),),
        objects=(SceneObject(material=Material(ks=(1.0, 1.0, 1.0), shininess=50.0)),),
    )


def mixed_lights(count: int) -> tuple[Light, ...]:
    """`count` lights cycling directional, point, spot, spread around the
    front of the scene; the positional ones attenuated, so a scene of two or
    more lights uses every light type's code and attenuation."""
    lights: list[Light] = []
    for i in range(count):
        angle = 2.0 * math.pi * i / count
        x, y = 2.0 * math.cos(angle), 1.5 + 0.5 * math.sin(angle)
        colour = (1.0 - 0.08 * i, 0.9, 0.6 + 0.05 * i)
        kind = (LightType.DIRECTIONAL, LightType.POINT, LightType.SPOT)[i % 3]
        if kind is LightType.DIRECTIONAL:
            lights.append(Light(direction=(-x, -y, -2.0), color=colour, intensity=0.6))
        elif kind is LightType.POINT:
            lights.append(Light(type=kind, position=(x, y, 2.0), color=colour,
                                attenuation=(1.0, 0.05, 0.02)))
        else:
            lights.append(Light(type=kind, position=(x, y, 2.5), direction=(-x, -y - 0.5, -2.5),
                                color=colour, spot_exponent=10.0, spot_cutoff=30.0,
                                attenuation=(1.0, 0.05, 0.0)))
    return tuple(lights)


def variant_scene(frequency: Frequency, count: int) -> Scene:
    """The bench sphere over a floor under `count` mixed lights."""
    floor = SceneObject(mesh="plane", resolution=16,
                        transform=Transform(position=(0.0, -1.0, 0.0), scale=(4.0, 1.0, 4.0)))
    return Scene(
        shading=Shading(frequency=frequency, specular=SpecularModel.PHONG),
        lights=mixed_lights(count),
        objects=(SceneObject(material=Material(ks=(1.0, 1.0, 1.0), shininess=50.0)), floor),
    )


def variant_figures(ctx: moderngl.Context, rounds: int, frames: int) -> dict[str, Any]:
    """Each scene's specialised program against the all-features baseline, in
    the same interleaved rounds, and the first compile of every program."""
    specialised = Renderer(ctx)
    baseline = Renderer(ctx, specialise=False)
    target = Offscreen(ctx, *BENCH_SIZE)
    fbo = target.framebuffer
    scenes = {
        f"{frequency.value} {count}": variant_scene(frequency, count)
        for frequency in (Frequency.PHONG, Frequency.GOURAUD, Frequency.FLAT)
        for count in VARIANT_LIGHT_COUNTS
    }
    candidates: dict[str, Callable[[], None]] = {}
    for name, scene in scenes.items():
        candidates[f"{name} specialised"] = _drawer(specialised, scene, fbo)
        candidates[f"{name} all-features"] = _drawer(baseline, scene, fbo)
    best = interleaved_minimum(ctx, candidates, rounds, frames)
    rows: dict[str, dict[str, Any]] = {}
    for name, scene in scenes.items():
        spec, base = best[f"{name} specialised"], best[f"{name} all-features"]
        rows[name] = {
            "variant": variant_for(scene).label(),
            "specialised_ms": spec * 1e3,
            "all_features_ms": base * 1e3,
            "speedup": base / spec,
        }
    compiles = first_compile_seconds(ctx, scenes, fbo)
    for name, row in rows.items():
        row.update(_compile_ms(compiles[name]))
    specialised.release()
    baseline.release()
    target.release()
    return {
        "size": f"{BENCH_SIZE[0]}x{BENCH_SIZE[1]}",
        "rounds": rounds,
        "frames_per_round": frames,
        "scenes": rows,
        "all_features_compile": {
            f.value: _compile_ms(compiles[f"{f.value} all-features"])
            for f in (Frequency.PHONG, Frequency.GOURAUD, Frequency.FLAT)
        },
        "constant_colour_compile": _compile_ms(compiles["floor"]),
        "shader_disk_cache": "off" if _disk_cache_off() else "on",
        "targets": {
            "speedup_one_light_phong": SPEEDUP_ONE_LIGHT_TARGET,
            "speedup_every_scene": SPEEDUP_FLOOR_TARGET,
            "first_compile_ms": FIRST_COMPILE_TARGET_S * 1e3,
        },
    }


def first_compile_seconds(ctx: moderngl.Context, scenes: dict[str, Scene],
                          fbo: moderngl.Framebuffer) -> dict[str, dict[str, float]]:
    """Per scene, the first draw of its specialised program from nothing, and
    each frequency's all-features program under "<frequency> all-features";
    also "floor": the bench's constant-colour yardstick, the least any program
    costs on this driver. Figures, in seconds:

    - `first_draw`: assemble + compile + link + the first draw + finish. Drivers
      (llvmpipe among them) finish compiling, to machine code, at the first
      draw, so the link alone would flatter;
    - `compile`: `first_draw` minus the warm frame drawn right after it, the
      extra time the first frame of a new variant costs;
    - `link`: the glCompileShader + glLinkProgram part alone.

    Every try starts from an empty program cache with Mesa's shader disk cache
    off (run_bench turns it off), so no try reuses an earlier compile; the
    minimum of COMPILE_TRIES tries is reported."""
    jobs: dict[str, tuple[Renderer, Scene]] = {}
    specialised = Renderer(ctx)
    baseline = Renderer(ctx, specialise=False)
    for name, scene in scenes.items():
        jobs[name] = (specialised, scene)
        jobs.setdefault(f"{scene.shading.frequency.value} all-features", (baseline, scene))
    for renderer, scene in jobs.values():  # meshes uploaded once, outside the timing
        renderer.draw(scene, fbo)
    ctx.finish()
    keys = ("first_draw", "compile", "link")
    best = {name: dict.fromkeys(keys, float("inf")) for name in (*jobs, "floor")}
    floor_scene = bench_scene(Frequency.PHONG)
    for _ in range(COMPILE_TRIES):
        for name, (renderer, scene) in jobs.items():
            renderer.forget_programs()
            start = time.perf_counter()
            stats = renderer.draw(scene, fbo)
            ctx.finish()
            first = time.perf_counter() - start
            _record(best[name], first, _warm_frame(ctx, functools.partial(
                _draw_discarding, renderer, scene, fbo)), stats.compile_seconds)
        start = time.perf_counter()
        floor = Yardstick(ctx, floor_scene, "flat_fill.frag")
        floor.draw(fbo)
        ctx.finish()
        first = time.perf_counter() - start
        _record(best["floor"], first, _warm_frame(ctx, functools.partial(floor.draw, fbo)), 0.0)
        for resource in (floor.vao, floor.prog, floor.vbo, floor.ibo):
            resource.release()
    specialised.release()
    baseline.release()
    return best


def _warm_frame(ctx: moderngl.Context, draw: Callable[[], None]) -> float:
    start = time.perf_counter()
    draw()
    ctx.finish()
    return time.perf_counter() - start


def _record(best: dict[str, float], first: float, warm: float, link: float) -> None:
    best["first_draw"] = min(best["first_draw"], first)
    best["compile"] = min(best["compile"], first - warm)
    best["link"] = min(best["link"], link)


def _compile_ms(figures: dict[str, float]) -> dict[str, float]:
    return {f"{key}_ms": value * 1e3 for key, value in figures.items()}


def _drawer(renderer: Renderer, scene: Scene, fbo: moderngl.Framebuffer) -> Callable[[], None]:
    return functools.partial(_draw_discarding, renderer, scene, fbo)


def _disk_cache_off() -> bool:
    return os.environ.get("MESA_SHADER_CACHE_DISABLE", "").lower() in ("1", "true", "yes")


def core_figures(ctx: moderngl.Context, rounds: int, frames: int) -> dict[str, Any]:
    renderer = Renderer(ctx)
    width, height = BENCH_SIZE
    target = Offscreen(ctx, width, height)
    fbo = target.framebuffer
    phong = bench_scene(Frequency.PHONG)
    gouraud = bench_scene(Frequency.GOURAUD)
    yardstick = Yardstick(ctx, phong, "yardstick_phong.frag")
    floor = Yardstick(ctx, phong, "flat_fill.frag")
    candidates: dict[str, Callable[[], None]] = {
        "lab_phong": functools.partial(_draw_discarding, renderer, phong, fbo),
        "lab_gouraud": functools.partial(_draw_discarding, renderer, gouraud, fbo),
        "yardstick_phong": lambda: yardstick.draw(fbo),
        "flat_fill": lambda: floor.draw(fbo),
    }
    best = interleaved_minimum(ctx, candidates, rounds, frames)
    renderer.release()
    for stick in (yardstick, floor):
        for resource in (stick.vao, stick.prog, stick.vbo, stick.ibo):
            resource.release()
    target.release()
    return {
        "size": f"{width}x{height}",
        "rounds": rounds,
        "frames_per_round": frames,
        "frame_ms": {k: v * 1e3 for k, v in best.items()},
        "ratios": {
            "lab_phong / yardstick_phong": best["lab_phong"] / best["yardstick_phong"],
            "lab_gouraud / flat_fill": best["lab_gouraud"] / best["flat_fill"],
            "yardstick_phong / flat_fill": best["yardstick_phong"] / best["flat_fill"],
        },
        "targets": {
            "lab_phong / yardstick_phong": 1.05,
            "lab_gouraud / flat_fill": 1.1,
        },
    }


def render_command_seconds(repeats: int = 3, env: dict[str, str] | None = None) -> float:
    """Wall time of `lightlab render PRESET` at 512x512, Python start included
    (in the user's environment: the shader disk cache as they have it)."""
    out = Path(os.environ.get("TMPDIR", "/tmp")) / f"lightlab-bench-{os.getpid()}.png"
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "app", "render", "phong-full", "-o", str(out),
             "--size", "512x512", "--force"],
            check=True, capture_output=True, env=env,
        )
        best = min(best, time.perf_counter() - start)
    out.unlink(missing_ok=True)
    return best


@dataclass(frozen=True)
class GuiBench:
    """The whole app's figures (app.gui.bench), handed in by the CLI: measure
    sits below the GUI and does not import it."""

    measure: Callable[[], dict[str, Any]]  # fps, cold start, click to frame
    format_clicks: Callable[[dict[str, Any]], list[str]]


def run_bench(rounds: int = 15, as_json: bool = False, quick: bool = False,
              gui: GuiBench | None = None,
              soak_session: Callable[[], Session] | None = None) -> int:
    """All figures; `quick` takes fewer rounds and frames (noisier, ~4x faster);
    the GUI's with `gui` (and a display, or Xvfb), the soak's with
    `soak_session` (app.state.soak_driver.ScriptedSession)."""
    user_env = dict(os.environ)
    # A first compile must compile: Mesa's on-disk shader cache would hand
    # back a program compiled by an earlier run. Read when the context is made.
    os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
    ctx = headless_context()
    frames = 5 if quick else 10
    rounds = min(rounds, 5) if quick else rounds
    results: dict[str, Any] = {
        "renderer": ctx.info["GL_RENDERER"],
        "core": core_figures(ctx, rounds, frames=frames),
        "variants": variant_figures(ctx, rounds, frames=frames),
        "render_command_s": render_command_seconds(env=user_env),
        "render_command_target_s": 1.0,
    }
    if soak_session is not None:
        results["soak"] = _soak_figures(ctx, soak_session(), quick)
    from app.grading.timing import grading_figures  # `lightlab grade`: one file's time

    results["grading"] = grading_figures(repeats=1 if quick else 2)
    from app.content.animate import bench_figures  # `lightlab animate` at 1280x720

    results["animate"] = bench_figures(ctx, frames=20 if quick else 50)
    results.update(_gui_figures(gui))
    if as_json:
        print(json.dumps(results, indent=2))
    else:
        print(format_results(results, gui.format_clicks if gui else None))
    return 0


def _soak_figures(ctx: moderngl.Context, session: Session, quick: bool) -> dict[str, Any]:
    """`lightlab soak` (app/measure/soak.py) on the bench's context: 10,000
    frames (1,000 with --quick), its verdict and the numbers it judged."""
    from app.measure.soak import FRAMES, run_soak

    r = run_soak(ctx, session, frames=FRAMES // 10 if quick else FRAMES)
    return {"frames": r.frames, "seconds": round(r.seconds, 1), "ok": r.ok,
            "gl_errors": len(r.gl_errors), "nan_frames": len(r.nan_frames),
            "replay_equal": r.replay_equal, "heap_growth_mb": round(r.growth_mb, 2),
            "growth_limit_mb": r.growth_limit_mb,
            "gl_objects_released": r.gl_live_end == r.gl_live_start,
            "rss_peak_mb": round(r.rss_peak_mb), "rss_trend_mb": round(r.rss_trend_mb, 1)}


def _gui_figures(gui: GuiBench | None) -> dict[str, Any]:
    if gui is None:
        return {}
    try:
        return {"gui": gui.measure()}
    except Exception as e:  # no display: the headless figures still stand
        return {"gui": {"skipped": str(e).splitlines()[0] if str(e) else type(e).__name__}}


def format_results(r: dict[str, Any],
                   format_clicks: Callable[[dict[str, Any]], list[str]] | None = None) -> str:
    core = r["core"]
    lines = [
        f"Lighting Lab bench on {r['renderer']}",
        f"core: default sphere, one light, {core['size']}, minimum of {core['rounds']} "
        f"interleaved rounds of {core['frames_per_round']} frames",
    ]
    for name, ms in core["frame_ms"].items():
        lines.append(f"  {name:<18} {ms:8.3f} ms/frame")
    for name, ratio in core["ratios"].items():
        target = core["targets"].get(name)
        verdict = "" if target is None else f"  (target <= {target:.2f}: "
        verdict += "" if target is None else ("met)" if ratio <= target else "MISSED)")
        lines.append(f"  {name:<30} {ratio:6.3f}{verdict}")
    if "variants" in r:
        lines.extend(format_variants(r["variants"]))
    t = r["render_command_s"]
    lines.append(
        f"lightlab render phong-full at 512x512: {t:.2f} s wall, Python start included "
        f"(target <= {r['render_command_target_s']:.1f} s: {'met' if t <= 1.0 else 'MISSED'})"
    )
    if "animate" in r:
        a = r["animate"]
        lines.append(f"lightlab animate teapot-brass --orbit-light 0 at {a['size']}, "
                     f"{a['samples']}x MSAA: {a['render_fps']:.1f} frames/s drawn, "
                     f"{a['render_and_encode_fps']:.1f} frames/s with the H.264 encode")
    gui = r.get("gui")
    if gui and "fps" in gui:
        lines.extend(format_gui(gui, format_clicks))
    if "grading" in r:  # lightlab grade: one file, its child process included
        times = ", ".join(f"{k} {v:.2f} s" for k, v in r["grading"]["one_file_s"].items())
        lines.append(f"lightlab grade, one file (child process, every scene): {times}")
    for key, value in r.items():
        if key not in ("renderer", "core", "variants", "render_command_s",
                       "render_command_target_s", "grading", "animate") \
                and not (key == "gui" and "fps" in value):
            lines.append(f"{key}: {json.dumps(value)}")
    return "\n".join(lines)


def format_gui(g: dict[str, Any],
               format_clicks: Callable[[dict[str, Any]], list[str]] | None = None) -> list[str]:
    """The whole app's figures: frames per second with the GUI, cold start."""
    w, h = g["size"]
    fps, cold = g["fps"], g["cold_start_s"]
    return [
        f"gui: the whole app on {g['preset']} with {g['lights']} lights, {w}x{h} window",
        f"  scene redrawn every frame   {fps:6.1f} fps  (target >= 60: "
        f"{'met' if fps >= 60 else 'MISSED'}; the view at its motion resolution)",
        f"  same, view at full size     {g.get('fps_full_resolution') or 0:6.1f} fps",
        f"  nothing changing            {g['fps_cached_scene']:6.1f} fps  (GUI alone, view reused)",
        *(_yardstick_lines(g) if g.get("fps_yardstick") else []),
        f"  cold start to first frame   {cold:6.2f} s    (target <= 1.5 s: "
        f"{'met' if cold <= 1.5 else 'MISSED'})",
        *(format_clicks(g["click_to_frame"])
          if format_clicks is not None and "click_to_frame" in g else []),
    ]


def _yardstick_lines(g: dict[str, Any]) -> list[str]:
    """The lab's frame beside a bare window drawing the same view texture."""
    lab_ms, bare_ms = 1e3 / g["fps_cached_scene"], 1e3 / g["fps_yardstick"]
    return [f"  yardstick: bare window      {g['fps_yardstick']:6.1f} fps  (the lab's fonts, "
            f"the same view texture, no panels)",
            f"  the GUI's own cost          {lab_ms - bare_ms:6.2f} ms/frame "
            f"({lab_ms:.2f} against {bare_ms:.2f}; lab / yardstick {lab_ms / bare_ms:.2f})"]


def format_variants(v: dict[str, Any]) -> list[str]:
    targets = v["targets"]
    lines = [
        f"variants: specialised vs all-features, sphere and floor, mixed lights, {v['size']}, "
        f"minimum of {v['rounds']} interleaved rounds of {v['frames_per_round']} frames",
        f"  first compile: compile = first draw (assemble + compile + link + draw) minus a warm "
        f"frame; link = glLinkProgram alone; shader disk cache {v['shader_disk_cache']}",
        f"  {'scene':<17} {'specialised':>11} {'all-features':>12} {'speed-up':>8}"
        f" {'compile':>9} {'link':>7}  variant",
    ]
    for name, row in v["scenes"].items():
        lines.append(
            f"  {name + ' lights':<17} {row['specialised_ms']:8.3f} ms"
            f" {row['all_features_ms']:9.3f} ms {row['speedup']:7.2f}x"
            f" {row['compile_ms']:6.1f} ms {row['link_ms']:4.1f} ms  {row['variant']}"
        )
    for f, c in v["all_features_compile"].items():
        lines.append(f"  all-features {f:<8} compile {c['compile_ms']:6.1f} ms, link "
                     f"{c['link_ms']:4.1f} ms, first draw {c['first_draw_ms']:6.1f} ms")
    floor = v["constant_colour_compile"]
    lines.append(f"  constant-colour yardstick (the driver's floor): compile "
                 f"{floor['compile_ms']:.1f} ms, first draw {floor['first_draw_ms']:.1f} ms")
    rows = v["scenes"].items()
    one = v["scenes"]["phong 1"]["speedup"]
    worst_name, worst = min(((n, r["speedup"]) for n, r in rows), key=lambda x: x[1])
    slow_name, slowest = max(((n, r["compile_ms"]) for n, r in rows), key=lambda x: x[1])
    one_target = targets["speedup_one_light_phong"]
    floor_target = targets["speedup_every_scene"]
    compile_target = targets["first_compile_ms"]
    lines += [
        f"  speed-up, phong 1 lights {one:.2f}x "
        f"(target >= {one_target:.1f}: {_verdict(one >= one_target)}",
        f"  least speed-up, {worst_name} lights {worst:.2f}x "
        f"(target >= {floor_target:.1f}: {_verdict(worst >= floor_target)}",
        f"  slowest compile, {slow_name} lights {slowest:.1f} ms "
        f"(target <= {compile_target:.0f} ms: {_verdict(slowest <= compile_target)}",
    ]
    return lines


def _verdict(met: bool) -> str:
    return "met)" if met else "MISSED)"


__all__ = ["GuiBench", "bench_scene", "core_figures", "run_bench", "variant_figures",
           "variant_scene"]


def _draw_discarding(renderer: Renderer, scene: Scene, fbo: moderngl.Framebuffer) -> None:
    """A frame to time: the draw, its statistics dropped."""
    renderer.draw(scene, fbo)
