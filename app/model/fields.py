# ruff: noqa: RUF001  (the Greek gamma is the spot angle, as in the course notes)
"""Every field of a scene, declared once: its valid range and what it is in
the equation.

A field is named by its dataclass and its name, ("Material", "kd"), and
reached in a scene by a path (app.model.paths: `objects[1].material.kd`,
`light.position`). What hangs off the declaration:

- `range`: the loader refuses a value outside it (app.scenefiles.presets: a
  preset, --set, --vary, a lecture's `set`, the API's `set`), and the GUI's
  sliders and fields span it (app.model.limits, which reads this table);
- `tip`: the tooltip the panels show on the field's control
  (app.gui.tooltips.tip(path));
- `colour`, `direction`: a single number is grey; a zero vector is refused;
- `undo_burst_s`: edits of the field this many seconds apart are one undo
  step (wheel notches); otherwise one drag of one control is one step.

The GUI's edits are keyed by the field's path, so undo groups by it too. A
new field is its dataclass attribute plus one line here; tests/test_fields.py
holds every field of the model to a declaration and walks each through
--set, the API, undo and its tooltip.

The lab's equation, as the tips write it:

    I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·max(N·L, 0) + Ls·ks·max(R·V, 0)ⁿ)
"""

from __future__ import annotations

from dataclasses import dataclass

from app.model.ranges import Range

# The 24-bit depth buffer resolves dz = z^2 / (near * 2^24): 1e-2 at z = 4 for
# near = 1e-4, where lightlab check's catalogue shows a clean frame; a nearer
# plane makes ordinary scenes z-fight (docs/lighting-model.md), and 0 leaves
# the perspective projection singular.
MIN_NEAR = 1e-4
REFLECTANCE = Range(0.0, 1.0)
LIGHT_COLOUR = Range(0.0, 1e6)
UNBOUNDED = Range(-1e9, 1e9)


@dataclass(frozen=True)
class Declared:
    tip: str
    range: Range | None = None  # numbers only (per component for a vector)
    colour: bool = False
    direction: bool = False
    undo_burst_s: float | None = None


FIELDS: dict[tuple[str, str], Declared] = {
    # Material (per object)
    ("Material", "ka"): Declared("ka: ambient reflectance, in Ia·ka (global ambient) and La·ka "
                                 "(each light's own ambient)", REFLECTANCE, colour=True),
    ("Material", "kd"): Declared("kd: diffuse reflectance, in Ld·kd·max(N·L, 0)", REFLECTANCE,
                                 colour=True),
    ("Material", "ks"): Declared("ks: specular reflectance, in Ls·ks·max(R·V, 0)ⁿ (Blinn: "
                                 "(N·H)ⁿ)", REFLECTANCE, colour=True),
    ("Material", "shininess"): Declared(
        "n: the specular exponent, in Ls·ks·max(R·V, 0)ⁿ; larger n is a smaller, sharper "
        "highlight. Drag, or type any value in the box", Range(0.0, 1e5)),
    ("Material", "emission"): Declared("ke: emission, added as is: I = ke + ... (lights "
                                       "nothing else)", Range(0.0, 1e3), colour=True),
    ("Material", "transmission"): Declared(
        "t: transmission, the share of what lies behind that shows through: "
        "(1 - t)·I + t·behind", REFLECTANCE, colour=True),
    # Transform (per object)
    ("Transform", "position"): Declared("Where the object's centre is, in world units",
                                        UNBOUNDED),
    ("Transform", "rotation"): Declared("Rotation about x, y, z in degrees (applied z, y, x)",
                                        Range(-3600.0, 3600.0)),
    ("Transform", "scale"): Declared("Scale along x, y, z; the normal matrix divides by it",
                                     Range(0.0, 1e6, low_open=True)),
    # Objects
    ("SceneObject", "mesh"): Declared("What is drawn: sphere, cube, torus, plane, teapot, or "
                                      "file (a mesh file)"),
    ("SceneObject", "resolution"): Declared("The mesh's subdivisions; 0: its default",
                                            Range(0, 1024)),
    ("SceneObject", "slices"): Declared("gluSphere's slices (with stacks: GLU's sphere, as "
                                        "glutSolidSphere draws it); 0: not", Range(0, 239)),
    ("SceneObject", "stacks"): Declared("gluSphere's stacks; 0: not GLU's sphere",
                                        Range(0, 239)),  # gluSphere's CACHE_SIZE - 1
    ("SceneObject", "path"): Declared("The mesh file (mesh = \"file\"), relative to the preset"),
    ("SceneObject", "hash"): Declared("The sha256 of the mesh file the picture was made with"),
    ("SceneObject", "crease_angle"): Declared(
        "Faces meeting at more than this angle get separate normals (a sharp edge); the "
        "file's own normals, where it has them, win", Range(0.0, 180.0)),
    ("SceneObject", "keep_size"): Declared("Off: the mesh is fitted into the unit sphere at "
                                           "the origin"),
    ("SceneObject", "label"): Declared("Text printed under the object in the view and on "
                                       "slides (\"n = 5\")"),
    # Lights
    ("Light", "type"): Declared("Ambient: only La·ka. Directional: L is one direction, no att. "
                                "Point: L from the point, with att. Spot: a point light times "
                                "Warn's spot factor"),
    ("Light", "enabled"): Declared("On or off: an off light leaves its term out of Σ"),
    ("Light", "color"): Declared("The light's colour: Ld and Ls (and their source for La) are "
                                 "colour·intensity", LIGHT_COLOUR, colour=True),
    ("Light", "intensity"): Declared("Scales Ld and Ls: Ld = Ls = colour·intensity",
                                     Range(0.0, 1e6)),
    ("Light", "direction"): Declared(
        "The way a directional light travels: L = -direction (normalised). OpenGL's "
        "GL_POSITION (x, y, z, 0) is the opposite: towards the light", UNBOUNDED,
        direction=True),
    ("Light", "position"): Declared("Where a point or spot light is: L = normalize(position "
                                    "- P), and d = |position - P| in att", UNBOUNDED),
    ("Light", "ambient"): Declared("La: this light's own ambient, in att·spot·La·ka",
                                   LIGHT_COLOUR, colour=True),
    ("Light", "diffuse"): Declared("Ld, when it differs from colour·intensity (GL_DIFFUSE)",
                                   LIGHT_COLOUR, colour=True),
    ("Light", "specular"): Declared("Ls, when it differs from colour·intensity (GL_SPECULAR)",
                                    LIGHT_COLOUR, colour=True),
    ("Light", "attenuation"): Declared("kc, kl, kq of att = 1 / (kc + kl·d + kq·d²)",
                                       Range(0.0, 1e6)),
    ("Light", "spot_exponent"): Declared("Warn's p: spot = cos(γ)^p inside the cone, a softer "
                                         "or tighter spot", Range(0.0, 1e4)),
    ("Light", "spot_cutoff"): Declared("The cutoff angle: spot = 0 where the angle γ between -L "
                                       "and the axis exceeds it", Range(0.0, 90.0)),
    # Camera
    ("Camera", "eye"): Declared("Where the camera is", UNBOUNDED, undo_burst_s=0.6),
    ("Camera", "target"): Declared("The point the camera looks at", UNBOUNDED,
                                   undo_burst_s=0.6),
    ("Camera", "up"): Declared("Which way is up on the screen", UNBOUNDED, direction=True),
    ("Camera", "fov_y"): Declared("The perspective view's vertical angle, in degrees",
                                  Range(1.0, 179.0), undo_burst_s=0.6),
    ("Camera", "ortho_height"): Declared("The orthographic view's height, in world units",
                                         Range(0.0, 1e6, low_open=True), undo_burst_s=0.6),
    ("Camera", "near"): Declared("The near clipping plane's distance", Range(MIN_NEAR, 1e6)),
    ("Camera", "far"): Declared("The far clipping plane's distance",
                                Range(0.0, 1e9, low_open=True)),
    ("Camera", "projection"): Declared("Perspective (gluPerspective) or orthographic "
                                       "(glOrtho)"),
    ("Camera", "ortho_fit"): Declared("Which side of the window ortho_height spans (light.c's "
                                      "reshape: the smaller)"),
    # Shading (scene-wide)
    ("Shading", "frequency"): Declared(
        "Where the equation is evaluated: once per face (flat), at the vertices with the "
        "colours interpolated (Gouraud), or per pixel with N interpolated (Phong)"),
    ("Shading", "specular"): Declared(
        "The specular factor: max(R·V, 0)ⁿ with R the mirror of L (Phong), or max(N·H, 0)ⁿ "
        "with H = normalize(L + V) (Blinn)"),
    ("Shading", "sides"): Declared(
        "N·L on back faces: max(N·L, 0) on the front side only (one), the flipped normal on "
        "the back (two), or |N·L| (the course notes)"),
    ("Shading", "local_viewer"): Declared(
        "V: towards the eye from each point (local), or one direction for the whole view "
        "(infinite, OpenGL's default)"),
    ("Shading", "global_ambient"): Declared("Ia: the global ambient light, in Ia·ka",
                                            LIGHT_COLOUR, colour=True),
    ("Shading", "flat_normal"): Declared(
        "The one normal a flat face is lit with: the face's own (textbook), or its last "
        "vertex's (GL_FLAT's provoking vertex)"),
    ("Terms", "ambient"): Declared("Include the ambient terms Ia·ka and att·spot·La·ka"),
    ("Terms", "diffuse"): Declared("Include the diffuse term Ld·kd·max(N·L, 0)"),
    ("Terms", "specular"): Declared("Include the specular term Ls·ks·max(R·V, 0)ⁿ"),
    ("Terms", "emission"): Declared("Include the emission ke"),
    # The scene itself
    ("Scene", "title"): Declared("What the scene shows, in a line"),
    ("Scene", "description"): Declared("What the scene shows and why, for the class"),
    ("Scene", "background"): Declared("The colour behind the objects", REFLECTANCE,
                                      colour=True),
}


def declared(owner: str, name: str) -> Declared | None:
    return FIELDS.get((owner, name))
