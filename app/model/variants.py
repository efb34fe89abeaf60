"""Scene -> Variant: the structural features a scene uses, nothing more.

A Variant decides which code is compiled (each field becomes a #define that
shaders/lighting.glsl declares with its default); the continuous values a
slider moves stay uniforms, so moving a slider never recompiles. Pure Python:
testable without a GL context.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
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


def option(define: str, *, codes: Mapping[Any, int] | None = None,
           runtime: bool = True) -> dict[str, Any]:
    """The metadata of a Variant field that is a shader option: compiled in as
    `#define <define> <value>` (through `codes` for an enum), and in the
    all-features baseline read from the uniform `u_<define in lower case>`
    when `runtime`."""
    return {"define": define, "codes": codes, "runtime": runtime}


def enum_codes() -> dict[str, int]:
    """Every enum option's codes by the shader's name for them, SHADING_FLAT,
    SPECULAR_BLINN, SIDES_ABS, OUTPUT_N_DOT_L...: the one source the GLSL's
    constants are generated from."""
    codes: dict[str, int] = {f"OUTPUT_{o.name}": int(o) for o in Output}
    for f in fields(Variant):
        table = f.metadata.get("codes")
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
    # Each field with `option(...)` is a #define of shaders/lighting.glsl:
    # `defines()` and `runtime_options()` are generated from these.
    frequency: Frequency = field(metadata=option("SHADING", codes=SHADING_CODES, runtime=False))
    specular: SpecularModel = field(metadata=option("SPECULAR", codes=SPECULAR_CODES))
    sides: Sides = field(metadata=option("SIDES", codes=SIDES_CODES))
    local_viewer: bool = field(metadata=option("LOCAL_VIEWER"))
    num_directional: int = field(metadata=option("NUM_DIRECTIONAL"))
    num_point: int = field(metadata=option("NUM_POINT"))
    num_spot: int = field(metadata=option("NUM_SPOT"))
    # Some point or spot light is attenuated; some light carries its own
    # GL_AMBIENT colour; some object emits.
    attenuation: bool = field(metadata=option("ATTENUATION"))
    light_ambient: bool = field(metadata=option("LIGHT_AMBIENT"))
    emission: bool = field(metadata=option("EMISSION"))
    term_ambient: bool = field(metadata=option("TERM_AMBIENT"))
    term_diffuse: bool = field(metadata=option("TERM_DIFFUSE"))
    term_specular: bool = field(metadata=option("TERM_SPECULAR"))
    term_emission: bool = field(metadata=option("TERM_EMISSION"))
    clamp: bool = field(metadata=option("CLAMP"))
    # The all-features baseline: every option but the shading frequency read
    # from uniforms at run time (see `baseline` and docs/variants.md).
    all_features: bool = False
    # A term view instead of the lit colour (per-pixel shading only). Like the
    # frequency, compile-time in the baseline too: it changes the output.
    output: Output = Output.TOTAL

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
        compiled = {f.metadata["define"]: _encode(getattr(self, f.name), f.metadata["codes"])
                    for f in fields(self) if "define" in f.metadata and not f.metadata["runtime"]}
        compiled["OUTPUT"] = int(self.output)
        if self.all_features:
            return {**compiled, "UBER": 1}
        return {**compiled, **self.runtime_options()}

    def runtime_options(self) -> dict[str, int]:
        """Every option except the shading frequency, by #define name: a
        specialised build compiles them in, the baseline reads each one from
        the uniform `u_<name in lower case>`."""
        return {f.metadata["define"]: _encode(getattr(self, f.name), f.metadata["codes"])
                for f in fields(self) if f.metadata.get("runtime")}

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
