"""Render options checked against the machine before anything is allocated.

`--samples` must be one the context supports (GL_MAX_SAMPLES), each side of
`--size` at most the largest renderbuffer and viewport (GL_MAX_RENDERBUFFER_SIZE,
GL_MAX_VIEWPORT_DIMS), and the memory one offscreen render needs (colour and
depth for the resolve and each sample, the read-back and the picture) within
MEMORY_BUDGET. Each failure is one line naming the limit.
"""

from __future__ import annotations

from typing import Protocol

MEMORY_BUDGET = 1 << 30  # 1 GiB for one render: 8192x8192 without MSAA fits
# Bytes per pixel: colour RGBA8 + depth24/stencil8, per buffer.
_TARGET_BYTES = 4 + 4
# The RGBA read-back and the RGB picture made from it.
_READ_BYTES = 4 + 3


class OptionError(ValueError):
    """An option the machine cannot honour: one line, exit status 2."""


class _Context(Protocol):
    @property
    def info(self) -> dict[str, object]: ...


def render_bytes(width: int, height: int, samples: int) -> int:
    buffers = 1 + (samples if samples > 1 else 0)
    return width * height * (_TARGET_BYTES * buffers + _READ_BYTES)


def check_render(ctx: _Context, width: int, height: int, samples: int) -> None:
    info = ctx.info
    renderer = str(info.get("GL_RENDERER", "this OpenGL"))
    max_samples = int(str(info.get("GL_MAX_SAMPLES", 0)))
    if samples < 0 or samples > max(max_samples, 1):
        raise OptionError(f"--samples {samples}: {renderer} supports 0 ... {max_samples} "
                          "(GL_MAX_SAMPLES)")
    if samples > 1 and samples & (samples - 1):  # moderngl refuses others: "invalid"
        raise OptionError(f"--samples {samples}: expected 0, 1 or a power of two "
                          f"(2, 4, ... up to {max_samples})")
    largest = int(str(info.get("GL_MAX_RENDERBUFFER_SIZE", 0)))
    viewport = info.get("GL_MAX_VIEWPORT_DIMS", (largest, largest))
    vw, vh = viewport if isinstance(viewport, tuple) else (largest, largest)
    if width > min(largest, int(vw)) or height > min(largest, int(vh)):
        raise OptionError(f"--size {width}x{height}: {renderer} draws at most "
                          f"{min(largest, int(vw))}x{min(largest, int(vh))} "
                          "(GL_MAX_RENDERBUFFER_SIZE, GL_MAX_VIEWPORT_DIMS)")
    need = render_bytes(width, height, samples)
    if need > MEMORY_BUDGET:
        raise OptionError(f"--size {width}x{height} --samples {samples}: needs "
                          f"{need / (1 << 20):.0f} MiB; the budget for one render is "
                          f"{MEMORY_BUDGET >> 20} MiB (fewer samples or a smaller size)")
