"""The Objects panel's rows for an object read from a mesh file: which file,
its normals, its crease angle, its size. Adding one is app.state.mesh_open's."""

from __future__ import annotations

from pathlib import Path

from imgui_bundle import imgui

from app.geometry import mesh_files
from app.gui import widgets
from app.model.scene import SceneObject
from app.scenefiles.presets import PresetError
from app.state.state import AppState

# The crease angle being dragged, per object: recomputing a big mesh's normals
# takes a moment, so the scene changes when the slider is let go.
_dragging: dict[int, float] = {}


def draw_file_controls(state: AppState, index: int, obj: SceneObject) -> None:
    """The Objects panel's rows for a mesh file: which file, its normals, its size."""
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
