"""The side panel's left edge: a grip that drags the panel wider (the Code
view's long lines at 2x on a projector) or narrower; its width is kept in
AppState.panel_em, in font heights, so a change of UI scale keeps its share."""

from __future__ import annotations

from imgui_bundle import hello_imgui, imgui

from app.state.state import AppState

PANEL_EDGE_WINDOW = "##panel edge"
MIN_PANEL_EM = 18.0  # a narrower panel cuts its sliders' labels
MAX_PANEL_SHARE = 0.8  # of the window's width: the view keeps a fifth
# The grip's window: as the lab's own fixed windows, without decoration or scrolling.
FLAGS = (imgui.WindowFlags_.no_decoration | imgui.WindowFlags_.no_move
         | imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_scroll_with_mouse
         | imgui.WindowFlags_.no_background)


def draw(state: AppState, x: float, h: float, display_w: float) -> None:
    """The side panel's left edge, dragged to make it wider (the Code view's
    long lines at 2x) or narrower: a grip window of its own over the view's
    edge, so that the drag is not the camera's orbit."""
    grip = hello_imgui.em_size(0.5)
    imgui.set_next_window_pos(imgui.ImVec2(x - grip / 2, 0))
    imgui.set_next_window_size(imgui.ImVec2(grip, h))
    imgui.push_style_var(imgui.StyleVar_.window_padding, imgui.ImVec2(0, 0))
    # ImGui's windows are at least 32 px wide: the grip would cover the panel's
    # first buttons (the Code view's Copy) and take their clicks.
    imgui.push_style_var(imgui.StyleVar_.window_min_size, imgui.ImVec2(1, 1))
    imgui.begin(PANEL_EDGE_WINDOW, None, FLAGS)
    # Above the panel it straddles, whichever window was brought forward
    # last; never above a popup or a dialog.
    if not imgui.is_popup_open("", imgui.PopupFlags_.any_popup_id):
        imgui.internal.bring_window_to_display_front(imgui.internal.get_current_window())
    imgui.invisible_button("##panel-edge", imgui.ImVec2(grip, h))
    if imgui.is_item_hovered() or imgui.is_item_active():
        imgui.set_mouse_cursor(imgui.MouseCursor_.resize_ew)
        colour = imgui.get_color_u32(imgui.Col_.separator_hovered)
        imgui.get_window_draw_list().add_line(imgui.ImVec2(x, 0), imgui.ImVec2(x, h), colour,
                                              max(2.0, grip / 3))
    if imgui.is_item_active():
        em = hello_imgui.em_size(1.0)
        width = display_w - imgui.get_io().mouse_pos.x
        width = min(max(width, MIN_PANEL_EM * em), display_w * MAX_PANEL_SHARE)
        state.panel_em = width / em
    imgui.set_item_tooltip("Drag to widen or narrow the panel")
    imgui.end()
    imgui.pop_style_var(2)
