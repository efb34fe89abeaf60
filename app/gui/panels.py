"""The side panel's sections, in order: one record each, its title typed once.

A Panel is a title, a draw(ctx) and how its header behaves; the loop in
app.gui.app draws the header from the record (`Panel.header`), so the title a
test or a lecture step names ("Pixel probe") is the one on the screen. What the
panels need from the window comes in one PanelContext, made each frame."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from imgui_bundle import imgui

from app.gui import (
    panel_camera,
    panel_code,
    panel_compare,
    panel_energy,
    panel_help,
    panel_lecture,
    panel_lights,
    panel_material,
    panel_objects,
    panel_plots,
    panel_probe,
    panel_scene,
    panel_shading,
    panel_stats,
    panel_sweep,
    panel_view,
)
from app.gui.dialogs import Dialogs
from app.gui.lecture_desk import LectureDesk
from app.gui.panel_exercise import ExercisePanel
from app.gui.viewport import Viewport
from app.state import lecture_player
from app.state.measure import Measurer
from app.state.recent import RecentFiles
from app.state.state import AppState


@dataclass(frozen=True)
class PanelContext:
    """What the panels draw from: the state and the window's parts."""

    state: AppState
    dialogs: Dialogs
    recent: RecentFiles
    desk: LectureDesk
    exercise: ExercisePanel
    viewport: Viewport | None
    measurer: Measurer
    frame_ms: float
    work_ms: float | None
    lab: panel_sweep.Lab  # the Sweep panel's view of the window


def _always(ctx: PanelContext) -> bool:
    return True


@dataclass(frozen=True)
class Panel:
    title: str  # the header's text and its ImGui id
    draw: Callable[[PanelContext], None]  # the section's body, while it is open
    open_at_start: bool = False
    shown: Callable[[PanelContext], bool] = _always  # no header at all when False
    # The header's text where it says more than the title (the title stays its id).
    label: Callable[[PanelContext], str] | None = None
    every_frame: Callable[[PanelContext], None] | None = None  # open or not

    def header(self, ctx: PanelContext) -> bool:
        """Draw the header; True while the section is open."""
        flags = imgui.TreeNodeFlags_.default_open if self.open_at_start else 0
        text = f"{self.label(ctx)}###{self.title}" if self.label is not None else self.title
        return imgui.collapsing_header(text, flags)

    def show(self, ctx: PanelContext) -> None:
        if self.every_frame is not None:
            self.every_frame(ctx)
        if self.shown(ctx) and self.header(ctx):
            self.draw(ctx)


def _lecture_title(ctx: PanelContext) -> str:
    player = ctx.desk.player
    return f"Lecture: {player.lecture.title}" if player is not None else "Lecture"


def _stats(ctx: PanelContext) -> None:
    if ctx.viewport is not None:
        panel_stats.draw(ctx.viewport.stats, ctx.frame_ms, ctx.state, ctx.measurer,
                         ctx.viewport.size, ctx.work_ms)


PANELS: tuple[Panel, ...] = (
    Panel("Lecture", lambda c: panel_lecture.draw(c.state, c.desk.player, c.desk.save),
          open_at_start=True, shown=lambda c: c.desk.player is not None, label=_lecture_title),
    Panel("Scene", lambda c: panel_scene.draw(c.state, c.dialogs, c.recent), open_at_start=True),
    Panel("Lights", lambda c: panel_lights.draw(c.state), open_at_start=True),
    Panel("Objects", lambda c: panel_objects.draw(c.state), open_at_start=True),
    Panel("Material", lambda c: panel_material.draw(c.state), open_at_start=True),
    Panel("Shading", lambda c: panel_shading.draw(c.state), open_at_start=True),
    Panel("Camera", lambda c: panel_camera.draw(c.state)),
    Panel("View and classroom", lambda c: panel_view.draw(c.state), open_at_start=True),
    Panel(lecture_player.PROBE_SECTION, lambda c: panel_probe.draw(c.state), open_at_start=True,
          every_frame=lambda c: panel_probe.follow_probe(c.state)),
    Panel(lecture_player.PLOTS_SECTION, lambda c: panel_plots.draw(c.state)),
    Panel(lecture_player.COMPARE_SECTION, lambda c: panel_compare.draw(c.state)),
    Panel("Energy budget", lambda c: panel_energy.draw(c.state)),
    Panel("Sweep and record", lambda c: panel_sweep.draw(c.lab)),
    Panel(lecture_player.CODE_SECTION, lambda c: panel_code.draw(
        c.state, c.viewport.sources if c.viewport is not None else None)),
    Panel("Stats", _stats, shown=lambda c: c.viewport is not None),
    Panel(lecture_player.EXERCISE_SECTION, lambda c: c.exercise.draw_section(c.state)),
    Panel("Help", lambda c: panel_help.draw()),
)
