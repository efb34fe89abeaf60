"""Opening and saving scenes: .toml presets and lab PNGs.

Every error a user can cause (a broken preset, a PNG from elsewhere, a folder
without write permission) ends up in the status line; the current scene is
never touched by a failed open or save.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from app.files import lab_header, printable, write_file
from app.model.scene import Scene
from app.scenefiles import opening, presets
from app.scenefiles.images import ImageWriteError
from app.scenefiles.presets import PresetError
from app.state.state import AppState


def open_path(state: AppState, path: Path) -> bool:
    """Open whatever `path` is (app.scenefiles.opening.open_path says): a scene
    replaces the document, a mesh joins the scene, a lecture is handed to the
    window. A failure leaves the scene as it was and says why."""
    import warnings

    from app.geometry.meshes import MeshInputWarning

    try:
        # A mesh file changed since the picture, or repaired: said in the status line.
        with warnings.catch_warnings(record=True) as notes:
            warnings.simplefilter("always", MeshInputWarning)
            opened = opening.open_path(path)
    except PresetError as e:
        state.status = f"Not opened: {e}"
        return False
    if isinstance(opened, opening.MeshFile):  # a mesh joins the scene rather than replacing it
        from app.state.mesh_open import add_mesh_file

        return add_mesh_file(state, opened.path)
    if isinstance(opened, opening.LectureFile):
        # The window opens it (app.gui.lecture_desk.LectureDesk.requests).
        state.want_lecture = (opened.path, opened.step)
        return True
    document = None if opened.picture else path
    said = "".join(f"; {n.message}" for n in notes if issubclass(n.category, MeshInputWarning))
    state.replace_document(opened.scene, preset_name=None, path=document,
                           status=f"Opened {printable(path)}{said}")
    return True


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
    """The scene to save or to carry in a screenshot: an edited preset, or a
    lecture's step edited in a detour, saved under a name of its own no longer
    claims the title and description it was opened with ("The course's
    init(): ... exactly"), which would be untrue of the edit; it says what it is."""
    scene, origin = state.scene, state.origin_scene
    if state.preset_name is not None:
        source = f"the {state.preset_name} preset"
    elif state.lecture_label is not None:
        source = state.lecture_label  # "Lighting, step 13 of 24"
    else:
        return scene  # a file of the user's: its words are theirs
    if scene == origin or scene.title != origin.title or scene.description != origin.description:
        return scene  # not edited, or the user retitled it already
    was = f" Its description was: {origin.description}" if origin.description else ""
    return dataclasses.replace(
        scene, title=f"{path.stem}: edited from {source}",
        description=f"Made by editing {source} ({origin.title}).{was}")
