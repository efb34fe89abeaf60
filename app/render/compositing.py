"""The split view's compositing pass: two images of the same view drawn by
Renderer.draw (two shading settings), shown divided by a vertical line, or as
their amplified difference clip(gain |A - B|), the GPU twin of
app.teaching.termviews.amplified_difference. GL only; the GUI owns the textures.
"""

from __future__ import annotations

import moderngl

from app.render.source import assemble
from app.render.uniforms import UniformWriter


class Compositor:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        vertex, fragment = assemble("composite.vert", {}).text, assemble("composite.frag", {}).text
        self.program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
        self.uniforms = UniformWriter(self.program, (vertex, fragment))
        # No attributes: the vertex shader makes its triangle from gl_VertexID.
        self._vao = ctx.vertex_array(self.program, [])

    def draw(self, a: moderngl.Texture, b: moderngl.Texture, framebuffer: moderngl.Framebuffer,
             *, split_px: float, difference: bool = False, gain: float = 8.0) -> None:
        """Fill `framebuffer` (the size of both textures) with A | B or the difference."""
        framebuffer.use()
        self.ctx.enable_only(moderngl.NOTHING)
        # The overlays drawn after this test against a cleared depth: the
        # composite has no single depth, so they show on top.
        framebuffer.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        a.use(0)
        b.use(1)
        self.uniforms.write_int("u_a", 0)
        self.uniforms.write_int("u_b", 1)
        self.uniforms.write("u_split", float(split_px))
        self.uniforms.write("u_gain", float(gain))
        self.uniforms.write_int("u_difference", int(difference))
        self._vao.render(moderngl.TRIANGLES, vertices=3)

    def release(self) -> None:
        self._vao.release()
        self.program.release()
