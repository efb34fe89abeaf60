"""The exercises: exercises/*.toml, loaded and checked once, and their scenes.

An exercise names the library functions a student writes (with the lab's own
signatures), the base scene they are checked on, a few shown variations and
a seed from which more scenes are generated at grading time, the checks (one
per term: the scene with every other term's coefficients set to zero, so a
wrong term shows in its own check whatever the student's code does), and a
tolerance in 8-bit levels.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from app.disk import toml_text
from app.model.scene import LightType, Scene, SpecularModel
from app.resources import exercises_path
from app.scenefiles import presets
from app.scenefiles.presets import PresetError

MAX_EXERCISE_BYTES = 1 << 18
TERMS = ("ambient", "diffuse", "specular")
LIGHT_SETS = ("all", "directional", "point", "spot")
# The lab's guards, which every exercise may call: they answer no term
# (a zero vector's direction, 0^0 and a cosine rounded past 1).
HELPERS = frozenset({"safe_normalize", "pow_guarded"})
# What an exercise's contract may name, for its scenes and probes to cover
# (tests/test_exercise_conditions.py holds each exercise to its list).
CONDITIONS = ("light behind", "grazing", "N·L = 0", "R·V < 0", "pow of a negative",
              "viewer off the axis", "local viewer", "several lights", "attenuation",
              "share above 1", "spot edge")
DEFAULT_TIME_LIMIT = 60.0  # seconds per submission graded: compile and every scene


# A template's first line names its exercise: `lightlab grade` and the panel read it.
_HEADER = re.compile(r"^//\s*lightlab exercise:\s*([\w-]+)")


def named_in(text: str) -> str | None:
    """The exercise a file's first line names, if any."""
    m = _HEADER.match(text)
    return m.group(1) if m else None


class ExerciseError(ValueError):
    """A bad exercise name or file, in one line."""


@dataclass(frozen=True)
class Function:
    name: str
    signature: str  # "float diffuse(vec3 N, vec3 L)", as shaders/lighting.glsl has it
    wrong: str  # the template's body: a marked wrong value
    solution: str  # the teacher's body


@dataclass(frozen=True)
class Check:
    name: str  # the term or the light it isolates: what a failure names
    terms: tuple[str, ...]  # the terms whose coefficients are kept
    lights: str  # which lights stay on


@dataclass(frozen=True)
class Exercise:
    name: str
    title: str
    summary: str
    instructions: str  # Markdown
    functions: tuple[Function, ...]
    checks: tuple[Check, ...]
    scene: Scene
    shown: tuple[tuple[str, ...], ...]  # override lists, one per shown variation
    generated: int
    seed: int
    tolerance: float  # 8-bit levels (1/255 of full scale), per channel
    max_share: float  # share of a check's pixels allowed over the tolerance
    size: int  # pixels per side of each render
    ranges: dict[str, tuple[float, float]]  # what the generator may vary
    order: int = 99  # place in the course
    # The lab's functions the student's may call (the earlier exercises' answers);
    # any other of the lab's is refused (app.grading.glsl_ast).
    may_call: frozenset[str] = frozenset()
    # Per shown scene ("shown-3"), the checks it leaves dark on purpose (a light
    # behind the surface: a wrong term shows as light where there is none).
    dark: dict[str, frozenset[str]] = field(default_factory=dict)
    conditions: tuple[str, ...] = ()  # from CONDITIONS: what the scenes and probes cover

    @property
    def callable(self) -> frozenset[str]:
        """The lab's functions a submission may call."""
        return self.may_call | HELPERS

    @property
    def names(self) -> frozenset[str]:
        return frozenset(f.name for f in self.functions)

    def scenes(self, seed: int | None = None, generated: int | None = None
               ) -> list[tuple[str, Scene]]:
        """The shown scenes, then `generated` more drawn from `seed`."""
        out = [("shown-1", self.scene)]
        for i, overrides in enumerate(self.shown, start=2):
            scene = self.scene
            for assignment in overrides:
                scene = presets.apply_override(scene, assignment, f"exercise {self.name}")
            out.append((f"shown-{i}", scene))
        rng = random.Random(self.seed if seed is None else seed)
        for i in range(self.generated if generated is None else generated):
            out.append((f"generated-{i + 1}", generate(self.scene, self.ranges, rng)))
        return out

    def check_scene(self, scene: Scene, check: Check) -> Scene:
        """`scene` with only `check`'s terms and lights left. A term is taken
        out by a zero coefficient, not by its switch, so the student's code
        runs as it is (a light_terms that ignores the switches is checked
        too); specular by the lights' colour, so the compiled variant (which
        drops specular code where no material has ks) stays the same; a light
        is taken out by a zero intensity, for the same reason."""
        zero = (0.0, 0.0, 0.0)
        objects = []
        for obj in scene.objects:
            m = obj.material
            m = replace(m, ka=m.ka if "ambient" in check.terms else zero,
                        kd=m.kd if "diffuse" in check.terms else zero, emission=zero)
            objects.append(replace(obj, material=m))
        lights = []
        for light in scene.lights:
            if light.type is not LightType.AMBIENT:
                if check.lights not in ("all", light.type.value):
                    # Dark rather than off: the light counts stay, and with
                    # them the uniforms a submission may name (u_spot_...).
                    light = replace(light, intensity=0.0)
                if "specular" not in check.terms:
                    light = replace(light, specular=zero)
            lights.append(light)
        return replace(scene, objects=tuple(objects), lights=tuple(lights))

    def rules(self) -> str:
        """What the instructions must say and the grader holds to: the scenes'
        specular model and viewer, and which of the lab's functions may be called."""
        shading = self.scene.shading
        model = ("Blinn's half vector, (N·H)^n" if shading.specular is SpecularModel.BLINN
                 else "Phong's (R·V)^n")
        viewer = ("a local viewer (V from the point to the camera)" if shading.local_viewer
                  else "an infinite viewer (V the same at every point)")
        calls = ("You may call the lab's "
                 + ", ".join(f"`{n}`" for n in sorted(self.may_call) + sorted(HELPERS)))
        return (f"The scenes use {model} and {viewer}. {calls}, besides GLSL's own "
                "(dot, max, pow, normalize, ...); a call to any other function of the lab's "
                "is refused, with its line.")

    def template(self) -> str:
        lines = [f"// lightlab exercise: {self.name}", f"// {self.title}", "//"]
        lines += [f"// {line}".rstrip() for line in self.instructions.strip().splitlines()]
        lines += ["//", *(f"// {line}" for line in _wrap(self.rules()))]
        lines += ["//", "// Write the bodies below. Only these functions may be defined here;",
                  f"// grade with: lightlab grade FILE.glsl --exercise {self.name}", ""]
        for f in self.functions:
            lines += [f"{f.signature} {{",
                      f"    {f.wrong}  // TODO(lightlab): a wrong value; write the term", "}", ""]
        return "\n".join(lines)

    def solution(self) -> str:
        lines = [f"// lightlab exercise: {self.name} (the teacher's solution)", ""]
        for f in self.functions:
            body = "\n".join(f"    {line}".rstrip() for line in f.solution.strip().splitlines())
            lines += [f"{f.signature} {{", body, "}", ""]
        return "\n".join(lines)


def _wrap(text: str, width: int = 76) -> list[str]:
    import textwrap

    return textwrap.wrap(text, width)


def generate(base: Scene, ranges: dict[str, tuple[float, float]], rng: random.Random) -> Scene:
    """A variation of `base`: lights moved and re-aimed, material and exponents
    redrawn within `ranges`, so a submission cannot be tuned to the shown scenes."""

    def pick(key: str, default: float) -> float:
        lo, hi = ranges.get(key, (default, default))
        return rng.uniform(lo, hi)

    def towards_camera() -> tuple[float, float, float]:
        # A direction on the camera's side (+z), so some of the subject is lit.
        while True:
            v = (rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.3, 1))
            n = sum(c * c for c in v) ** 0.5
            if 0.3 < n <= 1.0:
                return (v[0] / n, v[1] / n, v[2] / n)

    lights = []
    for light in base.lights:
        if light.type is LightType.DIRECTIONAL:
            d = towards_camera()
            light = replace(light, direction=(-d[0], -d[1], -d[2]))
        elif light.type in (LightType.POINT, LightType.SPOT):
            d, r = towards_camera(), pick("distance", 2.5)
            position = (d[0] * r, d[1] * r, d[2] * r)
            light = replace(light, position=position)
            if "attenuation_linear" in ranges or "attenuation_quadratic" in ranges:
                light = replace(light, attenuation=(
                    1.0, pick("attenuation_linear", 0.0), pick("attenuation_quadratic", 0.0)))
            if light.type is LightType.SPOT:
                aim = (rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2))
                axis = tuple(a - p for a, p in zip(aim, position, strict=True))
                light = replace(light, direction=(axis[0], axis[1], axis[2]),
                                spot_cutoff=pick("cutoff", light.spot_cutoff),
                                spot_exponent=pick("exponent", light.spot_exponent))
        lights.append(light)
    objects = []
    for obj in base.objects:
        m = obj.material
        m = replace(m, shininess=pick("shininess", m.shininess),
                    kd=tuple(round(rng.uniform(0.3, 1.0), 3) for _ in range(3)),  # type: ignore[arg-type]
                    ka=tuple(round(rng.uniform(0.2, 1.0), 3) for _ in range(3)))  # type: ignore[arg-type]
        objects.append(replace(obj, material=m))
    scene = replace(base, lights=tuple(lights), objects=tuple(objects))
    presets.check(scene, "generated scene")
    return scene


def exercise_dir() -> Path:
    return exercises_path()


def names() -> list[str]:
    return sorted(p.stem for p in exercise_dir().glob("*.toml"))


def all_exercises() -> list[Exercise]:
    return sorted((load(n) for n in names()), key=lambda e: (e.order, e.name))


def load(name: str) -> Exercise:
    path = exercise_dir() / f"{name}.toml"
    if "/" in name or not path.is_file():
        raise ExerciseError(f"no exercise {name!r}; the exercises are: {', '.join(names())}")
    raw = path.read_bytes()
    if len(raw) > MAX_EXERCISE_BYTES:
        raise ExerciseError(f"{path}: larger than {MAX_EXERCISE_BYTES} bytes")
    try:
        data = toml_text.parse(raw.decode("utf-8"))
        return _parse(name, data, str(path))
    except (toml_text.TomlError, UnicodeDecodeError) as e:
        raise ExerciseError(f"{path}: not TOML ({e})") from None
    except (KeyError, TypeError, ValueError) as e:
        if isinstance(e, PresetError):
            raise ExerciseError(str(e)) from None
        raise ExerciseError(f"{path}: {e!s}") from None


def _parse(name: str, data: dict[str, Any], source: str) -> Exercise:
    functions = tuple(
        Function(name=_function_name(f["signature"]), signature=str(f["signature"]),
                 wrong=str(f["wrong"]), solution=str(f["solution"]))
        for f in data["functions"])
    checks = []
    for c in data["checks"]:
        terms = tuple(c.get("terms", TERMS))
        lights = str(c.get("lights", "all"))
        if not set(terms) <= set(TERMS) or lights not in LIGHT_SETS:
            raise ValueError(f"check {c.get('name')!r}: terms from {TERMS}, "
                             f"lights from {LIGHT_SETS}")
        checks.append(Check(str(c["name"]), terms, lights))
    ranges = {k: (float(v[0]), float(v[1])) for k, v in data.get("generate", {}).items()}
    exercise = Exercise(
        name=name, title=str(data["title"]), summary=str(data["summary"]),
        instructions=str(data["instructions"]), functions=functions, checks=tuple(checks),
        scene=presets.from_dict(data["scene"], f"{source}: scene"),
        shown=tuple(tuple(s["set"]) for s in data.get("shown", [])),
        generated=int(data.get("generated", 3)), seed=int(data.get("seed", 0)),
        tolerance=float(data.get("tolerance", 2.0)), max_share=float(data.get("max_share", 0.0)),
        size=int(data.get("size", 64)), ranges=ranges, order=int(data.get("order", 99)),
        may_call=frozenset(str(n) for n in data.get("may_call", [])),
        conditions=_conditions(data.get("conditions", [])),
        dark={f"shown-{i}": frozenset(str(c) for c in s.get("dark", []))
              for i, s in enumerate(data.get("shown", []), start=2) if s.get("dark")})
    return exercise


def _conditions(names: list[Any]) -> tuple[str, ...]:
    unknown = [n for n in names if n not in CONDITIONS]
    if unknown:
        raise ValueError(f"conditions: {unknown[0]!r} is not one of {', '.join(CONDITIONS)}")
    return tuple(str(n) for n in names)


def _function_name(signature: str) -> str:
    head = signature.split("(", 1)[0].split()
    if len(head) != 2:
        raise ValueError(f"signature {signature!r}: expected 'type name(params)'")
    return head[1]
