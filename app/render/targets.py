"""Render targets: every framebuffer, texture and timer query the lab makes.

moderngl remembers the framebuffer last used and binds it back after it
creates the next one; if that framebuffer has been released since, the dead
name is GL_INVALID_OPERATION (the "new Renderer after releasing one" bug).
`_forget_released_binding` is the one guard against it: every target here
calls it before it creates GL objects and again before it releases its own.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Literal

import moderngl
import numpy as np

PixelType = Literal["u8", "f32"]


def _forget_released_binding(ctx: moderngl.Context,
                             releasing: tuple[moderngl.Framebuffer, ...] = ()) -> None:
    """Bind the default framebuffer (name 0 always exists) where the one
    bound now is dead, or is one of `releasing`, about to die."""
    bound: moderngl.Framebuffer | None = ctx.fbo  # None before any bind, whatever the stub says
    if bound is None:
        return
    if isinstance(bound.mglo, moderngl.InvalidObject) or any(
            bound.glo == fbo.glo for fbo in releasing):
        ctx.detect_framebuffer(0).use()


@contextmanager
def keep_binding(ctx: moderngl.Context) -> Iterator[None]:
    """Give back the framebuffer binding (and its viewport) found on entry:
    hello_imgui draws ImGui into the window's framebuffer after the view."""
    previous = ctx.detect_framebuffer()
    try:
        yield
    finally:
        previous.use()


def _release_framebuffer(fbo: moderngl.Framebuffer) -> None:
    for attachment in (*fbo.color_attachments, fbo.depth_attachment):
        if attachment is not None:
            attachment.release()
    fbo.release()


class Offscreen:
    """A colour + depth framebuffer, multisampled when asked, with a resolve.

    `dtype` "u8" is RGBA8, "f32" RGBA32F. With `texture=True` the resolved
    colour is a texture (`.texture`, NEAREST-filtered) that ImGui or a shader
    can sample; otherwise a renderbuffer and `.texture` is None. Draw into
    `.framebuffer`; `.read()` resolves and reads back (height, width, 3),
    top row first."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, *,
                 dtype: PixelType = "u8", samples: int = 0, texture: bool = False) -> None:
        if dtype not in ("u8", "f32"):
            raise ValueError(f"Offscreen dtype must be 'u8' or 'f32', not {dtype!r}")
        _forget_released_binding(ctx)
        self.ctx = ctx
        self.dtype: PixelType = dtype
        self.width, self.height = width, height
        gl_dtype = "f1" if dtype == "u8" else "f4"
        size = (width, height)
        self.texture: moderngl.Texture | None = None
        colour: moderngl.Texture | moderngl.Renderbuffer
        if texture:
            self.texture = colour = ctx.texture(size, 4, dtype=gl_dtype)
            colour.filter = (moderngl.NEAREST, moderngl.NEAREST)
        else:
            colour = ctx.renderbuffer(size, 4, dtype=gl_dtype)
        self._resolve = ctx.framebuffer(color_attachments=[colour],
                                        depth_attachment=ctx.depth_renderbuffer(size))
        if samples > 1:
            self.framebuffer = ctx.framebuffer(
                color_attachments=[ctx.renderbuffer(size, 4, samples=samples, dtype=gl_dtype)],
                depth_attachment=ctx.depth_renderbuffer(size, samples=samples),
            )
        else:
            self.framebuffer = self._resolve
        texel = 4 if dtype == "u8" else 16
        # Colour + depth (24/8) of the resolve, and again per sample if multisampled.
        self.nbytes = width * height * (texel + 4) * (1 + (samples if samples > 1 else 0))

    @property
    def size(self) -> tuple[int, int]:
        return (self.width, self.height)

    def resolve(self) -> None:
        """Copy the multisampled draw into the resolve (a no-op without samples)."""
        if self.framebuffer is not self._resolve:
            self.ctx.copy_framebuffer(self._resolve, self.framebuffer)

    def read(self) -> np.ndarray:
        self.resolve()
        gl_dtype = "f1" if self.dtype == "u8" else "f4"
        raw = self._resolve.read(components=3, dtype=gl_dtype)
        img = np.frombuffer(raw, dtype=np.uint8 if self.dtype == "u8" else np.float32)
        # GL's rows run bottom to top; images run top to bottom.
        return img.reshape(self.height, self.width, 3)[::-1].copy()

    def release(self) -> None:
        fbos = {id(self.framebuffer): self.framebuffer, id(self._resolve): self._resolve}
        _forget_released_binding(self.ctx, tuple(fbos.values()))
        for fbo in fbos.values():
            _release_framebuffer(fbo)


class ViewTarget:
    """The GUI view's texture + depth + framebuffer triple, remade only when
    its size changes (`ensure`); the texture is what ImGui shows."""

    def __init__(self, ctx: moderngl.Context, *, smooth: bool = False) -> None:
        self.ctx = ctx
        # NEAREST keeps a full-size frame's pixels; a reduced motion frame is
        # shown stretched, and LINEAR (`smooth`) hides its blocks.
        self.smooth = smooth
        self._target: Offscreen | None = None

    @property
    def texture(self) -> moderngl.Texture | None:
        return self._target.texture if self._target is not None else None

    @property
    def framebuffer(self) -> moderngl.Framebuffer | None:
        return self._target.framebuffer if self._target is not None else None

    @property
    def size(self) -> tuple[int, int]:
        return self._target.size if self._target is not None else (0, 0)

    def ensure(self, width: int, height: int) -> bool:
        """Make the target this size; True when it was (re)made."""
        if self._target is not None and self._target.size == (width, height):
            return False
        self.release()
        self._target = Offscreen(self.ctx, width, height, texture=True)
        if self.smooth and self._target.texture is not None:
            self._target.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        return True

    def release(self) -> None:
        if self._target is not None:
            self._target.release()
            self._target = None


def image_texture(ctx: moderngl.Context, image: np.ndarray) -> moderngl.Texture:
    """An RGB uint8 image (height, width, 3, top row first) as a texture, its
    rows in GL's bottom-to-top order, NEAREST-filtered (pixels stay pixels)."""
    h, w = image.shape[:2]
    data = np.ascontiguousarray(image[::-1], dtype=np.uint8).tobytes()
    texture = ctx.texture((w, h), 3, data)
    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
    return texture


# A timer query's "no result" (all ones in 32 bits), seen on llvmpipe for the
# first query of a context; never a real frame time.
BAD_QUERY_NS = 0xFFFFFFFF


class FrameTimer:
    """A GL time-elapsed query. `time()` wraps the GPU work to be timed; the
    result is read later (`elapsed_ms`), so that the reader need not wait for
    the GPU at once (the GUI reads it one frame late, after the swap)."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self._query = ctx.query(time=True)
        self.pending = False

    @contextmanager
    def time(self) -> Iterator[None]:
        with self._query:
            yield
        self.pending = True

    def measure(self, frame: Callable[[], None]) -> int | None:
        """Draw `frame` and wait for the GPU to finish it: its nanoseconds, or
        None where the query has no result (llvmpipe's first query of a
        context reads all ones)."""
        with self._query:
            frame()
        ns = int(self._query.elapsed)  # blocks until the GPU has finished the frame
        return None if ns == BAD_QUERY_NS else ns

    @property
    def elapsed_ms(self) -> float:
        """The last timed span's GPU time (waits for the GPU if it is still busy)."""
        self.pending = False
        return float(self._query.elapsed) / 1e6

    def release(self) -> None:
        # moderngl 5's Query has no release of its own; its mglo may.
        release = getattr(self._query.mglo, "release", None)
        if release is not None:
            release()
