"""Opening anything is one function (app.scenefiles.opening.open_path, issue
24): what a path is, said once for the command line, the API and the lab's
Open. One parametrised test over every kind, and files the lab does not open."""
from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from app import api
from app.cli_args import load_scene
from app.content.lectures import STEP_CHUNK
from app.model.scene import Scene
from app.scenefiles import opening, presets
from app.scenefiles.images import png_data, save_png
from app.scenefiles.presets import PresetError
from app.state import documents
from app.state.state import AppState

SCENE = Scene(title="opened")
PIXELS = np.zeros((4, 6, 3), np.uint8)
LECTURE = '[[steps]]\nheading = "One"\ncaption = "c"\nscene = "course-init"\n'
TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"


def _preset(tmp: Path) -> Path:
    (path := tmp / "mine.toml").write_text(presets.dumps(SCENE))
    return path


def _lab_png(tmp: Path) -> Path:
    save_png(path := tmp / "shot.png", PIXELS, SCENE)
    return path


def _mesh(tmp: Path) -> Path:
    (path := tmp / "tri.obj").write_text(TRIANGLE)
    return path


def _lecture(tmp: Path) -> Path:
    (path := tmp / "talk.toml").write_text(LECTURE)
    return path


def _step_png(tmp: Path) -> Path:
    lecture = _lecture(tmp)
    data = png_data(PIXELS, SCENE, {STEP_CHUNK: f"{lecture.resolve()}#1"})
    (path := tmp / "step-01.png").write_bytes(data)
    return path


def _as_opened(kind: str, tmp: Path, path: Path) -> opening.Opened:
    lecture = tmp / "talk.toml"
    return {"preset": lambda: opening.SceneFile(path, SCENE),
            "lab png": lambda: opening.SceneFile(path, SCENE),
            "mesh": lambda: opening.MeshFile(path),
            "lecture": lambda: opening.LectureFile(path, 1),
            "lecture step png": lambda: opening.LectureFile(lecture.resolve(), 1, path),
            }[kind]()


def _photo(tmp: Path) -> Path:
    (path := tmp / "holiday.jpg").write_bytes(b"\xff\xd8\xff\xe0 not a scene")
    return path


def _broken_toml(tmp: Path) -> Path:
    (path := tmp / "broken.toml").write_text("broken = [")
    return path


def _foreign_png(tmp: Path) -> Path:
    from PIL import Image

    Image.new("RGB", (3, 3)).save(path := tmp / "foreign.png")
    return path


KINDS: dict[str, Callable[[Path], Path]] = {
    "preset": _preset, "lab png": _lab_png, "mesh": _mesh, "lecture": _lecture,
    "lecture step png": _step_png}
BAD: dict[str, tuple[Callable[[Path], Path], str]] = {
    "photo": (_photo, "it is a JPEG image, not a scene; the lab opens"),
    "broken toml": (_broken_toml, "broken.toml"), "foreign png": (_foreign_png, "foreign.png"),
    "missing": (lambda tmp: tmp / "absent.toml", "absent.toml")}


@pytest.mark.parametrize("kind", [*KINDS, *BAD])
def test_open_path_says_what_each_kind_is(kind: str, tmp_path: Path) -> None:
    if kind in BAD:
        make, said = BAD[kind]
        path = make(tmp_path)
        with pytest.raises(PresetError) as e:
            opening.open_path(path)
        assert said in str(e.value) and "\n" not in str(e.value), "one line"
        state = AppState.from_scene(SCENE)
        assert not documents.open_path(state, path) and state.scene is SCENE
        assert state.status == f"Not opened: {e.value}", "the lab's Open says the same"
        with pytest.raises(PresetError):
            load_scene(path)  # the command line, and api.load through it
        return
    path = KINDS[kind](tmp_path)
    opened = opening.open_path(path)
    assert opened == _as_opened(kind, tmp_path, path)
    # The command line and the API render what is a scene, and say what is not.
    if kind in ("mesh", "lecture"):
        with pytest.raises(PresetError, match="not a scene"):
            load_scene(path)
    else:
        assert load_scene(path) == SCENE and api.load(path).model == SCENE
    # The lab's Open acts on the same answer.
    state = AppState.from_scene(presets.load(presets.find("course-init")))
    assert documents.open_path(state, path), state.status
    if isinstance(opened, opening.SceneFile):
        assert state.scene == SCENE and state.path == (None if opened.picture else path)
    elif isinstance(opened, opening.MeshFile):
        assert state.scene.objects[-1].path == str(path.resolve())
    else:
        assert state.want_lecture == (opened.path, opened.step)


def test_mesh_object_takes_only_a_mesh_file(tmp_path: Path) -> None:
    assert api.mesh_object(_mesh(tmp_path)).path == str((tmp_path / "tri.obj").resolve())
    with pytest.raises(PresetError, match="is not a mesh file"):
        api.mesh_object(_preset(tmp_path))
