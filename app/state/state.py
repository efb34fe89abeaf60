"""The one application state object: panels read it and replace its scene.

Nothing here knows ImGui or GL, so the behaviour of edits, undo, dirty flag and
file handling is testable without a window.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from enum import StrEnum
from pathlib import Path
from typing import Any

from app.memo import last_result
from app.model import fields, paths
from app.model.scene import Scene
from app.scenefiles import presets
from app.state.history import History
from app.state.instruments import SplitMode, TermMode
from app.teaching import probe as probing
from app.teaching import surface_point
from app.teaching.probe import Probe
from app.teaching.surface_point import Placement, SurfacePoint, Where

# How long a status message stays before the line says what is on show again.
STATUS_SECONDS = 8.0


class ShotSize(StrEnum):
    VIEW = "view"  # the 3D view's size on screen
    FULL_HD = "1920x1080"
    UHD = "3840x2160"


SHOT_SIZES: dict[ShotSize, tuple[int, int] | None] = {
    ShotSize.VIEW: None,
    ShotSize.FULL_HD: (1920, 1080),
    ShotSize.UHD: (3840, 2160),
}


@dataclass
class AppState:
    scene: Scene
    # The scene as last loaded or saved: dirty means "differs from it".
    saved_scene: Scene
    # What "Reset to preset" returns to: the preset or file as it was opened.
    origin_scene: Scene
    preset_name: str | None = None
    path: Path | None = None  # the file opened or saved, if any
    history: History = field(default_factory=History)
    selected_object: int = 0
    selected_light: int = 0
    status: str = ""
    # When `status` was last set (time.monotonic): a status line is news, and
    # after STATUS_SECONDS the line goes back to saying what is on show.
    status_at: float = 0.0
    # Where a restored autosave came from ("preset course-init, autosaved ..."), if one is on show.
    restored_from: str | None = None
    # The 3D view's width / height, as last drawn: new lights are placed in view.
    view_aspect: float | None = None
    # View options: not part of the scene, never saved.
    show_glyphs: bool = True
    show_labels: bool = True  # the objects' and a lecture's labels under the objects
    # While the scene changes frame after frame (a drag, the orbiting light)
    # the view may draw at a lower resolution to keep the motion smooth; any
    # frame that holds still is drawn again at full resolution at once.
    motion_resolution: bool = True
    presentation: bool = False
    animate_light: bool = False
    animation_speed: float = 30.0  # degrees per second about the target's vertical axis
    ui_scale: float = 1.0
    shot_size: ShotSize = ShotSize.VIEW
    # The teaching instruments (docs/instruments.md): view options too.
    # The pixel probe holds a point on a surface (app.teaching.surface_point):
    # `probe_pixel` is the pixel (x, y) of the view, top left origin, that point
    # lies in now (None while it is out of view or gone). Setting it probes that
    # pixel: its surface point is taken the next time the probe follows the view
    # (`follow_probe`, each frame), and from then on it moves with the point.
    probe_pixel: tuple[int, int] | None = None
    probe_point: SurfacePoint | None = None  # the point held
    probe_place: Placement | None = None  # where it is in the view (None: not yet taken)
    probe: Probe | None = None  # the probe at that point, GPU value filled by the viewport
    probe_scene: Scene | None = None  # the scene `probe` was taken of
    probe_key: tuple[object, ...] | None = None  # what `probe` was followed for
    document_number: int = 0  # documents opened so far: another one is another scene
    show_vectors: bool = True
    show_normals: bool = False
    normal_length: float = 0.1
    split_mode: SplitMode = SplitMode.OFF
    split_preset: str = "phong-full"
    split_x: float = 0.5  # the line, as a fraction of the view's width
    split_difference: bool = False  # show clip(gain |A - B|) instead of A | B
    difference_gain: float = 8.0
    term_mode: TermMode = TermMode.OFF
    term_light: int = 0  # index into scene.lights
    marker_colour: tuple[float, float, float] = (1.0, 0.0, 1.0)
    # What the Plots panel last marked, by plot title: (x, y) or None (for tests).
    plot_marks: dict[str, tuple[float, float] | None] = field(default_factory=dict)
    code_view_text: str = ""  # the Code view's tab on show (for tests)
    code_tab: str = ""  # a Code view tab to bring to the front (a lecture step's), once
    panel_em: float | None = None  # the side panel's width as dragged, in font heights
    code_wrap: bool = False  # the Code view wraps long lines (else it scrolls sideways)
    code_lines: tuple[int, int] | None = None  # only these lines, numbered (a lecture step's)
    # Requests the frame loop carries out (they need GL or the window).
    want_screenshot: bool = False
    want_measure: bool = False  # the Stats panel's Measure button
    show_heatmap: bool = False  # the view shows the measured error's heat map
    want_exit_dialog: bool = False
    want_lecture: tuple[Path, int] | None = None  # a lecture file and its step (from 1) to open
    # Files opened that are not the document: a mesh added to the scene, for
    # the recent files (which note the document itself, state.path, too).
    opened_files: list[Path] = field(default_factory=list)
    want_lecture_closed: bool = False
    # While a lecture's step is on show: "Lighting, step 3 of 24" (the picker and title say it).
    lecture_label: str | None = None
    # A lecture's labels for the objects on show (app.state.lecture_player): view options too.
    labels: tuple[str, ...] = ()
    want_fullscreen_toggle: bool = False

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "status":
            object.__setattr__(self, "status_at", time.monotonic())
        elif name == "probe_pixel":  # a pixel probed: the point there replaces the one held
            object.__setattr__(self, "probe_point", None)
            object.__setattr__(self, "probe_place", None)
        object.__setattr__(self, name, value)

    @classmethod
    def from_scene(cls, scene: Scene, *, preset_name: str | None = None,
                   path: Path | None = None) -> AppState:
        status = f"Preset {preset_name}: {scene.title}" if preset_name else scene.title
        return cls(scene=scene, saved_scene=scene, origin_scene=scene,
                   preset_name=preset_name, path=path, status=status)

    def current_probe(self) -> Probe | None:
        """The probe, if it is of this scene and its point is seen where it is:
        an edit made by a panel drawn before the Pixel probe panel is followed
        in the next frame, so for that frame the probe is stale."""
        if self.probe is None or self.probe_pixel is None or self.probe_scene != self.scene:
            return None
        if (self.probe.x, self.probe.y) != self.probe_pixel:
            return None
        return self.probe

    def follow_probe(self, width: int, height: int) -> None:
        """The probe in a width x height view: a pixel just probed becomes the
        surface point there (or the background); a point held is placed in
        this view of the scene, and probed at itself where it is seen. Once
        per scene, view size and point: every other call is a comparison."""
        if width <= 0 or height <= 0:
            return
        key = (self.scene, width, height, self.probe_pixel, self.probe_point,
               self.document_number)
        if key == self.probe_key:
            return
        scene = self.scene
        if self.probe_point is None and self.probe_place is None and self.probe_pixel is not None:
            x, y = self.probe_pixel
            self.probe = probing.probe(scene, width, height, x, y)
            if self.probe is None:
                self.probe_place = Placement(Where.BACKGROUND, pixel=(x, y))
            else:
                self.probe_point = surface_point.take(scene, self.probe, self.document_number)
                self.probe_place = Placement(Where.SHOWN, screen=(x + 0.5, y + 0.5),
                                             pixel=(x, y))
        elif self.probe_point is not None:
            point = self.probe_point
            place = (Placement(Where.GONE) if point.document != self.document_number
                     else surface_point.place(scene, point, width, height))
            self.probe_place = place
            self.probe = surface_point.probe_at(scene, point, width, height, place)
            # Where the point lies now: not a new pixel to probe (no __setattr__ hook).
            object.__setattr__(self, "probe_pixel", place.pixel)
        else:
            self.probe = None  # nothing probed, or the background
        self.probe_scene = scene
        self.probe_key = (scene, width, height, self.probe_pixel, self.probe_point,
                          self.document_number)

    def clear_probe(self) -> None:
        self.probe_pixel = None
        self.probe = None

    # ------------------------------------------------------------ editing

    @property
    def dirty(self) -> bool:
        """The scene differs from the file, camera included (Save writes it)."""
        return self.scene != self.saved_scene

    @property
    def unsaved_work(self) -> bool:
        """Differs in more than the camera: only this makes quitting ask. A
        look around (orbit, zoom) is saved with the scene and undoable, but
        is not work to lose."""
        return _differs_but_for_camera(self.scene, self.saved_scene)

    def edit_field(self, path: str, value: Any) -> None:
        """One field changed, by its path (app.model.paths): the edit's undo
        key is the path, so one drag of one control is one undo step, and a
        field declared with an undo burst (app.model.fields: the camera's
        wheel notches) groups edits that come close together."""
        declared = fields.declared(*paths.field_of(path, "edit"))
        self.edit(paths.replaced(self.scene, path, value, "edit"), key=paths.canonical(path),
                  burst_s=declared.undo_burst_s if declared is not None else None)

    def edit(self, scene: Scene, key: str | None = None, *,
             burst_s: float | None = None) -> None:
        """Replace the scene by an edited one; `key` names the widget so that
        one drag is one undo step, and with `burst_s` edits of that key less
        than that many seconds apart are one step too (wheel notches)."""
        if scene == self.scene:
            return
        self.history.record(self.scene, key, burst_s=burst_s)
        self.scene = scene
        self._clamp_selection()

    def status_line(self, now: float | None = None) -> str:
        """What the status line shows: the latest news while it is fresh, then
        what is on show."""
        now = time.monotonic() if now is None else now
        if self.status and now - self.status_at < STATUS_SECONDS:
            return self.status
        return self.document_label(long=True)

    def document_label(self, *, long: bool = False) -> str:
        """What is on show, truthfully: a preset as it is, an edit of one,
        a file, or a restored autosave and where it came from."""
        edited = self.unsaved_work
        if self.lecture_label is not None:
            return f"{self.lecture_label} (a detour)" if edited else self.lecture_label
        if self.restored_from is not None and edited:  # Ctrl+Z back: the opened scene
            return f"restored autosave of {self.restored_from}"
        if self.path is not None:
            name = self.path.name
            return f"{name} (edited)" if edited else (
                f"{name}: {self.scene.title}" if long else name)
        if self.preset_name is not None:
            if edited:
                return f"edited from {self.preset_name}"
            return f"{self.preset_name}: {self.scene.title}"
        return "edited scene, not saved" if edited else self.scene.title

    def mark_restored(self, where: str) -> None:
        """A restored autosave is on show: the picker and title say so, not
        the preset the lab was opened on."""
        self.restored_from = where

    def undo(self) -> None:
        previous = self.history.undo(self.scene)
        if previous is None:
            self.status = "Nothing to undo"
            return
        # Say so: the news of the change undone would stay up, no longer true.
        self.status = f"Undone: {changed_parts(self.scene, previous)}"
        self.scene = previous
        self._clamp_selection()

    def redo(self) -> None:
        following = self.history.redo(self.scene)
        if following is None:
            self.status = "Nothing to redo"
            return
        self.status = f"Redone: {changed_parts(self.scene, following)}"
        self.scene = following
        self._clamp_selection()

    def replace_document(self, scene: Scene, *, preset_name: str | None,
                         path: Path | None, status: str) -> None:
        """A preset or file was opened: it becomes the new saved and origin
        scene. The old scene stays on the undo stack, so opening never loses work."""
        if self.dirty:
            status += " (Ctrl+Z returns to the edited scene)"
        self.history.record(self.scene, None)
        self.history.close()
        self.scene = self.saved_scene = self.origin_scene = scene
        self.document_number += 1  # a probe held on the last document is not on this one
        self.preset_name, self.path = preset_name, path
        self.restored_from = self.lecture_label = None  # a lecture's step sets its own again
        self.selected_object = self.selected_light = 0
        self.status = status

    def reset_to_origin(self) -> None:
        self.edit(self.origin_scene)
        self.status = "Reset to the scene as opened (Ctrl+Z brings the edits back)"

    def mark_saved(self, path: Path) -> None:
        # The saved file is now the document: Reset goes back to it, not to
        # the preset it was made from (whose Reset-then-Save would overwrite it).
        self.saved_scene = self.origin_scene = self.scene
        self.path = path
        self.preset_name = None
        self.restored_from = self.lecture_label = None

    def _clamp_selection(self) -> None:
        self.selected_object = min(self.selected_object, max(len(self.scene.objects) - 1, 0))
        self.selected_light = min(self.selected_light, max(len(self.scene.lights) - 1, 0))


@last_result
def _differs_but_for_camera(scene: Scene, saved: Scene) -> bool:
    # Asked several times a frame (the title, the picker, the panels): once per pair.
    return replace(scene, camera=saved.camera) != saved


def changed_parts(before: Scene, after: Scene) -> str:
    """Which parts of the scene differ, in words: "the lights and the camera"."""
    if before.title != after.title:  # another document: an open or a preset undone
        return f"back to {after.title}"
    parts = [words for name, words in (("lights", "the lights"), ("objects", "the objects"),
                                        ("shading", "the shading"), ("camera", "the camera"),
                                        ("background", "the background"))
             if getattr(before, name) != getattr(after, name)]
    if before.description != after.description:
        parts.append("the description")
    if not parts:
        return "a change"
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def load_preset(name: str) -> Scene:
    return presets.load(presets.find(name))


def preset_names() -> list[str]:
    return presets.names()
