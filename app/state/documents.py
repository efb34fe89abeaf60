"""Opening and saving scenes: .toml presets and lab PNGs.

Every error a user can cause (a broken preset, a PNG from elsewhere, a folder
without write permission) ends up in the status line; the current scene is
never touched by a failed open or save.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from app.disk.file_kinds import not_a_scene
from app.files import lab_header, printable, write_file
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.images import ImageWriteError, load_scene_from_png
from app.scenefiles.presets import PresetError
from app.state.state import AppState


def read_scene(path: Path) -> Scene:
    """A scene from a .toml preset or a PNG the lab wrote; PresetError otherwise."""
    from app.geometry.mesh_files import check_files

    if path.suffix.lower() == ".png":
        scene = load_scene_from_png(path)
    else:
        why = not_a_scene(path)  # an OBJ, a photo...: say what it is, not "invalid TOML"
        if why is not None:
            raise PresetError(str(path), "", why)
        scene = presets.load(path)
    check_files(scene)  # a mesh file that cannot be read: not opened, said why
    return scene


def open_path(state: AppState, path: Path) -> bool:
    from app.geometry.mesh_files import is_mesh_file

    if is_mesh_file(path):  # a mesh joins the scene rather than replacing it
        from app.state.mesh_open import add_mesh_file

        return add_mesh_file(state, path)
    lecture = lecture_at(path)
    if lecture is not None:  # the window opens it (app.gui.lecture_desk.LectureDesk.requests)
        state.want_lecture = lecture
        return True
    import warnings

    from app.geometry.meshes import MeshInputWarning

    try:
        # A mesh file changed since the picture, or repaired: said in the status line.
        with warnings.catch_warnings(record=True) as notes:
            warnings.simplefilter("always", MeshInputWarning)
            scene = read_scene(path)
    except PresetError as e:
        state.status = f"Not opened: {e}"
        return False
    # A PNG is a picture of a scene, not a document to save back into.
    document = None if path.suffix.lower() == ".png" else path
    said = "".join(f"; {n.message}" for n in notes if issubclass(n.category, MeshInputWarning))
    state.replace_document(scene, preset_name=None, path=document,
                           status=f"Opened {printable(path)}{said}")
    return True


def lecture_at(path: Path) -> tuple[Path, int] | None:
    """(lecture file, step from 1) if `path` is a lecture (a .toml with steps)
    or the PNG of a lecture's step, which reopens at its step."""
    from app.content import lectures
    from app.disk import pngfile

    if path.suffix.lower() == ".png":
        try:
            marker = pngfile.read(path, lectures.STEP_CHUNK).text
        except pngfile.PngError:
            return None
        found = lectures.parse_marker(marker) if marker else None
        if found is None:
            return None
        where, number = found
        return (where if where.is_file() else lectures.find(where.name), number)
    if path.suffix.lower() == ".toml" and path.is_file():
        from app.disk import toml_text
        from app.files import FileReadError, read_limited

        try:  # FIFOs and devices refused, the size checked before reading
            raw = read_limited(path, lectures.MAX_LECTURE_BYTES)
        except FileReadError:
            return None
        try:
            data = toml_text.parse(raw.decode("utf-8", "replace"))
        except toml_text.TomlError:
            return None
        if isinstance(data.get("steps"), list):
            return (path, 1)
    return None


def open_preset(state: AppState, name: str) -> bool:
    path = presets.find(name)
    try:
        scene = presets.load(path)
    except PresetError as e:
        state.status = f"Not opened: {e}"
        return False
    state.replace_document(scene, preset_name=name, path=None,
                           status=f"Preset {printable(name)}: {printable(scene.title)}")
    return True


def can_save_in_place(state: AppState) -> bool:
    """Save writes back only to a .toml the user opened or saved as; a built-in
    preset or a PNG needs Save As (the presets folder is the lab's, not the user's)."""
    if state.path is None or state.path.suffix.lower() != ".toml":
        return False
    try:
        return presets.preset_dir().resolve() != state.path.resolve().parent
    except OSError:
        return False


def save_to(state: AppState, path: Path, *, replace: bool = False) -> bool:
    """Write the scene to `path` (.toml added). A file the lab did not write is
    replaced only when `replace` (the user said so: dialogs.py asks) or when it
    is the document the user opened and is saving back into."""
    if path.suffix.lower() != ".toml":
        path = path.with_suffix(".toml")
    scene = retitled(state, path)
    text = (lab_header("a scene saved from the lab") + presets.dumps(scene)).encode("utf-8")
    own_document = state.path is not None and path == state.path
    try:
        write_file(path, text, force=replace or own_document)
    except ImageWriteError as e:
        # A full disk or a read-only folder: the scene, its undo history and
        # the dirty mark stay as they were, so nothing is lost; say so.
        state.status = f"Not saved: {e}; the edits are kept, save them elsewhere"
        return False
    if scene != state.scene:  # the new title is part of the saved document
        state.scene = scene
    state.mark_saved(path)
    state.status = f"Saved {printable(path)}"
    return True


def retitled(state: AppState, path: Path) -> Scene:
    """The scene to save or to carry in a screenshot: an edited preset saved
    under a name of its own no longer claims the preset's title and
    description ("The course's init(): ... exactly"), which would be untrue of
    the edit; it says what it is."""
    scene, origin = state.scene, state.origin_scene
    if (state.preset_name is None or scene == origin or scene.title != origin.title
            or scene.description != origin.description):
        return scene  # not an edited preset, or the user retitled it already
    was = f" Its description was: {origin.description}" if origin.description else ""
    return dataclasses.replace(
        scene, title=f"{path.stem}: edited from the {state.preset_name} preset",
        description=f"Made by editing the {state.preset_name} preset ({origin.title}).{was}")
