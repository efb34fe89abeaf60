"""The soak: a long scripted session through the GUI's own state machinery.

A seeded script (a Session: app.state.soak_driver.ScriptedSession, handed in by
the CLI) plays a classroom session against `AppState` (the object the GUI's
panels edit) without a window: slider drags (one undo step per drag, as in the
GUI), lights added, removed and switched off, shading frequency changes, preset
switches, undo and redo, screenshots. Every frame the real
Renderer draws the scene into an offscreen view on an EGL context, as the
GUI's viewport does, and checks:

- no GL error after any frame;
- no NaN or infinity: every few frames an unclamped float image of the scene,
  and the scene itself stays one the preset loader accepts;
- memory, three ways (docs/robustness.md says why): the lab's own heap
  (Python objects and numpy arrays, traced by tracemalloc) after a warm-up
  against the end must grow by at most GROWTH_LIMIT_MB; the live GL objects
  (counted by name with glIsProgram, glIsBuffer...) must be back to where
  they started once the renderer is released; the caches never hold more
  than their bounds. The resident set is reported too (peak, and its trend),
  but not judged to 5 MB: llvmpipe's own bounded caches move it by tens of
  MB from one moment to the next, with no trend;
- the final state equals the replay: every edit the script applied is
  recorded as data, replayed on a fresh AppState, and the two must agree
  (scene, undo and redo stacks, document), so nothing drawing or saving
  did touched the state behind the edits' back.

`lightlab soak` runs it (10,000 frames by default); `lightlab bench` includes
it; tests/test_soak.py runs a shorter session.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import json
import math
import os
import random
import tempfile
import time
import tracemalloc
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Protocol

import moderngl
import numpy as np

from app.model.scene import Scene
from app.render.renderer import Renderer
from app.render.targets import Offscreen
from app.scenefiles import presets
from app.scenefiles.images import save_png

FRAMES = 10_000
GROWTH_LIMIT_MB = 5.0
VIEW = (256, 192)  # the offscreen "3D view" drawn every frame
NAN_EVERY = 25  # frames between unclamped float checks
VALID_EVERY = 50  # frames between loader round trips of the scene
# A step is plain data: (kind, *arguments), e.g. ("screenshot", width, height).
Op = tuple[Any, ...]


class Session(Protocol):
    """The scripted session the soak draws (app.state.soak_driver.ScriptedSession,
    handed in by the CLI: measure sits below the GUI)."""

    @property
    def scene(self) -> Scene: ...

    def step(self, rng: random.Random) -> Op:
        """Pick the next edit and apply it; ("screenshot", w, h) asks for a shot."""
        ...

    def replay_equal(self) -> bool:
        """The recorded edits, replayed on a fresh state, give the same state."""
        ...


@dataclass
class SoakResult:
    frames: int
    seconds: float
    seed: int
    gl_errors: list[str] = field(default_factory=list)
    nan_frames: list[int] = field(default_factory=list)
    invalid_scenes: list[str] = field(default_factory=list)
    warmup_frames: int = 0
    # The lab's heap (tracemalloc) after the warm-up and at the end.
    heap_after_warmup_mb: float = 0.0
    heap_end_mb: float = 0.0
    growth_mb: float = 0.0  # heap_end - heap_after_warmup: the figure judged
    # Live GL objects by kind, before the first draw and after the release.
    gl_live_start: dict[str, int] | None = None
    gl_live_end: dict[str, int] | None = None
    # The resident set: peak, trimmed samples every 100 frames, and the
    # least-squares trend of those samples over the frames after the warm-up.
    rss_start_mb: float = 0.0
    rss_end_mb: float = 0.0
    rss_peak_mb: float = 0.0
    rss_trend_mb: float = 0.0
    gl_objects_end: dict[str, int] = field(default_factory=dict)
    gl_objects_max: dict[str, int] = field(default_factory=dict)
    variants_seen: int = 0
    ops: dict[str, int] = field(default_factory=dict)
    replay_equal: bool = False
    growth_limit_mb: float = GROWTH_LIMIT_MB
    rss_trace_mb: list[float] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return (not self.gl_errors and not self.nan_frames and not self.invalid_scenes
                and self.growth_mb <= self.growth_limit_mb and self.replay_equal
                and self.gl_live_end == self.gl_live_start)

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["ok"] = self.ok
        d["gl_errors"] = d["gl_errors"][:10]
        d["nan_frames"] = d["nan_frames"][:10]
        d["invalid_scenes"] = d["invalid_scenes"][:3]
        return d


# ---------------------------------------------------------------- the run


def rss_mb(trim: bool = True) -> float:
    """The resident set of this process, from /proc (Linux).

    With `trim`, glibc first hands its free lists back to the system
    (malloc_trim), so the figure is what is held, not what the allocator
    keeps around after a 4K screenshot's buffers were freed."""
    gc.collect()
    if trim:
        _malloc_trim()
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
    except (OSError, ValueError, IndexError):
        return math.nan
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def _malloc_trim() -> None:
    # Not glibc: no trim, and the figure includes the allocator's free lists.
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)


_GL_KINDS = ("Program", "Shader", "Buffer", "VertexArray", "Framebuffer", "Renderbuffer",
             "Texture", "Query")
# Mesa hands out the lowest free name of each kind, so live names stay small.
_GL_NAMES_SCANNED = 1 << 14


def live_gl_objects() -> dict[str, int] | None:
    """How many GL objects of each kind exist in the current context, by
    asking glIsX of every name up to _GL_NAMES_SCANNED (None where the
    dispatch library cannot be loaded)."""
    try:
        gl = ctypes.CDLL("libOpenGL.so.0")
        probes = {kind: getattr(gl, f"glIs{kind}") for kind in _GL_KINDS}
    except (OSError, AttributeError):
        return None
    # A deleted program still in use stays alive (flagged for deletion, with
    # its shaders) until another is used: unbind it, or the last program
    # drawn with would count as a leak.
    gl.glUseProgram(0)
    counts = {}
    for kind, probe in probes.items():
        probe.restype = ctypes.c_ubyte
        counts[kind.lower()] = sum(1 for name in range(1, _GL_NAMES_SCANNED) if probe(name))
    return counts


def _heap_mb() -> float:
    gc.collect()
    return tracemalloc.get_traced_memory()[0] / 2**20


def _release(*renderers: Renderer) -> None:
    for r in renderers:
        r.release()  # usable again: everything is made afresh on the next draw
    # llvmpipe frees a deleted object once the draws using it are done.
    for r in renderers:
        r.ctx.finish()


def _trend(samples: list[tuple[int, float]], frames: int) -> float:
    """The least-squares slope of (frame, MB) times the frames it spans."""
    if len(samples) < 3:
        return 0.0
    x = np.array([f for f, _ in samples], dtype=float)
    y = np.array([v for _, v in samples], dtype=float)
    slope = float(np.polyfit(x, y, 1)[0])
    return slope * frames


def run_soak(ctx: moderngl.Context, session: Session, frames: int = FRAMES, seed: int = 0,
             shot_dir: Path | None = None, warmup: int | None = None) -> SoakResult:
    """Play `frames` frames of the scripted session; see the module's docstring."""
    rng = random.Random(seed)
    renderer = Renderer(ctx)
    # The NaN check draws unclamped through the all-features baseline (one
    # program per frequency): a specialised unclamped program per variant
    # would double the programs the session compiles.
    checker = Renderer(ctx, specialise=False)
    ops: Counter[str] = Counter()
    result = SoakResult(frames=frames, seconds=0.0, seed=seed)
    # The warm-up: the first tenth of the session (every preset and most
    # variants met once, the allocators at their working size); the growth
    # is measured from there to the end.
    if warmup is None:
        warmup = max(frames // 10, 20)
    result.warmup_frames = warmup = min(warmup, frames)
    variants: set[object] = set()
    maxima: Counter[str] = Counter()
    trace: list[tuple[int, float]] = []
    tracing = tracemalloc.is_tracing()
    if not tracing:
        tracemalloc.start()
    result.gl_live_start = live_gl_objects()
    view = Offscreen(ctx, *VIEW, texture=True)  # as the GUI's view: a texture to show
    result.rss_start_mb = result.rss_peak_mb = rss_mb()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(dir=shot_dir) as tmp:
        shot = Path(tmp) / "soak-shot.png"
        for frame in range(frames):
            op = session.step(rng)
            ops[op[0]] += 1
            scene = session.scene
            if op[0] == "screenshot":
                save_png(shot, renderer.render_image(scene, op[1], op[2]), scene)
            stats = renderer.draw(scene, view.framebuffer)
            variants.add(stats.variant)
            if frame % NAN_EVERY == 0:
                image = checker.render_image(scene, 32, 24, dtype="f32", clamp=False)
                if not np.isfinite(image).all():
                    result.nan_frames.append(frame)
            if frame % VALID_EVERY == 0:
                try:
                    presets.loads(presets.dumps(scene), f"soak frame {frame}")
                except presets.PresetError as e:
                    result.invalid_scenes.append(str(e))
            error = ctx.error
            if error != "GL_NO_ERROR":
                result.gl_errors.append(f"frame {frame} after {op[0]}: {error}")
            for name, count in renderer.gl_objects().items():
                maxima[name] = max(maxima[name], count)
            if frame + 1 == warmup:
                result.heap_after_warmup_mb = _heap_mb()
            if frame % 100 == 99:
                result.rss_peak_mb = max(result.rss_peak_mb, rss_mb(trim=False))
                rss = rss_mb()
                result.rss_trace_mb.append(round(rss, 1))
                if frame >= warmup:
                    trace.append((frame, rss))
    result.seconds = time.perf_counter() - start
    result.heap_end_mb = _heap_mb()
    result.growth_mb = result.heap_end_mb - result.heap_after_warmup_mb
    result.rss_trend_mb = _trend(trace, frames - warmup)
    result.gl_objects_end = renderer.gl_objects()
    result.gl_objects_max = dict(maxima)
    result.variants_seen = len(variants)
    result.ops = dict(ops)
    result.replay_equal = session.replay_equal()
    view.release()
    _release(renderer, checker)
    result.rss_end_mb = rss_mb()
    result.gl_live_end = live_gl_objects()
    if not tracing:
        tracemalloc.stop()
    return result


def format_result(r: SoakResult) -> str:
    verdict = "met" if r.ok else "MISSED"
    lines = [
        f"soak: {r.frames} frames in {r.seconds:.1f} s (seed {r.seed}), {verdict}",
        f"  GL errors: {len(r.gl_errors)}; frames with NaN: {len(r.nan_frames)}; "
        f"invalid scenes: {len(r.invalid_scenes)}; replay equal: {r.replay_equal}",
        f"  the lab's heap: {r.heap_after_warmup_mb:.2f} MB after {r.warmup_frames} warm-up "
        f"frames, {r.heap_end_mb:.2f} MB at the end: growth {r.growth_mb:+.2f} MB "
        f"(limit {r.growth_limit_mb:g} MB)",
        f"  live GL objects before: {json.dumps(r.gl_live_start)}; after release: "
        f"{json.dumps(r.gl_live_end)}",
        f"  cache objects most at once: {json.dumps(r.gl_objects_max)}; "
        f"variants drawn: {r.variants_seen}",
        f"  resident set: {r.rss_start_mb:.0f} MB at the start, peak {r.rss_peak_mb:.0f} MB, "
        f"{r.rss_end_mb:.0f} MB after release; trend after the warm-up "
        f"{r.rss_trend_mb:+.1f} MB (samples {min(r.rss_trace_mb, default=0):.0f} ... "
        f"{max(r.rss_trace_mb, default=0):.0f} MB)",
        f"  ops: {json.dumps(r.ops, sort_keys=True)}",
    ]
    lines += [f"  {e}" for e in r.gl_errors[:5]]
    return "\n".join(lines)


def run_command(session: Session, frames: int = FRAMES, seed: int = 0,
                as_json: bool = False) -> int:
    from app.render.context import headless_context

    result = run_soak(headless_context(), session, frames=frames, seed=seed)
    print(json.dumps(result.as_dict(), indent=2) if as_json else format_result(result))
    return 0 if result.ok else 1
