"""GPU time per frame, interleaved over every point of the sweep."""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

from app.measure.report.sweep import (
    Point,
    SweepConfig,
)
from app.model.scene import (
    Frequency,
    Scene,
    SpecularModel,
)
from app.progress import progress
from app.render.renderer import Renderer
from app.render.targets import FrameTimer, Offscreen

TimingKey = tuple[str, int, Frequency, SpecularModel, int, int, int, str]


def timing_key(p: Point) -> TimingKey:
    """What a frame's cost depends on; not the exponent, which is a uniform:
    every n runs the same program, so each key is timed once, at its first n."""
    return (p.mesh, p.resolution, p.frequency, p.model, p.width, p.height, p.msaa, p.shader)


@dataclass(frozen=True)
class Timing:
    runs: int
    gpu_ms: tuple[float, ...]  # timer-query results of the N counted frames
    wall_ms: tuple[float, ...]  # the same frames by the CPU clock, waiting for the result

    @property
    def gpu_min(self) -> float:
        return min(self.gpu_ms) if self.gpu_ms else math.nan

    @property
    def gpu_median(self) -> float:
        return statistics.median(self.gpu_ms) if self.gpu_ms else math.nan

    @property
    def wall_min(self) -> float:
        return min(self.wall_ms)

    @property
    def wall_median(self) -> float:
        return statistics.median(self.wall_ms)


def timed_frame(target: Offscreen, renderer: Renderer, scene: Scene) -> Callable[[], None]:
    """One frame into an RGBA8 target (the on-screen format), with its MSAA
    resolve: the resolve is part of an MSAA frame's cost."""
    def frame() -> None:
        renderer.draw(scene, target.framebuffer)
        target.resolve()
    return frame


def time_interleaved(timer: FrameTimer, frames: dict[TimingKey, Callable[[], None]],
                     config: SweepConfig, label: str) -> dict[TimingKey, Timing]:
    """Each frame's GPU time by a GL_TIME_ELAPSED query around it, in
    `config.rounds` interleaved rounds of one frame of every point, after
    `config.warmup` uncounted rounds. Interleaving spreads a slow spell of this
    shared machine over all points instead of ruining the few that were
    running (app.measure.timing does the same for the bench)."""
    for _ in range(config.warmup):
        for frame in frames.values():
            timer.measure(frame)  # waits: no warm-up frame overlaps a counted one
    gpu: dict[TimingKey, list[float]] = {k: [] for k in frames}
    wall: dict[TimingKey, list[float]] = {k: [] for k in frames}
    for _ in progress(range(config.rounds), config.rounds, label):
        for key, frame in frames.items():
            t0 = time.perf_counter()
            ns = timer.measure(frame)  # waits for the GPU to finish the frame
            wall[key].append((time.perf_counter() - t0) * 1e3)
            if ns is not None:
                gpu[key].append(ns / 1e6)
    return {k: Timing(len(wall[k]), tuple(gpu[k]), tuple(wall[k])) for k in frames}
