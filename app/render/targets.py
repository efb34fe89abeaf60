"""Offscreen render targets and the frame timer: the GL objects that measuring
code draws into, created and released in one place.

The interface (agreed for issue 14): `Offscreen(ctx, w, h, *, dtype="u8",
samples=0, texture=False)` with `.framebuffer`, `.texture`, `.read()`,
`.release()`, and `FrameTimer`. `resolve()` copies a multisampled frame into
its single-sample resolve: part of an MSAA frame's cost, so timing calls it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import moderngl
import numpy as np

# A timer query's "no result" (all ones in 32 bits), seen on llvmpipe for the
# first query of a context; never a real frame time.
BAD_QUERY_NS = 0xFFFFFFFF


class Offscreen:
    """A colour + depth target, multisampled when asked (`samples` > 1), with
    its single-sample resolve; the resolve's colour is a texture with
    `texture=True` (to show or sample it), a renderbuffer otherwise."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, *,
                 dtype: Literal["u8", "f32"] = "u8", samples: int = 0,
                 texture: bool = False) -> None:
        self.ctx, self.width, self.height, self.dtype = ctx, width, height, dtype
        gl_dtype = "f1" if dtype == "u8" else "f4"
        size = (width, height)
        self.texture: moderngl.Texture | None = (
            ctx.texture(size, 4, dtype=gl_dtype) if texture else None)
        colour = self.texture if self.texture is not None else ctx.renderbuffer(
            size, 4, dtype=gl_dtype)
        self._resolve = ctx.framebuffer(color_attachments=[colour],
                                        depth_attachment=ctx.depth_renderbuffer(size))
        self.framebuffer = self._resolve
        if samples > 1:
            self.framebuffer = ctx.framebuffer(
                color_attachments=[ctx.renderbuffer(size, 4, samples=samples, dtype=gl_dtype)],
                depth_attachment=ctx.depth_renderbuffer(size, samples=samples),
            )

    def resolve(self) -> None:
        """Copy the multisampled frame into the resolve (nothing without MSAA)."""
        if self.framebuffer is not self._resolve:
            self.ctx.copy_framebuffer(self._resolve, self.framebuffer)

    def read(self) -> np.ndarray:
        """The frame, resolved, as an (H, W, 3) array, top row first."""
        self.resolve()
        gl_dtype = "f1" if self.dtype == "u8" else "f4"
        raw = self._resolve.read(components=3, dtype=gl_dtype)
        img = np.frombuffer(raw, dtype=np.uint8 if self.dtype == "u8" else np.float32)
        # GL's rows run bottom to top; images run top to bottom.
        return img.reshape(self.height, self.width, 3)[::-1].copy()

    def release(self) -> None:
        fbos = {id(self.framebuffer): self.framebuffer, id(self._resolve): self._resolve}
        bound = self.ctx.fbo
        if bound is not None and any(bound.glo == fbo.glo for fbo in fbos.values()):
            # moderngl binds the framebuffer last used back when it creates the
            # next one; a deleted name there is GL_INVALID_OPERATION in a core
            # profile. Bind the default framebuffer first: name 0 always exists.
            self.ctx.detect_framebuffer(0).use()
        for fbo in fbos.values():
            for attachment in (*fbo.color_attachments, fbo.depth_attachment):
                if attachment is not None:
                    attachment.release()
            fbo.release()


class FrameTimer:
    """GL_TIME_ELAPSED around a frame: `timer.time(draw)` draws and waits for
    the GPU to finish it: its nanoseconds, or None where the query has no
    result. One query object serves many frames: moderngl cannot delete one."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self._query = ctx.query(time=True)

    def time(self, frame: Callable[[], None]) -> int | None:
        with self._query:
            frame()
        ns = int(self._query.elapsed)  # blocks until the GPU has finished the frame
        return None if ns == BAD_QUERY_NS else ns
