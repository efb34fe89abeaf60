# ruff: noqa: RUF001  (the Greek gamma is the spot angle, as in the course notes)
"""What each coefficient and light control is in the equation, in one table.

The lab's equation (the probe panel writes it the same way):

    I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·max(N·L, 0) + Ls·ks·max(R·V, 0)ⁿ)

with (N·H)ⁿ for Blinn's specular. Each panel calls `tip(key)` right after
its control, so the text shows on hover.
"""

from __future__ import annotations

from imgui_bundle import hello_imgui, imgui

EQUATION = "I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·max(N·L, 0) + Ls·ks·max(R·V, 0)ⁿ)"

TIPS: dict[str, str] = {
    # Material (per object)
    "material.ka": "ka: ambient reflectance, in Ia·ka (global ambient) and La·ka "
                   "(each light's own ambient)",
    "material.kd": "kd: diffuse reflectance, in Ld·kd·max(N·L, 0)",
    "material.ks": "ks: specular reflectance, in Ls·ks·max(R·V, 0)ⁿ (Blinn: (N·H)ⁿ)",
    "material.shininess": "n: the specular exponent, in Ls·ks·max(R·V, 0)ⁿ; larger n is a "
                          "smaller, sharper highlight. Drag, or type any value in the box",
    "material.emission": "ke: emission, added as is: I = ke + ... (lights nothing else)",
    "material.transmission": "t: transmission, the share of what lies behind that shows "
                             "through: (1 - t)·I + t·behind",
    "material.library": "A classic OpenGL material: sets ka, kd, ks and n together",
    # Lights
    "light.enabled": "On or off: an off light leaves its term out of Σ",
    "light.type": "Ambient: only La·ka. Directional: L is one direction, no att. Point: L "
                  "from the point, with att. Spot: a point light times Warn's spot factor",
    "light.color": "The light's colour: Ld and Ls (and their source for La) are "
                   "colour·intensity",
    "light.intensity": "Scales Ld and Ls: Ld = Ls = colour·intensity",
    "light.position": "Where a point or spot light is: L = normalize(position - P), and "
                      "d = |position - P| in att",
    "light.direction": "The way a directional light travels: L = -direction (normalised). "
                       "OpenGL's GL_POSITION (x, y, z, 0) is the opposite: towards the light",
    "light.gl_position": "glLightfv(GL_LIGHTi, GL_POSITION, {x, y, z, 0}), as the course's "
                         "code writes it: w = 0 makes (x, y, z) the direction towards the "
                         "light, minus Direction. light.c's {1, 1, 1, 0} is Direction "
                         "(-1, -1, -1)",
    "light.axis": "The spot's axis D: spot = max(-L·D, 0)^p inside the cutoff cone",
    "light.ambient": "La: this light's own ambient, in att·spot·La·ka",
    "light.kc": "kc: constant term of att = 1 / (kc + kl·d + kq·d²)",
    "light.kl": "kl: linear term of att = 1 / (kc + kl·d + kq·d²)",
    "light.kq": "kq: quadratic term of att = 1 / (kc + kl·d + kq·d²)",
    "light.range": "A (kc, kl, kq) triple from the Ogre/LearnOpenGL table: att fades "
                   "out near that distance",
    "light.spot_cutoff": "The cutoff angle: spot = 0 where the angle γ between -L and the "
                         "axis exceeds it",
    "light.spot_exponent": "Warn's p: spot = cos(γ)^p inside the cone, a softer or "
                           "tighter spot",
    # Shading (scene-wide)
    "shading.global_ambient": "Ia: the global ambient light, in Ia·ka",
    "shading.ambient": "Include the ambient terms Ia·ka and att·spot·La·ka",
    "shading.diffuse": "Include the diffuse term Ld·kd·max(N·L, 0)",
    "shading.specular": "Include the specular term Ls·ks·max(R·V, 0)ⁿ",
    "shading.emission": "Include the emission ke",
    "shading.choice.frequency": "Where the equation is evaluated: once per face (flat), at the "
                                "vertices with the colours interpolated (Gouraud), or per pixel "
                                "with N interpolated (Phong)",
    "shading.choice.flat_normal": "The one normal a flat face is lit with: the face's own "
                                  "(textbook), or its last vertex's (GL_FLAT's provoking vertex)",
    "shading.choice.specular": "The specular factor: max(R·V, 0)ⁿ with R the mirror of L "
                               "(Phong), or max(N·H, 0)ⁿ with H = normalize(L + V) (Blinn)",
    "shading.choice.sides": "N·L on back faces: max(N·L, 0) on the front side only (one), the "
                            "flipped normal on the back (two), or |N·L| (the course notes)",
    "shading.choice.local_viewer": "V: towards the eye from each point (local), or one "
                                   "direction for the whole view (infinite, OpenGL's default)",
}


def text(key: str) -> str:
    return TIPS[key]


TIP_EM = 24.0  # a tooltip's widest line, in font heights: a little narrower than the panel


def tip(key: str) -> None:
    """The tooltip of the control just drawn (on hover, also when disabled)."""
    show(TIPS[key])


def show(text: str) -> None:
    """`text` as the hovered item's tooltip, wrapped: on one line, the longer
    tips ran past the window's right edge at 2x and were cut off mid-word."""
    if not imgui.begin_item_tooltip():
        return
    margin = 4 * imgui.get_style().window_padding.x
    width = min(hello_imgui.em_size(TIP_EM), imgui.get_io().display_size.x - margin)
    imgui.push_text_wrap_pos(max(width, hello_imgui.em_size(4.0)))
    imgui.text_unformatted(text)
    imgui.pop_text_wrap_pos()
    imgui.end_tooltip()
