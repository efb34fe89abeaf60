"""Opening anything: one function says what a path is and reads it.

`open_path` is the one place that tells a scene preset or scene file, a lab
PNG, a mesh file and a lecture apart; the command line (app.cli_args), the
API (app.api) and the lab's Open (app.state.documents) all call it, so a file
is the same thing to each of them. Anything else is one PresetError line
("it is a JPEG image, not a scene; the lab opens ...").
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from app.disk.file_kinds import not_a_scene
from app.model.errors import PresetError
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.lecture_files import lecture_at


@dataclass(frozen=True)
class SceneFile:
    """A preset or scene file (.toml), or a PNG the lab saved with its scene."""

    path: Path
    scene: Scene

    @property
    def picture(self) -> bool:
        """A PNG is a picture of a scene, not a document to save back into."""
        return self.path.suffix.lower() == ".png"


@dataclass(frozen=True)
class MeshFile:
    """A mesh (OBJ, PLY, STL, OFF, glTF/GLB): it joins a scene as an object;
    reading it is the object's (app.geometry.mesh_files)."""

    path: Path


@dataclass(frozen=True)
class LectureFile:
    """A lecture and the step to open it at: a .toml with steps (step 1), or
    the PNG of a lecture's step (`picture`, which also carries that step's scene)."""

    path: Path
    step: int
    picture: Path | None = None


Opened = SceneFile | MeshFile | LectureFile


def open_path(path: Path, *, check_meshes: bool = True) -> Opened:
    """What `path` is, a scene read and validated; PresetError for anything
    the lab does not open. With `check_meshes`, a scene whose mesh file
    cannot be read is refused here (the command line checks after its --set
    overrides instead, which may change the file)."""
    from app.geometry.mesh_files import is_mesh_file

    if is_mesh_file(path):
        return MeshFile(path)
    lecture = lecture_at(path)
    if lecture is not None:
        where, step = lecture
        return LectureFile(where, step, path if path.suffix.lower() == ".png" else None)
    return SceneFile(path, read_scene(path, check_meshes=check_meshes))


def read_scene(path: Path, *, check_meshes: bool = True) -> Scene:
    """The scene in a .toml preset or a PNG the lab wrote; PresetError otherwise."""
    from app.geometry.mesh_files import check_files
    from app.scenefiles.images import load_scene_from_png

    if path.suffix.lower() == ".png":
        scene = load_scene_from_png(path)
    else:
        why = not_a_scene(path)  # an OBJ, a photo...: say what it is, not "invalid TOML"
        if why is not None:
            raise PresetError(str(path), "", why)
        scene = presets.load(path)
    if check_meshes:
        check_files(scene)  # a mesh file that cannot be read: not opened, said why
    return scene


def scene_of(opened: Opened, *, check_meshes: bool = True) -> Scene:
    """The scene an opened path stands for, where it is one (the command line
    and the API render scenes): a lecture step's PNG is the step's scene; a
    mesh file or a lecture file is one PresetError line saying what to do."""
    if isinstance(opened, SceneFile):
        return opened.scene
    if isinstance(opened, LectureFile):
        if opened.picture is not None:
            return read_scene(opened.picture, check_meshes=check_meshes)
        raise PresetError(str(opened.path), "", "is a lecture, not a scene; "
                          "`lightlab lecture open` gives it, or lightlab.lecture() in a script")
    raise PresetError(str(opened.path), "", "is a mesh file, not a scene; the lab's Open "
                      "adds it to the scene, or lightlab.mesh_object() in a script")
