"""One GLSL function evaluated on chosen inputs, on the GPU: a fragment per
case, the arguments read from a float texture, the results read back as
float32 (shaders/probe.frag; app.grading.probes chooses the cases). GL only."""

from __future__ import annotations

from collections.abc import Mapping

import moderngl
import numpy as np


def evaluate(ctx: moderngl.Context, vertex: str, fragment: str, args: np.ndarray,
             uniforms: Mapping[str, float] | None = None) -> np.ndarray:
    """`args`: (rows, cases, 4) float32, row r the r-th argument of each case.
    Returns (cases, 4) float32: what the fragment wrote for each case."""
    rows, cases, _ = args.shape
    # Bound again before ours is released: moderngl rebinds the framebuffer it
    # last used when it makes the next one, and a deleted one is GL_INVALID_OPERATION.
    bound: moderngl.Framebuffer | None = ctx.fbo  # None in a fresh context (stubs say never)
    previous = bound if bound is not None else ctx.detect_framebuffer(0)
    program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
    inputs = ctx.texture((cases, rows), 4, data=np.ascontiguousarray(args, np.float32).tobytes(),
                         dtype="f4")
    inputs.filter = (moderngl.NEAREST, moderngl.NEAREST)
    output = ctx.texture((cases, 1), 4, dtype="f4")
    framebuffer = ctx.framebuffer([output])
    vao = ctx.vertex_array(program, [])  # the triangle comes from gl_VertexID
    try:
        framebuffer.use()
        ctx.viewport = (0, 0, cases, 1)
        ctx.enable_only(moderngl.NOTHING)
        inputs.use(0)
        for name, value in {"u_inputs": 0, **(uniforms or {})}.items():
            member = program.get(name, None)  # one the function does not read is compiled away
            if isinstance(member, moderngl.Uniform):
                member.value = value
        vao.render(moderngl.TRIANGLES, vertices=3)
        data = np.frombuffer(output.read(), dtype=np.float32).reshape(cases, 4).copy()
    finally:
        previous.use()
        for obj in (vao, framebuffer, output, inputs, program):
            obj.release()
    return data
