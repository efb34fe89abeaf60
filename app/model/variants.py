"""Scene -> Variant: the structural features a scene uses, nothing more.

A Variant decides which code is compiled (each option field becomes a #define
of shaders/lighting.glsl, declared from the field: app/render/features.py);
the continuous values a
slider moves stay uniforms, so moving a slider never recompiles. Pure Python:
testable without a GL context.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import Field, dataclass, field, fields
from enum import Enum, IntEnum
from typing import Any

from app.model.scene import Frequency, LightType, Scene, Sides, SpecularModel

# The enum codes, written once: the shader's SHADING_FLAT, SPECULAR_BLINN,
# SIDES_ABS... are generated from these (app/render/features.py).
SHADING_CODES: Mapping[Frequency, int] = {Frequency.FLAT: 0, Frequency.GOURAUD: 1,
                                          Frequency.PHONG: 2}
SPECULAR_CODES: Mapping[SpecularModel, int] = {SpecularModel.PHONG: 0, SpecularModel.BLINN: 1}
SIDES_CODES: Mapping[Sides, int] = {Sides.ONE: 0, Sides.TWO: 1, Sides.ABS: 2}


class Output(IntEnum):
    """What the fragment stage writes (`OUTPUT` in shaders/lighting.glsl): the
    lit colour, or one of the GUI's term views. Not derived from the scene:
    the GUI asks for a view; every other caller draws TOTAL."""

    TOTAL = 0
    N_DOT_L = 1
    R_DOT_V = 2
    N_DOT_H = 3
    OVEREXPOSURE = 4


OUTPUT_CODES: Mapping[Output, int] = {o: int(o) for o in Output}


def option(define: str, default: object, *, codes: Mapping[Any, int] | None = None,
           runtime: bool = True, count: bool = False) -> dict[str, Any]:
    """The metadata of a Variant field that is a shader option, its one
    declaration: compiled in as `#define <define> <value>` (through `codes` for
    an enum), and in the all-features baseline read from the uniform
    `u_<define in lower case>` when `runtime`. `default` is the value the
    shader library declares (what an assembly with no options compiles).
    A `count` is a light count: its code form is a loop bound and an array
    size (app/render/features.py generates all of these)."""
    assert runtime or not count, "a light count is read at run time in the baseline"
    return {"define": define, "default": default, "codes": codes, "runtime": runtime,
            "count": count}


def options() -> list[Field[Any]]:
    """The Variant fields that are shader options, in declaration order."""
    return [f for f in fields(Variant) if "define" in f.metadata]


def encode(f: Field[Any], value: object) -> int:
    """A field's value as the integer its #define carries."""
    return _encode(value, f.metadata["codes"])


def enum_codes() -> dict[str, int]:
    """Every enum option's codes by the shader's name for them, SHADING_FLAT,
    SPECULAR_BLINN, SIDES_ABS, OUTPUT_N_DOT_L...: the one source the GLSL's
    constants are generated from."""
    codes: dict[str, int] = {}
    for f in options():
        table = f.metadata["codes"]
        if table is not None:
            codes.update({f"{f.metadata['define']}_{key.name}": code
                          for key, code in table.items()})
    return codes


def _encode(value: object, codes: Mapping[Any, int] | None) -> int:
    if codes is not None:
        return codes[value]
    assert isinstance(value, (bool, int)) and not isinstance(value, Enum)
    return int(value)


@dataclass(frozen=True)
class Variant:
    # Each field with `option(...)` is a shader option, declared here only:
    # `defines()`, `runtime_options()` and the GLSL's declarations (the option
    # with its default, its enum codes, OPT_/COUNT_/SLOTS_ and the baseline's
    # uniform; app/render/features.py) are generated from these.
    frequency: Frequency = field(metadata=option("SHADING", Frequency.PHONG, codes=SHADING_CODES,
                                                  runtime=False))
    specular: SpecularModel = field(metadata=option("SPECULAR", SpecularModel.BLINN,
                                                    codes=SPECULAR_CODES))
    sides: Sides = field(metadata=option("SIDES", Sides.ONE, codes=SIDES_CODES))
    local_viewer: bool = field(metadata=option("LOCAL_VIEWER", False))
    num_directional: int = field(metadata=option("NUM_DIRECTIONAL", 1, count=True))
    num_point: int = field(metadata=option("NUM_POINT", 0, count=True))
    num_spot: int = field(metadata=option("NUM_SPOT", 0, count=True))
    # Some point or spot light is attenuated; some light carries its own
    # GL_AMBIENT colour; some object emits.
    attenuation: bool = field(metadata=option("ATTENUATION", False))
    light_ambient: bool = field(metadata=option("LIGHT_AMBIENT", False))
    emission: bool = field(metadata=option("EMISSION", False))
    term_ambient: bool = field(metadata=option("TERM_AMBIENT", True))
    term_diffuse: bool = field(metadata=option("TERM_DIFFUSE", True))
    term_specular: bool = field(metadata=option("TERM_SPECULAR", True))
    term_emission: bool = field(metadata=option("TERM_EMISSION", True))
    clamp: bool = field(metadata=option("CLAMP", True))
    # The all-features baseline: every option but the shading frequency and
    # the output read from uniforms at run time (see `baseline` and
    # docs/variants.md). It is the UBER switch, not an option of its own.
    all_features: bool = False
    # A term view instead of the lit colour (per-pixel shading only). Like the
    # frequency, compile-time in the baseline too: it changes the output.
    output: Output = field(default=Output.TOTAL,
                           metadata=option("OUTPUT", Output.TOTAL, codes=OUTPUT_CODES,
                                           runtime=False))

    @classmethod
    def baseline(cls, frequency: Frequency) -> Variant:
        """The all-features program for one shading frequency: one program
        serves every scene drawn at that frequency, so the other fields hold
        fixed placeholder values and the cache keeps one program per frequency."""
        return cls(
            frequency=frequency, specular=SpecularModel.BLINN, sides=Sides.ONE,
            local_viewer=False, num_directional=0, num_point=0, num_spot=0,
            attenuation=False, light_ambient=False, emission=False, term_ambient=True,
            term_diffuse=True, term_specular=True, term_emission=True, clamp=True,
            all_features=True,
        )

    def defines(self) -> dict[str, int]:
        """The #defines a program is compiled with. The baseline sets only the
        shading frequency; everything else it reads from `runtime_options`."""
        compiled = {f.metadata["define"]: encode(f, getattr(self, f.name))
                    for f in options() if not f.metadata["runtime"]}
        if self.all_features:
            return {**compiled, "UBER": 1}
        return {**compiled, **self.runtime_options()}

    def runtime_options(self) -> dict[str, int]:
        """Every option except the shading frequency, by #define name: a
        specialised build compiles them in, the baseline reads each one from
        the uniform `u_<name in lower case>`."""
        return {f.metadata["define"]: encode(f, getattr(self, f.name))
                for f in options() if f.metadata["runtime"]}

    def label(self) -> str:
        """A short human-readable name, for the Stats panel and the bench."""
        if self.all_features:
            return f"{self.frequency.value} all-features"
        lights = f"{self.num_directional}d{self.num_point}p{self.num_spot}s"
        flags = [f for f, on in (("att", self.attenuation), ("La", self.light_ambient),
                                 ("emit", self.emission), ("local", self.local_viewer),
                                 ("noclamp", not self.clamp),
                                 (self.output.name.lower(), self.output is not Output.TOTAL))
                 if on]
        names = [self.frequency.value, self.specular.value, self.sides.value, lights]
        return " ".join([*names, *flags])


def variant_for(scene: Scene, *, clamp: bool = True) -> Variant:
    lights = [light for light in scene.active_lights() if light.type is not LightType.AMBIENT]
    terms = scene.shading.terms
    # A specular switch with no specular reflectance anywhere compiles no specular code.
    specular_used = terms.specular and any(any(o.material.ks) for o in scene.objects)
    return Variant(
        frequency=scene.shading.frequency,
        specular=scene.shading.specular,
        sides=scene.shading.sides,
        local_viewer=scene.shading.local_viewer and specular_used,
        num_directional=sum(light.type is LightType.DIRECTIONAL for light in lights),
        num_point=sum(light.type is LightType.POINT for light in lights),
        num_spot=sum(light.type is LightType.SPOT for light in lights),
        attenuation=any(light.attenuated for light in lights),
        light_ambient=terms.ambient and any(any(light.ambient_rgb()) for light in lights),
        emission=terms.emission and any(any(o.material.emission) for o in scene.objects),
        term_ambient=terms.ambient,
        term_diffuse=terms.diffuse,
        term_specular=specular_used,
        term_emission=terms.emission,
        clamp=clamp,
    )
