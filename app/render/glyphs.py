"""Light glyphs drawn over the scene in the GUI's 3D view.

A point light is a small sphere in its colour, a directional light an arrow
along its direction (placed upstream of the camera's target), a spot a cone
whose opening is its cutoff. They are drawn after Renderer.draw into the same
framebuffer, depth-tested against the scene, and never into screenshots or
renders (those go through Renderer.render_image only).
"""

from __future__ import annotations

import itertools
import math

import moderngl
import numpy as np

from app.arrays import unit_or
from app.geometry import meshes
from app.model.scene import Light, LightType, Scene
from app.model.transforms import projection_matrix, view_direction, view_matrix
from app.render import wide_lines
from app.render.source import assemble
from app.render.uniforms import UniformWriter

SPHERE_RADIUS = 0.08
ARROW_LENGTH = 0.9
ARROW_DISTANCE = 1.6  # from the camera's target, against the light's travel
CONE_LENGTH = 0.7
CONE_SEGMENTS = 24
MAX_DRAWN_CUTOFF = 80.0  # a 90-degree "cone" is a plane: draw it as 80
LINE_PX = 2.0  # the narrowest a glyph's line is drawn (at 1x UI scale)


class LightGlyphs:
    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        vertex, fragment = assemble("overlay.vert", {}).text, assemble("overlay.frag", {}).text
        self.program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
        self.uniforms = UniformWriter(self.program, (vertex, fragment))
        sphere = meshes.build_mesh("sphere", 12)
        data = np.hstack([sphere.positions, sphere.normals]).astype("f4")
        self._sphere_vbo = ctx.buffer(data.tobytes())
        self._sphere_ibo = ctx.buffer(sphere.triangles.astype("u4").tobytes())
        self._sphere = ctx.vertex_array(
            self.program, [(self._sphere_vbo, "3f 3f", "in_position", "in_normal")],
            index_buffer=self._sphere_ibo, index_element_size=4)
        self._lines_vbo = ctx.buffer(reserve=6 * 4 * 4096, dynamic=True)
        self._lines = ctx.vertex_array(
            self.program, [(self._lines_vbo, "3f 3f", "in_position", "in_normal")])
        self._view_proj = np.eye(4)
        self._size = (1, 1)

    def draw(self, scene: Scene, framebuffer: moderngl.Framebuffer,
             selected_light: int | None = None, line_px: float = LINE_PX) -> None:
        """`line_px`: the arrows' and cones' width in the framebuffer's pixels
        (the viewport scales it with the UI scale)."""
        framebuffer.use()
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        fb_width, fb_height = framebuffer.size
        cam = scene.camera
        view_proj = projection_matrix(cam, fb_width / max(fb_height, 1)) @ view_matrix(cam)
        self._view_proj, self._size = view_proj, (fb_width, fb_height)
        self.uniforms.write("u_view_proj", view_proj.T)
        self.uniforms.write("u_view_dir", view_direction(cam))
        for index, light in enumerate(scene.lights):
            if not light.enabled or light.type is LightType.AMBIENT:
                continue
            color = display_colour(light)
            scale = 1.6 if index == selected_light else 1.0
            width = line_px * (1.5 if index == selected_light else 1.0)
            if light.type in (LightType.POINT, LightType.SPOT):
                self._draw_sphere(light.position, SPHERE_RADIUS * scale, color)
            if light.type is LightType.DIRECTIONAL:
                self._draw_lines(_arrow(light, np.asarray(cam.target, dtype=float)), color,
                                 width)
            elif light.type is LightType.SPOT:
                self._draw_lines(_cone(light), color, width)

    def _draw_sphere(self, center: tuple[float, float, float], radius: float,
                     color: tuple[float, float, float]) -> None:
        model = np.diag([radius, radius, radius, 1.0])
        model[:3, 3] = center
        self.uniforms.write("u_model", model.T)
        self.uniforms.write("u_color", color)
        self._sphere.render(moderngl.TRIANGLES)

    def _draw_lines(self, segments: np.ndarray, color: tuple[float, float, float],
                    width: float) -> None:
        """Segments (pairs of points, flattened) as quads `width` px wide."""
        corners = wide_lines.quads(segments.reshape(-1, 2, 3), self._view_proj, self._size,
                                   width)
        if len(corners) == 0:
            return
        data = np.hstack([corners, np.zeros_like(corners)]).astype("f4")
        raw = data.tobytes()
        if len(raw) > self._lines_vbo.size:
            self._lines_vbo.orphan(len(raw))
        self._lines_vbo.write(raw)
        # The corners are in NDC already.
        self.uniforms.write("u_view_proj", np.eye(4))
        self.uniforms.write("u_model", np.eye(4))
        self.uniforms.write("u_color", color)
        self._lines.render(moderngl.TRIANGLES, vertices=len(corners))
        self.uniforms.write("u_view_proj", self._view_proj.T)

    def release(self) -> None:
        for obj in (self._sphere, self._lines, self._sphere_vbo, self._sphere_ibo,
                    self._lines_vbo, self.program):
            obj.release()


def display_colour(light: Light) -> tuple[float, float, float]:
    """The light's colour brought into [0, 1] (an intensity of 50 is still
    drawn as its hue); a black light is drawn grey so it stays visible."""
    c = np.asarray(light.color, dtype=float)
    peak = float(c.max())
    if peak <= 1e-6:
        return (0.5, 0.5, 0.5)
    c = c / max(peak, 1.0)
    return (float(c[0]), float(c[1]), float(c[2]))


def _basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    helper = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _arrow(light: Light, target: np.ndarray) -> np.ndarray:
    d = unit_or(light.direction, (0.0, 0.0, -1.0))
    tip = target - d * ARROW_DISTANCE
    tail = tip - d * ARROW_LENGTH
    u, v = _basis(d)
    head = 0.15
    points = [tail, tip]
    for side in (u, -u, v, -v):
        points += [tip, tip - d * head + side * head * 0.5]
    return np.asarray(points)


def _cone(light: Light) -> np.ndarray:
    apex = np.asarray(light.position, dtype=float)
    axis = unit_or(light.direction, (0.0, 0.0, -1.0))
    u, v = _basis(axis)
    cutoff = math.radians(min(light.spot_cutoff, MAX_DRAWN_CUTOFF))
    radius = CONE_LENGTH * math.tan(cutoff)
    center = apex + axis * CONE_LENGTH
    ring = [center + radius * (math.cos(t) * u + math.sin(t) * v)
            for t in np.linspace(0.0, 2.0 * math.pi, CONE_SEGMENTS + 1)]
    points: list[np.ndarray] = [apex, center]
    for a, b in itertools.pairwise(ring):
        points += [a, b]
    for k in range(0, CONE_SEGMENTS, CONE_SEGMENTS // 4):
        points += [apex, ring[k]]
    return np.asarray(points)
