"""Lectures (issue 23): the file format and its one-line errors, the shipped
lecture against the course notes' order, stepping without a window, editing,
`lightlab lecture list | render | export`, and the Python API."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageDraw, ImageFont

from app import api
from app.cli import main
from app.content import lectures, slides
from app.disk import pngfile
from app.files import FileWriteError
from app.geometry.light_placement import in_view, object_bounds
from app.model.scene import LightType, Scene, SpecularModel
from app.render.renderer import Renderer
from app.scenefiles import opening, presets
from app.scenefiles.presets import PresetError
from app.state import documents, lecture_player
from app.state.instruments import SplitMode
from app.state.lecture_player import LecturePlayer
from app.state.state import AppState
from tests.conftest import ROOT

SMALL = (320, 180)


@pytest.fixture(scope="module")
def lighting() -> lectures.Lecture:
    return lectures.load(lectures.find("lighting"))


def _drawn(scene: Scene) -> Scene:
    """What a scene draws: all of it but its title and description, which a
    step that changes its preset rewrites to say so."""
    return replace(scene, title="", description="")


def _write(tmp_path: Path, text: str, name: str = "talk.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


# ---------------------------------------------------------------- the format


TWO_STEPS = '''
title = "Exponent"
[[steps]]
heading = "Low n"
caption = "A wide, dull highlight."
notes = "Ask what n = 500 will look like."
scene = "course-init"
set = { "material.shininess" = 5 }
labels = ["n = 5"]
show = { split = "phong | blinn" }
[[steps]]
heading = "High n"
caption = "A small, sharp highlight."
set = { material = { shininess = 500 } }
terms = { ambient = false }
'''


def test_a_step_without_a_scene_builds_on_the_one_before(tmp_path: Path) -> None:
    talk = lectures.load(_write(tmp_path, TWO_STEPS))
    first, second = talk.steps
    course = presets.load(presets.find("course-init"))
    assert _drawn(first.scene) == _drawn(presets.apply_value(course, "material.shininess", 5))
    # The second step's changes on top of the first's scene: shininess, and the terms.
    assert second.scene.objects[0].material.shininess == 500
    assert not second.scene.shading.terms.ambient and second.scene.shading.terms.diffuse
    assert second.scene.camera == first.scene.camera
    assert second.labels == ("n = 5",), "labels carry on while the objects stay"
    assert second.show == lectures.Show(), "what a step shows beside its scene is its own"
    assert first.notes and first.caption == "A wide, dull highlight."


MISTAKES = [
    # (what is wrong, the TOML, the start of the one line)
    ("an unknown top-level key", 'title = "t"\nslides = 1\n[[steps]]\nheading = "h"\n'
     'caption = "c"\nscene = "course-init"', "talk.toml: slides: unknown field"),
    ("no steps", 'title = "t"', "talk.toml: steps: expected at least one"),
    ("an unknown step field", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\ncolour = 1', 'talk.toml: step 1 (\'h\'): colour: unknown field'),
    ("a missing preset", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-inti"', "talk.toml: step 1 ('h'): scene: no preset or file named"),
    ("a bad key in set", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nset = { "material.shinyness" = 5 }',
     "talk.toml: step 1 ('h'): set.\"material.shinyness\": unknown key (expected one of: "),
    ("a value out of range", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nset = { "material.shininess" = -5 }',
     "talk.toml: step 1 ('h'): set.\"material.shininess\": "),
    ("no heading", 'title = "t"\n[[steps]]\ncaption = "c"\nscene = "course-init"',
     "talk.toml: step 1: heading: missing"),
    ("four caption lines", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "a\\nb\\nc\\nd"\n'
     'scene = "course-init"', "talk.toml: step 1 ('h'): caption: at most 3 lines"),
    ("a first step without a scene", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"',
     "talk.toml: step 1 ('h'): scene: the first step needs a scene"),
    ("a term that is not one", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nterms = { glow = false }', "talk.toml: step 1 ('h'): terms.glow"),
    ("more labels than objects", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nlabels = ["a", "b"]', "talk.toml: step 1 ('h'): labels: 2 labels"),
    ("an unknown instrument", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nshow = { heatmap = true }', "talk.toml: step 1 ('h'): show.heatmap"),
    ("a split that is not one", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nshow = { split = "left | right" }',
     "talk.toml: step 1 ('h'): show.split: expected one of"),
    ("a split line without a split", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nshow = { split_at = 0.3 }', "talk.toml: step 1 ('h'): show.split_at"),
    ("lines without code", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nshow = { lines = [1, 2] }', "talk.toml: step 1 ('h'): show.lines"),
    ("a light that is not there", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nmotion = { orbit_light = 3 }',
     "talk.toml: step 1 ('h'): motion.orbit_light"),
    ("a vary that cannot apply", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nmotion = { vary = "material.shininess=1:-5" }',
     "talk.toml: step 1 ('h'): motion.vary"),
    ("an unknown exercise", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\nexercise = "refraction"', "talk.toml: step 1 ('h'): exercise"),
    ("the second step's mistake", 'title = "t"\n[[steps]]\nheading = "h"\ncaption = "c"\n'
     'scene = "course-init"\n[[steps]]\nheading = "two"\ncaption = "c"\nset = { "x.y" = 1 }',
     "talk.toml: step 2 ('two'): set.\"x.y\": no such key"),
    ("not TOML", 'title = "t"\n[[steps]\n', "talk.toml: is not valid TOML"),
]


@pytest.mark.parametrize(("what", "text", "start"), MISTAKES, ids=[m[0] for m in MISTAKES])
def test_a_mistake_is_one_line_naming_the_step_and_the_key(
        tmp_path: Path, what: str, text: str, start: str) -> None:
    with pytest.raises(PresetError) as caught:
        lectures.load(_write(tmp_path, text))
    message = str(caught.value).replace(str(tmp_path) + "/", "")
    assert message.startswith(start), (what, message)
    assert "\n" not in message


def test_the_command_line_says_a_mistake_in_one_line_and_writes_nothing(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = _write(tmp_path, MISTAKES[4][1])
    assert main(["lecture", "render", str(bad), "-o", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("lightlab: error: ") and "set.\"material.shinyness\"" in err
    assert len(err.splitlines()) == 1
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------- the shipped lecture


def test_the_lighting_lecture_follows_the_course_notes(lighting: lectures.Lecture) -> None:
    assert 15 <= len(lighting.steps) <= 30
    headings = " | ".join(s.heading.lower() for s in lighting.steps)
    # The notes' order: illumination and lighting, the components, ambient,
    # directional, point with attenuation, spot, normals, diffuse, specular with n,
    # Blinn's half vector, the sum, colour, flat / Gouraud / Phong, the OpenGL steps.
    order = ["illumination", "components", "ambient", "directional", "point", "attenuation",
             "spot", "normal", "diffuse", "specular", "blinn", "sum", "colour", "flat",
             "gouraud", "phong shading", "opengl steps", "init()"]
    at = [headings.find(word) for word in order]
    assert -1 not in at, dict(zip(order, at, strict=True))
    assert at == sorted(at), "the steps follow the notes' order"
    captions = " ".join(s.caption for s in lighting.steps).lower()
    notes = ROOT.parent / "shared" / "course-notes.txt"
    # Phrases the captions quote from the notes (checked against the notes where
    # the checkout has them beside it, as CI's does).
    for phrase in ("luminous flux", "reflected from a 3d point", "all rays are parallel",
                   "a total hack", "falls off to 0", "per r, g and b"):
        assert phrase in captions, phrase
        if notes.exists() and phrase not in ("falls off to 0", "per r, g and b"):
            assert phrase in notes.read_text().lower(), phrase
    labels = {label for s in lighting.steps for label in s.labels}
    assert {"n = 5", "n = 50", "n = 500"} <= labels
    vary = [s.motion.vary for s in lighting.steps if s.motion and s.motion.vary]
    assert any(v.path.endswith("shininess") and v.values[0] == 1 and v.values[-1] == 500
               for v in vary), "n from 1 to 500"


def test_every_step_has_its_objects_and_its_lights_in_view(lighting: lectures.Lecture) -> None:
    aspect = 16 / 9
    for s in lighting.steps:
        for i, b in enumerate(object_bounds(s.scene)):
            if s.scene.objects[i].mesh == "plane":
                continue  # a floor runs out of the picture by design
            assert in_view(s.scene.camera, aspect, b.centre), f"step {s.number}: object {i}"
        for k, light in enumerate(s.scene.lights):
            if light.type in (LightType.POINT, LightType.SPOT):
                assert in_view(s.scene.camera, aspect, np.asarray(light.position)), \
                    f"step {s.number} ({s.heading}): light {k}'s glyph is out of view"


def test_a_caption_that_writes_one_specular_term_draws_that_term(
        lighting: lectures.Lecture) -> None:
    """"Specular reflection" and "n from 1 to 500" wrote I = Ip ks (R·V)^n over
    course-init, whose OpenGL convention draws Blinn's (N·H)^n: the class read
    one term and saw the other, and the plot drew the other's lobe. A step whose
    caption writes only one of the two (and no split showing both) draws it."""
    checked = []
    for s in lighting.steps:
        rv, nh = "(R·V)^n" in s.caption, "(N·H)^n" in s.caption
        if rv == nh or s.show.split is not SplitMode.OFF:
            continue
        expected = SpecularModel.PHONG if rv else SpecularModel.BLINN
        assert s.scene.shading.specular is expected, \
            f"step {s.number} ({s.heading}) writes {'(R·V)^n' if rv else '(N·H)^n'} " \
            f"but draws {s.scene.shading.specular.value}"
        checked.append(s.number)
    assert len(checked) >= 3, checked  # the specular steps and the sum


def test_the_init_step_shows_lines_of_init(lighting: lectures.Lecture) -> None:
    from app.teaching.codegen import fixed_function_c

    for s in lighting.steps:
        if s.show.lines is not None:
            first, last = s.show.lines
            lines = fixed_function_c(s.scene).splitlines()[first - 1:last]
            assert lines[0].startswith("void init(void)") and lines[-1] == "}"


# ---------------------------------------------------------------- stepping, without a window


def test_stepping_a_detour_and_r(lighting: lectures.Lecture) -> None:
    state = AppState.from_scene(presets.load(presets.find("phong-full")), preset_name="phong-full")
    player = LecturePlayer(lighting)
    player.go(state, 0)
    assert state.scene == lighting.steps[0].scene and not player.detoured(state)
    player.next(state)
    assert player.index == 1 and state.labels == lighting.steps[1].labels
    # A detour: the teacher turns the light off.
    from dataclasses import replace

    dark = replace(state.scene, lights=tuple(replace(light, enabled=False)
                                             for light in state.scene.lights))
    state.edit(dark, key="light0.enabled")
    assert player.detoured(state)
    player.restore(state)
    assert state.scene == lighting.steps[1].scene and not player.detoured(state)
    state.undo()
    assert state.scene == dark, "the detour stays on the undo stack"
    player.next(state)  # stepping on leaves the detour without asking
    assert state.scene == lighting.steps[2].scene
    player.go(state, len(lighting.steps) - 1)
    player.next(state)
    assert player.index == len(lighting.steps) - 1


def test_a_motion_runs_over_its_seconds_and_stops_at_a_detour(
        lighting: lectures.Lecture) -> None:
    index = next(i for i, s in enumerate(lighting.steps) if s.motion and s.motion.vary)
    step = lighting.steps[index]
    assert step.motion is not None and step.motion.vary is not None
    state = AppState.from_scene(step.scene)
    player = LecturePlayer(lighting)
    player.go(state, index, now=100.0)
    path = step.motion.vary.path
    assert player.tick(state, now=100.0 + step.motion.seconds / 2)
    halfway = state.scene
    assert not player.tick(state, now=100.0 + step.motion.seconds + 1)
    end = state.scene
    value = presets.to_dict(end)
    assert value != presets.to_dict(halfway) and not state.history.undo_stack[1:]
    assert presets.differences(step.scene, end).keys() == {path.replace("material.",
                                                                        "objects[0].material.")}
    from dataclasses import replace

    state.scene = replace(state.scene, background=(1.0, 0.0, 0.0))  # the teacher's hand
    assert not player.tick(state, now=100.0 + 1)
    assert state.scene.background == (1.0, 0.0, 0.0)


def test_differences_turn_one_scene_into_another() -> None:
    a = presets.load(presets.find("rgb-lights"))
    b = presets.apply_value(a, "lights[2].color", [0.1, 0.2, 0.3])
    b = presets.apply_value(b, "camera.fov_y", 30)
    b = presets.apply_value(b, "objects[1].material.kd", [0.5, 0.5, 0.5])
    diff = presets.differences(a, b)
    assert set(diff) == {"lights[2].color", "camera.fov_y", "objects[1].material.kd"}
    c = a
    for key, value in diff.items():
        c = presets.apply_value(c, key, value)
    assert c == b
    fewer = presets.from_dict({**presets.to_dict(a), "lights": presets.to_dict(a)["lights"][:1]})
    assert set(presets.differences(a, fewer)) == {"lights"}


def test_update_insert_undo_and_save_the_lecture(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LIGHTLAB_USER_PRESETS", str(tmp_path / "presets"))
    mine = _write(tmp_path, "# my own notes on this lecture\n" + TWO_STEPS)
    before = mine.read_text()
    talk = lectures.load(mine)
    state = AppState.from_scene(talk.steps[0].scene)
    player = LecturePlayer(talk)
    player.go(state, 0)
    viewed = presets.apply_value(state.scene, "camera.eye", [0.0, 1.0, 6.0])
    state.edit(viewed, key="camera")
    player.update_step(state)
    assert _drawn(player.lecture.steps[0].scene) == _drawn(viewed)
    assert state.scene == player.lecture.steps[0].scene and not player.detoured(state)
    assert player.lecture.steps[1].scene.camera == viewed.camera, "the next step builds on it"
    player.insert_step(state)
    assert len(player.lecture.steps) == 3 and player.index == 1
    assert _drawn(player.lecture.steps[1].scene) == _drawn(viewed)
    player.undo_edit(state)
    assert len(player.lecture.steps) == 2
    said = lecture_player.save(player)
    # A file written by hand is never rewritten (its comments would be lost).
    assert mine.read_text() == before
    saved = lectures.user_folder() / "talk-edited.toml"
    assert said == f"Lecture saved to {saved}" and saved.is_file()
    again = lectures.load(saved)
    assert _drawn(again.steps[0].scene) == _drawn(viewed) and len(again.steps) == 2
    # From then on the lab's own file is the lecture's, and saved in place.
    player.insert_step(state)
    assert lecture_player.save(player) == f"Lecture saved to {saved}"
    assert len(lectures.load(saved).steps) == 3


def test_a_lecture_file_and_a_steps_png_open_as_a_lecture(tmp_path: Path) -> None:
    path = _write(tmp_path, TWO_STEPS)
    assert opening.open_path(path) == opening.LectureFile(path, 1)
    assert isinstance(opening.open_path(presets.find("course-init")), opening.SceneFile)
    state = AppState.from_scene(presets.load(presets.find("course-init")))
    assert documents.open_path(state, path) and state.want_lecture == (path, 1)


# ---------------------------------------------------------------- the command line


def test_lecture_list_names_the_shipped_lecture(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["lecture", "list"]) == 0
    out = capsys.readouterr().out
    lecture = lectures.load(lectures.find("lighting"))
    assert f"lighting: Lighting, {len(lecture.steps)} steps" in out


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("render") / "steps"
    assert main(["lecture", "render", "lighting", "-o", str(out), "--size",
                 f"{SMALL[0]}x{SMALL[1]}", "--samples", "0"]) == 0
    return out


def test_lecture_render_writes_each_step_as_a_lab_png_that_reopens_at_its_step(
        rendered: Path, lighting: lectures.Lecture, renderer: Renderer) -> None:
    files = sorted(rendered.glob("*.png"))
    assert [p.name for p in files] == [f"step-{n:02d}.png" for n in
                                       range(1, len(lighting.steps) + 1)]
    for path, step in zip(files, lighting.steps, strict=True):
        assert presets.loads(pngfile.read(path).text or "", str(path)) == step.scene
        opened = opening.open_path(path)
        assert isinstance(opened, opening.LectureFile) and opened.picture == path
        assert opened.step == step.number
        assert opened.path.resolve() == lighting.path.resolve() if lighting.path else True
        assert opening.scene_of(opened) == step.scene, "the CLI renders the step's scene"
        pixels = np.asarray(Image.open(path).convert("RGB"))
        plain = renderer.render_image(step.scene, *SMALL)
        if not any(step.labels):  # the picture is the render, exactly
            assert np.array_equal(pixels, plain), f"step {step.number}"
        else:  # the labels are drawn under the objects, the rest is the render
            changed = np.abs(pixels.astype(int) - plain).max(axis=-1) > 0
            assert 0 < changed.mean() < 0.2, f"step {step.number}"


def test_lecture_export_writes_one_page_per_step_with_the_renders_picture(
        tmp_path: Path, rendered: Path, lighting: lectures.Lecture) -> None:
    if shutil.which("pdfinfo") is None or shutil.which("pdfimages") is None:
        pytest.skip("poppler-utils (pdfinfo, pdftoppm, pdfimages) are not installed")
    pdf = tmp_path / "l.pdf"
    assert main(["lecture", "export", "lighting", "-o", str(pdf), "--size",
                 f"{SMALL[0]}x{SMALL[1]}", "--samples", "0"]) == 0
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True,
                          check=True).stdout
    assert f"Pages:           {len(lighting.steps)}" in info
    subprocess.run(["pdfimages", "-png", str(pdf), str(tmp_path / "img")], check=True)
    subprocess.run(["pdftoppm", "-r", "96", "-png", str(pdf), str(tmp_path / "page")],
                   check=True)
    images = sorted(tmp_path.glob("img-*.png"))
    pages = sorted(tmp_path.glob("page-*.png"))
    assert len(images) == len(pages) == len(lighting.steps)
    x, y, w, h = slides.picture_box(SMALL)
    for image, page, step in zip(images, pages, lighting.steps, strict=True):
        embedded = np.asarray(Image.open(image).convert("RGB")).astype(int)
        picture = np.asarray(Image.open(rendered / slides.step_file_name(step))
                             .convert("RGB")).astype(int)
        # The page's own pixels hold the step's picture exactly (stored losslessly).
        assert np.array_equal(embedded[y:y + h, x:x + w], picture), f"page {step.number}"
        # And poppler draws the page at its size; resampled, so close rather than equal.
        drawn = np.asarray(Image.open(page).convert("RGB")).astype(int)
        assert drawn.shape == embedded.shape
        assert np.abs(drawn - embedded).mean() < 12, f"page {step.number}"
    # The handout adds the notes: the pages grow.
    handout = tmp_path / "handout.pdf"
    assert main(["lecture", "export", "lighting", "-o", str(handout), "--notes", "--size",
                 f"{SMALL[0]}x{SMALL[1]}", "--samples", "0"]) == 0
    # Replacing a file the lab did not write needs --force; ours too (a PDF carries no mark).
    before = handout.read_bytes()
    assert main(["lecture", "export", "lighting", "-o", str(handout)]) == 2
    assert handout.read_bytes() == before, "refused, and the file is as it was"


def test_the_slide_draws_heading_caption_and_notes_only_for_a_handout(
        lighting: lectures.Lecture) -> None:
    step = lighting.steps[0]
    picture = np.zeros((SMALL[1], SMALL[0], 3), np.uint8)
    slide, handout = slides.slide(step, picture), slides.slide(step, picture, notes=True)
    assert handout.size[1] > slide.size[1] and handout.size[0] == slide.size[0]
    x, y, w, h = slides.picture_box(SMALL)
    page = np.asarray(slide)
    assert (page[y:y + h, x:x + w] == 0).all() and (page[:y] < 200).any(), "a heading above"
    assert (page[y + h:] < 200).any(), "a caption below"


def test_the_slides_font_has_every_character_the_lecture_uses(
        lighting: lectures.Lecture) -> None:
    from fontTools.ttLib import TTFont

    face = slides.font(20)
    assert isinstance(face, ImageFont.FreeTypeFont)
    cmap = TTFont(face.path).getBestCmap()
    text = "".join(s.heading + s.caption + s.notes + "".join(s.labels) for s in lighting.steps)
    missing = sorted({c for c in text if ord(c) not in cmap and not c.isspace()})
    assert missing == [], f"drawn as boxes on the slides: {missing}"


# ---------------------------------------------------------------- the Python API


def test_the_api_loads_steps_and_draws_a_lecture(lighting: lectures.Lecture,
                                                 tmp_path: Path) -> None:
    talk = api.lecture("lighting")
    assert len(talk) == len(lighting.steps) and talk.title == "Lighting"
    assert talk.scene(3).model == lighting.steps[2].scene
    assert talk.caption(1) == lighting.steps[0].caption
    picture = talk.picture(1, *SMALL)
    assert picture.shape == (SMALL[1], SMALL[0], 3)
    assert np.array_equal(picture, talk.scene(1).render(*SMALL))
    with pytest.raises(PresetError, match=r"step: expected 1 \.\.\. "):
        talk.scene(0)
    with pytest.raises(PresetError, match=r"the slides are a \.pdf file"):
        talk.export(tmp_path / "l.png")


def test_a_save_that_cannot_be_written_says_so(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LIGHTLAB_USER_PRESETS", str(tmp_path / "presets"))
    talk = lectures.load(_write(tmp_path, TWO_STEPS))
    player = LecturePlayer(talk)
    player.edited = True

    def refuse(*_: object, **__: object) -> None:
        raise FileWriteError("talk.toml: could not be written (No space left on device)")

    monkeypatch.setattr("app.files.write_file", refuse)
    assert lecture_player.save(player) == ("Lecture not saved: talk.toml: could not be "
                                           "written (No space left on device)")
    assert player.edited


def test_a_rewritten_step_writes_what_the_view_shows_and_not_its_title() -> None:
    """Update step from the view: the step's `set` holds the differences of
    the picture (a background here); the title and description typed in the
    lab are not written into it, and the step's scene, now unlike its preset,
    says which step it is rather than claiming the preset's words."""
    from app.content import lecture_edits

    lecture = lectures.load(ROOT / "lectures" / "lighting.toml")
    shown = replace(lecture.steps[1].scene, title="renamed in the lab",
                    description="words typed in the lab", background=(0.1, 0.2, 0.3))
    edited = lecture_edits.with_step_scene(lecture, 1, shown)
    written = edited.steps[1].written
    assert written["set"] == {"background": [0.1, 0.2, 0.3]}
    assert edited.steps[1].scene.background == (0.1, 0.2, 0.3)
    assert edited.steps[1].scene.title == "Lighting, step 2: The components of illumination"
    assert edited.steps[1].scene.description.startswith(
        "Made for Lighting, step 2 from phong-full (Full Phong: ambient + diffuse + specular), "
        "with background = [0.1, 0.2, 0.3].")
    assert "typed in the lab" not in edited.steps[1].scene.description


def test_a_step_that_changes_its_preset_says_so_in_its_own_words(
        lighting: lectures.Lecture, tmp_path: Path) -> None:
    """A step's scene claims its preset's title and description only while it
    draws that preset: course-init's "light.c, exactly ... Blinn's half
    vector" is untrue of step 13 (Phong's R, specular alone, on grey), and the
    Scene panel, an F12 screenshot and Save As all take the scene's words."""
    from app.scenefiles.images import load_scene_from_png
    from app.state import screenshots

    changed = 0
    for step in lighting.steps:
        named = next(s for s in reversed(lighting.steps[:step.number])
                     if "scene" in s.written).written["scene"]
        preset = presets.load(presets.find(named))
        differs = presets.differences(preset, step.scene)
        differs.pop("title", None)
        differs.pop("description", None)
        if not differs:
            assert (step.scene.title, step.scene.description) == (preset.title,
                                                                 preset.description)
            continue
        changed += 1
        where = f"Lighting, step {step.number}"
        assert step.scene.title == f"{where}: {step.heading}"
        said = step.scene.description
        assert said.startswith(f"Made for {where} from {named} ({preset.title}), with ")
        assert all(key in said for key in list(differs)[:6]), (step.number, said)
        assert said.endswith(f"Its description was: {preset.description}")
    assert changed >= 10, "the shipped lecture changes its presets in most steps"

    class Picture:  # the view's pixels stand in; the words are what is checked
        size = (8, 8)

        def screenshot_pixels(self, scene: Scene, w: int, h: int) -> np.ndarray:
            return np.zeros((h, w, 3), np.uint8)

    state = AppState.from_scene(lighting.steps[0].scene)
    LecturePlayer(lighting).go(state, 12)
    shot = screenshots.take(state, Picture(), tmp_path)
    assert shot is not None
    reopened = load_scene_from_png(shot)
    assert reopened.title == "Lighting, step 13: Specular reflection"
    assert "shading.specular = 'phong'" in reopened.description
    # A detour from the step (a green background) is an edit of it, and says so.
    state.edit(replace(state.scene, background=(0.0, 0.4, 0.0)), key="detour")
    shot = screenshots.take(state, Picture(), tmp_path)
    assert shot is not None
    detour = load_scene_from_png(shot)
    assert detour.background == (0.0, 0.4, 0.0)
    assert detour.title == f"{shot.stem}: edited from Lighting, step 13 of 24"
    assert detour.description.startswith(
        "Made by editing Lighting, step 13 of 24 (Lighting, step 13: Specular reflection). "
        "Its description was: Made for Lighting, step 13 from course-init")


def test_a_step_that_puts_its_preset_back_takes_the_presets_words_again(
        tmp_path: Path) -> None:
    talk = lectures.load(_write(tmp_path, TWO_STEPS.replace(
        "set = { material = { shininess = 500 } }\nterms = { ambient = false }",
        "set = { material = { shininess = 50 } }")))
    course = presets.load(presets.find("course-init"))
    first, second = talk.steps
    assert first.scene.title == "Exponent, step 1: Low n"
    assert "material.shininess = 5" in first.scene.description
    assert (second.scene.title, second.scene.description) == (course.title, course.description)


def test_a_caption_keeps_its_equations_whole_and_the_slides_draw_them_as_written() -> None:
    """Each "=" of a caption is held to its neighbours by no-break spaces (the
    band's rows are checked in the window, tests/gui/test_lecture.py); a slide
    draws them as spaces, not as a missing glyph's box."""
    step = lectures.load(ROOT / "lectures" / "lighting.toml").steps[12]
    assert step.caption_lines[0] == ("Shiny surfaces reflect like a mirror: "
                                     "I\u00a0=\u00a0Ip ks (R·V)^n.")
    face = slides.font(40)

    def drawn(text: str) -> np.ndarray:
        page = Image.new("L", (400, 60), 255)
        ImageDraw.Draw(page).text((5, 5), text, font=face, fill=0)
        return np.asarray(page)

    assert np.array_equal(drawn("I\u00a0=\u00a0Ip"), drawn("I = Ip"))
    assert not np.array_equal(drawn("I\u00a0=\u00a0Ip"), drawn("I=Ip")), "the spaces are drawn"
