"""Exercises: every solution passes against the float64 reference, each typical
mistake fails and names the right term, and the seam and the scenes behave."""

from __future__ import annotations

import moderngl
import numpy as np
import pytest

from app.grading import catalogue, grading
from app.grading.catalogue import Exercise
from app.model.variants import variant_for
from app.reference import render as reference
from app.render.source import Substitution, assemble


def spotlight_with(**bodies: str) -> str:
    """The spotlight exercise's solution with some function bodies replaced."""
    ex = catalogue.load("spotlight")
    return "\n".join(f"{f.signature} {{\n{bodies.get(f.name, f.solution)}\n}}"
                     for f in ex.functions)


def shade_with(old: str, new: str) -> str:
    """The whole-light exercise's solution with one piece of it changed."""
    f = catalogue.load("whole-light").functions[0]
    assert old in f.solution
    return f"{f.signature} {{\n{f.solution.replace(old, new)}\n}}"


PHONG = "float specular_phong(vec3 N, vec3 L, vec3 V, float n) {{ {} }}"
BLINN = "float specular_blinn(vec3 N, vec3 L, vec3 V, float n) {{ {} }}"
GUARD = "if (dot(N, L) <= 0.0) return 0.0; "

# (exercise, the mistake, the file, the checks that must fail, checks that must pass)
MISTAKES = [
    ("diffuse", "no max(N.L, 0)", "float diffuse(vec3 N, vec3 L) { return dot(N, L); }",
     {"diffuse"}, set()),
    ("specular-phong", "R not normalised",
     PHONG.format(GUARD + "vec3 R = 2.0 * N - L; return pow(max(dot(R, V), 0.0), n);"),
     {"specular"}, set()),
    ("specular-phong", "R built from V",
     PHONG.format(GUARD + "vec3 R = 2.0 * dot(N, V) * N - V; return pow(max(dot(R, V), 0.0), n);"),
     {"specular"}, set()),
    ("specular-phong", "pow of a negative cosine",
     PHONG.format(GUARD + "vec3 R = 2.0 * dot(N, L) * N - L; return pow(dot(R, V), n);"),
     {"specular"}, set()),
    ("specular-phong", "specular left on for N.L <= 0",
     PHONG.format("vec3 R = 2.0 * dot(N, L) * N - L; return pow(max(dot(R, V), 0.0), n);"),
     {"specular"}, set()),
    ("blinn", "specular left on for N.L <= 0",
     BLINN.format("vec3 H = normalize(L + V); return pow(max(dot(N, H), 0.0), n);"),
     {"specular"}, set()),
    ("blinn", "H not normalised",
     BLINN.format(GUARD + "vec3 H = L + V; return pow(max(dot(N, H), 0.0), n);"),
     {"specular"}, set()),
    ("ambient", "ambient scaled by N.L",
     "vec3 light_terms(vec3 N, vec3 L, vec3 V, vec3 ka_La, vec3 kd_Ld, vec3 ks_Ls) {"
     " return ka_La * max(dot(N, L), 0.0) + kd_Ld * diffuse(N, L)"
     " + ks_Ls * specular(N, L, V, u_shininess); }",
     {"ambient"}, {"diffuse", "specular"}),
    ("spotlight", "L pointing from the light",
     spotlight_with(to_light="vec3 D = P - light_position; d = length(D); return D / d;"),
     {"point light", "spot light"}, set()),
    ("spotlight", "the cutoff in degrees where cosines are compared",
     spotlight_with(spot_warn="float c = dot(-L, axis);"
                    " if (degrees(acos(c)) > cos_cutoff) return 0.0; return pow(max(c, 0.0), p);"),
     {"spot light"}, {"point light"}),
    ("spotlight", "attenuation forgotten",
     spotlight_with(attenuation="return 1.0;"),
     {"point light", "spot light"}, set()),
    ("whole-light", "attenuation applied to the global ambient",
     shade_with("I += att * (u_point_ka_La[0]", "I += att * (u_ambient_term + u_point_ka_La[0]")
     .replace("vec3 I = u_ambient_term;", "vec3 I = vec3(0.0);"),
     {"ambient"}, {"point light", "spot light"}),
    ("whole-light", "the point light's attenuation forgotten",
     shade_with("float att = attenuation(u_point_attenuation[0], d);", "float att = 1.0;"),
     {"point light"}, {"spot light"}),
]


@pytest.mark.parametrize("name", catalogue.names())
def test_every_solution_passes(gl_context: moderngl.Context, name: str) -> None:
    ex = catalogue.load(name)
    g = grading.grade(ex, ex.solution(), "solution.glsl", ctx=gl_context)
    assert g.status == "pass", g.message
    # Every check ran on every scene, and on pixels that carry the term.
    assert len(g.results) == len(ex.scenes()) * len(ex.checks)


@pytest.mark.parametrize("name", catalogue.names())
def test_the_template_fails_every_check(gl_context: moderngl.Context, name: str) -> None:
    ex = catalogue.load(name)
    g = grading.grade(ex, ex.template(), "template.glsl", ctx=gl_context)
    assert g.status == "fail"
    assert set(g.failing_checks()) == {c.name for c in ex.checks}


@pytest.mark.parametrize(("name", "mistake", "text", "fails", "passes"), MISTAKES,
                         ids=[f"{m[0]}: {m[1]}" for m in MISTAKES])
def test_a_typical_mistake_fails_and_names_the_term(
        gl_context: moderngl.Context, name: str, mistake: str, text: str,
        fails: set[str], passes: set[str]) -> None:
    g = grading.grade(catalogue.load(name), text, "student.glsl", ctx=gl_context)
    assert g.status == "fail", mistake
    failing = set(g.failing_checks())
    assert fails <= failing, (mistake, failing)
    assert not (passes & failing), (mistake, failing)
    # The message names the wrong term and shows a pixel with its inputs.
    assert all(term in g.message for term in fails)
    assert "N=(" in g.message and "L=(" in g.message and "expected" in g.message
    bad = next(r for r in g.results if not r.passed)
    assert bad.example is not None and bad.share_over > 0.0


def test_checks_split_the_reference_into_its_terms() -> None:
    """Ambient, diffuse and specular checks of a scene add up to the whole
    scene's reference: each check keeps its term and nothing else."""
    ex = catalogue.load("ambient")
    scene = ex.scenes()[1][1]
    whole = reference.render(scene, 32, 32, clamp=False)
    parts = [reference.render(ex.check_scene(scene, c), 32, 32, clamp=False).color
             for c in ex.checks]
    covered = whole.object_id >= 0
    total = np.sum(parts, axis=0)
    np.testing.assert_allclose(total[covered], whole.color[covered], atol=1e-12)
    for c, part in zip(ex.checks, parts, strict=True):
        assert part[covered].max() > 0.05, f"{c.name} carries no light"
        # Removing a term never changes what the renderer compiles for the scene.
        assert variant_for(ex.check_scene(scene, c)).term_specular == \
            variant_for(scene).term_specular


def test_generated_scenes_follow_the_seed() -> None:
    ex = catalogue.load("spotlight")
    a, b, c = ex.scenes(seed=1), ex.scenes(seed=1), ex.scenes(seed=2)
    assert [s for _, s in a] == [s for _, s in b]
    assert a[-1][1] != c[-1][1]
    shown = len(ex.shown) + 1
    assert [s for _, s in a[:shown]] == [s for _, s in c[:shown]]  # the shown ones stay


def test_a_compile_error_names_the_students_file_and_line(gl_context: moderngl.Context) -> None:
    text = "float diffuse(vec3 N, vec3 L) {\n    float k = 1.0;\n    return k * undeclared;\n}\n"
    g = grading.grade(catalogue.load("diffuse"), text, "mine.glsl", ctx=gl_context)
    assert g.status == "compile error"
    assert g.errors and all(e.startswith("mine.glsl:3: ") for e in g.errors), g.errors
    assert all("\n" not in e for e in g.errors)


def test_the_seam_replaces_only_the_named_functions() -> None:
    ex: Exercise = catalogue.load("spotlight")
    text = ex.solution()
    defines = variant_for(ex.scene).defines()
    plain = assemble("mesh.frag", defines)
    swapped = assemble("mesh.frag", defines, substitute=Substitution(ex.names, text, "s.glsl"))
    assert "s.glsl" in swapped.files and "s.glsl" not in plain.files
    lab_attenuation = "1.0 / max(denominator, ATTENUATION_MIN_DENOMINATOR)"
    assert lab_attenuation in plain.text  # the lab's attenuation ...
    assert lab_attenuation not in swapped.text  # ... gone
    assert "return 1.0 / (k.x + k.y * d + k.z * d * d);" in swapped.text
    for name in ("diffuse", "specular_blinn", "shade", "light_terms"):  # the rest kept
        assert swapped.text.count(f" {name}(vec3") == plain.text.count(f" {name}(vec3")
    index = swapped.files.index("s.glsl")
    assert f"#line 1 {index}" in swapped.text


def test_every_check_of_every_scene_has_light_to_grade() -> None:
    """Guard on the exercise data: in every shown and generated scene each
    check lights some pixels, so a wrong term has somewhere to show."""
    for name in catalogue.names():
        ex = catalogue.load(name)
        for scene_name, scene in ex.scenes():
            for c in ex.checks:
                if c.name in ex.dark.get(scene_name, frozenset()):
                    continue  # dark on purpose: checked below to be dark
                img = reference.render(ex.check_scene(scene, c), 24, 24, clamp=False)
                assert img.color[img.object_id >= 0].max() > 0.02, (name, scene_name, c.name)
        for scene_name, scene in ex.scenes():
            for c in ex.checks:
                if c.name in ex.dark.get(scene_name, frozenset()):
                    img = reference.render(ex.check_scene(scene, c), 24, 24, clamp=False)
                    assert img.color[img.object_id >= 0].max() == 0.0, (name, scene_name)
