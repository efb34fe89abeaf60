"""The shader source assembler: #include, #line, options and #if, and what
reaches the compiler for a scene."""

from __future__ import annotations

import re
from pathlib import Path

import moderngl
import pytest

from app.model.scene import MAX_LIGHTS, Frequency, Light, LightType, Scene, SceneObject, Shading
from app.model.variants import Variant, variant_for
from app.render.features import constants
from app.render.source import ShaderSource, ShaderSourceError, assemble, read_source

VERTEX = "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n"


def write(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (root / name).write_text(text, encoding="utf-8")
    return root


def compile_log(ctx: moderngl.Context, fragment: ShaderSource) -> str:
    with pytest.raises(moderngl.Error) as e:
        ctx.program(vertex_shader=VERTEX, fragment_shader=fragment.text)
    return fragment.explain(str(e.value))


# ---------------------------------------------------------------- #line


def test_an_error_in_an_included_file_names_that_file_and_line(
        gl_context: moderngl.Context, tmp_path: Path) -> None:
    root = write(tmp_path, {
        "lib.glsl": "// a library\nfloat f() {\n    return undeclared_thing;\n}\n",
        "main.frag": '#version 330 core\n#include "lib.glsl"\nout vec4 c;\n'
                     "void main() { c = vec4(f()); }\n",
    })
    log = compile_log(gl_context, assemble("main.frag", {}, root=root))
    assert "lib.glsl:3:" in log, log


def test_an_error_after_an_include_and_a_dropped_branch_names_the_stage_line(
        gl_context: moderngl.Context, tmp_path: Path) -> None:
    root = write(tmp_path, {
        "lib.glsl": "#define WIDE 0\nfloat g() { return 1.0; }\n",
        "main.frag": '#version 330 core\n#include "lib.glsl"\n#if WIDE\nfloat a;\nfloat b;\n'
                     "#endif\nout vec4 c;\nvoid main() { c = vec4(g()) + nope; }\n",
    })
    log = compile_log(gl_context, assemble("main.frag", {}, root=root))
    assert "main.frag:8:" in log, log


def test_an_error_in_the_generated_options_header_names_it(
        gl_context: moderngl.Context, tmp_path: Path) -> None:
    """The header generated from Variant's fields is a file of its own to the
    compiler: a clash with it is reported at its line, under its name."""
    root = write(tmp_path, {
        "main.frag": "#version 330 core\n#define u_specular 1.0\n"
                     '#include "generated/options.glsl"\nout vec4 c;\n'
                     "void main() { c = vec4(1.0); }\n",
    })
    src = assemble("main.frag", {"UBER": 1}, root=root)
    assert "generated/options.glsl" in src.files
    header = read_source("generated/options.glsl").splitlines()
    line = next(i for i, text in enumerate(header, 1) if text.startswith("uniform int u_specular"))
    log = compile_log(gl_context, src)
    assert f"generated/options.glsl:{line}:" in log, log


def test_a_bare_location_is_rewritten_and_others_kept() -> None:
    src = ShaderSource("", ["mesh.frag", "lighting.glsl"])
    assert src.explain("1:42(7): error: x") == "lighting.glsl:42:7: error: x"
    assert src.explain("5:1(1): error") == "<5>:1:1: error"


# ---------------------------------------------------------------- options


def test_an_option_the_source_does_not_declare_is_an_error(tmp_path: Path) -> None:
    root = write(tmp_path, {"main.frag": "#version 330 core\n#define LIGHTS 1\n"})
    assert "#define LIGHTS 3" in assemble("main.frag", {"LIGHTS": 3}, root=root).text
    with pytest.raises(ShaderSourceError, match="LIHGTS"):
        assemble("main.frag", {"LIHGTS": 3}, root=root)


def test_float_options_are_glsl_float_literals(
        gl_context: moderngl.Context, tmp_path: Path) -> None:
    root = write(tmp_path, {"main.frag": "#version 330 core\n#define FLOOR 1.0\n"
                            "out vec4 f;\nvoid main() { f = vec4(FLOOR); }\n"})
    for value in (1e-24, 0.5, 3.0):
        src = assemble("main.frag", {"FLOOR": value}, root=root)
        assert f"#define FLOOR {value!r}\n" in src.text
        gl_context.program(vertex_shader=VERTEX, fragment_shader=src.text).release()


def test_a_constant_only_python_sets_must_be_known(tmp_path: Path) -> None:
    root = write(tmp_path, {"main.frag": "#version 330 core\n"
                            "#define MAX_LIGHTS FROM_PYTHON  // app.model.scene's\n"
                            "#define NOT_A_CONSTANT FROM_PYTHON\n"})
    with pytest.raises(ShaderSourceError, match=r"main.frag:3: NOT_A_CONSTANT is set from Python"):
        assemble("main.frag", {}, root=root)
    root = write(tmp_path, {"main.frag": "#version 330 core\n#define MAX_LIGHTS FROM_PYTHON\n"})
    assert f"#define MAX_LIGHTS {MAX_LIGHTS}\n" in assemble("main.frag", {}, root=root).text


def test_version_must_come_first(tmp_path: Path) -> None:
    root = write(tmp_path, {"main.frag": "// hello\n#version 330 core\n"})
    with pytest.raises(ShaderSourceError, match="#version"):
        assemble("main.frag", {}, root=root)


# ---------------------------------------------------------------- #include


def test_an_include_cycle_is_an_error(tmp_path: Path) -> None:
    root = write(tmp_path, {
        "main.frag": '#version 330 core\n#include "a.glsl"\n',
        "a.glsl": '#include "b.glsl"\n',
        "b.glsl": '#include "a.glsl"\n',
    })
    cycle = re.escape("cycle: main.frag -> a.glsl -> b.glsl -> a.glsl")
    with pytest.raises(ShaderSourceError, match=cycle):
        assemble("main.frag", {}, root=root)


def test_includes_nested_too_deep_are_an_error(tmp_path: Path) -> None:
    files = {f"f{i}.glsl": f'#include "f{i + 1}.glsl"\n' for i in range(12)}
    files["f12.glsl"] = "float x;\n"
    files["main.frag"] = '#version 330 core\n#include "f0.glsl"\n'
    with pytest.raises(ShaderSourceError, match="deeper"):
        assemble("main.frag", {}, root=write(tmp_path, files))


def test_a_file_included_twice_is_pasted_once(tmp_path: Path) -> None:
    root = write(tmp_path, {
        "main.frag": '#version 330 core\n#include "a.glsl"\n#include "b.glsl"\n',
        "a.glsl": '#include "c.glsl"\n', "b.glsl": '#include "c.glsl"\n',
        "c.glsl": "float shared_thing;\n",
    })
    assert assemble("main.frag", {}, root=root).text.count("shared_thing") == 1


def test_a_missing_include_is_an_error(tmp_path: Path) -> None:
    root = write(tmp_path, {"main.frag": '#version 330 core\n#include "gone.glsl"\n'})
    with pytest.raises(ShaderSourceError, match=re.escape("gone.glsl")):
        assemble("main.frag", {}, root=root)


# ---------------------------------------------------------------- #if


def _kept(tmp_path: Path, body: str, defines: dict[str, int] | None = None) -> list[str]:
    root = write(tmp_path, {"main.frag": "#version 330 core\n" + body})
    text = assemble("main.frag", defines or {}, root=root).text
    return [line for line in text.splitlines() if line.startswith("keep")]


def test_inactive_branches_are_left_out(tmp_path: Path) -> None:
    body = """#define A 2
#define B (A > 1 && !defined(C))
#if B
keep1
#if A == 3
drop
#elif A == 2 || A == 5
keep2
#else
drop
#endif
#else
drop
#endif
#ifdef C
drop
#endif
#ifndef C
keep3
#endif
#if 0
#if A
drop
#else
drop
#endif
#endif
"""
    assert _kept(tmp_path, body) == ["keep1", "keep2", "keep3"]
    assert _kept(tmp_path, body.replace("#define A 2", "#define A 3")) == ["keep1", "keep3"]


def test_an_option_set_by_python_decides_the_branch(tmp_path: Path) -> None:
    body = "#define USE 0 // off by default\n#if USE\nkeep\n#endif\n"
    assert _kept(tmp_path, body) == []
    assert _kept(tmp_path, body, {"USE": 1}) == ["keep"]


@pytest.mark.parametrize("body, message", [
    ("#if u_uniform\n#endif\n", "not a macro"),
    ("#endif\n", "without #if"),
    ("#if 1\n", "without #endif"),
    ("#if (1\n#endif\n", r"incomplete|missing"),
    ("#if 1 $ 2\n#endif\n", "cannot read"),
])
def test_a_bad_conditional_is_an_error(tmp_path: Path, body: str, message: str) -> None:
    with pytest.raises(ShaderSourceError, match=message):
        _kept(tmp_path, body)


# ---------------------------------------------------------------- the lab's sources

SUN = Light(direction=(0.0, -1.0, -1.0))
BULB = Light(type=LightType.POINT, position=(1.0, 1.0, 2.0))
SPOT = Light(type=LightType.SPOT, position=(0.0, 2.0, 1.0), direction=(0.0, -1.0, -0.5),
             attenuation=(1.0, 0.1, 0.0))


def fragment_text(variant: Variant) -> str:
    return assemble("mesh.frag", variant.defines()).text


def lab_scene(*lights: Light) -> Scene:
    return Scene(shading=Shading(frequency=Frequency.PHONG), lights=lights,
                 objects=(SceneObject(),))


def test_a_scene_without_spots_hands_the_compiler_no_spot_code() -> None:
    text = fragment_text(variant_for(lab_scene(SUN, BULB)))
    assert "spot_warn(" not in text
    assert "u_spot_" not in text
    assert "attenuation(" not in text  # no light is attenuated either
    assert "u_eye" not in text  # infinite viewer
    with_spot = fragment_text(variant_for(lab_scene(SUN, SPOT)))
    assert "spot_warn(u_spot_axis[i]" in with_spot
    assert "attenuation(u_spot_attenuation[i], d)" in with_spot


def test_terms_that_are_off_are_not_compiled() -> None:
    scene = lab_scene(SUN)
    dark = Scene(shading=Shading(frequency=Frequency.PHONG), lights=(SUN,),
                 objects=(SceneObject(),))
    text = fragment_text(variant_for(dark))  # OpenGL's default material: ks = 0
    assert "specular(N, L, V, u_shininess)" not in text
    assert "u_shininess" not in text
    assert "u_ke" not in text  # nothing emits
    assert variant_for(scene) == variant_for(dark)


def test_the_baseline_compiles_every_feature() -> None:
    text = fragment_text(Variant.baseline(Frequency.PHONG))
    for needle in ("spot_warn(", "u_spot_", "attenuation(", "u_eye", "u_ke", "u_num_point",
                   "u_dir_ka_La[SLOTS_DIRECTIONAL]", "#define SLOTS_DIRECTIONAL MAX_LIGHTS"):
        assert needle in text, needle


@pytest.mark.parametrize("stage", ["mesh.vert", "mesh.frag"])
@pytest.mark.parametrize("variant", [
    variant_for(lab_scene(SUN, BULB)),
    variant_for(lab_scene(SUN, SPOT)),
    Variant.baseline(Frequency.PHONG),
    Variant.baseline(Frequency.FLAT),
], ids=["sun-bulb", "sun-spot", "baseline-phong", "baseline-flat"])
def test_every_line_handed_over_sits_at_its_own_file_and_line(stage: str,
                                                              variant: Variant) -> None:
    """Follow the #line directives as the compiler does: each line of the
    assembled text must be that line of that file (options aside)."""
    src = assemble(stage, variant.defines())
    originals = {name: read_source(name).splitlines() for name in src.files}
    file, number = 0, 1
    for line in src.text.splitlines():
        if line.startswith("#line "):
            number, file = (int(x) for x in line.split()[1:3])
            continue
        original = originals[src.files[file]][number - 1]
        # Options and Python's constants (app.render.features) have their value written in.
        if original.startswith("#define ") and original.split()[1] in {
                **variant.defines(), **constants()}:
            assert line.split()[:2] == original.split()[:2]
        else:
            assert line == original, f"{src.files[file]}:{number}"
        number += 1
