"""Objects panel: add and remove objects, choose mesh and resolution, place them."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from imgui_bundle import imgui

from app.geometry import meshes
from app.gui import widgets
from app.model import limits
from app.model.limits import control_range
from app.model.scene import SceneObject, Transform
from app.scenefiles.presets import MAX_OBJECTS
from app.state.state import AppState

# Past a few hundred the software rasteriser slows to a crawl; Ctrl+click the
# slider to type a larger value, up to the mesh's own limit.
SLIDER_MAX_RESOLUTION = 256


def _max_resolution(kind: str) -> int:
    per_kind: dict[str, int] = getattr(meshes, "MAX_RESOLUTION_OF", {})
    return per_kind.get(kind, meshes.MAX_RESOLUTION)


def _resolution(state: AppState, index: int, obj: SceneObject) -> None:
    resolution = obj.resolution or meshes.DEFAULT_RESOLUTION[obj.mesh]
    high = _max_resolution(obj.mesh)
    changed, value = imgui.slider_int("Resolution", resolution, meshes.MIN_RESOLUTION[obj.mesh],
                                      min(SLIDER_MAX_RESOLUTION, high), "%d",
                                      imgui.SliderFlags_.logarithmic)
    if changed:
        value = max(meshes.MIN_RESOLUTION[obj.mesh], min(high, value))
        widgets.edit_object(state, index, resolution=value)


def _glu_counts(state: AppState, index: int, obj: SceneObject) -> None:
    """A GLU sphere's mesh is gluSphere(slices, stacks): its resolution has no
    effect, so the panel offers the two counts instead."""
    imgui.text_disabled("GLU sphere: gluSphere(q, 1.0, slices, stacks)")
    for name, low, value in (("slices", limits.GLU_MIN_SLICES, obj.slices),
                             ("stacks", limits.GLU_MIN_STACKS, obj.stacks)):
        high = int(control_range("SceneObject", name)[1])
        low = max(low, int(control_range("SceneObject", name)[0]))
        changed, new = imgui.slider_int(name.capitalize(), value, low, high, "%d",
                                        imgui.SliderFlags_.always_clamp)
        if changed:
            widgets.edit_object(state, index, **{name: max(low, min(high, new))})


def draw(state: AppState) -> None:
    scene = state.scene
    for index, obj in enumerate(scene.objects):
        shown = Path(obj.path).name if obj.mesh == "file" else obj.mesh
        chosen, _ = imgui.selectable(f"Object {index}: {shown}##object-row{index}",
                                     index == state.selected_object)
        if chosen:
            state.selected_object = index
    imgui.text_disabled("(or click an object in the 3D view)")
    imgui.begin_disabled(len(scene.objects) >= MAX_OBJECTS)
    if imgui.button("Add object"):
        new = SceneObject(transform=Transform(position=(0.0, 0.0, 0.0)))
        state.edit(replace(scene, objects=(*scene.objects, new)))
        state.selected_object = len(state.scene.objects) - 1
    imgui.end_disabled()
    imgui.same_line()
    imgui.begin_disabled(not scene.objects)
    if imgui.button("Remove object") and scene.objects:
        objects = list(scene.objects)
        del objects[state.selected_object]
        state.edit(replace(scene, objects=tuple(objects)))
    imgui.end_disabled()
    if not state.scene.objects:
        return
    index = state.selected_object
    obj = state.scene.objects[index]
    imgui.separator()
    imgui.push_id(f"object{index}")
    if imgui.begin_combo("Mesh", obj.mesh):
        for kind in meshes.MESH_KINDS:
            if imgui.selectable(kind, kind == obj.mesh)[0]:
                # GLU's counts belong to the sphere alone.
                widgets.edit_object(state, index, mesh=kind, resolution=0,
                                    slices=0, stacks=0)
        imgui.end_combo()
    obj = state.scene.objects[index]
    if obj.mesh == "file":
        from app.gui.mesh_controls import draw_file_controls

        draw_file_controls(state, index, obj)
    elif meshes.is_glu_sphere(obj):
        _glu_counts(state, index, obj)
    else:
        _resolution(state, index, obj)
    t = obj.transform
    changed, v = widgets.drag3("Position", t.position, "Transform", "position", 0.02)
    if changed:
        widgets.edit_transform(state, index, position=v)
    changed, v = widgets.drag3("Rotation", t.rotation, "Transform", "rotation", 0.5)
    if changed:
        widgets.edit_transform(state, index, rotation=v)
    changed, v = widgets.drag3("Scale", t.scale, "Transform", "scale", 0.01)
    if changed and min(v) > 0.0:
        widgets.edit_transform(state, index, scale=v)
    imgui.pop_id()
