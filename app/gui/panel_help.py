"""Help panel: every shortcut and mouse gesture, from app.gui.shortcuts' table
(the same table the key handling dispatches from)."""

from __future__ import annotations

from imgui_bundle import imgui

from app.gui.shortcuts import TABLE


def draw() -> None:
    flags = imgui.TableFlags_.row_bg | imgui.TableFlags_.borders_inner_h
    if imgui.begin_table("shortcuts", 2, flags):
        for s in TABLE:
            if not s.keys:
                continue  # a second key of a row above
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text_wrapped(s.keys)
            imgui.table_next_column()
            imgui.text_wrapped(s.does)
        imgui.end_table()
