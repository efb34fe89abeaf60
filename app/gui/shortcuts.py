"""Every shortcut and mouse gesture of the lab, in one table.

The Lab's key handling (app.gui.app.Lab._shortcuts) dispatches from KEYS, and
the Help panel lists TABLE, so the help cannot drift from what the keys do.
A gesture's row documents app/gui/viewport.py's handling of the mouse.
"""

from __future__ import annotations

from dataclasses import dataclass

from imgui_bundle import imgui


@dataclass(frozen=True)
class Shortcut:
    keys: str  # as the Help panel shows it
    does: str
    action: str = ""  # the Lab's action for a key; "" for a mouse gesture
    key: imgui.Key | None = None
    ctrl: bool = False
    shift: bool = False


K = imgui.Key
TABLE: tuple[Shortcut, ...] = (
    Shortcut("Left drag in the view", "orbit the camera; on a light's sphere: move the "
             "light; on an arrow's tip or a cone's centre: turn it"),
    Shortcut("Middle drag / Shift+left drag", "pan"),
    Shortcut("Wheel", "zoom"),
    Shortcut("Click an object", "select it for the Material, Energy and Plots panels"),
    Shortcut("Ctrl+click in the view", "probe that pixel: its equation term by term "
             "(Ctrl+drag to sweep)"),
    Shortcut("Drag the split line", "move it (Split and term views)"),
    Shortcut("Ctrl+Z", "undo", "undo", K.z, ctrl=True),
    Shortcut("Ctrl+Shift+Z / Ctrl+Y", "redo", "redo", K.z, ctrl=True, shift=True),
    Shortcut("", "", "redo", K.y, ctrl=True),  # the second key for redo, listed above
    Shortcut("Ctrl+O", "open a preset or a lab PNG", "open", K.o, ctrl=True),
    Shortcut("Ctrl+S", "save (Save As for a built-in preset)", "save", K.s, ctrl=True),
    Shortcut("Ctrl+Q", "quit (asks if there are unsaved edits)", "quit", K.q, ctrl=True),
    Shortcut("F12", "screenshot of the 3D view into screenshots/", "screenshot", K.f12),
    Shortcut("Tab", "presentation mode: hide every panel", "presentation", K.tab),
    Shortcut("F11", "full screen", "fullscreen", K.f11),
    Shortcut("F5", "reload the shader files (a compile error shows its log; the last good "
             "shaders keep drawing)", "reload", K.f5),
    Shortcut("Esc", "close a menu, list or colour picker", "close-popups", K.escape),
    # A lecture (docs/lectures.md); a presenter's remote sends PageUp/PageDown and B or ".".
    Shortcut("PageDown / Space / Right / Down", "lecture: the next step", "lecture-next",
             K.page_down),
    Shortcut("", "", "lecture-next", K.space),
    Shortcut("", "", "lecture-next", K.right_arrow),
    Shortcut("", "", "lecture-next", K.down_arrow),
    Shortcut("PageUp / Backspace / Left / Up", "lecture: the step before", "lecture-back",
             K.page_up),
    Shortcut("", "", "lecture-back", K.backspace),
    Shortcut("", "", "lecture-back", K.left_arrow),
    Shortcut("", "", "lecture-back", K.up_arrow),
    Shortcut("Home", "lecture: the first step", "lecture-first", K.home),
    Shortcut("End", "lecture: the last step", "lecture-last", K.end),
    Shortcut("B / .", "lecture: a black screen (again: back)", "lecture-black", K.b),
    Shortcut("", "", "lecture-black", K.period),
    Shortcut("R", "lecture: back to the step as written, after a detour", "lecture-restore",
             K.r),
    Shortcut("Drop a .toml or lab PNG", "open it (a lecture too, or a lecture step's PNG)"),
    Shortcut("Ctrl+click a slider", "type an exact value"),
)
KEYS = tuple(s for s in TABLE if s.key is not None)


def pressed(io: imgui.IO) -> Shortcut | None:
    """The key shortcut pressed this frame, if any (its modifiers exactly)."""
    for s in KEYS:
        assert s.key is not None
        if imgui.is_key_pressed(s.key, False) and io.key_ctrl == s.ctrl \
                and io.key_shift == s.shift:
            return s
    return None
