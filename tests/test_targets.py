"""app/render/targets.py and uniforms.py: offscreen targets read back what GL
drew (rows top first), the rebinding guard, and the strict uniform writer;
and Renderer's mesh_source seam."""

from __future__ import annotations

from collections.abc import Iterator

import moderngl
import numpy as np
import pytest

from app.geometry import meshes
from app.model.scene import Scene, SceneObject
from app.render.renderer import Renderer
from app.render.targets import FrameTimer, Offscreen, keep_binding
from app.render.uniforms import UniformWriter, declared_uniforms

W, H = 8, 6


@pytest.fixture
def ctx(gl_context: moderngl.Context) -> Iterator[moderngl.Context]:
    assert gl_context.error == "GL_NO_ERROR"
    yield gl_context
    assert gl_context.error == "GL_NO_ERROR", "the test left a GL error"


@pytest.mark.parametrize(("dtype", "samples"), [("u8", 0), ("f32", 0), ("u8", 4)])
def test_offscreen_reads_what_was_cleared_top_row_first(
        ctx: moderngl.Context, dtype: str, samples: int) -> None:
    target = Offscreen(ctx, W, H, dtype=dtype, samples=samples)  # type: ignore[arg-type]
    fbo = target.framebuffer
    fbo.use()
    fbo.clear(0.0, 0.0, 1.0, 1.0)
    # GL's window rows count from the bottom: clear the bottom two red.
    fbo.clear(1.0, 0.0, 0.0, 1.0, viewport=(0, 0, W, 2))
    image = target.read()
    target.release()
    assert image.shape == (H, W, 3)
    top = 255 if dtype == "u8" else 1.0
    assert image.dtype == (np.uint8 if dtype == "u8" else np.float32)
    assert (image[:H - 2] == (0, 0, top)).all()
    assert (image[H - 2:] == (top, 0, 0)).all()


def test_offscreen_texture_on_request(ctx: moderngl.Context) -> None:
    with_texture = Offscreen(ctx, W, H, texture=True)
    without = Offscreen(ctx, W, H)
    assert with_texture.texture is not None and with_texture.texture.size == (W, H)
    assert without.texture is None
    with_texture.release()
    without.release()


def test_a_released_target_left_bound_does_not_break_the_next(ctx: moderngl.Context) -> None:
    """moderngl binds the last framebuffer used back after it makes a new one:
    a dead name there was GL_INVALID_OPERATION."""
    first = Offscreen(ctx, W, H)
    first.framebuffer.use()
    first.release()
    # A framebuffer released behind the targets' back, still bound.
    raw = ctx.framebuffer(color_attachments=[ctx.renderbuffer((W, H))])
    raw.use()
    raw.color_attachments[0].release()
    raw.release()
    second = Offscreen(ctx, W, H)
    assert ctx.error == "GL_NO_ERROR"
    second.framebuffer.use()
    second.framebuffer.clear(0.0, 1.0, 0.0, 1.0)
    assert (second.read() == (0, 255, 0)).all()
    second.release()


def test_keep_binding_restores_the_framebuffer(ctx: moderngl.Context) -> None:
    a, b = Offscreen(ctx, W, H), Offscreen(ctx, 2 * W, H)
    a.framebuffer.use()
    with keep_binding(ctx):
        b.framebuffer.use()
        assert ctx.fbo.glo == b.framebuffer.glo
    assert ctx.fbo.glo == a.framebuffer.glo
    a.release()
    b.release()


def test_frame_timer_times_gpu_work(ctx: moderngl.Context) -> None:
    timer = FrameTimer(ctx)
    target = Offscreen(ctx, W, H)
    with timer.time():
        target.framebuffer.use()
        target.framebuffer.clear(0.5, 0.5, 0.5, 1.0)
    assert timer.pending
    assert timer.elapsed_ms >= 0.0 and not timer.pending
    target.release()
    timer.release()


def test_declared_uniforms_reads_lists_arrays_and_skips_comments() -> None:
    text = ("uniform int u_a, u_b[3];\n// uniform float u_commented;\n"
            "/* uniform vec3 u_block; */ uniform highp mat4 u_m; uniform vec3 u_v[N];")
    assert declared_uniforms([text]) == {"u_a", "u_b", "u_m", "u_v"}


def test_uniform_writer_is_strict_by_name(ctx: moderngl.Context) -> None:
    vs = ("#version 330 core\nin vec3 in_position;\nuniform mat4 u_used;\n"
          "uniform vec3 u_unused;\nvoid main() { gl_Position = u_used * vec4(in_position, 1.0); }")
    fs = "#version 330 core\nout vec4 f;\nvoid main() { f = vec4(1.0); }"
    program = ctx.program(vertex_shader=vs, fragment_shader=fs)
    writer = UniformWriter(program, (vs, fs))
    writer.write_matrix("u_used", np.eye(4) * 2.0)
    assert np.allclose(np.frombuffer(program["u_used"].read(), "f4"), (np.eye(4) * 2.0).ravel())
    writer.write("u_unused", (1.0, 2.0, 3.0))  # declared, compiled out: skipped
    with pytest.raises(KeyError, match="u_typo"):
        writer.write("u_typo", 1.0)
    with pytest.raises(KeyError, match="u_typo"):
        writer.write_int("u_typo", 1)
    program.release()


def test_mesh_source_draws_the_given_mesh(renderer: Renderer) -> None:
    """A sphere object drawn through a mesh source that hands it the cube is
    the cube object's image, and another mesh handed later is drawn."""
    ctx = renderer.ctx
    cube = meshes.build_mesh("cube", 1)
    given = {"mesh": cube}
    drawn = Renderer(ctx, mesh_source=lambda obj, flat: given["mesh"])
    try:
        sphere_scene = Scene(objects=(SceneObject(mesh="sphere"),))
        cube_scene = Scene(objects=(SceneObject(mesh="cube", resolution=1),))
        expected = renderer.render_image(cube_scene, 48, 32)
        assert np.array_equal(drawn.render_image(sphere_scene, 48, 32), expected)
        assert not np.array_equal(renderer.render_image(sphere_scene, 48, 32), expected)
        given["mesh"] = meshes.build_mesh("sphere", 64)
        assert np.array_equal(drawn.render_image(sphere_scene, 48, 32),
                              renderer.render_image(sphere_scene, 48, 32))
    finally:
        drawn.release()
