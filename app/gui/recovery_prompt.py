"""The modal that offers a crashed session's unsaved work back: Restore or
Discard. What it offers and what each answer does is app.state.recovery's
(RecoveryOffer); this module only draws it."""

from __future__ import annotations

from imgui_bundle import imgui

from app import files
from app.state.recovery import RecoveryOffer
from app.state.state import AppState

POPUP = "Restore unsaved work?"


class RecoveryPrompt(RecoveryOffer):
    """RecoveryOffer, drawn as a modal each frame while anything is offered."""

    def draw(self, state: AppState) -> None:
        self.take_notice(state)
        if not self.queue:
            return
        item = self.queue[0]
        if not imgui.is_popup_open(POPUP):
            imgui.open_popup(POPUP)
        opened, _ = imgui.begin_popup_modal(POPUP, None, imgui.WindowFlags_.always_auto_resize)
        if not opened:
            return
        imgui.text("The lab did not close normally last time.")
        imgui.text(f"Unsaved work was autosaved on {item.saved_at:%Y-%m-%d at %H:%M:%S}.")
        if item.scene is not None:
            imgui.text(f"Scene: {files.printable(item.scene.title) or '(untitled)'}")
            if imgui.button("Restore"):
                self.queue.pop(0)
                imgui.close_current_popup()
                self.restore(state, item)
            imgui.same_line()
        if imgui.button("Discard"):
            self.queue.pop(0)
            imgui.close_current_popup()
            self.discard(state, item)
        imgui.text_disabled(f"{files.printable(item.path)} (Discard keeps it there, renamed)")
        imgui.end_popup()
