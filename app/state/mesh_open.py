"""Open or drop a mesh file in the lab: it joins the scene as a new object
(the Objects panel's rows for it are app.gui.mesh_controls')."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from app.geometry import mesh_files
from app.geometry.object_placement import place_new
from app.scenefiles.presets import MAX_OBJECTS, PresetError
from app.state.state import AppState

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
