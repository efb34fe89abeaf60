"""Editing a lecture from the lab: a step rewritten from what the view shows, a
step inserted, the words of a step, and the file's text for Save (the lab's
header first, so that the write path knows the file as the lab's own)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from app.content import lectures
from app.content.lectures import Lecture
from app.model.scene import Scene
from app.scenefiles import presets


def base_scene(lecture: Lecture, index: int) -> Scene:
    """What step `index`'s changes apply to: its own `scene`, or the step before."""
    step = lecture.steps[index]
    if "scene" in step.written:
        base = lecture.path.parent if lecture.path is not None else Path(".")
        return lectures.base_scene_of(step.written["scene"], f"step {step.number}", base)
    return lecture.steps[index - 1].scene


def with_step_scene(lecture: Lecture, index: int, scene: Scene) -> Lecture:
    """The lecture with step `index` showing `scene`: its camera, terms and set
    rewritten as the differences from what it builds on; the steps after it
    that build on it see the change too."""
    written = {k: v for k, v in lecture.steps[index].written.items()
               if k not in ("set", "camera", "terms")}
    diff = presets.differences(base_scene(lecture, index), scene, words=False)
    if diff:
        written["set"] = diff
    return _rewritten(lecture, [*_written(lecture)[:index], written,
                                *_written(lecture)[index + 1:]])


def with_step_inserted(lecture: Lecture, index: int, scene: Scene) -> Lecture:
    """A new step after step `index`, showing `scene`, to be given its words."""
    step = {"heading": "A new step", "caption": "(what the class reads)",
            "notes": "(what the teacher reads)"}
    steps = [*_written(lecture)[:index + 1], step, *_written(lecture)[index + 1:]]
    lecture = _rewritten(lecture, steps)
    return with_step_scene(lecture, index + 1, scene)


def with_step_words(lecture: Lecture, index: int, heading: str, caption: str,
                    notes: str) -> Lecture:
    steps = _written(lecture)
    steps[index] = {**steps[index], "heading": heading, "caption": caption, "notes": notes}
    return _rewritten(lecture, steps)


def _written(lecture: Lecture) -> list[dict[str, Any]]:
    return [dict(s.written) for s in lecture.steps]


def _rewritten(lecture: Lecture, steps: list[dict[str, Any]]) -> Lecture:
    data: dict[str, Any] = {"title": lecture.title}
    if lecture.description:
        data["description"] = lecture.description
    data["steps"] = steps
    return lectures.from_dict(data, lecture.name, lecture.path)


def dumps(lecture: Lecture) -> str:
    """The lecture as a file says it (the lab's header first: its own file)."""
    from app.disk import toml_text
    from app.files import lab_header

    data: dict[str, Any] = {"title": lecture.title}
    if lecture.description:
        data["description"] = lecture.description
    data["steps"] = _written(lecture)
    return lab_header(f"the lecture {lecture.title} (docs/lectures.md)") + toml_text.dumps(data)
