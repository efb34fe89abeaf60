"""Teaching overlays drawn as lines in the GUI's 3D view, over the scene:
the probe's vectors N, L, V, R, H at the probed point, and the mesh's normals.
Drawn with the light glyphs' overlay program (a line has a zero normal, so it
takes its flat colour); never in screenshots or renders.
"""

from __future__ import annotations

from collections.abc import Sequence

import moderngl
import numpy as np

from app.arrays import RGB
from app.model.scene import Scene
from app.model.transforms import projection_matrix, view_direction, view_matrix
from app.render import wide_lines
from app.render.source import assemble
from app.render.uniforms import UniformWriter

# Floats per vertex: position and a zero normal (the overlay shader's layout).
_STRIDE = 6 * 4


class OverlayLines:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        vertex, fragment = assemble("overlay.vert", {}).text, assemble("overlay.frag", {}).text
        self.program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
        self.uniforms = UniformWriter(self.program, (vertex, fragment))
        self._vbo = ctx.buffer(reserve=_STRIDE * 2 * 4096, dynamic=True)
        self._vao = ctx.vertex_array(
            self.program, [(self._vbo, "3f 3f", "in_position", "in_normal")])

    def draw(self, scene: Scene, framebuffer: moderngl.Framebuffer,
             groups: Sequence[tuple[np.ndarray, RGB]], *, depth_test: bool = True,
             line_px: float = 2.0) -> None:
        """Each group: world-space segments (K, 2, 3) in one colour, drawn as
        quads `line_px` wide in the framebuffer's pixels (app.render.wide_lines).

        depth_test=False for the probe's arrows: they start on the surface and
        would be half hidden by it at grazing angles; the normals are tested,
        so the back of an object does not show through."""
        framebuffer.use()
        self.ctx.enable_only(moderngl.DEPTH_TEST if depth_test else moderngl.NOTHING)
        width, height = framebuffer.size
        cam = scene.camera
        view_proj = projection_matrix(cam, width / max(height, 1)) @ view_matrix(cam)
        # The quads' corners come in NDC: identity matrices.
        self.uniforms.write("u_view_proj", np.eye(4))
        self.uniforms.write("u_view_dir", view_direction(cam))
        self.uniforms.write("u_model", np.eye(4))
        for segments, colour in groups:
            points = wide_lines.quads(segments, view_proj, (width, height), line_px)
            if len(points) == 0:
                continue
            data = np.hstack([points, np.zeros_like(points)]).astype("f4").tobytes()
            if len(data) > self._vbo.size:
                self._vbo.orphan(len(data))
            self._vbo.write(data)
            self.uniforms.write("u_color", colour)
            self._vao.render(moderngl.TRIANGLES, vertices=len(points))

    def release(self) -> None:
        for obj in (self._vao, self._vbo, self.program):
            obj.release()
