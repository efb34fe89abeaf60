"""OpenGL contexts: a standalone EGL one for headless work.

The GUI makes its own (a window's); everything else renders offscreen through
EGL and never needs a display.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import moderngl

GL_REQUIRED = 330


class NoOpenGLError(RuntimeError):
    """No usable OpenGL 3.3: the message says what is missing and what provides it."""


# One headless context per process. A second standalone EGL context becomes
# the current one, and a Renderer still holding the first then draws through
# whatever is current: GL errors at best, a crash in llvmpipe at worst (seen
# when a test ran `lightlab render` in-process beside the session's context).
_SHARED: list[moderngl.Context] = []


def headless_context() -> moderngl.Context:
    """The process's headless context, made on first use; never release it."""
    if _SHARED:
        return _SHARED[0]
    try:
        # (moderngl's stub types `backend` as a dict: it is the string glcontext takes.)
        ctx = moderngl.create_standalone_context(
            backend="egl", require=GL_REQUIRED)  # type: ignore[arg-type]
    except Exception as e:  # glcontext raises bare Exceptions for a missing libEGL
        raise NoOpenGLError(
            "no headless OpenGL 3.3 through EGL "
            f"({str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__}); "
            "install Mesa's EGL and llvmpipe: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri"
        ) from None
    _SHARED.append(ctx)
    return ctx


@contextmanager
def as_if_first_use() -> Iterator[None]:
    """Within the block, headless_context() behaves as in a fresh process.

    For tests of the first-use path (no libEGL, a Mesa below 3.3) in a process
    that already holds its context; the held context is put back afterwards,
    never released. A context made inside the block is dropped (not released).
    """
    held = list(_SHARED)
    _SHARED.clear()
    try:
        yield
    finally:
        _SHARED[:] = held


def window_context() -> moderngl.Context:
    """moderngl on the context current in this thread (the GUI's window)."""
    return moderngl.create_context()
