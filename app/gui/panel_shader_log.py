"""The shader compiler's log: F5 re-reads the shader files and recompiles the
programs in use (Renderer.reload_shaders); when one fails, this window shows
the compiler's messages by file and line ("mesh.frag:12:3: error: ...")
while the last good programs keep drawing. No GL here: the reload itself is
the frame loop's (app/gui/app.py), this module only keeps and shows its result.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from imgui_bundle import hello_imgui, imgui

WINDOW = "Shader compiler log"
_LOCATED = re.compile(r"[\w.-]+\.(?:glsl|vert|frag):\d+:\d+")


@dataclass
class ShaderLog:
    text: str = ""  # the last failed reload's log; empty once a reload compiles
    open: bool = False
    reloads: int = 0
    failures: int = 0

    def record(self, error: str | None) -> None:
        """The result of one reload: None when every program compiled."""
        self.reloads += 1
        if error is None:
            self.text, self.open = "", False
            return
        self.failures += 1
        self.text, self.open = error.strip(), True

    def headline(self) -> str:
        """The first located message, for the status line."""
        for line in self.text.splitlines():
            if _LOCATED.search(line):
                return line.strip()
        lines = [line.strip() for line in self.text.splitlines() if line.strip()]
        return lines[0] if lines else ""


def draw(log: ShaderLog) -> None:
    if not log.open:
        return
    imgui.set_next_window_size(imgui.ImVec2(hello_imgui.em_size(44), hello_imgui.em_size(16)),
                               imgui.Cond_.first_use_ever)
    expanded, still_open = imgui.begin(WINDOW, log.open)
    log.open = bool(still_open)
    if expanded:
        imgui.text_wrapped("The shaders did not compile; the last good programs are still "
                           "drawing. Fix the file and press F5 again.")
        if imgui.button("Copy"):
            imgui.set_clipboard_text(log.text)
        imgui.same_line()
        if imgui.button("Close"):
            log.open = False
        imgui.input_text_multiline("##log", log.text, imgui.ImVec2(-1, -1),
                                   imgui.InputTextFlags_.read_only)
    imgui.end()
