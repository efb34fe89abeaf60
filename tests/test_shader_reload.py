"""Live shader editing (the GUI's F5): a broken file is reported by file and
line and the last good programs keep drawing; a fixed one is used at once.
Also the renderer's caches: bounded, and their GL objects released cleanly."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import moderngl
import numpy as np
import pytest

from app.model.scene import Frequency, Scene
from app.render import renderer as renderer_module
from app.render.renderer import Renderer
from app.resources import shaders_path
from app.scenefiles import presets

SIZE = 64


@pytest.fixture
def shaders(tmp_path: Path) -> Path:
    root = tmp_path / "shaders"
    shutil.copytree(shaders_path(), root)
    return root


@pytest.fixture
def own_renderer(gl_context: moderngl.Context, shaders: Path) -> Iterator[Renderer]:
    assert gl_context.error == "GL_NO_ERROR"
    r = Renderer(gl_context)
    r.programs.root = shaders
    yield r
    r.release()
    assert gl_context.error == "GL_NO_ERROR", "the test left a GL error"


def _scene() -> Scene:
    return presets.load(presets.find("phong-full"))


def _break_main(path: Path) -> int:
    """Put a line that is not GLSL first in main(); its 1-based line number."""
    lines = path.read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("void main()"))
    lines.insert(at + 1, "    this is not glsl;")
    path.write_text("\n".join(lines) + "\n")
    return at + 2


def test_a_broken_shader_names_file_and_line_and_keeps_the_last_good_program(
        own_renderer: Renderer, shaders: Path) -> None:
    scenes = [_scene(), replace(_scene(), shading=replace(_scene().shading,
                                                          frequency=Frequency.GOURAUD))]
    before = [own_renderer.render_image(s, SIZE, SIZE) for s in scenes]
    programs_before = [c.program.glo for c in own_renderer.programs.programs()]

    line = _break_main(shaders / "mesh.frag")
    error = own_renderer.reload_shaders()
    assert error is not None
    assert f"mesh.frag:{line}:" in error, error
    assert own_renderer.ctx.error == "GL_NO_ERROR", "a failed compile left a GL error"
    # Nothing swapped: the same programs draw the same pictures.
    assert [c.program.glo for c in own_renderer.programs.programs()] == programs_before
    for scene, image in zip(scenes, before, strict=True):
        assert np.array_equal(own_renderer.render_image(scene, SIZE, SIZE), image)

    # Fixed, and changed: every pixel at half its value. The new programs draw.
    text = (shaders / "mesh.frag").read_text().replace("    this is not glsl;\n", "")
    text = text.rstrip()
    assert text.endswith("}")
    (shaders / "mesh.frag").write_text(text[:-1] + "    f_color.rgb *= 0.5;\n}\n")
    assert own_renderer.reload_shaders() is None
    assert len(own_renderer.programs) == len(programs_before)
    for scene, image in zip(scenes, before, strict=True):
        after = own_renderer.render_image(scene, SIZE, SIZE).astype(int)
        assert np.abs(after - image.astype(int) * 0.5).max() <= 1.0


def test_a_broken_library_file_is_named_too(own_renderer: Renderer, shaders: Path) -> None:
    own_renderer.render_image(_scene(), SIZE, SIZE)
    library = shaders / "lighting.glsl"
    lines = library.read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("float diffuse("))
    lines.insert(at + 1, "    undeclared_name += 1.0;")
    library.write_text("\n".join(lines) + "\n")
    error = own_renderer.reload_shaders()
    assert error is not None and f"lighting.glsl:{at + 2}:" in error, error


def test_reload_with_nothing_compiled_still_checks(own_renderer: Renderer,
                                                   shaders: Path) -> None:
    assert own_renderer.reload_shaders() is None
    assert len(own_renderer.programs) == 0, "a check keeps nothing"
    line = _break_main(shaders / "mesh.frag")
    error = own_renderer.reload_shaders()
    assert error is not None and f"mesh.frag:{line}:" in error


def test_a_missing_include_is_reported_not_raised(own_renderer: Renderer,
                                                  shaders: Path) -> None:
    own_renderer.render_image(_scene(), SIZE, SIZE)
    (shaders / "lighting.glsl").unlink()
    error = own_renderer.reload_shaders()
    assert error is not None and "lighting.glsl" in error
    assert own_renderer.render_image(_scene(), SIZE, SIZE).any()


def test_a_new_renderer_after_releasing_offscreen_targets(gl_context: moderngl.Context) -> None:
    """The colleague's report: release one renderer's framebuffers, draw with
    a new one: GL_INVALID_OPERATION. moderngl kept the released framebuffer as
    the bound one and bound its dead name back after making the next."""
    assert gl_context.error == "GL_NO_ERROR"
    first = Renderer(gl_context)
    first.render_image(Scene(), 32, 32)
    first.release()
    assert gl_context.error == "GL_NO_ERROR"
    second = Renderer(gl_context)
    image = second.render_image(Scene(), 32, 32)
    assert gl_context.error == "GL_NO_ERROR"
    assert image.any()
    second.release()


def test_offscreen_targets_are_bounded(gl_context: moderngl.Context) -> None:
    r = Renderer(gl_context)
    scene = Scene()
    r.render_image(scene, 3840, 2160)
    assert r.gl_objects()["targets"] == 0, "a 4K target is not pinned after its read"
    for size in (16, 24, 32, 40, 48, 56):
        r.render_image(scene, size, size)
    held = r.gl_objects()
    assert held["targets"] == renderer_module.MAX_TARGETS
    assert held["target_bytes"] <= renderer_module.MAX_TARGET_BYTES
    # The most recent stay: drawing the last size again makes no new target.
    r.render_image(scene, 56, 56)
    assert r.gl_objects()["targets"] == renderer_module.MAX_TARGETS
    r.release()
    assert gl_context.error == "GL_NO_ERROR"


def test_program_and_mesh_caches_are_bounded(gl_context: moderngl.Context,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(renderer_module, "MAX_MESHES", 3)
    r = Renderer(gl_context)
    r.programs.max_programs = 2
    base = _scene()
    frequencies = list(Frequency)
    for k, resolution in enumerate((8, 10, 12, 14, 16, 18)):
        objects = tuple(replace(o, resolution=resolution) if o.mesh == "sphere" else o
                        for o in base.objects)
        shading = replace(base.shading, frequency=frequencies[k % 3])
        image = r.render_image(replace(base, objects=objects, shading=shading), 32, 32)
        assert image.any()
        held = r.gl_objects()
        assert held["programs"] <= 2 and held["meshes"] <= 3
        # Every vertex array belongs to a program and a mesh still held.
        assert held["vertex_arrays"] <= held["programs"] * held["meshes"]
    assert gl_context.error == "GL_NO_ERROR"
    r.release()


def test_a_file_mid_edit_is_a_compile_error(own_renderer: Renderer, shaders: Path) -> None:
    """A stage that lost its #version (an editor saving half a file) is the
    same ShaderCompileError the CLI prints in one line and the GUI shows."""
    from app.render.programs import ShaderCompileError

    (shaders / "mesh.vert").write_text("// half a file\n")
    with pytest.raises(ShaderCompileError, match=r"mesh\.vert: the first line must be #version"):
        own_renderer.render_image(_scene(), SIZE, SIZE)
    error = own_renderer.reload_shaders()
    assert error is not None and "mesh.vert" in error


def test_a_new_renderer_after_someone_released_a_bound_framebuffer(
        gl_context: moderngl.Context) -> None:
    """The same bug through a framebuffer the renderer did not make (the
    soak's view, the GUI's): released while bound, then a new renderer."""
    assert gl_context.error == "GL_NO_ERROR"
    first = Renderer(gl_context)
    colour = gl_context.texture((16, 16), 4)
    fbo = gl_context.framebuffer([colour])
    first.draw(Scene(), fbo)
    fbo.release()
    colour.release()
    first.release()
    second = Renderer(gl_context)
    assert second.render_image(Scene(), 16, 16).any()
    assert gl_context.error == "GL_NO_ERROR"
    second.release()
