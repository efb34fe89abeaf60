"""The benchmark's yardsticks: hand-written shaders drawing the bench scene's
mesh outside the lab's machinery (bench/README.md says what each one is)."""

from __future__ import annotations

import moderngl
import numpy as np

from app.geometry import meshes
from app.model.scene import LightType, Scene
from app.model.transforms import (
    model_matrix,
    normal_matrix,
    projection_matrix,
    view_direction,
    view_matrix,
)
from app.render.uniforms import UniformWriter
from app.resources import bench_path


class Yardstick:
    def __init__(self, ctx: moderngl.Context, scene: Scene, fragment: str) -> None:
        light = scene.lights[0]
        obj = scene.objects[0]
        if len(scene.objects) != 1 or light.type is not LightType.DIRECTIONAL:
            raise ValueError("the yardstick draws one object under one directional light")
        root = bench_path()
        sources = ((root / "yardstick.vert").read_text(), (root / fragment).read_text())
        self.prog = ctx.program(vertex_shader=sources[0], fragment_shader=sources[1])
        self.uniforms = UniformWriter(self.prog, sources)
        mesh = meshes.object_mesh(obj)
        self.vbo = ctx.buffer(np.hstack([mesh.positions, mesh.normals]).astype("f4").tobytes())
        self.ibo = ctx.buffer(mesh.triangles.astype("u4").tobytes())
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, "3f 3f", "in_position", "in_normal")],
                                    index_buffer=self.ibo, index_element_size=4, skip_errors=True)
        self.scene = scene
        m = obj.material
        to_light = -np.asarray(light.direction) / np.linalg.norm(light.direction)
        values = {
            "u_L": to_light,
            "u_V": view_direction(scene.camera),
            "u_ambient_term": np.multiply(m.ka, scene.ambient_intensity()),
            "u_kd_light": np.multiply(m.kd, light.diffuse_rgb()),
            "u_ks_light": np.multiply(m.ks, light.specular_rgb()),
            "u_shininess": m.shininess,
        }
        # flat_fill.frag, the rasteriser's floor, declares none of the
        # lighting's uniforms: write those its fragment shader declares.
        self.uniforms.write_declared(values)
        model = model_matrix(obj.transform)
        self.uniforms.write_matrix("u_model", model)
        self.uniforms.write_matrix("u_normal_matrix", normal_matrix(model))

    def draw(self, framebuffer: moderngl.Framebuffer) -> None:
        ctx = self.prog.ctx
        framebuffer.use()
        ctx.enable_only(moderngl.DEPTH_TEST)
        framebuffer.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        w, h = framebuffer.size
        cam = self.scene.camera
        self.uniforms.write_matrix("u_view_proj", projection_matrix(cam, w / h) @ view_matrix(cam))
        self.vao.render(moderngl.TRIANGLES)
