"""glBlendColor, which moderngl does not expose, for per-channel transmission.

A transmissive object is blended as src (1 - t) + dst t with t an RGB
colour: glBlendFunc(GL_ONE_MINUS_CONSTANT_COLOR, GL_CONSTANT_COLOR) with the
blend colour t. The call goes through the GL dispatch library, which routes it
to whatever context is current (EGL headless, GLX in the window).
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from functools import cache

GL_CONSTANT_COLOR = 0x8001
GL_ONE_MINUS_CONSTANT_COLOR = 0x8002
_LIBRARIES = ("libOpenGL.so.0", "libGL.so.1", "libGL.so")


@cache
def _gl_blend_color() -> Callable[[float, float, float, float], None]:
    for name in _LIBRARIES:
        try:
            fn = ctypes.CDLL(name).glBlendColor
        except (OSError, AttributeError):
            continue
        fn.argtypes = [ctypes.c_float] * 4
        fn.restype = None
        return fn
    raise RuntimeError("glBlendColor not found in libOpenGL or libGL (apt-get install libopengl0)")


def set_blend_color(r: float, g: float, b: float, a: float = 1.0) -> None:
    _gl_blend_color()(r, g, b, a)
