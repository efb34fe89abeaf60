"""Open or drop a mesh file in the lab: it joins the scene as a new object."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from app.geometry import mesh_files
from app.geometry.object_placement import place_new
from app.gui.state import AppState
from app.model.scene import SceneObject
from app.scenefiles.presets import MAX_OBJECTS, PresetError

DEFAULT_ASPECT = 16 / 9  # before the view has been drawn once


def add_mesh_file(state: AppState, path: Path) -> bool:
    """Add the mesh at `path` as an object with the default material, selected;
    a file that cannot be used leaves the scene as it was and says why."""
    scene = state.scene
    if len(scene.objects) >= MAX_OBJECTS:
        state.status = f"Not added: a scene has at most {MAX_OBJECTS} objects"
        return False
    try:  # file_object too: a symbolic-link loop is refused while resolving the path
        obj = mesh_files.file_object(path)
        loaded = mesh_files.load(obj)
    except PresetError as e:
        state.status = f"Not added: {e}"
        return False
    # Beside the scene's objects and in view, not inside the sphere at the
    # origin where every mesh is fitted (app.geometry.object_placement).
    obj, camera = place_new(scene, obj, state.view_aspect or DEFAULT_ASPECT)
    state.edit(replace(scene, objects=(*scene.objects, obj), camera=camera))
    state.selected_object = len(state.scene.objects) - 1
    state.opened_files.append(path)
    normals = ("its own normals" if loaded.own_normals
               else f"smooth normals split at {obj.crease_angle:g} degrees")
    notes = f" ({'; '.join(loaded.notes)})" if loaded.notes else ""
    framed = "; the camera framed to show it" if camera != scene.camera else ""
    state.status = (f"Added {path.name}: {len(loaded.mesh.triangles):,} triangles, "
                    f"{normals}{notes}{framed}")
    return True


# The crease angle being dragged, per object: recomputing a big mesh's normals
# takes a moment, so the scene changes when the slider is let go.
_dragging: dict[int, float] = {}


def draw_file_controls(state: AppState, index: int, obj: SceneObject) -> None:
    """The Objects panel's rows for a mesh file: which file, its normals, its size."""
    from imgui_bundle import imgui

    from app.gui import widgets

    imgui.text(f"File: {Path(obj.path).name}")
    imgui.set_item_tooltip(obj.path)
    try:
        loaded = mesh_files.load(obj)
    except PresetError as e:
        imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.35, 1.0), f"Cannot be drawn: {e.message}")
        return
    own = loaded.own_normals
    imgui.text_disabled(f"{len(loaded.mesh.triangles):,} triangles, "
                        + ("the file's own normals" if own else "smooth normals"))
    imgui.begin_disabled(own)
    value = _dragging.get(index, obj.crease_angle)
    # With the file's own normals the angle does nothing: say so on the slider.
    shown = "unused: the file's normals" if own else "%.0f deg"
    _, value = imgui.slider_float("Crease angle", value, 0.0, 180.0, shown)
    _dragging[index] = value
    if imgui.is_item_deactivated_after_edit():
        widgets.edit_object(state, index, crease_angle=float(value))
    if not imgui.is_item_active():
        _dragging.pop(index, None)
    imgui.end_disabled()
    imgui.set_item_tooltip("Faces meeting at more than this angle get separate normals "
                           "(a sharp edge); the file's own normals, where it has them, win")
    changed, keep = imgui.checkbox("Keep the file's size", obj.keep_size)
    if changed:
        widgets.edit_object(state, index, keep_size=keep)
    imgui.set_item_tooltip("Off: fitted into the unit sphere at the origin")
