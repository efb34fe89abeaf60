"""Crash recovery: the working scene autosaved, and offered back after a crash.

While the scene has unsaved edits, the lab writes it every AUTOSAVE_S seconds
(only when it changed since the last write) to a recovery file in the user's
state folder: $LIGHTLAB_STATE_DIR if set (tests), else
$XDG_STATE_HOME/lightlab, else ~/.local/state/lightlab. The write is atomic
(app.files), so a kill at any moment leaves the previous
autosave or the new one. A clean exit removes the file; so does saving (the
work is then in the user's own file).

Each running lab has its own file, session-PID.toml, so two labs on one
account (two windows in a lesson) never overwrite each other. At start, a
session file whose process is gone is a crash's leftover: a modal
(app/gui/recovery_prompt.py) offers Restore or Discard. Discard never deletes
a user's work: the file is renamed aside (discarded-YYYYMMDD-HHMMSS-PID.toml)
in the same folder.

The file is an ordinary preset (TOML, a few comment lines on top), so it can
also be opened by hand, or with `lightlab render`.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from app import files
from app.files import write_file
from app.model.scene import Scene
from app.scenefiles import presets
from app.scenefiles.images import ImageWriteError
from app.scenefiles.presets import PresetError
from app.state.state import AppState

ENV_DIR = "LIGHTLAB_STATE_DIR"
AUTOSAVE_S = 5.0
PREFIX = "session-"


def state_dir() -> Path:
    override = os.environ.get(ENV_DIR)
    if override:
        return Path(override).expanduser()
    xdg = os.environ.get("XDG_STATE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".local" / "state"
    return base / "lightlab"


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive, and not ours to take
        return True
    except OverflowError:  # beyond any pid the system can give
        return False
    return True


@dataclass
class Leftover:
    """A crashed session's recovery file, read once."""

    path: Path
    pid: int
    saved_at: dt.datetime
    scene: Scene | None
    error: str | None = None  # why it cannot be restored (then only Discard)


def leftovers(folder: Path, own_pid: int | None = None) -> list[Leftover]:
    """Recovery files of sessions that are no longer running, newest first."""
    own_pid = os.getpid() if own_pid is None else own_pid
    found: list[Leftover] = []
    try:
        candidates = list(folder.glob(f"{PREFIX}*.toml"))
    except OSError:
        return []
    for path in candidates:
        try:
            pid = int(path.stem.removeprefix(PREFIX))
        except ValueError:
            continue
        if pid == own_pid or pid_alive(pid):
            continue
        try:
            when = dt.datetime.fromtimestamp(path.stat().st_mtime)
        except OSError:
            continue
        try:
            found.append(Leftover(path, pid, when, presets.load(path)))
        except PresetError as e:
            found.append(Leftover(path, pid, when, None, str(e)))
    return sorted(found, key=lambda f: f.saved_at, reverse=True)


def set_aside(path: Path, reason: str = "discarded") -> Path:
    """Rename a recovery file out of the way, never deleting it."""
    stamp = dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    for n in range(1000):
        suffix = f"-{n}" if n else ""
        target = path.with_name(f"{reason}-{stamp}-{path.stem.removeprefix(PREFIX)}{suffix}.toml")
        if files.move_aside(path, target):
            return target
    raise FileExistsError(f"{path}: no free name to set it aside")


@dataclass
class Recovery:
    """This session's recovery file and its autosave clock."""

    folder: Path
    interval_s: float = AUTOSAVE_S
    pid: int = field(default_factory=os.getpid)
    clock: Callable[[], float] = time.monotonic
    error: str | None = None  # the last autosave failure, if any
    writes: int = 0
    _written: Scene | None = field(default=None, init=False)
    _last_try: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        self._last_try = self.clock()

    @classmethod
    def for_user(cls) -> Recovery:
        return cls(state_dir())

    @property
    def path(self) -> Path:
        return self.folder / f"{PREFIX}{self.pid}.toml"

    def tick(self, state: AppState) -> bool:
        """Called every frame; writes at most every interval_s, only when the
        scene is dirty and differs from the last autosave. True if it wrote."""
        now = self.clock()
        if now - self._last_try < self.interval_s:
            return False
        self._last_try = now
        if not state.dirty:
            # Saved, or undone back to the file: nothing left to recover.
            if self._written is not None:
                self.remove()
            return False
        if state.scene == self._written:
            return False
        return self.write(state)

    def write(self, state: AppState) -> bool:
        where = state.path or (f"preset {state.preset_name}" if state.preset_name else "unsaved")
        header = (f"# Lighting Lab recovery file: unsaved work on {where},\n"
                  f"# autosaved {dt.datetime.now():%Y-%m-%d %H:%M:%S} by process {self.pid}.\n"
                  "# An ordinary preset: open it in the lab to get the scene back.\n\n")
        data = (header + presets.dumps(state.scene)).encode("utf-8")
        try:
            write_file(self.path, data)
        except ImageWriteError as e:
            if self.error != str(e):  # say it once, not every few seconds
                state.status = f"Autosave failed (the edits are still here): {e}"
            self.error = str(e)
            return False
        self.error = None
        self._written = state.scene
        self.writes += 1
        return True

    def remove(self) -> None:
        with contextlib.suppress(OSError):
            self.path.unlink()
        self._written = None

    def finish(self) -> None:
        """A clean exit: the work was saved or knowingly discarded."""
        self.remove()


class RecoveryOffer:
    """What the modal offers at start (app.gui.recovery_prompt draws it), once
    per crashed session found. A file that cannot be restored is not offered:
    it is set aside at once (files.set_aside: NAME.bad-STAMP, never deleted)
    and the status line says so, so a bad file never stands between the user
    and the lab."""

    def __init__(self, recovery: Recovery, found: list[Leftover]) -> None:
        self.recovery = recovery
        self.queue = [item for item in found if item.scene is not None]
        self.answers: list[tuple[str, Path]] = []  # ("restored" | "discarded", file): for tests
        self.notice = ""  # for the status line, on the first frame
        for item in found:
            if item.scene is None:
                self.notice = _set_aside_unreadable(item)
                self.answers.append(("set aside", item.path))

    @property
    def pending(self) -> bool:
        return bool(self.queue)

    def restore(self, state: AppState, item: Leftover) -> None:
        assert item.scene is not None
        # An edit of the scene the lab opened on: dirty, and Ctrl+Z goes back to it.
        state.edit(item.scene)
        state.mark_restored(f"'{item.scene.title}' from {item.saved_at:%Y-%m-%d %H:%M}")
        state.history.close()
        state.status = (f"Restored the unsaved work autosaved {item.saved_at:%Y-%m-%d %H:%M} "
                        "(Ctrl+Z returns to the scene the lab opened on)")
        # The work now lives in this session's own file; the old one goes
        # only once that write succeeded.
        if self.recovery.write(state):
            with contextlib.suppress(OSError):
                item.path.unlink()
        else:
            with contextlib.suppress(OSError):
                set_aside(item.path, "restored")
        self.answers.append(("restored", item.path))

    def discard(self, state: AppState, item: Leftover) -> None:
        try:
            kept = set_aside(item.path)
        except OSError as e:
            state.status = (f"The recovery file {files.printable(item.path)} stays where it is "
                            f"({files.printable(e)})")
        else:
            state.status = f"Not restored; the autosave is kept as {files.printable(kept)}"
        self.answers.append(("discarded", item.path))

    def take_notice(self, state: AppState) -> None:
        """The status line's word about a set-aside file, on the first frame."""
        if self.notice:
            state.status, self.notice = self.notice, ""


def _set_aside_unreadable(item: Leftover) -> str:
    """The status line: what happened first (it is cut at the window's edge),
    the file's new name without its folder (the modal's folder is the state
    folder), then why."""
    reason = (item.error or "").removeprefix(f"{files.printable(item.path)}: ")
    try:
        kept = files.set_aside(item.path)
    except OSError as e:
        return (f"Recovery file {files.printable(item.path.name)} could not be read and stays "
                f"where it is ({files.printable(e)}): {reason}")
    return (f"Recovery file set aside as {files.printable(kept.name)} (in "
            f"{files.printable(kept.parent)}): it could not be read: {reason}")
