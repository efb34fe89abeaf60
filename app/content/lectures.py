"""Lectures: a course's scenes in the order the teacher gives them (docs/lectures.md).

A lecture file (lectures/NAME.toml, or the user's own beside their presets) has a
title and ordered steps. Each step has a heading, a caption the class reads and
notes the teacher reads; its scene is a preset or file plus changes in --set's key
paths, or, with no `scene`, the step before it with the changes on top, so that a
lecture can add one thing at a time. Scene fields (the camera, the terms drawn,
anything `set` reaches) carry on to the next step; what a step shows beside the
scene (an instrument, a motion, an exercise) is its own. Labels carry on while
the objects stay.

Every mistake is one PresetError naming the file, the step and the key:
`lighting.toml: step 3 ("Diffuse"): set."material.shinyness": no such key`.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, TypeVar

from app.content import sweep
from app.disk import toml_text
from app.disk.messages import printable
from app.files import FileReadError, read_limited
from app.model.errors import PresetError
from app.model.scene import Scene
from app.scenefiles import presets, user_presets
from app.scenefiles.lecture_files import MAX_LECTURE_BYTES as MAX_LECTURE_BYTES
from app.scenefiles.lecture_files import STEP_CHUNK as STEP_CHUNK
from app.scenefiles.lecture_files import find as find
from app.scenefiles.lecture_files import lectures_dir as lectures_dir
from app.scenefiles.lecture_files import user_folder as user_folder
from app.teaching.instrument_modes import SplitMode, TermMode

MAX_STEPS = 200
MAX_CAPTION_LINES = 3
MAX_CAPTION_CHARS = 300  # three lines the class can read from the back of the room
MAX_HEADING_CHARS = 80
MAX_NOTES_CHARS = 4000
MAX_LABEL_CHARS = 40
DEFAULT_MOTION_SECONDS = 8.0
MAX_MOTION_SECONDS = 600.0
TERM_NAMES = ("ambient", "diffuse", "specular", "emission")
NO_BREAK = "\u00a0"
# The Code view's tabs (app/gui/panel_code.py draws them in this order).
CODE_TABS = ("Fixed-function C", "GLSL fragment", "GLSL vertex")
LECTURE_KEYS = ("title", "description", "steps")
STEP_KEYS = ("heading", "caption", "notes", "scene", "set", "camera", "terms", "labels",
             "show", "motion", "exercise")
SHOW_KEYS = ("probe", "plots", "normals", "split", "split_at", "false_colour", "code", "lines")
MOTION_KEYS = ("orbit_light", "vary", "seconds")
Mode = TypeVar("Mode", SplitMode, TermMode)


@dataclass(frozen=True)
class Show:
    """The instruments a step opens (docs/instruments.md)."""
    probe: tuple[float, float, float] | None = None  # a world point on a surface
    plots: bool = False
    normals: bool = False  # the mesh's normals drawn at its vertices
    split: SplitMode = SplitMode.OFF
    split_at: float = 0.5  # the split line, a fraction of the view's width: through the highlight
    false_colour: TermMode = TermMode.OFF
    code: str = ""  # one of CODE_TABS
    lines: tuple[int, int] | None = None  # first and last line of `code` to show


@dataclass(frozen=True)
class Motion:
    """What moves while the step is on show: a light circling the scene, a value
    running from START to STOP (as --vary spells it), over `seconds`."""
    orbit_light: int | None = None
    vary: sweep.Vary | None = None
    seconds: float = DEFAULT_MOTION_SECONDS

    def motions(self) -> list[Any]:
        from app.content import animate

        out: list[Any] = [] if self.orbit_light is None else [animate.OrbitLight(self.orbit_light)]
        return out + ([] if self.vary is None else [self.vary])


@dataclass(frozen=True)
class Step:
    number: int  # from 1, as the teacher counts them
    heading: str
    caption: str
    notes: str
    scene: Scene  # the scene as the step writes it, every change applied
    labels: tuple[str, ...] = ()  # one per object; "" for none
    show: Show = field(default_factory=Show)
    motion: Motion | None = None
    exercise: str = ""  # an exercise's name: stepping here opens it
    written: dict[str, Any] = field(default_factory=dict, compare=False)  # the step as in the file
    # The preset or file the scene starts from (named here or by a step before), as read.
    based_on: tuple[str, Scene] | None = field(default=None, compare=False, repr=False)

    @property
    def caption_lines(self) -> list[str]:
        """The caption's lines as the class reads them, wrapped where they
        must be: each equation's "=" is held to the words on either side by
        no-break spaces, which ImGui's wrapping and the slides' treat as part
        of a word (at 2x step 13 read "... like a mirror: I" over "= Ip ks (R·V)^n")."""
        return [line.replace(" = ", f"{NO_BREAK}={NO_BREAK}")
                for line in self.caption.splitlines()]


@dataclass(frozen=True)
class Lecture:
    title: str
    steps: tuple[Step, ...]
    description: str = ""
    path: Path | None = None  # the file it was read from

    @property
    def name(self) -> str:
        return self.path.stem if self.path is not None else self.title


# ---------------------------------------------------------------- finding


# lectures_dir, user_folder and find: app.scenefiles.lecture_files, beside the
# test that tells a lecture from a scene when a path is opened.


def listing() -> list[Path]:
    """The lab's lectures, then the user's, by name."""
    out = sorted(lectures_dir().glob("*.toml"))
    with contextlib.suppress(OSError):  # an unreadable user folder lists nothing of its own
        out += sorted(p for p in user_folder().glob("*.toml") if p.is_file())
    return out


# ---------------------------------------------------------------- reading


def load(path: str | Path) -> Lecture:
    path = Path(path)
    source = printable(path)
    if not path.exists():
        raise PresetError(source, "", "no such lecture (`lightlab lecture list` names them)")
    try:
        raw = read_limited(path, MAX_LECTURE_BYTES)
    except FileReadError as e:
        raise PresetError(source, "", e.reason.replace("at most", "a lecture is at most")) from None
    return loads(raw, source, path)


def loads(raw: bytes | str, source: str = "<lecture>", path: Path | None = None) -> Lecture:
    try:
        text = raw.decode("utf-8") if isinstance(raw, bytes) else raw
    except UnicodeDecodeError as e:
        raise PresetError(source, "", f"is not UTF-8 text (byte {e.start})") from None
    try:
        data = toml_text.parse(text.removeprefix("\ufeff"))
    except toml_text.TomlError as e:  # tomllib's complaint, too deep, or anything it raised
        raise PresetError(source, "", f"is not valid TOML: {e}") from None
    return from_dict(data, source, path)


def from_dict(data: dict[str, Any], source: str = "<lecture>",
              path: Path | None = None) -> Lecture:
    _known(data, LECTURE_KEYS, source, "")
    title = _text(data.get("title"), source, "title", MAX_HEADING_CHARS, required=True)
    description = _text(data.get("description", ""), source, "description", MAX_NOTES_CHARS)
    steps = data.get("steps")
    if not isinstance(steps, list) or not steps:
        raise PresetError(source, "steps", "expected at least one [[steps]] table")
    if len(steps) > MAX_STEPS:
        raise PresetError(source, "steps", f"at most {MAX_STEPS} steps, got {len(steps)}")
    base = path.parent if path is not None else Path(".")
    out: list[Step] = []
    for i, written in enumerate(steps):
        if not isinstance(written, dict):
            raise PresetError(source, f"step {i + 1}", "expected a [[steps]] table")
        out.append(_step(written, i + 1, out[-1] if out else None, source, base, title))
    return Lecture(title, tuple(out), description, path)


def _step(written: dict[str, Any], number: int, before: Step | None, source: str,
          base: Path, lecture: str) -> Step:
    heading = written.get("heading")
    where = f"{source}: step {number}" + (f" ({heading!r})" if isinstance(heading, str) else "")
    _known(written, STEP_KEYS, where, "")
    heading = _text(heading, where, "heading", MAX_HEADING_CHARS, required=True)
    caption = _text(written.get("caption"), where, "caption", MAX_CAPTION_CHARS, required=True)
    if len(caption.splitlines()) > MAX_CAPTION_LINES:
        raise PresetError(where, "caption", f"at most {MAX_CAPTION_LINES} lines, the class reads "
                          f"it from the back of the room; got {len(caption.splitlines())}")
    notes = _text(written.get("notes", ""), where, "notes", MAX_NOTES_CHARS)
    if "scene" in written:
        scene = base_scene_of(written["scene"], where, base)
        based_on: tuple[str, Scene] | None = (str(written["scene"]), scene)
    elif before is None:
        raise PresetError(where, "scene", "the first step needs a scene (a preset or a file)")
    else:
        scene, based_on = before.scene, before.based_on
    for key, value in changes(written, where):
        try:
            scene = presets.apply_value(scene, key, value, where)
        except PresetError as e:
            raise PresetError(where, _change_key(written, key), e.message) from None
    scene = _in_its_own_words(scene, based_on, f"{lecture}, step {number}", heading)
    carried = before.labels if before is not None and "scene" not in written else ()
    labels = _labels(written["labels"], scene, where) if "labels" in written else carried
    if len(labels) > len(scene.objects):
        labels = labels[:len(scene.objects)]
    return Step(number, heading, caption, notes, scene, labels,
                _show(written.get("show", {}), where),
                _motion(written["motion"], scene, where) if "motion" in written else None,
                _exercise(written.get("exercise", ""), where), written, based_on)


def _in_its_own_words(scene: Scene, based_on: tuple[str, Scene] | None, step: str,
                      heading: str) -> Scene:
    """A step's scene that changes what it starts from no longer carries that
    scene's title and description ("The course's init(): ... exactly"), which
    the Scene panel, an F12 screenshot and Save As would pass on as the
    step's; it says what it was made from and what changed, as an edited
    preset saved under its own name does (app.state.documents.retitled)."""
    if based_on is None:
        return scene
    name, origin = based_on
    changed = presets.differences(origin, scene, words=False)
    if not changed:  # as read, or a step that put back what the one before changed
        return replace(scene, title=origin.title, description=origin.description)
    listed = [f"{key} = {presets.quoted(value)}" for key, value in list(changed.items())[:6]]
    if len(changed) > 6:
        listed.append(f"and {len(changed) - 6} more")
    was = f" Its description was: {origin.description}" if origin.description else ""
    return replace(scene, title=f"{step}: {heading}", description=(
        f"Made for {step} from {name} ({origin.title}), with {'; '.join(listed)}.{was}"))


def changes(written: dict[str, Any], where: str) -> Iterator[tuple[str, Any]]:
    """A step's changes as (key path, value), in the order they apply: the
    camera table, the terms table, then `set` (whose quoted keys are paths;
    tables inside it are walked, so `set = { material = { shininess = 5 } }`
    says the same)."""
    for table, prefix in (("camera", "camera."), ("terms", "shading.terms.")):
        if table in written:
            value = written[table]
            if not isinstance(value, dict):
                raise PresetError(where, table, f"expected a table, got {presets.quoted(value)}")
            if table == "terms":
                for k, v in value.items():
                    if k not in TERM_NAMES:
                        raise PresetError(where, f"terms.{k}",
                                          f"expected one of {', '.join(TERM_NAMES)}")
                    if not isinstance(v, bool):
                        raise PresetError(where, f"terms.{k}", "expected true or false")
            yield from _paths(value, prefix)
    if "set" in written:
        value = written["set"]
        if not isinstance(value, dict):
            raise PresetError(where, "set", 'expected a table like { "material.shininess" = 5 }')
        yield from _paths(value, "")


def _paths(table: dict[str, Any], prefix: str) -> Iterator[tuple[str, Any]]:
    for key, value in table.items():
        if isinstance(value, dict):
            yield from _paths(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _change_key(written: dict[str, Any], path: str) -> str:
    if path.startswith("camera.") and "camera" in written:
        return path
    if path.startswith("shading.terms.") and "terms" in written:
        return "terms." + path.removeprefix("shading.terms.")
    return f'set."{path}"'


def base_scene_of(name: Any, where: str, base: Path) -> Scene:
    """The scene a step names (`scene = ...`), loaded; PresetError naming `where`."""
    if not isinstance(name, str) or not name.strip():
        raise PresetError(where, "scene", "expected a preset's name or a file's path")
    path = scene_path(name, base)
    if path is None:
        raise PresetError(where, "scene", f"no preset or file named {name!r} "
                          "(`lightlab render --help` lists where presets are found)")
    try:
        if path.suffix.lower() == ".png":
            from app.scenefiles.images import load_scene_from_png

            return load_scene_from_png(path)
        return presets.load(path)
    except PresetError as e:
        raise PresetError(where, "scene", str(e)) from None


def scene_path(name: str, base: Path) -> Path | None:
    """Where a step's `scene` is: a file relative to the lecture, or a preset
    (the lab's, then the user's); None if nowhere."""
    if Path(name).suffix or "/" in name:
        p = Path(name) if Path(name).is_absolute() else base / name
        return p if p.is_file() else None
    for p in (presets.preset_dir() / f"{name}.toml", user_presets.folder() / f"{name}.toml"):
        if p.is_file():
            return p
    return None


def _labels(value: Any, scene: Scene, where: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise PresetError(where, "labels", 'expected a list of texts, one per object: ["n = 5"]')
    if len(value) > len(scene.objects):
        raise PresetError(where, "labels", f"{len(value)} labels for {len(scene.objects)} objects")
    for i, v in enumerate(value):
        if len(v) > MAX_LABEL_CHARS or "\n" in v:
            raise PresetError(where, f"labels[{i}]", f"one line of at most {MAX_LABEL_CHARS} "
                              "characters")
    return tuple(value)


def _show(value: Any, where: str) -> Show:
    if not isinstance(value, dict):
        raise PresetError(where, "show", "expected a table like { split = \"gouraud | phong\" }")
    _known(value, SHOW_KEYS, where, "show.")
    show = Show()
    if "probe" in value:
        show = replace(show, probe=_point(value["probe"], where, "show.probe"))
    if "plots" in value:
        if not isinstance(value["plots"], bool):
            raise PresetError(where, "show.plots", "expected true or false")
        show = replace(show, plots=value["plots"])
    if "normals" in value:
        if not isinstance(value["normals"], bool):
            raise PresetError(where, "show.normals", "expected true or false")
        show = replace(show, normals=value["normals"])
    if "split" in value:
        show = replace(show, split=_choice(value["split"], SplitMode, where, "show.split"))
    if "split_at" in value:
        at = value["split_at"]
        if not (isinstance(at, int | float) and not isinstance(at, bool) and 0.05 <= at <= 0.95):
            raise PresetError(where, "show.split_at", "expected a fraction of the view's width, "
                              "0.05 ... 0.95")
        if show.split is SplitMode.OFF:
            raise PresetError(where, "show.split_at", "needs show.split, the two sides")
        show = replace(show, split_at=float(at))
    if "false_colour" in value:
        show = replace(show, false_colour=_choice(value["false_colour"], TermMode, where,
                                                  "show.false_colour"))
    if "code" in value:
        if value["code"] not in CODE_TABS:
            raise PresetError(where, "show.code", "expected one of "
                              + ", ".join(f'"{t}"' for t in CODE_TABS))
        show = replace(show, code=value["code"])
    if "lines" in value:
        lines = value["lines"]
        if not show.code:
            raise PresetError(where, "show.lines", "needs show.code, the tab the lines are in")
        if not (isinstance(lines, list) and len(lines) == 2
                and all(isinstance(n, int) and not isinstance(n, bool) for n in lines)
                and 1 <= lines[0] <= lines[1] <= 100_000):
            raise PresetError(where, "show.lines", "expected [FIRST, LAST], line numbers from 1")
        show = replace(show, lines=(lines[0], lines[1]))
    return show


def _choice(value: Any, kind: type[Mode], where: str, key: str) -> Mode:
    try:
        return kind(value)
    except ValueError:
        names = ", ".join(f'"{m.value}"' for m in kind)
        raise PresetError(where, key, f"expected one of {names}, got {presets.quoted(value)}"
                          ) from None


def _point(value: Any, where: str, key: str) -> tuple[float, float, float]:
    if not (isinstance(value, list) and len(value) == 3
            and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
            and all(math.isfinite(v) and abs(v) < 1e6 for v in value)):
        raise PresetError(where, key, "expected a point [x, y, z] in world units")
    return (float(value[0]), float(value[1]), float(value[2]))


def _motion(value: Any, scene: Scene, where: str) -> Motion:
    if not isinstance(value, dict):
        raise PresetError(where, "motion", 'expected a table like { orbit_light = 0 }')
    _known(value, MOTION_KEYS, where, "motion.")
    if "orbit_light" not in value and "vary" not in value:
        raise PresetError(where, "motion", "expected orbit_light = N or vary = "
                          '"KEY=START:STOP[:log]"')
    motion = Motion()
    if "orbit_light" in value:
        n = value["orbit_light"]
        if not isinstance(n, int) or isinstance(n, bool) or not 0 <= n < len(scene.lights):
            raise PresetError(where, "motion.orbit_light",
                              f"expected a light's index, 0 ... {len(scene.lights) - 1}")
        motion = replace(motion, orbit_light=n)
    if "vary" in value:
        if not isinstance(value["vary"], str):
            raise PresetError(where, "motion.vary", 'expected "KEY=START:STOP[:log]"')
        try:
            vary = sweep.parse_vary(value["vary"], default_steps=2, source=where)
            sweep.with_value(scene, vary.path, vary.values[0], where)
            sweep.with_value(scene, vary.path, vary.values[-1], where)
        except PresetError as e:
            raise PresetError(where, "motion.vary", e.message) from None
        motion = replace(motion, vary=vary)
    if "seconds" in value:
        s = value["seconds"]
        if not (isinstance(s, int | float) and not isinstance(s, bool)
                and 1.0 <= s <= MAX_MOTION_SECONDS):
            raise PresetError(where, "motion.seconds", f"expected 1 ... {MAX_MOTION_SECONDS:g}")
        motion = replace(motion, seconds=float(s))
    return motion


def _exercise(value: Any, where: str) -> str:
    if value == "":
        return ""
    from app.resources import exercises_path

    if not isinstance(value, str) or not (exercises_path() / f"{value}.toml").is_file():
        names = ", ".join(sorted(p.stem for p in exercises_path().glob("*.toml")))
        raise PresetError(where, "exercise", f"expected one of {names}, got "
                          f"{presets.quoted(value)}")
    return value


def _known(table: dict[str, Any], keys: tuple[str, ...], where: str, prefix: str) -> None:
    for key in table:
        if key not in keys:
            raise PresetError(where, f"{prefix}{key}", "unknown field; expected one of "
                              + ", ".join(keys))


def _text(value: Any, where: str, key: str, limit: int, *, required: bool = False) -> str:
    if value is None and required:
        raise PresetError(where, key, "missing; every step has a heading and a caption"
                          if key in ("heading", "caption") else "missing")
    if not isinstance(value, str):
        raise PresetError(where, key, f"expected text, got {presets.quoted(value)}")
    text = value.strip()
    if required and not text:
        raise PresetError(where, key, "is empty")
    if len(text) > limit:
        raise PresetError(where, key, f"at most {limit} characters, got {len(text)}")
    return text


# ---------------------------------------------------------------- a step's picture


def step_scene(step: Step, seconds: float = 0.0) -> Scene:
    """The step's scene `seconds` into its motion (the still: 0)."""
    if step.motion is None or seconds <= 0.0:
        return step.scene
    from app.content import animate

    frames = 1000
    t = min(seconds / step.motion.seconds, 1.0)
    return animate.frame_scene(step.scene, step.motion.motions(), round(t * (frames - 1)),
                               frames)


def step_marker(lecture: Lecture, step: Step) -> str:
    """What a step's PNG carries so that opening it opens the lecture there."""
    where = str(lecture.path.resolve()) if lecture.path is not None else lecture.name
    return f"{where}#{step.number}"
