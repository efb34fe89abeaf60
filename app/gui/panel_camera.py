"""Camera panel: field of view, eye and target, projection, reset. The mouse in
the 3D view orbits (left drag), pans (middle or Shift+left drag) and zooms (wheel)."""

from __future__ import annotations

from dataclasses import replace

from imgui_bundle import imgui

from app.gui import widgets
from app.model.scene import Projection
from app.state.state import AppState


def draw(state: AppState) -> None:
    cam = state.scene.camera

    def set_cam(key: str, **changes: object) -> None:
        state.edit(replace(state.scene, camera=replace(cam, **changes)),  # type: ignore[arg-type]
                   key=f"camera.{key}")

    # Wrapped at the panel's edge: one line at 1x ran past it at 2x.
    imgui.push_text_wrap_pos(0.0)
    imgui.text_disabled("Left drag: orbit. Middle / Shift drag: pan. Wheel: zoom.")
    imgui.pop_text_wrap_pos()
    if imgui.radio_button("Perspective", cam.projection is Projection.PERSPECTIVE):
        set_cam("projection", projection=Projection.PERSPECTIVE)
    imgui.same_line()
    if imgui.radio_button("Orthographic", cam.projection is Projection.ORTHOGRAPHIC):
        set_cam("projection", projection=Projection.ORTHOGRAPHIC)
    if cam.projection is Projection.PERSPECTIVE:
        changed, fov = widgets.slider("Field of view", cam.fov_y, "Camera", "fov_y",
                                      high=120.0, fmt="%.1f deg")
        if changed:
            set_cam("fov", fov_y=fov)
    else:
        changed, h = widgets.slider("View height", cam.ortho_height, "Camera", "ortho_height",
                                    low=0.1, high=50.0, log=True, fmt="%.2f")
        if changed:
            set_cam("ortho", ortho_height=h)
    changed, eye = widgets.drag3("Eye", cam.eye, "Camera", "eye", 0.02)
    if changed and eye != cam.target:
        set_cam("eye", eye=eye)
    changed, target = widgets.drag3("Target", cam.target, "Camera", "target", 0.02)
    if changed and target != cam.eye:
        set_cam("target", target=target)
    if imgui.button("Reset camera"):
        state.edit(replace(state.scene, camera=state.origin_scene.camera))
