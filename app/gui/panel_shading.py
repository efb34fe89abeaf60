"""Shading panel: frequency, specular model, sides, viewer, terms, and two conventions."""

from __future__ import annotations

from dataclasses import replace

from imgui_bundle import imgui

from app.gui import tooltips, widgets
from app.model.scene import FlatNormal, Frequency, Shading, Sides, SpecularModel, Terms
from app.state.state import AppState

# The course notes' form: per-pixel, (R.V)^n, a local viewer, abs(N.L) (each
# light sees the side turned to it, as in the notes' equation).
# Flat shading, if chosen, lights each face with its own normal.
TEXTBOOK = {"frequency": Frequency.PHONG, "specular": SpecularModel.PHONG,
            "sides": Sides.ABS, "local_viewer": True, "flat_normal": FlatNormal.FACE}
# What glShadeModel(GL_SMOOTH) + glLight computes with its defaults; GL_FLAT,
# if chosen, lights the provoking vertex with its own normal.
FIXED_FUNCTION = {"frequency": Frequency.GOURAUD, "specular": SpecularModel.BLINN,
                  "sides": Sides.ONE, "local_viewer": False, "flat_normal": FlatNormal.VERTEX}
VIEWS = {
    "Total": Terms(),
    "Ambient only": Terms(ambient=True, diffuse=False, specular=False, emission=False),
    "Diffuse only": Terms(ambient=False, diffuse=True, specular=False, emission=False),
    "Specular only": Terms(ambient=False, diffuse=False, specular=True, emission=False),
    "Emission only": Terms(ambient=False, diffuse=False, specular=False, emission=True),
}


def _set(state: AppState, key: str, **changes: object) -> None:
    shading = replace(state.scene.shading, **changes)  # type: ignore[arg-type]
    state.edit(replace(state.scene, shading=shading), key=f"shading.{key}")


def _matches(shading: Shading, convention: dict[str, object]) -> bool:
    # The flat normal only means something under flat shading.
    return all(getattr(shading, k) == v for k, v in convention.items()
               if k != "flat_normal" or shading.frequency is Frequency.FLAT)


def _radio_row(state: AppState, field: str, options: tuple[tuple[str, object], ...]) -> None:
    current = getattr(state.scene.shading, field)
    for i, (label, value) in enumerate(options):
        widgets.flow(i == 0, label)
        if imgui.radio_button(label, current == value):
            _set(state, field, **{field: value})
        tooltips.tip(f"shading.{field}")


def draw(state: AppState) -> None:
    s = state.scene.shading
    # One convention a line: side by side they do not fit the panel at 1x.
    imgui.text("Convention")
    if imgui.radio_button("Textbook Phong", _matches(s, TEXTBOOK)):
        _set(state, "convention", **TEXTBOOK)
    widgets.help_marker("Course notes: per pixel, (R·V)ⁿ, local viewer, |N·L|.")
    if imgui.radio_button("OpenGL fixed function", _matches(s, FIXED_FUNCTION)):
        _set(state, "convention", **FIXED_FUNCTION)
    widgets.help_marker("glLight defaults: Gouraud, Blinn (N·H)ⁿ, infinite viewer, one side.")
    imgui.text("Frequency")
    _radio_row(state, "frequency", (("Flat", Frequency.FLAT), ("Gouraud", Frequency.GOURAUD),
                                    ("Phong##freq", Frequency.PHONG)))
    if s.frequency is Frequency.FLAT:
        imgui.text("Flat normal")
        _radio_row(state, "flat_normal", (("Face (textbook)", FlatNormal.FACE),
                                          ("Last vertex's (GL_FLAT)", FlatNormal.VERTEX)))
    imgui.text("Specular")
    _radio_row(state, "specular", (("Phong (R·V)ⁿ", SpecularModel.PHONG),
                                   ("Blinn (N·H)ⁿ", SpecularModel.BLINN)))
    imgui.text("Sides")
    _radio_row(state, "sides", (("One", Sides.ONE), ("Two", Sides.TWO), ("|N·L|", Sides.ABS)))
    imgui.text("Viewer")
    _radio_row(state, "local_viewer", (("Local", True), ("Infinite", False)))
    imgui.separator()
    terms = s.terms
    for i, name in enumerate(("ambient", "diffuse", "specular", "emission")):
        widgets.flow(i == 0, name.capitalize())
        changed, on = imgui.checkbox(name.capitalize(), getattr(terms, name))
        tooltips.tip(f"shading.terms.{name}")
        if changed:
            _set(state, "terms", terms=replace(terms, **{name: on}))
    view = next((label for label, t in VIEWS.items() if t == terms), "Custom")
    if imgui.begin_combo("View", view):
        for label, t in VIEWS.items():
            if imgui.selectable(label, label == view)[0]:
                _set(state, "terms", terms=t)
        imgui.end_combo()
    changed, ga = widgets.colour("Global ambient", s.global_ambient, "Shading",
                                 "global_ambient", hdr=True)
    tooltips.tip("shading.global_ambient")
    if changed:
        _set(state, "global_ambient", global_ambient=ga)
    changed, bg = widgets.colour("Background", state.scene.background, "Scene", "background")
    if changed:
        state.edit(replace(state.scene, background=bg), key="background")
