"""Scene -> Variant, in pure Python: what changes the program and what does not."""

from __future__ import annotations

import dataclasses
import re

import pytest

from app.model.floors import ATTENUATION_MIN_DENOMINATOR
from app.model.scene import (
    MAX_LIGHTS,
    Camera,
    Frequency,
    Light,
    LightType,
    Material,
    Scene,
    SceneObject,
    Shading,
    Sides,
    SpecularModel,
    Terms,
)
from app.model.variants import (
    SIDES_CODES,
    SPECULAR_CODES,
    Output,
    Variant,
    enum_codes,
    options,
    variant_for,
)
from app.reference import render as reference
from app.render import features
from app.render.source import assemble
from app.resources import shaders_path

SHINY = Material(ks=(1.0, 1.0, 1.0), shininess=30.0)
SUN = Light(direction=(-1.0, -1.0, -1.0))
BULB = Light(type=LightType.POINT, position=(1.0, 2.0, 2.0))
SPOT = Light(type=LightType.SPOT, position=(0.0, 2.0, 1.0), direction=(0.0, -1.0, -0.5),
             spot_cutoff=30.0)


def scene(*lights: Light, material: Material = SHINY, **shading: object) -> Scene:
    return Scene(shading=Shading(**shading),  # type: ignore[arg-type]
                 lights=lights, objects=(SceneObject(material=material),))


def test_counts_lights_by_type() -> None:
    v = variant_for(scene(SUN, BULB, BULB, SPOT))
    assert (v.num_directional, v.num_point, v.num_spot) == (1, 2, 1)


def test_adding_a_spot_light_bumps_num_spot_only() -> None:
    before = variant_for(scene(SUN, BULB))
    after = variant_for(scene(SUN, BULB, SPOT))
    assert after.num_spot == before.num_spot + 1
    assert dataclasses.replace(after, num_spot=before.num_spot) == before


def test_ambient_lights_do_not_count() -> None:
    ambient = Light(type=LightType.AMBIENT, color=(0.3, 0.2, 0.1))
    v = variant_for(scene(SUN, ambient))
    assert v == variant_for(scene(SUN))  # it only raises Ia, a uniform
    assert not v.light_ambient


def test_disabled_lights_do_not_count() -> None:
    off = dataclasses.replace(SPOT, enabled=False, attenuation=(1.0, 0.5, 0.0))
    assert variant_for(scene(SUN, off)) == variant_for(scene(SUN))


def test_attenuation_only_for_an_attenuated_positional_light() -> None:
    assert not variant_for(scene(SUN, BULB, SPOT)).attenuation  # OpenGL's default (1, 0, 0)
    directional = dataclasses.replace(SUN, attenuation=(1.0, 0.5, 0.2))
    assert not variant_for(scene(directional)).attenuation  # a sun does not fall off
    assert variant_for(scene(SUN, dataclasses.replace(BULB, attenuation=(1.0, 0.1, 0.0))))\
        .attenuation
    assert variant_for(scene(dataclasses.replace(SPOT, attenuation=(0.5, 0.0, 0.0)))).attenuation


def test_light_ambient_only_when_a_light_has_it_and_the_term_is_on() -> None:
    glowing = dataclasses.replace(SUN, ambient=(0.1, 0.1, 0.1))
    assert variant_for(scene(glowing)).light_ambient
    assert not variant_for(scene(SUN)).light_ambient
    assert not variant_for(scene(glowing, terms=Terms(ambient=False))).light_ambient


def test_emission_only_when_something_emits() -> None:
    assert not variant_for(scene(SUN)).emission
    glow = dataclasses.replace(SHINY, emission=(0.2, 0.0, 0.0))
    assert variant_for(scene(SUN, material=glow)).emission
    assert not variant_for(scene(SUN, material=glow, terms=Terms(emission=False))).emission


def test_no_specular_reflectance_compiles_no_specular() -> None:
    matte = Material(ks=(0.0, 0.0, 0.0))
    v = variant_for(scene(SUN, material=matte, local_viewer=True))
    assert not v.term_specular
    assert not v.local_viewer  # only the specular term looks at V
    assert variant_for(scene(SUN, local_viewer=True)).local_viewer


@pytest.mark.parametrize("field, value", [
    ("frequency", Frequency.PHONG), ("specular", SpecularModel.PHONG), ("sides", Sides.TWO),
    ("terms", Terms(diffuse=False)),
])
def test_structural_shading_options_change_the_variant(field: str, value: object) -> None:
    assert variant_for(scene(SUN, **{field: value})) != variant_for(scene(SUN))


def _slider_moves(s: Scene) -> list[Scene]:
    """Continuous edits the GUI's sliders make: none may recompile."""
    light = s.lights[1]
    obj = s.objects[0]
    moved_light = [
        dataclasses.replace(light, position=(3.0, 1.0, 0.5)),
        dataclasses.replace(light, color=(0.2, 0.9, 0.4), intensity=2.5),
        dataclasses.replace(light, spot_exponent=40.0, spot_cutoff=12.0),
        dataclasses.replace(light, attenuation=(1.0, 0.3, 0.1)),  # still attenuated
    ]
    moved_material = [
        dataclasses.replace(obj.material, shininess=200.0),
        dataclasses.replace(obj.material, kd=(0.1, 0.2, 0.9), ks=(0.5, 0.5, 0.5)),
    ]
    return [
        *(dataclasses.replace(s, lights=(s.lights[0], m)) for m in moved_light),
        *(dataclasses.replace(s, objects=(dataclasses.replace(obj, material=m),))
          for m in moved_material),
        dataclasses.replace(s, camera=Camera(eye=(2.0, 1.0, 4.0), fov_y=60.0)),
        dataclasses.replace(s, shading=dataclasses.replace(s.shading, global_ambient=(0.5,) * 3)),
        dataclasses.replace(s, background=(0.3, 0.3, 0.3)),
    ]


def test_slider_changes_give_an_equal_variant() -> None:
    base = scene(SUN, dataclasses.replace(SPOT, attenuation=(1.0, 0.1, 0.0)))
    v = variant_for(base)
    for moved in _slider_moves(base):
        assert variant_for(moved) == v
        assert hash(variant_for(moved)) == hash(v)  # the program cache's key


def test_defines_are_ints_and_the_baseline_reads_the_rest_at_run_time() -> None:
    v = variant_for(scene(SUN, BULB, SPOT, frequency=Frequency.PHONG))
    assert all(isinstance(x, int) for x in v.defines().values())
    # OUTPUT (the GUI's term views) is compile-time in both, like SHADING.
    assert set(v.defines()) == {"SHADING", "OUTPUT", *v.runtime_options()}
    base = Variant.baseline(Frequency.PHONG)
    assert base.defines() == {"SHADING": v.defines()["SHADING"], "OUTPUT": 0, "UBER": 1}


def test_one_baseline_per_frequency_whatever_the_scene() -> None:
    keys = {Variant.baseline(variant_for(s).frequency)
            for s in (scene(SUN), scene(SUN, BULB, SPOT), scene(BULB, sides=Sides.TWO))}
    assert keys == {Variant.baseline(Frequency.GOURAUD)}
    assert "all-features" in Variant.baseline(Frequency.FLAT).label()


def test_the_library_declares_every_option() -> None:
    """Each option field is declared in the assembled library exactly once, with
    its default, and has its run-time uniform and code form in the baseline."""
    defaults = assemble("mesh.frag", {}).text
    declared = re.findall(r"^#define\s+([A-Z_]+)\s+(\S+)", defaults, flags=re.MULTILINE)
    names = [name for name, _ in declared]
    v = variant_for(scene(SUN))
    for f in options():
        define = f.metadata["define"]
        assert names.count(define) == 1, define
    assert set(v.defines()) | {"UBER"} <= set(names)
    value = dict(declared)
    assert value["NUM_DIRECTIONAL"] == "1" and value["SPECULAR"] == "SPECULAR_BLINN"
    assert value["UBER"] == "0"
    base = assemble("mesh.frag", Variant.baseline(Frequency.PHONG).defines()).text
    # Every run-time option of the baseline has its uniform, named after the define,
    # and reaches the code through OPT_X or, for a light count, COUNT_X and SLOTS_X.
    for name in v.runtime_options():
        assert re.search(rf"\bu_{name.lower()}\b", base), name
        forms = ([f"COUNT_{name[4:]} u_{name.lower()}", f"SLOTS_{name[4:]} MAX_LIGHTS"]
                 if name.startswith("NUM_") else [f"OPT_{name} u_{name.lower()}"])
        for form in forms:
            assert f"#define {form}" in base, form
        specialised = [f"COUNT_{name[4:]} {name}", f"SLOTS_{name[4:]} {name}"] \
            if name.startswith("NUM_") else [f"OPT_{name} {name}"]
        for form in specialised:
            assert f"#define {form}" in defaults, form
    # The GLSL file itself declares none of them: the Variant field is the one home.
    library = re.sub(r"//[^\n]*", "", (shaders_path() / "lighting.glsl").read_text("utf-8"))
    typed = set(re.findall(r"^#define\s+([A-Z_]+)\s", library, flags=re.MULTILINE))
    assert not typed & {f.metadata["define"] for f in options()}
    assert not re.search(r"^#define (OPT|COUNT|SLOTS)_", library, flags=re.MULTILINE)
    assert "uniform int" not in library


def test_python_sets_max_lights_the_floor_and_the_enum_codes() -> None:
    """The generated code carries app's values; the GLSL file types none of them."""
    text = assemble("mesh.frag", Variant.baseline(Frequency.PHONG).defines()).text
    assert f"#define MAX_LIGHTS {MAX_LIGHTS}\n" in text
    assert f"#define ATTENUATION_MIN_DENOMINATOR {ATTENUATION_MIN_DENOMINATOR!r}\n" in text
    assert float(re.search(r"#define ATTENUATION_MIN_DENOMINATOR (\S+)", text)[1]) \
        == ATTENUATION_MIN_DENOMINATOR == reference.ATTENUATION_MIN_DENOMINATOR
    assert f"#define SPECULAR_BLINN {SPECULAR_CODES[SpecularModel.BLINN]}\n" in text
    assert f"#define SIDES_ABS {SIDES_CODES[Sides.ABS]}\n" in text
    assert f"#define OUTPUT_OVEREXPOSURE {int(Output.OVEREXPOSURE)}\n" in text
    library = (shaders_path() / "lighting.glsl").read_text(encoding="utf-8")
    code = re.sub(r"//[^\n]*", "", library)
    for name in features.constants():
        assert re.search(rf"^#define {name} FROM_PYTHON\s*$", code, flags=re.MULTILINE), name
    assert "1e-24" not in code and not re.search(r"\[\s*8\s*\]", code)


def test_options_and_codes_come_from_the_variant_fields() -> None:
    """Each option field is one #define: none is forgotten, none is typed twice."""
    v = variant_for(scene(SUN, BULB, sides=Sides.ABS))
    fields = [f for f in dataclasses.fields(Variant) if "define" in f.metadata]
    assert fields == options()
    assert list(v.defines()) == ["SHADING", "OUTPUT", *v.runtime_options()]
    assert len(v.runtime_options()) == len(fields) - 2  # all but SHADING and OUTPUT
    assert v.runtime_options()["SIDES"] == SIDES_CODES[Sides.ABS] == enum_codes()["SIDES_ABS"]
    assert v.runtime_options()["NUM_POINT"] == 1


@pytest.mark.parametrize("count, expected", [(1, (1, 0, 0)), (2, (1, 1, 0)), (4, (2, 1, 1)),
                                             (8, (3, 3, 2))])
def test_the_bench_scenes_mix_light_types(count: int, expected: tuple[int, int, int]) -> None:
    from app.measure.bench import variant_scene

    v = variant_for(variant_scene(Frequency.GOURAUD, count))
    assert (v.num_directional, v.num_point, v.num_spot) == expected
    assert v.attenuation == (count > 1)
    assert v.frequency is Frequency.GOURAUD and v.term_specular
