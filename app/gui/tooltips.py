
"""What each coefficient and light control is in the equation, in one table.

The lab's equation (the probe panel writes it the same way):

    I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·max(N·L, 0) + Ls·ks·max(R·V, 0)ⁿ)

with (N·H)ⁿ for Blinn's specular. Each panel calls `tip(key)` right after
its control, so the text shows on hover: `key` is the field's path, and its
text the field's declaration (app.model.fields); the few controls that are
not one field have theirs below.
"""

from __future__ import annotations

from imgui_bundle import hello_imgui, imgui

from app.model import paths
from app.model.fields import FIELDS

EQUATION = "I = ke + Ia·ka + Σ att·spot·(La·ka + Ld·kd·max(N·L, 0) + Ls·ks·max(R·V, 0)ⁿ)"

# Controls that are not one field of the scene: the rest of the panels' tips
# are the fields' own (app.model.fields), found by the field's path.
TIPS: dict[str, str] = {
    "material.library": "A classic OpenGL material: sets ka, kd, ks and n together",
    "light.gl_position": "glLightfv(GL_LIGHTi, GL_POSITION, {x, y, z, 0}), as the course's "
                         "code writes it: w = 0 makes (x, y, z) the direction towards the "
                         "light, minus Direction. light.c's {1, 1, 1, 0} is Direction "
                         "(-1, -1, -1)",
    "light.axis": "The spot's axis D: spot = max(-L·D, 0)^p inside the cutoff cone",
    "light.kc": "kc: constant term of att = 1 / (kc + kl·d + kq·d²)",
    "light.kl": "kl: linear term of att = 1 / (kc + kl·d + kq·d²)",
    "light.kq": "kq: quadratic term of att = 1 / (kc + kl·d + kq·d²)",
    "light.range": "A (kc, kl, kq) triple from the Ogre/LearnOpenGL table: att fades "
                   "out near that distance",
}


def text(key: str) -> str:
    """A control's tip: a field's, by its path (`material.kd`, `lights[1].position`,
    `shading.terms.specular`: the field's declaration), or a control's of its own."""
    if key in TIPS:
        return TIPS[key]
    owner, name = paths.field_of(key, "tooltip")
    return FIELDS[(owner, name)].tip


TIP_EM = 24.0  # a tooltip's widest line, in font heights: a little narrower than the panel


def tip(key: str) -> None:
    """The tooltip of the control just drawn (on hover, also when disabled);
    its text is looked up only then (forty controls ask every frame)."""
    if imgui.begin_item_tooltip():
        _wrapped(text(key))


def show(text: str) -> None:
    """`text` as the hovered item's tooltip."""
    if imgui.begin_item_tooltip():
        _wrapped(text)


def _wrapped(text: str) -> None:
    """The open tooltip's text, wrapped: on one line, the longer tips ran past
    the window's right edge at 2x and were cut off mid-word."""
    margin = 4 * imgui.get_style().window_padding.x
    width = min(hello_imgui.em_size(TIP_EM), imgui.get_io().display_size.x - margin)
    imgui.push_text_wrap_pos(max(width, hello_imgui.em_size(4.0)))
    imgui.text_unformatted(text)
    imgui.pop_text_wrap_pos()
    imgui.end_tooltip()
